/* What the instances of the wall extrapolation share (walls/extrapolate.c,
 * the lane source extrapolate_lanes.h, its variants extrapolate_<isa>.c). */
#ifndef SANDSPH_WALLS_EXTRAPOLATE_INTERNAL_H
#define SANDSPH_WALLS_EXTRAPOLATE_INTERNAL_H

#include <math.h>
#include <stdint.h>

#include "sandsph/core/lanes.h"
#include "sandsph/core/omp_loop.h"
#include "sandsph/core/simd.h"
#include "sandsph/walls/conditions.h"
#include "sandsph/walls/walls.h"

/* The constants of one call (of its struct walls_extrapolate_in). */
struct extrapolate_ctx {
  struct sph_particles *p;
  const struct sph_grid *g;
  const struct sph_nlist *nl; /* NULL: the cell walk */
  const struct sph_kernel *k;
  const struct sph_wall *walls;
  double supp2, t;            /* t: the walls' push time */
  double gx, gy, dt, spacing, wall_rho;
  int push, isotropic;
};

/* The Shepard sums of a wall particle over its soil neighbours. */
struct extrapolate_sums {
  double sw, sxx, syy, szz, sxy, vx, vy, rho, rx, ry;
};

/* A rotating wall as its condition sees it at push time t: a copy with the
 * normal turned by theta, and the acceleration of its point (x, y): the
 * translation's, the ramp's alpha ez x r and the centripetal -omega^2 r. */
static inline const struct sph_wall *wall_turned(const struct sph_wall *w, double t, double x,
                                          double y, struct sph_wall *out, double acc[2]) {
  struct sph_wall_pose o;
  walls_pose(w, t, &o);
  *out = *w;
  out->normal[0] = o.c * w->normal[0] - o.sn * w->normal[1];
  out->normal[1] = o.sn * w->normal[0] + o.c * w->normal[1];
  const double rx = x - o.pivot[0] - o.d[0], ry = y - o.pivot[1] - o.d[1];
  acc[0] += -o.alpha * ry - o.omega * o.omega * rx;
  acc[1] += o.alpha * rx - o.omega * o.omega * ry;
  return out;
}

/* Wall particle i's values from its sums (inline: most walls have no
 * soil near, and the call would cost more than their values). */
static inline __attribute__((always_inline)) void
extrapolate_finish(const struct extrapolate_ctx *c, size_t i, const struct extrapolate_sums *sums) {
  struct sph_particles *p = c->p;
  const struct extrapolate_sums a = *sums;
  const double sw = a.sw, sxx = a.sxx, syy = a.syy, szz = a.szz, sxy = a.sxy;
  const double rho = a.rho, rx = a.rx, ry = a.ry, vx = a.vx, vy = a.vy;
  if (sw <= 0.0) {
    for (int q = 0; q < S_N; q++) p->sig[q][i] = 0.0;
    p->rho[i] = c->wall_rho;
    p->vw[0][i] = p->v[0][i];
    p->vw[1][i] = p->v[1][i];
    return;
  }
  const struct sph_wall *w = &c->walls[p->wall[i]];
  double dd[2], vv[2], acc[2];
  walls_motion(w, c->t, dd, vv, acc);
  struct sph_wall turned; /* a rotating wall: its normal turned, the point's acceleration */
  if (w->omega != 0.0) w = wall_turned(w, c->t, p->x[0][i], p->x[1][i], &turned, acc);
  const double gax = c->gx - acc[0], gay = c->gy - acc[1];
  const double inv = 1.0 / sw;
  /* equilibrium d sigma_ij/dx_j = -rho (g - a_w)_i carried across the wall */
  double tx = gax * rx * inv, ty = gay * ry * inv;
  const struct wall_condition_in in = {
      .v = {p->v[0][i], p->v[1][i]}, .vs = {vx * inv, vy * inv},
      .soil = {sxx * inv, syy * inv, szz * inv, sxy * inv}, .rho = rho * inv,
      .dt = c->dt, .spacing = c->spacing, .push = c->push};
  const double *soil = in.soil;
  double sig[4], vw[2];
  if (c->isotropic) {
    double tt = tx + ty;
    sig[0] = soil[0] - tt;
    sig[1] = soil[1] - tt;
    sig[2] = soil[2] - tt;
  } else {
    sig[0] = soil[0] - tx;
    sig[1] = soil[1] - ty;
    sig[2] = soil[2];
  }
  sig[3] = soil[3];
  p->rho[i] = in.rho;
  w->condition->apply(w, &in, sig, vw); /* walls/conditions.h */
  p->sig[S_XX][i] = sig[0];
  p->sig[S_YY][i] = sig[1];
  p->sig[S_ZZ][i] = sig[2];
  p->sig[S_XY][i] = sig[3];
  p->vw[0][i] = vw[0];
  p->vw[1][i] = vw[1];
}


/* The vector variants (extrapolate_<isa>.c): the walls of [begin, end),
 * the neighbour-list groups as 8 lanes, the walls with no soil near one by
 * one; 0 (nothing done) unless begin and end are column boundaries. */
int extrapolate_groups_portable(const struct extrapolate_ctx *c, size_t begin, size_t end);
int extrapolate_groups_avx2(const struct extrapolate_ctx *c, size_t begin, size_t end);
int extrapolate_groups_avx512(const struct extrapolate_ctx *c, size_t begin, size_t end);

#endif
