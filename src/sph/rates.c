/* The SPH interaction loop for soil particles: velocity gradient (with the
 * optional Bonet-Lok correction), continuity, and the momentum equation in
 * Bui's form with Monaghan viscosity and Gray-Monaghan artificial stress.
 * Gather form: each particle sums over its neighbours in (cell, gid) order
 * (the neighbour list of the last rebuild, core/nlist.h, or the one
 * neighbour walk, core/grid.h, when the list is not valid: the same pairs
 * in the same order) and writes only its own rates, so any thread/rank
 * count gives the same bits. One walk computes everything; the loop is
 * instantiated per kernel (kernel/kernel.h), with and without artificial
 * stress. What the loop reads of a neighbour that does not depend on the
 * pair (V, sigma / rho^2, the velocity seen, c_p) is computed once per
 * particle and step by sph_rates_prepare, with the same operations.
 * The pair term is written once over lanes (rates_lanes.h, core/lanes.h):
 * this file's instance at W = 1 is the scalar loop, the reference; the
 * vector variants (rates_portable.c, rates_avx2.c, rates_avx512.c, chosen
 * at run time by core/simd.h) sum the soil 8 particles at a time, one per
 * lane, each lane over its own list in its own order with the same
 * operations: the same bits. */
#include <stdlib.h>
#include <string.h>

#include "sandsph/core/omp_loop.h"
#include "sandsph/core/error.h"
#include "sandsph/core/simd.h"
#include "rates_internal.h"

/* The scalar loop, the reference: the lane source at W = 1. */
#define RATES_W 1
#define RATES_SFX scalar
#include "rates_lanes.h"
#undef RATES_W
#undef RATES_SFX

void sph_rates_reserve(struct sph_sim *s) {
  struct sph_pair_data *pd = &s->pd;
  const size_t n = s->p.n;
  if (pd->cap < n + 1) {
    pd->cap = n + n / 8 + 16;
    free(pd->rec);
    pd->rec = aligned_alloc(64, pd->cap * SPH_PD_N * sizeof(double));
    if (!pd->rec) sph_error("out of memory: pair data of %zu particles", pd->cap);
    memset(pd->rec, 0, pd->cap * SPH_PD_N * sizeof(double)); /* the padding stays 0 */
  }
  /* the sentinel: r^2 = inf with every particle, so never within the support */
  double *q = pd->rec + SPH_PD_N * n;
  for (int f = 0; f < SPH_PD_N; f++) q[f] = 0.0;
  q[PD_X] = q[PD_Y] = 1e300;
}

void sph_rates_free(struct sph_sim *s) {
  free(s->pd.rec);
  s->pd = (struct sph_pair_data){0};
}

void sph_rates_prepare(struct sph_sim *s, size_t begin, size_t end) {
  struct sph_particles *p = &s->p;
  double *rec = s->pd.rec;
  /* an owned wall particle with no soil within the list radius is in no
   * soil's list: while the lists are valid nobody reads its record */
  const struct sph_nlist *nl = s->nlist.valid ? &s->nlist : NULL;
  if (end > p->n || p->n + 1 > s->pd.cap)
    sph_error("sph_rates_prepare: %zu particles, room for %zu", p->n, s->pd.cap);
SPH_PARALLEL_FOR("omp parallel for schedule(static)",
  for (size_t j = begin; j < end; j++) {
    double *q = rec + SPH_PD_N * j;
    const int wall = p->kind[j] == sph_kind_wall;
    if (wall && nl && p->owned[j] && nl->start[j + 1] == nl->start[j]) continue;
    const double rhoj = p->rho[j], jr2 = 1.0 / (rhoj * rhoj);
    q[PD_X] = p->x[0][j];
    q[PD_Y] = p->x[1][j];
    q[PD_VX] = wall ? p->vw[0][j] : p->v[0][j];
    q[PD_VY] = wall ? p->vw[1][j] : p->v[1][j];
    q[PD_V] = p->mass[j] / rhoj;
    q[PD_SXX] = p->sig[S_XX][j] * jr2;
    q[PD_SYY] = p->sig[S_YY][j] * jr2;
    q[PD_SXY] = p->sig[S_XY][j] * jr2;
    q[PD_M] = p->mass[j];
    q[PD_RHO] = rhoj;
    q[PD_CP] = wall ? 0.0 : s->mat[p->material[j]].c_p;
    q[PD_WALL] = wall ? 1.0 : 0.0;
  });
}

void sph_rates_compute(struct sph_sim *s, size_t begin, size_t end) {
  const struct sph_kernel *k = &s->kern;
  const double h = k->h;
  /* penalty against wall penetration, only below 0.75 spacing (on the
   * lattice soil and walls sit one spacing apart, so it is idle there) */
  const double rep_r0 = 0.75 * s->spacing;
  /* and against soil pairs merging where walls crush them (a pair closer
   * than 0.3 spacing is ~10x the sand's density: never met in a flow) */
  const double con_r0 = 0.3 * s->spacing;
  struct rates_ctx c = {
      .s = s, .p = &s->p, .g = &s->grid, .k = k,
      .nl = s->nlist.valid ? &s->nlist : NULL, .pd = s->pd.rec,
      .supp2 = k->support * k->support, .h = h,
      .av_a = s->cfg.av_alpha, .av_b = s->cfg.av_beta, .eta2 = 0.01 * h * h,
      .as_n = s->cfg.as_n, .w_dx = kernel_w(k, s->spacing),
      .gx = s->g[0], .gy = s->g[1], .damp = s->damping,
      .rep_r0 = rep_r0, .rep_r02 = rep_r0 * rep_r0,
      .rep_k = s->cfg.wall_repulsion * s->c_max * s->c_max / s->spacing,
      .con_r0 = con_r0, .con_r02 = con_r0 * con_r0,
      .con_k = s->cfg.soil_repulsion * s->c_max * s->c_max / s->spacing,
      .bonet_lok = s->cfg.bonet_lok};
  c.rep = c.rep_k > 0.0;
  c.con = c.con_k > 0.0;
  const enum sph_lanes_isa isa = sph_lanes_isa();
  if (c.nl && !s->cfg.artificial_stress && isa != SPH_LANES_SCALAR) {
    size_t g0, g1;
    nlist_group_range(&c.nl->soil, begin, end, &g0, &g1);
    switch (isa) { /* the variant is chosen here, once per call */
#if SPH_HAVE_X86_LANES
    case SPH_LANES_AVX512: rates_groups_avx512(&c, g0, g1, begin, end); return;
    case SPH_LANES_AVX2: rates_groups_avx2(&c, g0, g1, begin, end); return;
#endif
    default: rates_groups_portable(&c, g0, g1, begin, end); return;
    }
  }
  /* the kernel and the artificial stress are chosen here, once per call */
#define RATES_LOOP(KT, ART)                                                   \
  SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 64)",                  \
                   for (size_t i = begin; i < end; i++) rates_one_scalar(&c, i, KT, ART);)
#define KERNEL_DISPATCH_BODY(KT)                                              \
  if (s->cfg.artificial_stress) { RATES_LOOP(KT, 1); } else { RATES_LOOP(KT, 0); }
  KERNEL_DISPATCH(c.k->type)
#undef KERNEL_DISPATCH_BODY
#undef RATES_LOOP
}
