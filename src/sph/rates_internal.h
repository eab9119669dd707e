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
  const struct sph_material *mat;
  struct sph_particles *p;
  const struct sph_grid *g;
  const struct sph_nlist *nl; /* NULL: the cell walk */
  const struct sph_kernel *k;
  const double *pd;           /* pair data records (in->pd) */
  double supp2, h, av_a, av_b, eta2, as_n, w_dx, gx, gy, damp;
  double rep_r0, rep_r02, rep_k;
  double con_r0, con_r02, con_k; /* soil-soil contact penalty */
  int bonet_lok;
  int rep, con; /* rep_k > 0, con_k > 0 */
  /* the corrected scheme (rates_lanes.h's instances with X = 1) */
  int mc;             /* enum sph_momentum_correction */
  double hg;          /* hourglass coefficient, 0 = off */
  const double *px;   /* its records (SPH_PX_N per particle), NULL when off */
};

/* The corrected scheme's record of a soil particle, after the pair
 * records (sph_rates_prepare): its Bonet-Lok matrix L = M^-1 of the
 * momentum correction (symmetric; I where M is near singular) and the
 * symmetric part D of its velocity gradient of the last step (hourglass
 * control). A ghost's is its owner's (one rank: the periodic images). */
enum { PX_LXX, PX_LYY, PX_LXY, PX_DXX, PX_DYY, PX_DXY, SPH_PX_USED, SPH_PX_N = 8 };
/* What the pass that fills those records reads (sph_rates_prepare). */
struct px_ctx {
  const struct sph_particles *p;
  const struct sph_kernel *k;
  const struct sph_grid *g;
  const struct sph_nlist *nl; /* NULL: the cell walk */
  double *px;
  double supp2, vw;           /* support^2; a wall's volume, spacing^2 */
  uint32_t pad;               /* the padding index of the list groups (n) */
};

/* Particle i's record from its sums m = M (xx yy xy): L = M^-1 where
 * |det M| > 0.25 (mp_bonet_lok's guard), else I; D = sym(l) of the last
 * step. One source for every instance, so the same bits. */
static inline void px_finish(const struct px_ctx *c, size_t i, double mxx, double myy,
                             double mxy) {
  double *e = c->px + SPH_PX_N * i;
  const double det = mxx * myy - mxy * mxy;
  if (det > 0.25 || det < -0.25) {
    e[PX_LXX] = myy / det; e[PX_LYY] = mxx / det; e[PX_LXY] = -mxy / det;
  } else {
    e[PX_LXX] = 1.0; e[PX_LYY] = 1.0; e[PX_LXY] = 0.0;
  }
  e[PX_DXX] = c->p->l[0][i];
  e[PX_DYY] = c->p->l[3][i];
  e[PX_DXY] = 0.5 * (c->p->l[1][i] + c->p->l[2][i]);
}

/* [sph] momentum_correction or hourglass set: the X = 1 instances */
static inline int rates_corrected(const struct sph_config *cfg) {
  return cfg->momentum_correction != sph_mc_none || cfg->hourglass > 0.0;
}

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
 * whose particles all lie in [begin, end) in lanes (8, or two halves of 4
 * with avx2), the particles in
 * [begin, end) of the others one by one. Without artificial stress. */
void rates_groups_portable(const struct rates_ctx *c, size_t g0, size_t g1, size_t begin,
                           size_t end);
void rates_groups_avx2(const struct rates_ctx *c, size_t g0, size_t g1, size_t begin, size_t end);
void rates_groups_avx512(const struct rates_ctx *c, size_t g0, size_t g1, size_t begin,
                         size_t end);
/* The records of the corrected scheme of the soil groups [g0, g1) likewise
 * (the particles in [begin, end) of a group that straddles it one by one). */
void px_groups_portable(const struct px_ctx *c, size_t g0, size_t g1, size_t begin, size_t end);
void px_groups_avx2(const struct px_ctx *c, size_t g0, size_t g1, size_t begin, size_t end);
void px_groups_avx512(const struct px_ctx *c, size_t g0, size_t g1, size_t begin, size_t end);
/* One soil particle's (the W = 1 instance of rates.c). */
void px_one(const struct px_ctx *c, size_t i);

#endif
