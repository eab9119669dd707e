/* What the instances of the pair loop share (sph/rates.c, the lane source
 * rates_lanes.h and its variants rates_<isa>.c). */
#ifndef SANDSPH_SPH_RATES_INTERNAL_H
#define SANDSPH_SPH_RATES_INTERNAL_H

#include <math.h>
#include <stdint.h>

#include "sandsph/core/lanes.h"
#include "sandsph/core/nlist.h"
#include "sandsph/sph/material_point.h"
#include "sandsph/sph/rates.h"

_Static_assert(SPH_PD_USED <= SPH_PD_N && SPH_PD_N % 8 == 0,
               "the pair record: SPH_PD_USED fields in SPH_PD_N doubles (64-byte rows)");

/* The constants of one call, computed once. */
struct rates_ctx {
  struct sph_sim *s;
  struct sph_particles *p;
  const struct sph_grid *g;
  const struct sph_nlist *nl; /* NULL: the cell walk */
  const struct sph_kernel *k;
  const double *pd;           /* pair data records (s->pd) */
  double supp2, h, av_a, av_b, eta2, as_n, w_dx, gx, gy, damp;
  double rep_r0, rep_r02, rep_k;
  double con_r0, con_r02, con_k; /* soil-soil contact penalty */
  int bonet_lok;
  int rep, con; /* rep_k > 0, con_k > 0 */
};

/* Particle i's sums over its neighbours, and its own values the rates
 * need. */
struct rates_out {
  double l00, l01, l10, l11; /* sum V (v_b - v_a) (x) gradW */
  double m00, m01, m10, m11; /* sum V x_ba (x) gradW */
  double ax, ay, vxi, vyi, rhoi;
};

/* Particle i's rates from its sums: the correction and the trace are
 * the D = 2 material-point operations (sph/material_point_dim.h). */
static inline __attribute__((always_inline)) void
rates_finish(const struct rates_ctx *c, size_t i, const struct rates_out *a) {
  struct sph_particles *p = c->p;
  double l[2][2] = {{a->l00, a->l01}, {a->l10, a->l11}};
  if (c->bonet_lok) { /* l <- l M^-1, skipped where M is near singular */
    const double m[2][2] = {{a->m00, a->m01}, {a->m10, a->m11}};
    mp_bonet_lok_2d(l, m);
  }
  p->l[0][i] = l[0][0]; p->l[1][i] = l[0][1]; p->l[2][i] = l[1][0]; p->l[3][i] = l[1][1];
  p->drho[i] = -a->rhoi * mp_trace_2d((const double(*)[2])l);
  p->a[0][i] = a->ax + c->gx - c->damp * a->vxi;
  p->a[1][i] = a->ay + c->gy - c->damp * a->vyi;
}

/* The vector variants (rates_<isa>.c): the soil groups g of [g0, g1)
 * whose particles all lie in [begin, end) as 8 lanes, the particles in
 * [begin, end) of the others one by one. Without artificial stress. */
void rates_groups_portable(const struct rates_ctx *c, size_t g0, size_t g1, size_t begin,
                           size_t end);
void rates_groups_avx2(const struct rates_ctx *c, size_t g0, size_t g1, size_t begin, size_t end);
void rates_groups_avx512(const struct rates_ctx *c, size_t g0, size_t g1, size_t begin,
                         size_t end);

#endif
