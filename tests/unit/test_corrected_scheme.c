/* Unit test of the corrected scheme of the pair loop (sph/rates.c,
 * rates_lanes.h with X = 1: [sph] momentum_correction, hourglass;
 * docs/theory.md) on an isolated, jittered patch of soil (no walls, no
 * gravity, no damping), the scalar loop over the neighbour lists:
 *  1. bonet_lok: sum_i m_i a_i = 0 to round-off (antisymmetric pair
 *     forces), with viscosity, contact penalty and hourglass control on;
 *  2. a linear stress field (uniform density): consistent gives
 *     rho a = div sigma to round-off on the interior (farther than a
 *     support from the free edges), none and bonet_lok do not (their
 *     zeroth moment sum_b V_b gradW != 0 on an irregular set: printed);
 *  3. the hourglass term vanishes for a linear velocity field v = A x whose
 *     gradient the particles hold (l = A), everywhere, free edges too, and
 *     does not for a quadratic one.
 * Tolerances: round-off, relative to the sum of |terms| (1e-12: ~1e4
 * pairs summed in doubles, eps 2.2e-16 times their count). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/core/simd.h"
#include "sandsph/sph/rates.h"

static unsigned long long lcg;
static double uni(void) { /* [-1, 1) */
  lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(lcg >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

enum { NX = 30, NY = 24 };
static const double dx = 0.00125;

/* the soil patch; field(): sigma, v and l of each particle */
static void setup(struct sph_sim *s, int mc, double hg, double jitter) {
  memset(s, 0, sizeof *s);
  s->spacing = dx;
  kernel_init(&s->kern, sph_kernel_wendland_c2, 2, 1.3 * dx);
  s->skin = s->kern.support * 0.1;
  s->cfg.bonet_lok = 1;
  s->cfg.momentum_correction = mc;
  s->cfg.hourglass = hg;
  s->nmat = 1;
  s->mat[0].c_p = 15.0;
  s->c_max = 15.0;
  s->stage = sph_stage_push;
  const double domain[4] = {-0.01, NX * dx + 0.01, -0.01, NY * dx + 0.01};
  grid_init(&s->grid, domain, s->kern.support + s->skin, 0);
  grid_set_rect(&s->grid, 0, s->grid.ncx, 0, s->grid.ncy);
  particles_init(&s->p);
  struct sph_particles *p = &s->p;
  lcg = 4242ULL;
  for (int iy = 0; iy < NY; iy++)
    for (int ix = 0; ix < NX; ix++) {
      const size_t i = particles_append(p);
      p->kind[i] = sph_kind_soil;
      p->wall[i] = -1;
      p->material[i] = 0;
      p->owned[i] = 1;
      p->gid[i] = (int64_t)i;
      p->x[0][i] = (ix + 0.5) * dx + jitter * dx * uni();
      p->x[1][i] = (iy + 0.5) * dx + jitter * dx * uni();
      p->xr[0][i] = p->x[0][i];
      p->xr[1][i] = p->x[1][i];
      p->mass[i] = 1560 * dx * dx;
      p->rho[i] = 1560;
      p->cell[i] = (int32_t)grid_local_cell(&s->grid, grid_column_of(&s->grid, p->xr[0][i]),
                                            grid_row_of(&s->grid, p->xr[1][i]));
    }
  grid_sort_particles(&s->grid, p);
  p->n_owned = p->n;
  sph_rates_reserve(SPH_RATES_IN(s));
}

static void rates(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  sph_lanes_force(SPH_LANES_SCALAR);
  nlist_build(&s->nlist, &s->grid, p, 0, p->n, (s->kern.support + s->skin) * (1 + 1e-6),
              s->kern.support);
  s->nlist.valid = 1;
  sph_rates_prepare(SPH_RATES_IN(s), 0, p->n);
  sph_rates_compute(SPH_RATES_IN(s), 0, p->n);
  sph_lanes_force(SPH_LANES_NISA);
}

static void done(struct sph_sim *s) {
  nlist_free(&s->nlist);
  sph_rates_free(&s->pd);
  grid_free(&s->grid);
  particles_free(&s->p);
}

/* interior: farther than a support (+ jitter) from every free edge */
static int interior(const struct sph_sim *s, size_t i) {
  const double m = s->kern.support + dx;
  const double x = s->p.x[0][i], y = s->p.x[1][i];
  return x > m && x < NX * dx - m && y > m && y < NY * dx - m;
}

/* 1. momentum: sum m a over the isolated set */
static int check_momentum(int mc, const char *name, int must) {
  struct sph_sim s;
  setup(&s, mc, 0.5, 0.3);
  s.cfg.av_alpha = 0.5;
  s.cfg.av_beta = 0.5;
  s.cfg.soil_repulsion = 0.1;
  struct sph_particles *p = &s.p;
  for (size_t i = 0; i < p->n; i++) {
    p->v[0][i] = 0.05 * uni();
    p->v[1][i] = 0.05 * uni();
    p->rho[i] = 1560 * (1 + 0.01 * uni());
    for (int q = 0; q < 4; q++) p->sig[q][i] = -300 * (1 + uni());
    for (int q = 0; q < 4; q++) p->l[q][i] = 2.0 * uni(); /* the last step's gradient */
  }
  rates(&s);
  double P[2] = {0, 0}, scale = 0;
  for (size_t i = 0; i < p->n; i++)
    for (int d = 0; d < 2; d++) {
      P[d] += p->mass[i] * p->a[d][i];
      scale += p->mass[i] * fabs(p->a[d][i]);
    }
  const double rel = hypot(P[0], P[1]) / scale;
  const int ok = must ? rel <= 1e-12 : 1;
  printf("  [%s] %s: |sum m a| / sum m |a| = %.2e%s\n", ok ? "ok" : "FAIL", name, rel,
         must ? " (<= 1e-12: momentum conserved)" : " (not conserved: printed only)");
  done(&s);
  return !ok;
}

/* 2. divergence of a linear stress: rho a = div sigma on the interior */
static int check_linear_stress(int mc, const char *name, int exact) {
  struct sph_sim s;
  setup(&s, mc, 0.0, 0.2);
  struct sph_particles *p = &s.p;
  /* sigma = s0 + G x (Pa), div sigma = (dxx/dx + dxy/dy, dxy/dx + dyy/dy) */
  const double gxx[2] = {3e4, -1e4}, gyy[2] = {2e4, -4e4}, gxy[2] = {1e4, 2e4};
  const double div[2] = {gxx[0] + gxy[1], gxy[0] + gyy[1]};
  for (size_t i = 0; i < p->n; i++) {
    const double x = p->x[0][i], y = p->x[1][i];
    p->sig[S_XX][i] = -300 + gxx[0] * x + gxx[1] * y;
    p->sig[S_YY][i] = -500 + gyy[0] * x + gyy[1] * y;
    p->sig[S_XY][i] = 50 + gxy[0] * x + gxy[1] * y;
  }
  rates(&s);
  double worst = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < p->n; i++) {
    if (!interior(&s, i)) continue;
    n++;
    for (int d = 0; d < 2; d++)
      worst = fmax(worst, fabs(p->rho[i] * p->a[d][i] - div[d]) / hypot(div[0], div[1]));
  }
  const int ok = exact ? worst <= 1e-12 && n > 50 : worst > 1e-3;
  printf("  [%s] %s: rho a vs div sigma on %zu interior particles (jitter 0.2 dx): worst "
         "error %.2e of |div sigma| (%s)\n", ok ? "ok" : "FAIL", name, n, worst,
         exact ? "<= 1e-12: exact" : "> 1e-3: not exact, the zeroth moment");
  done(&s);
  return !ok;
}

/* 3. the hourglass term alone (no stress, no viscosity) for v = A x with
 * l = A, against v quadratic */
static int check_hourglass(void) {
  const double A[2][2] = {{0.3, -0.7}, {0.5, -0.2}};
  double amax[2] = {0, 0};
  for (int quad = 0; quad < 2; quad++) {
    struct sph_sim s;
    setup(&s, sph_mc_none, 1.0, 0.3);
    struct sph_particles *p = &s.p;
    for (size_t i = 0; i < p->n; i++) {
      const double x = p->x[0][i], y = p->x[1][i];
      p->v[0][i] = A[0][0] * x + A[0][1] * y + (quad ? 40.0 * x * y : 0.0);
      p->v[1][i] = A[1][0] * x + A[1][1] * y + (quad ? 30.0 * x * x : 0.0);
      p->l[0][i] = A[0][0]; p->l[1][i] = A[0][1]; p->l[2][i] = A[1][0]; p->l[3][i] = A[1][1];
    }
    rates(&s);
    for (size_t i = 0; i < p->n; i++) amax[quad] = fmax(amax[quad], hypot(p->a[0][i], p->a[1][i]));
    done(&s);
  }
  /* the scale: the same term for the quadratic field */
  const int ok = amax[0] <= 1e-12 * amax[1] && amax[1] > 0.0;
  printf("  [%s] hourglass: max |a| for v = A x, l = A: %.2e; for v quadratic: %.2e "
         "(ratio <= 1e-12)\n", ok ? "ok" : "FAIL", amax[0], amax[1]);
  return !ok;
}

int main(void) {
  int failures = 0;
  failures += check_momentum(sph_mc_bonet_lok, "bonet_lok + hourglass", 1);
  failures += check_momentum(sph_mc_none, "none + hourglass (Bui's form)", 1);
  failures += check_momentum(sph_mc_consistent, "consistent + hourglass", 0);
  failures += check_linear_stress(sph_mc_consistent, "consistent", 1);
  failures += check_linear_stress(sph_mc_none, "none", 0);
  failures += check_linear_stress(sph_mc_bonet_lok, "bonet_lok", 0);
  failures += check_hourglass();
  if (failures) {
    printf("test_corrected_scheme: %d check(s) FAILED\n", failures);
    return 1;
  }
  printf("test_corrected_scheme: all checks passed\n");
  return 0;
}
