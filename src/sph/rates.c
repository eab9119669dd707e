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
 * operations: the same bits.
 * The corrected scheme ([sph] momentum_correction, hourglass; the
 * instances with X = 1, so the default loop is today's) reads a second
 * record per particle (rates_internal.h, SPH_PX_N doubles after the pair
 * records): its Bonet-Lok matrix, summed here from the neighbours'
 * positions and volumes before the pair loop, and its strain rate of the
 * last step. A ghost's record is its owner's, copied along the halo's
 * link to this rank (the periodic images): one rank only. */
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

/* The corrected scheme's records, after the pair records (NULL: off). */
static double *px_records(const struct sph_rates_in *in) {
  return rates_corrected(in->cfg) ? in->pd->rec + SPH_PD_N * in->pd->cap : NULL;
}

void sph_rates_reserve(const struct sph_rates_in *in) {
  struct sph_pair_data *pd = in->pd;
  const size_t n = in->p->n;
  const int corrected = rates_corrected(in->cfg);
  if (corrected && in->nranks > 1)
    sph_error("[sph] momentum_correction and hourglass run on one rank: the ghosts' "
              "correction matrices and strain rates are not exchanged between ranks");
  const size_t row = SPH_PD_N + (corrected ? SPH_PX_N : 0); /* doubles per particle */
  if (pd->cap < n + 1) {
    pd->cap = n + n / 8 + 16;
    free(pd->rec);
    pd->rec = aligned_alloc(64, pd->cap * row * sizeof(double));
    if (!pd->rec) sph_error("out of memory: pair data of %zu particles", pd->cap);
    memset(pd->rec, 0, pd->cap * row * sizeof(double)); /* the padding stays 0 */
  }
  /* the sentinel: r^2 = inf with every particle, so never within the support */
  double *q = pd->rec + SPH_PD_N * n;
  for (int f = 0; f < SPH_PD_N; f++) q[f] = 0.0;
  q[PD_X] = q[PD_Y] = 1e300;
  if (corrected)
    for (int f = 0; f < SPH_PX_N; f++) px_records(in)[SPH_PX_N * n + f] = 0.0;
}

/* The scalar instance of the corrected scheme's pass (rates_lanes.h). */
void px_one(const struct px_ctx *c, size_t i) {
  switch (c->k->type) {
#define PX_CASE(name)                                                         \
  case sph_kernel_##name: px_one_scalar(c, i, sph_kernel_##name); break;
    SPH_KERNELS(PX_CASE)
#undef PX_CASE
  }
}

/* The corrected scheme's records of the soil of [begin, end) (owned):
 * L = M^-1 with M = sum_b V_b x_jb (x) gradW (= -V F x_jb (x) x_jb:
 * symmetric; a wall's V its lattice cell, spacing^2, so that no wall
 * density extrapolated in the same pass is read), D = sym(l) of the last
 * step. Reads positions, masses and densities only: those of the step's
 * start. Over the list groups in lanes where the rates run in lanes: the
 * same sums in the same order, the same bits. */
static void px_records_fill(const struct sph_rates_in *in, size_t begin, size_t end) {
  const struct px_ctx c = {.p = in->p, .k = in->kern, .g = in->grid,
                           .nl = in->nlist, .px = px_records(in),
                           .supp2 = in->kern->support * in->kern->support,
                           .vw = in->spacing * in->spacing, .pad = (uint32_t)in->p->n};
  const enum sph_lanes_isa isa = sph_lanes_isa();
  if (c.nl && isa != SPH_LANES_SCALAR) {
    size_t g0, g1;
    nlist_group_range(&c.nl->soil, begin, end, &g0, &g1);
    switch (isa) {
#if SPH_HAVE_X86_LANES
    case SPH_LANES_AVX512: px_groups_avx512(&c, g0, g1, begin, end); return;
    case SPH_LANES_AVX2: px_groups_avx2(&c, g0, g1, begin, end); return;
#endif
    default: px_groups_portable(&c, g0, g1, begin, end); return;
    }
  }
SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 64)",
  for (size_t i = begin; i < end; i++) px_one(&c, i););
}

/* The ghosts of [begin, end) take their owners' records: the links to
 * this rank (periodic images), whose lists pair them in gid order. */
static void px_ghosts(const struct sph_rates_in *in, size_t begin, size_t end) {
  double *px = px_records(in);
  for (int k = 0; k < in->halo->nlinks; k++) {
    const struct sph_halo_link *l = &in->halo->link[k];
    if (l->rank != in->rank || l->nsend != l->nrecv)
      sph_error("internal: the corrected scheme's ghosts need the halo's own-rank links");
    for (size_t q = 0; q < l->nrecv; q++) {
      const size_t g = l->recv[q], o = l->send[q];
      if (g < begin || g >= end) continue;
      if (in->p->gid[g] != in->p->gid[o]) sph_error("internal: ghost %zu is not the image of %zu", g, o);
      memcpy(px + SPH_PX_N * g, px + SPH_PX_N * o, SPH_PX_N * sizeof(double));
    }
  }
}

void sph_rates_free(struct sph_pair_data *pd) {
  free(pd->rec);
  *pd = (struct sph_pair_data){0};
}

void sph_rates_prepare(const struct sph_rates_in *in, size_t begin, size_t end) {
  struct sph_particles *p = in->p;
  double *rec = in->pd->rec;
  /* an owned wall particle with no soil within the list radius is in no
   * soil's list: while the lists are valid nobody reads its record */
  const struct sph_nlist *nl = in->nlist;
  if (end > p->n || p->n + 1 > in->pd->cap)
    sph_error("sph_rates_prepare: %zu particles, room for %zu", p->n, in->pd->cap);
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
    q[PD_CP] = wall ? 0.0 : in->mat[p->material[j]].c_p;
    q[PD_WALL] = wall ? 1.0 : 0.0;
  });
  double *px = px_records(in);
  if (!px) return;
  const size_t owned_end = in->owned_end;
  const size_t oe = owned_end < end ? owned_end : end;
  if (oe > begin) px_records_fill(in, begin, oe);
  if (end > owned_end) px_ghosts(in, begin > owned_end ? begin : owned_end, end);
}

void sph_rates_compute(const struct sph_rates_in *in, size_t begin, size_t end) {
  const struct sph_kernel *k = in->kern;
  const struct sph_config *cfg = in->cfg;
  const double h = k->h;
  /* penalty against wall penetration, only below 0.75 spacing (on the
   * lattice soil and walls sit one spacing apart, so it is idle there) */
  const double rep_r0 = 0.75 * in->spacing;
  /* and against soil pairs merging where walls crush them (a pair closer
   * than 0.3 spacing is ~10x the sand's density: never met in a flow) */
  const double con_r0 = 0.3 * in->spacing;
  struct rates_ctx c = {
      .mat = in->mat, .p = in->p, .g = in->grid, .k = k,
      .nl = in->nlist, .pd = in->pd->rec,
      .supp2 = k->support * k->support, .h = h,
      .av_a = cfg->av_alpha, .av_b = cfg->av_beta, .eta2 = 0.01 * h * h,
      .as_n = cfg->as_n, .w_dx = kernel_w(k, in->spacing),
      .gx = in->g[0], .gy = in->g[1], .damp = in->damping,
      .rep_r0 = rep_r0, .rep_r02 = rep_r0 * rep_r0,
      .rep_k = cfg->wall_repulsion * in->c_max * in->c_max / in->spacing,
      .con_r0 = con_r0, .con_r02 = con_r0 * con_r0,
      .con_k = cfg->soil_repulsion * in->c_max * in->c_max / in->spacing,
      .bonet_lok = cfg->bonet_lok,
      .mc = cfg->momentum_correction, .hg = cfg->hourglass, .px = px_records(in)};
  c.rep = c.rep_k > 0.0;
  c.con = c.con_k > 0.0;
  const enum sph_lanes_isa isa = sph_lanes_isa();
  if (c.nl && !cfg->artificial_stress && isa != SPH_LANES_SCALAR) {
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
#define RATES_LOOP(KT, ART, X)                                                \
  SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 64)",                  \
                   for (size_t i = begin; i < end; i++) rates_one_scalar(&c, i, KT, ART, X);)
#define KERNEL_DISPATCH_BODY(KT)                                              \
  if (c.px) {                                                                 \
    if (cfg->artificial_stress) { RATES_LOOP(KT, 1, 1); } else { RATES_LOOP(KT, 0, 1); } \
  } else {                                                                    \
    if (cfg->artificial_stress) { RATES_LOOP(KT, 1, 0); } else { RATES_LOOP(KT, 0, 0); } \
  }
  KERNEL_DISPATCH(c.k->type)
#undef KERNEL_DISPATCH_BODY
#undef RATES_LOOP
}
