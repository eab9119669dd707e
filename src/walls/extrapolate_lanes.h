/* The Shepard sums of walls/extrapolate.c, written once over lanes
 * (core/lanes.h). No include guard: an instance per inclusion, with
 *   XW    1 (lane type double: one wall particle over its soil list or the
 *         cell walk, the reference) or SPH_LANES (lane8: the wall particles
 *         of a neighbour-list group, core/nlist.h, one per lane)
 *   XSFX  the suffix of the instance's names.
 * At W = 1 the instance is extrapolate_one_<sfx>(c, i, kt); at W = 8
 * extrapolate_groups_<sfx>(c, begin, end), which takes the walls with no
 * soil near from the W = 1 instance named by XSCALAR_SFX. Every lane sums
 * its own soil in its own list order with the same operations; a pair is
 * masked off where the scalar loop returns early (lane_any lets W = 1
 * branch as before); extrapolate_finish does the rest per wall. */
#define XCAT_(a, b) a##_##b
#define XCAT(a, b) XCAT_(a, b)
#define XFN(name) XCAT(name, XSFX)
#if XW == 1
#define XL double
#define XM int
#else
#define XL lane8
#define XM lmask8
#endif

/* A lane's position and sums. */
struct XFN(extrapolate_acc) {
  XL xi, yi, sw, sxx, syy, szz, sxy, vx, vy, rho, rx, ry;
};

/* The term of soil neighbours j[0 .. W) in the lanes `valid`. */
static inline __attribute__((always_inline)) void
XFN(extrapolate_pair)(const struct extrapolate_ctx *c, struct XFN(extrapolate_acc) *a,
                      const uint32_t *j, const XM valid, const int kt) {
  const struct sph_particles *p = c->p;
  const XL dx = a->xi - lane_gather(valid, p->x[0], j);
  const XL dy = a->yi - lane_gather(valid, p->x[1], j);
  const XL r2 = dx * dx + dy * dy;
  const XM m = lane_andnot_ge(valid, r2, c->supp2);
  if (!lane_any(m)) return;
  const XL W = kernel_w_lanes(kt, c->k, lane_sqrt(r2));
  const XL rj = lane_gather(m, p->rho, j);
  a->sw = lane_add_if(m, a->sw, W);
  a->sxx = lane_add_if(m, a->sxx, lane_gather(m, p->sig[S_XX], j) * W);
  a->syy = lane_add_if(m, a->syy, lane_gather(m, p->sig[S_YY], j) * W);
  a->szz = lane_add_if(m, a->szz, lane_gather(m, p->sig[S_ZZ], j) * W);
  a->sxy = lane_add_if(m, a->sxy, lane_gather(m, p->sig[S_XY], j) * W);
  a->vx = lane_add_if(m, a->vx, lane_gather(m, p->v[0], j) * W);
  a->vy = lane_add_if(m, a->vy, lane_gather(m, p->v[1], j) * W);
  a->rho = lane_add_if(m, a->rho, rj * W);
  a->rx = lane_add_if(m, a->rx, rj * dx * W);
  a->ry = lane_add_if(m, a->ry, rj * dy * W);
}

#if XW == 1
/* Wall particle i over its soil neighbours (the list, often empty, or the
 * cell walk). */
static inline __attribute__((always_inline)) void
XFN(extrapolate_one)(const struct extrapolate_ctx *c, size_t i, const int kt) {
  const struct sph_particles *p = c->p;
  if (p->kind[i] != sph_kind_wall) return;
  struct XFN(extrapolate_acc) a = {.xi = p->x[0][i], .yi = p->x[1][i]};
  if (c->nl) {
    const uint32_t *nj = c->nl->j;
    for (size_t q = c->nl->start[i]; q < c->nl->start[i + 1]; q++)
      XFN(extrapolate_pair)(c, &a, nj + q, 1, kt);
  } else {
    struct grid_neighbour_ranges nr;
    grid_neighbour_ranges(c->g, p->cell[i], &nr);
    for (int rg = 0; rg < nr.n; rg++)
      for (size_t j = nr.begin[rg]; j < nr.end[rg]; j++)
        if (p->kind[j] == sph_kind_soil) {
          const uint32_t jj = (uint32_t)j;
          XFN(extrapolate_pair)(c, &a, &jj, 1, kt);
        }
  }
  const struct extrapolate_sums o = {a.sw, a.sxx, a.syy, a.szz, a.sxy,
                                     a.vx, a.vy,  a.rho, a.rx,  a.ry};
  extrapolate_finish(c, i, &o);
}
#else
/* The NLIST_LANES wall particles of group g (the walls with soil near). */
static inline __attribute__((always_inline)) void
XFN(extrapolate_group)(const struct extrapolate_ctx *c, size_t g, const int kt) {
  const struct sph_particles *p = c->p;
  const struct nlist_groups *gr = &c->nl->walls;
  const uint32_t *gi = gr->i + (size_t)NLIST_LANES * g;
  const uint32_t pad = (uint32_t)p->n;
  const XM lanes = lane8_index_ne(gi, pad);
  const XL zero = {0};
  struct XFN(extrapolate_acc) a = {lane_gather(lanes, p->x[0], gi), lane_gather(lanes, p->x[1], gi),
                                   zero, zero, zero, zero, zero, zero, zero, zero, zero, zero};
  for (size_t row = gr->row[g]; row < gr->row[g + 1]; row++) {
    const uint32_t *jr = gr->j + (size_t)NLIST_LANES * row;
    XFN(extrapolate_pair)(c, &a, jr, lane8_index_ne(jr, pad), kt);
  }
  /* stored once, so the sums stay in registers in the loop above */
  const XL v[10] = {a.sw, a.sxx, a.syy, a.szz, a.sxy, a.vx, a.vy, a.rho, a.rx, a.ry};
  double out[10][SPH_LANES];
  __builtin_memcpy(out, v, sizeof out);
  for (int l = 0; l < SPH_LANES; l++) {
    if (gi[l] == pad) continue;
    const struct extrapolate_sums o = {out[0][l], out[1][l], out[2][l], out[3][l], out[4][l],
                                       out[5][l], out[6][l], out[7][l], out[8][l], out[9][l]};
    extrapolate_finish(c, gi[l], &o);
  }
}

#define XGROUPS_KT(KT)                                                        \
  static void XFN(extrapolate_groups_##KT)(const struct extrapolate_ctx *c, size_t g0, \
                                           size_t g1, size_t begin, size_t end) { \
    const struct sph_nlist *nl = c->nl;                                       \
    SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 4)",                 \
    for (size_t g = g0; g < g1; g++) XFN(extrapolate_group)(c, g, sph_kernel_##KT);); \
    size_t f0 = 0, f1 = nl->nfar; /* the far walls in [begin, end) */         \
    while (f0 < f1) {                                                         \
      const size_t mid = (f0 + f1) / 2;                                       \
      if (nl->far[mid] < begin) f0 = mid + 1; else f1 = mid;                  \
    }                                                                         \
    for (size_t f = f0; f < nl->nfar && nl->far[f] < end; f++)                \
      XCAT(extrapolate_one, XSCALAR_SFX)(c, nl->far[f], sph_kernel_##KT);     \
  }
SPH_KERNELS(XGROUPS_KT)
#undef XGROUPS_KT

int XFN(extrapolate_groups)(const struct extrapolate_ctx *c, size_t begin, size_t end) {
  if (!nlist_column_boundary(c->g, c->p, begin) || !nlist_column_boundary(c->g, c->p, end))
    return 0;
  size_t g0, g1;
  nlist_group_range(&c->nl->walls, begin, end, &g0, &g1);
  switch (c->k->type) { /* the kernel is chosen here, once per call */
#define XCASE(name)                                                           \
  case sph_kernel_##name: XFN(extrapolate_groups_##name)(c, g0, g1, begin, end); break;
    SPH_KERNELS(XCASE)
#undef XCASE
  }
  return 1;
}
#endif

#undef XL
#undef XM
#undef XFN
#undef XCAT
#undef XCAT_
