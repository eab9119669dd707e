/* What the instances of the symplectic Euler update share
 * (symplectic_euler.c, the lane source advance_lanes.h, its variants
 * symplectic_euler_<isa>.c). */
#ifndef SANDSPH_TIME_ADVANCE_INTERNAL_H
#define SANDSPH_TIME_ADVANCE_INTERNAL_H

#include <string.h>

#include "sandsph/core/omp_loop.h"
#include "sandsph/core/lanes.h"
#include "sandsph/core/simd.h"
#include "sandsph/time/integrator.h"

/* Box walls (>= 3 layers) are impenetrable: a soil particle that crossed
 * the soil-facing side of one is put back on that face and loses its
 * velocity into the wall (relative to the wall). The Adami wall stress
 * keeps soil away from walls in normal states; this catches the squeeze at
 * the corner between a mobile wall and the base. Returns 1 if moved. */
static inline int wall_contact(const struct sph_wall_set *ws, double *x, double *y, double *vx,
                               double *vy) {
  int moved = 0;
  for (int w = 0; w < ws->n; w++) {
    const struct sph_wall *rw = &ws->w[w];
    if (!rw->is_box) continue;
    const double x0 = rw->box[0] + rw->disp[0], x1 = rw->box[1] + rw->disp[0];
    const double y0 = rw->box[2] + rw->disp[1], y1 = rw->box[3] + rw->disp[1];
    if (!(*x > x0 && *x < x1 && *y > y0 && *y < y1)) continue;
    const double nx = rw->normal[0], ny = rw->normal[1];
    if (nx > 0) *x = x1; else if (nx < 0) *x = x0;
    if (ny > 0) *y = y1; else if (ny < 0) *y = y0;
    const double vn = (*vx - rw->vnow[0]) * nx + (*vy - rw->vnow[1]) * ny;
    if (vn < 0) {
      *vx -= vn * nx;
      *vy -= vn * ny;
    }
    moved = 1;
  }
  return moved;
}

/* ADVANCE_BLOCKS(sfx) defines advance_blocks_<sfx>(in, begin, end): the
 * blocks of 8 particles whose soil has one material as lanes (instance
 * advance_<sfx>), the others (mixed blocks) and the tail one by one
 * (advance_one); returns the wall contacts. The loops read a local copy
 * of the input (its pointers stay in registers). */
#define ADVANCE_BLOCKS(SFX)                                                   \
  long advance_blocks_##SFX(const struct sph_advance_in *in_, size_t begin, size_t end) { \
    const struct sph_advance_in in = *in_;                                    \
    struct sph_particles *p = in.p;                                           \
    long contacts = 0;                                                        \
    const size_t nblk = (end - begin) / SPH_LANES;                            \
    SPH_PARALLEL_FOR("omp parallel for schedule(static) reduction(+ : contacts)",      \
    for (size_t k = 0; k < nblk; k++) {                                       \
      const size_t i0 = begin + SPH_LANES * k;                                \
      unsigned bits = 0;                                                      \
      int mat = -1, mixed = 0;                                                \
      for (int l = 0; l < SPH_LANES; l++) {                                   \
        if (p->kind[i0 + l] != sph_kind_soil) continue;                       \
        bits |= 1u << l;                                                      \
        if (mat < 0) mat = p->material[i0 + l];                               \
        else if (p->material[i0 + l] != mat) mixed = 1;                       \
      }                                                                       \
      if (!bits) continue;                                                    \
      if (!mixed) {                                                           \
        contacts += advance_##SFX(&in, i0, lane8_mask_bits(bits), &in.mat[mat]); \
        continue;                                                             \
      }                                                                       \
      for (int l = 0; l < SPH_LANES; l++)                                     \
        if (bits & (1u << l))                                                 \
          contacts += advance_one(&in, i0 + l, 1, &in.mat[p->material[i0 + l]]); \
    });                                                                         \
    for (size_t i = begin + SPH_LANES * nblk; i < end; i++)                   \
      if (p->kind[i] == sph_kind_soil)                                        \
        contacts += advance_one(&in, i, 1, &in.mat[p->material[i]]);          \
    return contacts;                                                          \
  }

long advance_blocks_portable(const struct sph_advance_in *in, size_t begin, size_t end);
long advance_blocks_avx2(const struct sph_advance_in *in, size_t begin, size_t end);
long advance_blocks_avx512(const struct sph_advance_in *in, size_t begin, size_t end);

#endif
