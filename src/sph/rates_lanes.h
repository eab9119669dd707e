/* The pair loop of sph/rates.c, written once over lanes (core/lanes.h).
 * No include guard: an instance per inclusion, with
 *   RATES_W    1 (lane type double: the scalar loop, the reference),
 *              SPH_LANES (lane8: one soil particle of a neighbour-list
 *              group per lane, core/nlist.h) or 4 (lane4: a group as two
 *              halves of 4 lanes, the avx2 variant: a lane8 there is two
 *              ymm registers, too many for the 16 it has)
 *   RATES_SFX  the suffix of the instance's names.
 * At W = 1 the instance is rates_one_<sfx> (one particle over its list or
 * the cell walk), at W = 8 or 4 rates_groups_<sfx> (the groups of a range),
 * which takes the particles of a group that straddles the range from the
 * W = 1 instance named by RATES_SCALAR_SFX. Every lane sums its own neighbours in
 * its own list order with the same operations; a lane's term is masked
 * off where the scalar loop returns early or skips it (lane_any tests let
 * W = 1 branch as before). The material-point terms of a pair are the
 * D = 2 instance of sph/material_point_dim.h (W = 1: material_point.h's
 * mp_*_2d; W = 8, 4: its lane8, lane4 instances mp_*_2d8, mp_*_2d4);
 * here the geometry, the kernel and the wall and contact penalties. */
#include "sandsph/core/omp_loop.h"
#define RATES_CAT_(a, b) a##_##b
#define RATES_CAT(a, b) RATES_CAT_(a, b)
#define RFN(name) RATES_CAT(name, RATES_SFX)
#if RATES_W == 1
#define RL double
#define RM int
#define RMP(name) name##_2d /* sph/material_point.h */
#elif RATES_W == SPH_LANES
#define RL lane8
#define RM lmask8
#define RLN(name) lane8_##name /* the lane type's own helpers (core/lanes.h) */
#define RMP(name) name##_2d8
#include "sandsph/sph/material_point_lane8.h"
#elif RATES_W == SPH_LANES4
#define RL lane4
#define RM lmask4
#define RLN(name) lane4_##name
#define RMP(name) name##_2d4
#include "sandsph/sph/material_point_lane8.h"
#else
#error "RATES_W must be 1, SPH_LANES or SPH_LANES4"
#endif
_Static_assert(NLIST_LANES % RATES_W == 0, "a list group is whole lane vectors");

/* A lane's own values (particle i); L, D: its record of the corrected
 * scheme (rates_internal.h, sig order), with X = 1 only. */
struct RFN(rates_own) {
  RL xi, yi, vxi, vyi, rhoi, Sxx, Syy, Sxy, ci, Rxi, Ryi, Rxyi;
  RL L[6], D[6];
};
/* A lane's sums over its neighbours. */
struct RFN(rates_sum) {
  RL l[2][2], m[2][2], a[2];
};

/* The term of neighbours j[0 .. W) (j != i) in the lanes `live`. X = 1:
 * the corrected scheme ([sph] momentum_correction, hourglass; c->mc and
 * c->hg are the call's), X = 0 compiles it out: today's loop. */
static inline __attribute__((always_inline)) void
RFN(rates_pair)(const struct rates_ctx *c, const struct RFN(rates_own) *a,
                struct RFN(rates_sum) *s, const uint32_t *j, const RM live, const int kt,
                const int art, const int X) {
  RL f[SPH_PD_USED]; /* the pair records of j (sph_rates_prepare) */
  lane_load_fields(c->pd, SPH_PD_N, j, SPH_PD_USED, f);
  const RL dx = a->xi - f[PD_X], dy = a->yi - f[PD_Y];
  const RL r2 = dx * dx + dy * dy;
  const RM m = lane_andnot(live, lane_ge(r2, c->supp2));
  if (!lane_any(m)) return;
  const RL r = lane_sqrt(r2);
  const RL F = kernel_f_lanes(kt, c->k, r);
  const RL xab[2] = {dx, dy}, gw[2] = {F * dx, F * dy};
  const RL mj = f[PD_M], rhoj = f[PD_RHO], Vj = f[PD_V];
  const RM wall = lane_ne(f[PD_WALL], 0.0);
  const RL dv[2] = {f[PD_VX] - a->vxi, f[PD_VY] - a->vyi};
  /* the D = 2 material-point pair terms (sph/material_point_dim.h) */
  RMP(mp_grad_pair)(s->l, s->m, m, Vj, dv, xab, gw);
  RL T[6], Si[6], Sj[6];
  Si[S_XX] = a->Sxx; Si[S_YY] = a->Syy; Si[S_XY] = a->Sxy;
  Sj[S_XX] = f[PD_SXX]; Sj[S_YY] = f[PD_SYY]; Sj[S_XY] = f[PD_SXY];
  const int consistent = X && c->mc == sph_mc_consistent;
  const int bonet_lok = X && c->mc == sph_mc_bonet_lok;
  if (consistent || bonet_lok) { /* the stresses enter below, as a difference */
    T[S_XX] = T[S_YY] = T[S_XY] = lane_splat_as(r2, 0.0);
  } else {
    RMP(mp_pair_stress)(T, Si, Sj);
  }
  const struct mp_av av = {c->h, c->eta2, c->av_a, c->av_b};
  const RL cj = lane_select(wall, a->ci, f[PD_CP]);
  const RL vdotx = RMP(mp_vdotx)(dv, xab);
  RMP(mp_viscosity)(T, &av, m, vdotx, r2, a->ci, cj, a->rhoi, rhoj);
  RL Lj[6], Dj[6]; /* j's record of the corrected scheme; a wall: i's (a mirror) */
  if (X) {
    RL e[SPH_PX_N]; /* all 8: a whole row (transposed where AVX-512 is) */
    lane_load_fields(c->px, SPH_PX_N, j, SPH_PX_N, e);
    Lj[S_XX] = lane_select(wall, a->L[S_XX], e[PX_LXX]);
    Lj[S_YY] = lane_select(wall, a->L[S_YY], e[PX_LYY]);
    Lj[S_XY] = lane_select(wall, a->L[S_XY], e[PX_LXY]);
    Dj[S_XX] = lane_select(wall, a->D[S_XX], e[PX_DXX]);
    Dj[S_YY] = lane_select(wall, a->D[S_YY], e[PX_DYY]);
    Dj[S_XY] = lane_select(wall, a->D[S_XY], e[PX_DXY]);
    if (c->hg > 0.0) {
      RL Dm[6];
      Dm[S_XX] = 0.5 * (a->D[S_XX] + Dj[S_XX]);
      Dm[S_YY] = 0.5 * (a->D[S_YY] + Dj[S_YY]);
      Dm[S_XY] = 0.5 * (a->D[S_XY] + Dj[S_XY]);
      RMP(mp_hourglass)(T, &av, c->hg, m, vdotx, xab, Dm, r2, a->ci, cj, a->rhoi, rhoj);
    }
  }
  if (art) {
    const RL fa = lane_pow(kernel_w_lanes(kt, c->k, r) / c->w_dx, c->as_n);
    RL Ri[6], Rj[6];
    Ri[S_XX] = a->Rxi; Ri[S_YY] = a->Ryi; Ri[S_XY] = a->Rxyi;
    Rj[S_XX] = lane_gather(m, c->p->as[0], j);
    Rj[S_YY] = lane_gather(m, c->p->as[1], j);
    Rj[S_XY] = lane_gather(m, c->p->as[2], j);
    RMP(mp_artificial_pair)(T, Ri, Rj, fa);
  }
  RMP(mp_momentum_pair)(s->a, m, mj, T, gw); /* with X = 1: viscosity, hourglass, R */
  if (consistent) { /* V_b / rho_a (sig_b - sig_a) . L_a gradW */
    RL Sd[6], g[2];
    const RL ri2 = a->rhoi * a->rhoi, rj2 = rhoj * rhoj;
    Sd[S_XX] = Sj[S_XX] * rj2 - Si[S_XX] * ri2;
    Sd[S_YY] = Sj[S_YY] * rj2 - Si[S_YY] * ri2;
    Sd[S_XY] = Sj[S_XY] * rj2 - Si[S_XY] * ri2;
    RMP(mp_sym_apply)(g, a->L, gw);
    RMP(mp_momentum_pair)(s->a, m, Vj / a->rhoi, Sd, g);
  }
  if (bonet_lok) { /* m_b (S_a L_a + S_b L_b) gradW */
    RL g[2];
    RMP(mp_sym_apply)(g, a->L, gw);
    RMP(mp_momentum_pair)(s->a, m, mj, Si, g);
    RMP(mp_sym_apply)(g, Lj, gw);
    RMP(mp_momentum_pair)(s->a, m, mj, Sj, g);
  }
  const RM mrep = m & wall & lane_lt(r2, c->rep_r02);
  if (c->rep && lane_any(mrep)) {
    const RL t = 1.0 - r / c->rep_r0, fr = c->rep_k * t * t / r;
    s->a[0] = lane_add_if(mrep, s->a[0], fr * dx);
    s->a[1] = lane_add_if(mrep, s->a[1], fr * dy);
  }
  if (c->con) {
    const RM mcon = lane_andnot(m, wall) & lane_lt(r2, c->con_r02) & lane_gt(r2, 0.0);
    if (lane_any(mcon)) {
      const RL t = 1.0 - r / c->con_r0, fc = c->con_k * t * t / r;
      s->a[0] = lane_add_if(mcon, s->a[0], fc * dx);
      s->a[1] = lane_add_if(mcon, s->a[1], fc * dy);
    }
  }
}

/* The corrected scheme's M sums (xx yy xy, rates_internal.h) of the lanes'
 * particles over neighbours j[0 .. W) in the lanes `live`, from the
 * particle arrays (positions, masses, densities of the step's start; no
 * pair record, which another block may be writing): mm -= V F x_ab (x)
 * x_ab, a wall's V the lattice cell. */
static inline __attribute__((always_inline)) void
RFN(px_pair)(const struct px_ctx *c, const RL xi, const RL yi, RL mm[3], const uint32_t *j,
             const RM live, const int kt) {
  const struct sph_particles *p = c->p;
#if RATES_W == 1
  const RM on = live, wall = p->kind[*j] == sph_kind_wall;
#else
  unsigned lb = 0, wb = 0;
  for (int l = 0; l < RATES_W; l++)
    if (j[l] != c->pad) {
      lb |= 1u << l;
      wb |= (unsigned)(p->kind[j[l]] == sph_kind_wall) << l;
    }
  const RM on = live & RLN(mask_bits)(lb), wall = RLN(mask_bits)(wb);
#endif
  const RL dx = xi - lane_gather(on, p->x[0], j), dy = yi - lane_gather(on, p->x[1], j);
  const RL r2 = dx * dx + dy * dy;
  const RM m = on & lane_lt(r2, c->supp2);
  if (!lane_any(m)) return;
  const RM ms = lane_andnot(m, wall);
  const RL one = lane_splat_as(r2, 1.0);
  const RL V = lane_select(ms, lane_gather(ms, p->mass, j) /
                                   lane_select(ms, lane_gather(ms, p->rho, j), one),
                           lane_splat_as(r2, c->vw));
  const RL VF = V * kernel_f_lanes(kt, c->k, lane_sqrt(r2));
  mm[0] = lane_sub_if(m, mm[0], VF * dx * dx);
  mm[1] = lane_sub_if(m, mm[1], VF * dy * dy);
  mm[2] = lane_sub_if(m, mm[2], VF * dx * dy);
}

#if RATES_W == 1
#ifndef RATES_EACH_NEIGHBOUR
/* BODY for each neighbour *JP of particle I: its list NL, or (NL NULL) the
 * cell walk of grid G from its cell CELL, in the same order. */
#define RATES_EACH_NEIGHBOUR(NL, G, CELL, I, JP, BODY)                        \
  do {                                                                        \
    if (NL) {                                                                 \
      for (size_t q_ = (NL)->start[I]; q_ < (NL)->start[(I) + 1]; q_++) {     \
        const uint32_t *JP = (NL)->j + q_;                                    \
        BODY;                                                                 \
      }                                                                       \
    } else {                                                                  \
      struct grid_neighbour_ranges nr_;                                       \
      grid_neighbour_ranges(G, CELL, &nr_);                                   \
      for (int rg_ = 0; rg_ < nr_.n; rg_++)                                   \
        for (size_t j_ = nr_.begin[rg_]; j_ < nr_.end[rg_]; j_++)             \
          if (j_ != (I)) {                                                    \
            const uint32_t jj_ = (uint32_t)j_, *JP = &jj_;                    \
            BODY;                                                             \
          }                                                                   \
    }                                                                         \
  } while (0)
#endif
/* The corrected scheme's record of soil particle i, over its list (or the
 * cell walk). */
static inline __attribute__((always_inline)) void
RFN(px_one)(const struct px_ctx *c, size_t i, const int kt) {
  const struct sph_particles *p = c->p;
  if (p->kind[i] != sph_kind_soil) return;
  const double xi = p->x[0][i], yi = p->x[1][i];
  double mm[3] = {0, 0, 0};
  RATES_EACH_NEIGHBOUR(c->nl, c->g, p->cell[i], i, jp, RFN(px_pair)(c, xi, yi, mm, jp, 1, kt));
  px_finish(c, i, mm[0], mm[1], mm[2]);
}

/* Soil particle i over its list (or the cell walk). */
static inline __attribute__((always_inline)) void
RFN(rates_one)(const struct rates_ctx *c, size_t i, const int kt, const int art,
               const int X) {
  struct sph_particles *p = c->p;
  if (p->kind[i] != sph_kind_soil) return;
  struct RFN(rates_own) a;
  a.xi = p->x[0][i]; a.yi = p->x[1][i];
  a.vxi = p->v[0][i]; a.vyi = p->v[1][i];
  a.rhoi = p->rho[i];
  const double ir2 = 1.0 / (a.rhoi * a.rhoi);
  a.Sxx = p->sig[S_XX][i] * ir2; a.Syy = p->sig[S_YY][i] * ir2;
  a.Sxy = p->sig[S_XY][i] * ir2;
  a.ci = c->mat[p->material[i]].c_p;
  a.Rxi = a.Ryi = a.Rxyi = 0;
  if (art) { a.Rxi = p->as[0][i]; a.Ryi = p->as[1][i]; a.Rxyi = p->as[2][i]; }
  if (X) {
    const double *e = c->px + SPH_PX_N * i;
    a.L[S_XX] = e[PX_LXX]; a.L[S_YY] = e[PX_LYY]; a.L[S_XY] = e[PX_LXY];
    a.D[S_XX] = e[PX_DXX]; a.D[S_YY] = e[PX_DYY]; a.D[S_XY] = e[PX_DXY];
  }
  struct RFN(rates_sum) u = {0};
  RATES_EACH_NEIGHBOUR(c->nl, c->g, p->cell[i], i, jp,
                       RFN(rates_pair)(c, &a, &u, jp, 1, kt, art, X));
  const struct rates_out o = {u.l[0][0], u.l[0][1], u.l[1][0], u.l[1][1],
                              u.m[0][0], u.m[0][1], u.m[1][0], u.m[1][1],
                              u.a[0],    u.a[1],    a.vxi,     a.vyi,     a.rhoi};
  rates_finish(c, i, &o);
}
#else
/* The soil particles of lanes [l0, l0 + W) of group g, one per lane (l0 = 0
 * at W = 8; 0 and 4, the two halves, at W = 4). */
static inline __attribute__((always_inline)) void
RFN(rates_group)(const struct rates_ctx *c, size_t g, const int l0, const int kt, const int X) {
  const struct nlist_groups *gr = &c->nl->soil;
  const uint32_t *gi = gr->i + (size_t)NLIST_LANES * g + l0;
  const uint32_t pad = (uint32_t)c->p->n;
  unsigned bits = 0;
  for (int l = 0; l < RATES_W; l++) bits |= (unsigned)(gi[l] != pad) << l;
  if (!bits) return; /* a half of padding */
  const RM live = RLN(mask_bits)(bits);
  RL fi[SPH_PD_USED]; /* the lanes' own records: soil, so v, S and c_p are theirs */
  lane_load_fields(c->pd, SPH_PD_N, gi, SPH_PD_USED, fi);
  const RL zero = {0};
  struct RFN(rates_own) a = {
      .xi = fi[PD_X], .yi = fi[PD_Y], .vxi = fi[PD_VX], .vyi = fi[PD_VY],
      .rhoi = fi[PD_RHO], .Sxx = fi[PD_SXX], .Syy = fi[PD_SYY], .Sxy = fi[PD_SXY],
      .ci = fi[PD_CP], .Rxi = zero, .Ryi = zero, .Rxyi = zero};
  if (X) {
    RL e[SPH_PX_N]; /* all 8: a whole row (transposed where AVX-512 is) */
    lane_load_fields(c->px, SPH_PX_N, gi, SPH_PX_N, e);
    a.L[S_XX] = e[PX_LXX]; a.L[S_YY] = e[PX_LYY]; a.L[S_XY] = e[PX_LXY];
    a.D[S_XX] = e[PX_DXX]; a.D[S_YY] = e[PX_DYY]; a.D[S_XY] = e[PX_DXY];
  }
  struct RFN(rates_sum) u = {{{zero, zero}, {zero, zero}}, {{zero, zero}, {zero, zero}}, {zero, zero}};
  for (size_t row = gr->row[g]; row < gr->row[g + 1]; row++)
    RFN(rates_pair)(c, &a, &u, gr->j + (size_t)NLIST_LANES * row + l0, live, kt, 0, X);
  for (int l = 0; l < RATES_W; l++) {
    if (gi[l] == pad) continue;
    const struct rates_out o = {u.l[0][0][l], u.l[0][1][l], u.l[1][0][l], u.l[1][1][l],
                                u.m[0][0][l], u.m[0][1][l], u.m[1][0][l], u.m[1][1][l],
                                u.a[0][l],    u.a[1][l],    a.vxi[l],     a.vyi[l],
                                a.rhoi[l]};
    rates_finish(c, gi[l], &o);
  }
}

/* The corrected scheme's records of the soil particles of lanes [l0, l0 + W)
 * of group g. */
static inline __attribute__((always_inline)) void
RFN(px_group)(const struct px_ctx *c, size_t g, const int l0, const int kt) {
  const struct nlist_groups *gr = &c->nl->soil;
  const uint32_t *gi = gr->i + (size_t)NLIST_LANES * g + l0;
  unsigned bits = 0;
  for (int l = 0; l < RATES_W; l++) bits |= (unsigned)(gi[l] != c->pad) << l;
  if (!bits) return;
  const RM live = RLN(mask_bits)(bits);
  const RL xi = lane_gather(live, c->p->x[0], gi), yi = lane_gather(live, c->p->x[1], gi);
  const RL zero = {0};
  RL mm[3] = {zero, zero, zero};
  for (size_t row = gr->row[g]; row < gr->row[g + 1]; row++)
    RFN(px_pair)(c, xi, yi, mm, gr->j + (size_t)NLIST_LANES * row + l0, live, kt);
  for (int l = 0; l < RATES_W; l++)
    if (gi[l] != c->pad) px_finish(c, gi[l], mm[0][l], mm[1][l], mm[2][l]);
}

#define PX_GROUPS_KT(KT)                                                      \
  static void RFN(px_groups_##KT)(const struct px_ctx *c, size_t g0, size_t g1, size_t begin, \
                                  size_t end) {                               \
    SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 4)",                 \
    for (size_t g = g0; g < g1; g++) {                                        \
      const uint32_t *gi = c->nl->soil.i + (size_t)NLIST_LANES * g;           \
      if (c->nl->soil.first[g] >= begin && c->nl->soil.last[g] < end) {       \
        for (int l0 = 0; l0 < NLIST_LANES; l0 += RATES_W)                      \
          RFN(px_group)(c, g, l0, sph_kernel_##KT);                            \
      } else {                                                                \
        for (int l = 0; l < NLIST_LANES; l++)                                 \
          if (gi[l] != c->pad && gi[l] >= begin && gi[l] < end)               \
            RATES_CAT(px_one, RATES_SCALAR_SFX)(c, gi[l], sph_kernel_##KT);   \
      }                                                                       \
    });                                                                       \
  }
SPH_KERNELS(PX_GROUPS_KT)
#undef PX_GROUPS_KT

void RFN(px_groups)(const struct px_ctx *c, size_t g0, size_t g1, size_t begin, size_t end) {
  switch (c->k->type) {
#define PX_CASE(name)                                                         \
  case sph_kernel_##name: RFN(px_groups_##name)(c, g0, g1, begin, end); break;
    SPH_KERNELS(PX_CASE)
#undef PX_CASE
  }
}

/* a group that straddles the range: its particles one by one (rare; kept
 * out of line, so it costs the group loop no registers) */
#define RATES_STRADDLE_KT_X(KT, X)                                            \
  static __attribute__((noinline)) void RFN(rates_straddle_##KT##_##X)(       \
      const struct rates_ctx *c, const uint32_t *gi, size_t begin, size_t end) { \
    const uint32_t pad = (uint32_t)c->p->n;                                   \
    for (int l = 0; l < NLIST_LANES; l++)                                     \
      if (gi[l] != pad && gi[l] >= begin && gi[l] < end)                      \
        RATES_CAT(rates_one, RATES_SCALAR_SFX)(c, gi[l], sph_kernel_##KT, 0, X); \
  }
#define RATES_STRADDLE_KT(KT) RATES_STRADDLE_KT_X(KT, 0) RATES_STRADDLE_KT_X(KT, 1)
SPH_KERNELS(RATES_STRADDLE_KT)
#undef RATES_STRADDLE_KT
#undef RATES_STRADDLE_KT_X

#define RATES_GROUPS_KT_X(KT, X)                                              \
  static void RFN(rates_groups_##KT##_##X)(const struct rates_ctx *c, size_t g0, size_t g1, \
                                           size_t begin, size_t end) {        \
    SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 4)",                          \
    for (size_t g = g0; g < g1; g++) {                                        \
      const uint32_t *gi = c->nl->soil.i + (size_t)NLIST_LANES * g;           \
      if (c->nl->soil.first[g] >= begin && c->nl->soil.last[g] < end) {       \
        for (int l0 = 0; l0 < NLIST_LANES; l0 += RATES_W) /* W = 4: two halves */ \
          RFN(rates_group)(c, g, l0, sph_kernel_##KT, X);                      \
      } else {                                                                \
        RFN(rates_straddle_##KT##_##X)(c, gi, begin, end);                    \
      }                                                                       \
    });                                                                         \
  }
#define RATES_GROUPS_KT(KT) RATES_GROUPS_KT_X(KT, 0) RATES_GROUPS_KT_X(KT, 1)
SPH_KERNELS(RATES_GROUPS_KT)
#undef RATES_GROUPS_KT
#undef RATES_GROUPS_KT_X

void RFN(rates_groups)(const struct rates_ctx *c, size_t g0, size_t g1, size_t begin,
                       size_t end) {
  switch (c->k->type) { /* the kernel is chosen here, once per call */
#define RATES_CASE(name)                                                      \
  case sph_kernel_##name:                                                     \
    if (c->px) RFN(rates_groups_##name##_1)(c, g0, g1, begin, end);           \
    else RFN(rates_groups_##name##_0)(c, g0, g1, begin, end);                 \
    break;
    SPH_KERNELS(RATES_CASE)
#undef RATES_CASE
  }
}
#endif

#undef RL
#undef RM
#undef RMP
#undef RLN
#undef RFN
#undef RATES_CAT
#undef RATES_CAT_
