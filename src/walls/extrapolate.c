/* The Adami et al. (2012) extrapolation of soil stress, density and
 * velocity onto the wall particles, generalised to a stress tensor with
 * gravity and wall acceleration terms; the wall's condition
 * (walls/conditions.h) then sets the ghost velocity and may limit the
 * traction. A gather over the wall's soil
 * neighbours (the neighbour list, or the one neighbour walk when it is not
 * valid: the same pairs in the same order), instantiated per kernel; with
 * AVX-512 (core/simd.h) 8 walls at a time, one per lane, the same bits. */
#include <math.h>

#include "sandsph/core/omp_loop.h"
#include "sandsph/walls/conditions.h"
#include "sandsph/walls/walls.h"
#include "sandsph/core/simd.h"

struct extrapolate_ctx {
  struct sph_sim *s;
  struct sph_particles *p;
  const struct sph_grid *g;
  const struct sph_nlist *nl; /* NULL: the cell walk */
  const struct sph_kernel *k;
  double supp2, t;
  int isotropic;
};

/* The Shepard sums of wall particle i over its soil neighbour j. */
struct extrapolate_sums {
  double xi, yi, sw, sxx, syy, szz, sxy, vx, vy, rho, rx, ry;
};

static inline __attribute__((always_inline)) void
extrapolate_pair(const struct extrapolate_ctx *c, struct extrapolate_sums *a, size_t j,
                 const int kt) {
  const struct sph_particles *p = c->p;
  double dx = a->xi - p->x[0][j], dy = a->yi - p->x[1][j];
  double r2 = dx * dx + dy * dy;
  if (r2 >= c->supp2) return;
  double W = kernel_w_of(kt, c->k, sqrt(r2));
  a->sw += W;
  a->sxx += p->sig[S_XX][j] * W;
  a->syy += p->sig[S_YY][j] * W;
  a->szz += p->sig[S_ZZ][j] * W;
  a->sxy += p->sig[S_XY][j] * W;
  a->vx += p->v[0][j] * W;
  a->vy += p->v[1][j] * W;
  a->rho += p->rho[j] * W;
  a->rx += p->rho[j] * dx * W;
  a->ry += p->rho[j] * dy * W;
}

static inline __attribute__((always_inline)) void
extrapolate_finish(const struct extrapolate_ctx *c, size_t i, const struct extrapolate_sums *sums);

/* A rotating wall as its condition sees it at push time t: a copy with the
 * normal turned by theta, and the acceleration of its point (x, y): the
 * translation's, the ramp's alpha ez x r and the centripetal -omega^2 r. */
static const struct sph_wall *wall_turned(const struct sph_wall *w, double t, double x,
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

static inline __attribute__((always_inline)) void
extrapolate_one(const struct extrapolate_ctx *c, size_t i, const int kt) {
  struct sph_particles *p = c->p;
  if (p->kind[i] != sph_kind_wall) return;
  struct extrapolate_sums a = {.xi = p->x[0][i], .yi = p->x[1][i]};
  if (c->nl) { /* the wall's soil neighbours (often none) */
    const uint32_t *nj = c->nl->j;
    for (size_t q = c->nl->start[i]; q < c->nl->start[i + 1]; q++)
      extrapolate_pair(c, &a, nj[q], kt);
  } else {
    struct grid_neighbour_ranges nr;
    grid_neighbour_ranges(c->g, p->cell[i], &nr);
    for (int rg = 0; rg < nr.n; rg++)
      for (size_t j = nr.begin[rg]; j < nr.end[rg]; j++)
        if (p->kind[j] == sph_kind_soil) extrapolate_pair(c, &a, j, kt);
  }
  extrapolate_finish(c, i, &a);
}

/* Wall particle i's values from its sums. */
static inline __attribute__((always_inline)) void
extrapolate_finish(const struct extrapolate_ctx *c, size_t i, const struct extrapolate_sums *sums) {
  struct sph_sim *s = c->s;
  struct sph_particles *p = c->p;
  const struct extrapolate_sums a = *sums;
  const double sw = a.sw, sxx = a.sxx, syy = a.syy, szz = a.szz, sxy = a.sxy;
  const double rho = a.rho, rx = a.rx, ry = a.ry, vx = a.vx, vy = a.vy;
  if (sw <= 0.0) {
    for (int q = 0; q < S_N; q++) p->sig[q][i] = 0.0;
    p->rho[i] = s->wall_rho;
    p->vw[0][i] = p->v[0][i];
    p->vw[1][i] = p->v[1][i];
    return;
  }
  const struct sph_wall *w = &s->walls[p->wall[i]];
  double dd[2], vv[2], acc[2];
  walls_motion(w, s->stage == sph_stage_push ? c->t : 0.0, dd, vv, acc);
  struct sph_wall turned; /* a rotating wall: its normal turned, the point's acceleration */
  if (w->omega != 0.0) w = wall_turned(w, s->stage == sph_stage_push ? c->t : 0.0,
                                       p->x[0][i], p->x[1][i], &turned, acc);
  const double gax = s->g[0] - acc[0], gay = s->g[1] - acc[1];
  const double inv = 1.0 / sw;
  /* equilibrium d sigma_ij/dx_j = -rho (g - a_w)_i carried across the wall */
  double tx = gax * rx * inv, ty = gay * ry * inv;
  const struct wall_condition_in in = {
      .v = {p->v[0][i], p->v[1][i]}, .vs = {vx * inv, vy * inv},
      .soil = {sxx * inv, syy * inv, szz * inv, sxy * inv}, .rho = rho * inv,
      .dt = s->dt, .spacing = s->spacing, .push = s->stage == sph_stage_push};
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

#if SPH_HAVE_AVX512
/* The vector loop: the NLIST_LANES wall particles of a group (the walls
 * with soil near, core/nlist.h) at once, one lane each, every lane over
 * its own soil list in its order with extrapolate_pair's operations, a
 * pair masked off where extrapolate_pair returns early. */
static inline SPH_AVX512 __attribute__((always_inline)) void
extrapolate_group8(const struct extrapolate_ctx *c, size_t g, const int kt) {
  const struct sph_particles *p = c->p;
  const struct nlist_groups *gr = &c->nl->walls;
  const uint32_t *gi = gr->i + (size_t)NLIST_LANES * g;
  const uint32_t pad = (uint32_t)p->n;
  __mmask8 lanes = 0;
  for (int l = 0; l < NLIST_LANES; l++)
    if (gi[l] != pad) lanes |= (__mmask8)(1u << l);
  const __m256i ii = _mm256_loadu_si256((const __m256i *)gi);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d xi = _mm512_mask_i32gather_pd(zero, lanes, ii, p->x[0], 8);
  const __m512d yi = _mm512_mask_i32gather_pd(zero, lanes, ii, p->x[1], 8);
  const __m512d supp2 = _mm512_set1_pd(c->supp2);
  __m512d sw = zero, sxx = zero, syy = zero, szz = zero, sxy = zero, vx = zero, vy = zero;
  __m512d rho = zero, rx = zero, ry = zero;
  for (size_t row = gr->row[g]; row < gr->row[g + 1]; row++) {
    const uint32_t *jr = gr->j + (size_t)NLIST_LANES * row;
    __mmask8 valid = 0;
    for (int l = 0; l < NLIST_LANES; l++)
      if (jr[l] != pad) valid |= (__mmask8)(1u << l);
    const __m256i jj = _mm256_loadu_si256((const __m256i *)jr);
    const __m512d dx = xi - _mm512_mask_i32gather_pd(zero, valid, jj, p->x[0], 8);
    const __m512d dy = yi - _mm512_mask_i32gather_pd(zero, valid, jj, p->x[1], 8);
    const __m512d r2 = dx * dx + dy * dy;
    const __mmask8 m = valid & _mm512_cmp_pd_mask(r2, supp2, _CMP_NGE_UQ);
    if (!m) continue;
    const __m512d W = kernel_w8_of(kt, c->k, _mm512_sqrt_pd(r2));
    const __m512d rj = _mm512_mask_i32gather_pd(zero, m, jj, p->rho, 8);
    sw = _mm512_mask_add_pd(sw, m, sw, W);
    sxx = _mm512_mask_add_pd(sxx, m, sxx, _mm512_mask_i32gather_pd(zero, m, jj, p->sig[S_XX], 8) * W);
    syy = _mm512_mask_add_pd(syy, m, syy, _mm512_mask_i32gather_pd(zero, m, jj, p->sig[S_YY], 8) * W);
    szz = _mm512_mask_add_pd(szz, m, szz, _mm512_mask_i32gather_pd(zero, m, jj, p->sig[S_ZZ], 8) * W);
    sxy = _mm512_mask_add_pd(sxy, m, sxy, _mm512_mask_i32gather_pd(zero, m, jj, p->sig[S_XY], 8) * W);
    vx = _mm512_mask_add_pd(vx, m, vx, _mm512_mask_i32gather_pd(zero, m, jj, p->v[0], 8) * W);
    vy = _mm512_mask_add_pd(vy, m, vy, _mm512_mask_i32gather_pd(zero, m, jj, p->v[1], 8) * W);
    rho = _mm512_mask_add_pd(rho, m, rho, rj * W);
    rx = _mm512_mask_add_pd(rx, m, rx, rj * dx * W);
    ry = _mm512_mask_add_pd(ry, m, ry, rj * dy * W);
  }
  double out[10][NLIST_LANES];
  const __m512d v[10] = {sw, sxx, syy, szz, sxy, vx, vy, rho, rx, ry};
  for (int q = 0; q < 10; q++) _mm512_storeu_pd(out[q], v[q]);
  for (int l = 0; l < NLIST_LANES; l++) {
    if (gi[l] == pad) continue;
    const struct extrapolate_sums a = {
        .sw = out[0][l], .sxx = out[1][l], .syy = out[2][l], .szz = out[3][l],
        .sxy = out[4][l], .vx = out[5][l], .vy = out[6][l], .rho = out[7][l],
        .rx = out[8][l], .ry = out[9][l]};
    extrapolate_finish(c, gi[l], &a);
  }
}

/* The walls of [begin, end): the groups as vectors, the walls with no
 * soil near (in no group) one by one (their fast path). 0 unless begin
 * and end are column boundaries (the caller then takes the scalar loop). */
#define EXTRAPOLATE_GROUPS(KT)                                                \
  static SPH_AVX512 int extrapolate_groups_##KT(const struct extrapolate_ctx *c, size_t begin, \
                                                size_t end) {                 \
    const struct sph_nlist *nl = c->nl;                                       \
    if (!nlist_column_boundary(c->g, c->p, begin) ||                          \
        !nlist_column_boundary(c->g, c->p, end))                              \
      return 0;                                                               \
    size_t g0, g1;                                                            \
    nlist_group_range(&nl->walls, begin, end, &g0, &g1);                      \
    SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 4)",                          \
    for (size_t g = g0; g < g1; g++) extrapolate_group8(c, g, sph_kernel_##KT);); \
    size_t f0 = 0, f1 = nl->nfar; /* the far walls in [begin, end) */         \
    while (f0 < f1) {                                                         \
      const size_t mid = (f0 + f1) / 2;                                       \
      if (nl->far[mid] < begin) f0 = mid + 1; else f1 = mid;                  \
    }                                                                         \
    for (size_t f = f0; f < nl->nfar && nl->far[f] < end; f++)                \
      extrapolate_one(c, nl->far[f], sph_kernel_##KT);                        \
    return 1;                                                                 \
  }
SPH_KERNELS(EXTRAPOLATE_GROUPS)
#undef EXTRAPOLATE_GROUPS
#endif

void walls_extrapolate(struct sph_sim *s, size_t begin, size_t end) {
  const struct extrapolate_ctx c = {
      .s = s, .p = &s->p, .g = &s->grid, .k = &s->kern,
      .nl = s->nlist.valid ? &s->nlist : NULL,
      .supp2 = s->kern.support * s->kern.support,
      .t = s->stage == sph_stage_push ? s->time : 0.0,
      .isotropic = s->cfg.wall_stress == sph_wall_stress_isotropic};
#if SPH_HAVE_AVX512
  if (c.nl && sph_simd_available()) {
    int done = 0;
    switch (c.k->type) { /* the kernel is chosen here, once per call */
#define EXTRAPOLATE_CASE(name)                                                \
  case sph_kernel_##name: done = extrapolate_groups_##name(&c, begin, end); break;
      SPH_KERNELS(EXTRAPOLATE_CASE)
#undef EXTRAPOLATE_CASE
    }
    if (done) return;
  }
#endif
  /* the kernel is chosen here, once per call */
#define KERNEL_DISPATCH_BODY(KT)                                              \
  SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 64)",                  \
                   for (size_t i = begin; i < end; i++) extrapolate_one(&c, i, KT);)
  KERNEL_DISPATCH(c.k->type)
#undef KERNEL_DISPATCH_BODY
}
