/* Unit test of the fast pair loops (sph/rates.c, walls/extrapolate.c,
 * both written once over lanes: rates_lanes.h, extrapolate_lanes.h):
 * on a jittered patch of soil over a base and beside a side wall (which
 * fills some wall groups: all 8 lanes taken; some soil within the wall
 * repulsion distance, viscosity on and off per pair, Bonet-Lok), the
 * rates and the wall extrapolation must be bit-identical whether they run
 * the cell walk, the scalar neighbour lists (the lane source at W = 1, the
 * reference) or a vector variant of the lane source over the list groups
 * (core/lanes.h: portable, avx2, avx512), for each kernel. The portable
 * variant runs on every CPU and in the -Dsimd=portable build; a variant
 * that is built but that this CPU lacks is reported as not run (the
 * portable one has still compared the lane source at W = 8). The
 * soil-soil contact penalty (soil pairs closer than 0.3 spacing) is on,
 * and its term is checked against its formula. All of it for today's
 * scheme and for the corrected ones ([sph] momentum_correction =
 * bonet_lok and consistent, each with hourglass control on, the
 * particles' last-step gradients l set: the instances with X = 1). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/walls/conditions.h"
#include "sandsph/core/simd.h"
#include "sandsph/sph/rates.h"
#include "sandsph/walls/walls.h"

static unsigned long long lcg;
static double uni(void) { /* [-1, 1) */
  lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(lcg >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

static int scheme_mc;        /* [sph] momentum_correction of the scheme under test */
static double scheme_hg;     /* [sph] hourglass */

static void setup(struct sph_sim *s, int kernel) {
  memset(s, 0, sizeof *s);
  s->cfg.momentum_correction = scheme_mc;
  s->cfg.hourglass = scheme_hg;
  const double dx = 0.00125, L = 0.06, H = 0.03;
  s->spacing = dx;
  kernel_init(&s->kern, kernel, 2, 1.3 * dx);
  s->skin = s->kern.support * 0.1;
  s->cfg.av_alpha = 0.2;
  s->cfg.av_beta = 0.4;
  s->cfg.bonet_lok = 1;
  s->cfg.wall_repulsion = 0.1;
  s->cfg.soil_repulsion = 0.1;
  s->cfg.wall_stress = 0;
  s->g[0] = 1.7; /* tilted: both gravity terms of the wall extrapolation count */
  s->g[1] = -9.81;
  s->nmat = 1;
  s->mat[0].c_p = 15.0;
  s->c_max = 15.0;
  s->wall_rho = 1560;
  s->nwalls = 1;
  s->walls[0].normal[1] = 1.0;
  s->walls[0].condition = wall_condition_of(sph_slip_noslip); /* walls_init's part */
  s->stage = sph_stage_push;
  const double domain[4] = {0, L, 0, H};
  grid_init(&s->grid, domain, s->kern.support + s->skin, 0);
  grid_set_rect(&s->grid, 0, s->grid.ncx, 0, s->grid.ncy);
  particles_init(&s->p);
  struct sph_particles *p = &s->p;
  lcg = 777ULL;
  for (int iy = 0; iy < 18; iy++)
    for (int ix = 0; ix < 46; ix++) {
      const size_t i = particles_append(p);
      const int wall = iy < 4 || ix < 3; /* the base and a side: full wall groups */
      p->kind[i] = wall ? sph_kind_wall : sph_kind_soil;
      p->wall[i] = wall ? 0 : -1;
      p->material[i] = wall ? -1 : 0;
      p->owned[i] = 1;
      p->gid[i] = (int64_t)i;
      /* soil jittered by 0.3 dx: the first soil row comes within 0.75 dx of the wall */
      const double j = wall ? 0.0 : 0.4 * dx;
      p->x[0][i] = (ix + 0.5) * dx + j * uni();
      p->x[1][i] = (iy + 0.5) * dx + j * uni();
      p->xr[0][i] = p->x[0][i];
      p->xr[1][i] = p->x[1][i];
      p->mass[i] = 1560 * dx * dx;
      p->rho[i] = 1560 * (1 + 0.01 * uni());
      p->v[0][i] = wall ? 0.0 : 0.05 * uni();
      p->v[1][i] = wall ? 0.0 : 0.05 * uni();
      for (int q = 0; q < 4; q++) p->sig[q][i] = -300 * (1 + uni());
      p->cell[i] = (int32_t)grid_local_cell(&s->grid, grid_column_of(&s->grid, p->xr[0][i]),
                                            grid_row_of(&s->grid, p->xr[1][i]));
    }
  for (size_t i = 0; i < p->n; i++) /* the last step's gradients (hourglass control) */
    for (int q = 0; q < 4; q++) p->l[q][i] = p->kind[i] == sph_kind_soil ? sin(0.7 * i + q) : 0.0;
  grid_sort_particles(&s->grid, p);
  p->n_owned = p->n;
  sph_rates_reserve(SPH_RATES_IN(s));
}

/* rates and extrapolation of every particle; the results in out */
static void run(struct sph_sim *s, int lists, enum sph_lanes_isa isa, double *out) {
  struct sph_particles *p = &s->p;
  sph_lanes_force(isa);
  if (lists)
    nlist_build(&s->nlist, &s->grid, p, sim_owned_begin(s), sim_owned_end(s),
                (s->kern.support + s->skin) * (1 + 1e-6), s->kern.support);
  s->nlist.valid = lists;
  const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
  const struct walls_extrapolate_in wx = walls_extrapolate_input(s);
  walls_extrapolate(&wx, b, e);
  sph_rates_prepare(SPH_RATES_IN(s), 0, p->n);
  sph_rates_compute(SPH_RATES_IN(s), b, e);
  size_t k = 0;
  for (size_t i = 0; i < p->n; i++) {
    const double v[] = {p->l[0][i], p->l[1][i], p->l[2][i], p->l[3][i], p->drho[i],
                        p->a[0][i], p->a[1][i], p->sig[0][i], p->sig[1][i], p->sig[2][i],
                        p->sig[3][i], p->rho[i], p->vw[0][i], p->vw[1][i]};
    for (size_t q = 0; q < sizeof v / sizeof v[0]; q++) out[k++] = v[q];
  }
  sph_lanes_force(SPH_LANES_NISA);
}

int main(void) {
  int failures = 0;
  static double ref[20000 * 14], got[20000 * 14];
  const int kernels[2] = {sph_kernel_wendland_c2, sph_kernel_cubic_spline};
  const int schemes[3] = {sph_mc_none, sph_mc_bonet_lok, sph_mc_consistent};
  for (int sc = 0; sc < 3; sc++) {
  scheme_mc = schemes[sc];
  scheme_hg = sc ? 0.5 : 0.0;
  const char *scheme_names[3] = {"today's scheme", "bonet_lok + hourglass",
                                 "consistent + hourglass"};
  printf(" %s:\n", scheme_names[sc]);
  const char *names[2] = {"Wendland C2", "cubic spline"};
  for (int t = 0; t < 2; t++) {
    struct sph_sim s;
    setup(&s, kernels[t]);
    const size_t nv = s.p.n * 14;
    run(&s, 0, SPH_LANES_SCALAR, ref); /* the cell walk, scalar */
    static double today[2][20000 * 14]; /* today's scheme's accelerations differ */
    if (sc == 0) memcpy(today[t], ref, nv * sizeof(double));
    size_t moved = 0;
    for (size_t i = 0; sc > 0 && i < s.p.n; i++)
      moved += s.p.kind[i] == sph_kind_soil && (ref[14 * i + 5] != today[t][14 * i + 5] ||
                                                ref[14 * i + 6] != today[t][14 * i + 6]);
    if (sc > 0) {
      const int mok = moved > 0;
      printf("  [%s] %s: the scheme changes a of %zu soil particles\n", mok ? "ok" : "FAIL",
             names[t], moved);
      failures += !mok;
    }
    long near = 0; /* soil-wall pairs within the repulsion distance 0.75 dx */
    for (size_t i = 0; i < s.p.n; i++)
      for (size_t j = 0; j < s.p.n; j++)
        if (s.p.kind[i] == sph_kind_soil && s.p.kind[j] == sph_kind_wall &&
            hypot(s.p.x[0][i] - s.p.x[0][j], s.p.x[1][i] - s.p.x[1][j]) < 0.75 * s.spacing)
          near++;
    long close = 0; /* soil-soil pairs within the contact distance 0.3 dx */
    for (size_t i = 0; i < s.p.n; i++)
      for (size_t j = 0; j < i; j++)
        if (s.p.kind[i] == sph_kind_soil && s.p.kind[j] == sph_kind_soil &&
            hypot(s.p.x[0][i] - s.p.x[0][j], s.p.x[1][i] - s.p.x[1][j]) < 0.3 * s.spacing)
          close++;
    if (close == 0) {
      printf("  [FAIL] %s: no soil pair within the contact distance: the test misses that term\n",
             names[t]);
      failures++;
    }
    { /* the contact term alone: the rates with it minus the rates without */
      static double off[20000 * 14];
      setup(&s, kernels[t]);
      s.cfg.soil_repulsion = 0.0;
      run(&s, 0, SPH_LANES_SCALAR, off);
      const double k = 0.1 * s.c_max * s.c_max / s.spacing, r0 = 0.3 * s.spacing;
      double worst = 0.0;
      for (size_t i = 0; i < s.p.n; i++) {
        if (s.p.kind[i] != sph_kind_soil) continue;
        double ex = 0.0, ey = 0.0;
        for (size_t j = 0; j < s.p.n; j++) {
          if (j == i || s.p.kind[j] != sph_kind_soil) continue;
          const double dx = s.p.x[0][i] - s.p.x[0][j], dy = s.p.x[1][i] - s.p.x[1][j];
          const double r = hypot(dx, dy);
          if (r < r0) {
            const double q = 1.0 - r / r0;
            ex += k * q * q * dx / r;
            ey += k * q * q * dy / r;
          }
        }
        worst = fmax(worst, fabs(ref[14 * i + 5] - off[14 * i + 5] - ex));
        worst = fmax(worst, fabs(ref[14 * i + 6] - off[14 * i + 6] - ey));
      }
      const int ok = worst <= 1e-9 * k;
      printf("  [%s] %s: the contact penalty adds k (1 - r/0.3dx)^2 along x_ij for %ld close "
             "soil pairs (worst error %.2e of k)\n", ok ? "ok" : "FAIL", names[t], close, worst / k);
      failures += !ok;
    }
    if (near == 0) {
      printf("  [FAIL] %s: no soil within the repulsion distance: the test misses that term\n",
             names[t]);
      failures++;
    }
    for (int v = SPH_LANES_SCALAR; v < SPH_LANES_NISA; v++) {
      const int vector = v != SPH_LANES_SCALAR;
      if (!sph_lanes_supported((enum sph_lanes_isa)v)) {
#if SPH_HAVE_X86_LANES
        printf("  [--] %s: the %s lanes: not on this CPU, not run here\n", names[t],
               sph_lanes_isa_names[v]);
#endif
        continue;
      }
      setup(&s, kernels[t]);
      run(&s, 1, (enum sph_lanes_isa)v, got);
      /* the walls' extrapolated values alone (sig, rho, vw: fields 7 ..
       * 13), so that a difference names the extrapolation */
      size_t near_walls = 0, walls = 0, wall_bad = 0;
      for (size_t i = 0; i < s.p.n; i++) {
        if (s.p.kind[i] != sph_kind_wall) continue;
        walls++;
        near_walls += ref[14 * i + 7] != 0.0; /* soil within the support */
        wall_bad += memcmp(ref + 14 * i + 7, got + 14 * i + 7, 7 * sizeof(double)) != 0;
      }
      size_t full = 0; /* wall groups with all 8 lanes taken */
      for (size_t g = 0; g < s.nlist.walls.n; g++) {
        int taken = 0;
        for (int l = 0; l < NLIST_LANES; l++)
          taken += s.nlist.walls.i[(size_t)NLIST_LANES * g + l] != (uint32_t)s.p.n;
        full += taken == NLIST_LANES;
      }
      const int wok = wall_bad == 0 && near_walls > 0 && near_walls < walls && full > 0;
      printf("  [%s] %s: the wall extrapolation, %s%s over the lists == the cell walk, bit for "
             "bit (%zu of %zu walls with soil near, %zu full groups of %zu; %zu differ)\n",
             wok ? "ok" : "FAIL", names[t], sph_lanes_isa_names[v], vector ? " lanes" : "",
             near_walls, walls, full, s.nlist.walls.n, wall_bad);
      failures += !wok;
      const int ok = memcmp(ref, got, nv * sizeof(double)) == 0;
      printf("  [%s] %s: %s%s over the lists == the cell walk, bit for bit (%zu particles, "
             "%ld pairs in the wall repulsion)\n", ok ? "ok" : "FAIL", names[t],
             sph_lanes_isa_names[v], vector ? " lanes" : "", s.p.n, near);
      failures += !ok;
    }
    nlist_free(&s.nlist);
    sph_rates_free(&s.pd);
    grid_free(&s.grid);
    particles_free(&s.p);
  }
  }
  if (failures) {
    printf("test_rates: %d check(s) FAILED\n", failures);
    return 1;
  }
  printf("test_rates: all checks passed\n");
  return 0;
}
