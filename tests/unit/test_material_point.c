/* Unit test of the dimension-generic material-point operations
 * (include/sandsph/sph/material_point_dim.h, issue 28 items 1-2):
 * (a) the D = 2 instance (which the 2-D solver now calls: the bits against
 *     the hand-written 2-D code it replaced are compare_builds') gives
 *     the solver's bits around it: the rates
 *     (sph_rates_compute, the cell walk, Bonet-Lok, viscosity and
 *     artificial stress on a jittered patch of soil over a wall, both
 *     kernels), the artificial stress R (artificial_stress_compute) and
 *     the strain, return and Jaumann rotation of the integrator
 *     (sph_integrator_symplectic_euler, scalar), called on the same inputs
 *     and compared with memcmp; the D = 3 instance gives the D = 2 values
 *     (==) on a plane state, and its lane8 instance (MP_L = lane8, as a
 *     vector loop will use it) each lane's scalar bits;
 * (b) rigid rotation in 3-D about x, y, z and an oblique axis: the
 *     objective rotation keeps p and J2 to 1e-12 relative over 20000 steps
 *     and turns sig as the exact rotation by the Cayley angle; the
 *     explicit first-order rotation (today's, D-generic) keeps p to 1e-12
 *     and grows ||s||^2 exactly as its closed form (1 + 4 w^2)^N in the
 *     plane of w, (1 + w^2)^N out of it; its six formulas equal w sig -
 *     sig w of the full matrices; the 3-D artificial stress R turns with
 *     the stress and reduces to the 2-D closed form on a plane state;
 * (c) a linear velocity field on a 3-D lattice, regular and jittered,
 *     inside and at a face, an edge and a corner: the corrected l equals
 *     the field's gradient to 1e-12 wherever |det M| > 0.25;
 * (d) Drucker-Prager element tests in 3-D with the loading axes oblique
 *     to x, y, z (all six stress components active), through
 *     mp_strain_spin_3d and dp_update with the plane-strain match (= the
 *     cone inscribed in the Mohr-Coulomb pyramid, docs/theory.md):
 *     triaxial compression reaches q = (k + a p0)/(sqrt(2/3) - a/3), plane
 *     strain the in-plane Mohr circle of the match, to 1e-9.
 * Tolerances: 0 (memcmp) where the same operations must give the same
 * bits; 1e-12 where the result is exact in arithmetic and only round-off
 * accumulates (measured: <= 2e-14 after 20000 rotation steps, <= 6e-16 for
 * the lattice gradients, <= 2e-15 for the peaks); 1e-9 for the element
 * peaks as in test_drucker_prager (the secant iteration stops at 1e-13
 * p0; a cohesion term 1 % off moves q by ~1e-4). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/constitutive/drucker_prager.h"
#include "sandsph/constitutive/model.h"
#include "sandsph/core/simd.h"
#include "sandsph/sph/material_point.h"
#include "sandsph/sph/rates.h"
#include "sandsph/time/integrator.h"
#include "sandsph/walls/conditions.h"
#include "sandsph/walls/walls.h"

/* the lane instance a vector loop uses (portable lanes in this file) */
#include "sandsph/sph/material_point_lane8.h"

static int failures = 0;
static void check(int ok, const char *what, double value, double tol) {
  printf("  [%s] %-66s %.3e (tol %.1e)\n", ok ? "ok" : "FAIL", what, value, tol);
  failures += !ok;
}
#define CHECK_LE(what, value, tol) check((value) <= (tol), what, value, tol)

static unsigned long long lcg = 4242ULL;
static double uni(void) { /* [-1, 1) */
  lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(lcg >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}
static const double deg = M_PI / 180.0;

/* ---- (a) the D = 2 instance against today's 2-D code -------------------- */

static void patch(struct sph_sim *s, int kernel, int art) {
  memset(s, 0, sizeof *s);
  const double dx = 0.00125, domain[4] = {0, 0.03, 0, 0.02};
  s->spacing = dx;
  kernel_init(&s->kern, kernel, 2, 1.3 * dx);
  s->skin = s->kern.support * 0.1;
  s->cfg.av_alpha = 0.2;
  s->cfg.av_beta = 0.4;
  s->cfg.bonet_lok = 1;
  s->cfg.artificial_stress = art;
  s->cfg.as_epsilon = 0.3;
  s->cfg.as_n = 2.55;
  s->g[0] = 1.7;
  s->g[1] = -9.81;
  s->damping = 3.0;
  s->nmat = 1;
  s->mat[0].c_p = 15.0;
  s->c_max = 15.0;
  s->wall_rho = 1560;
  s->nwalls = 1;
  s->walls[0].normal[1] = 1.0;
  s->walls[0].condition = wall_condition_of(sph_slip_noslip);
  s->stage = sph_stage_push;
  grid_init(&s->grid, domain, s->kern.support + s->skin, 0);
  grid_set_rect(&s->grid, 0, s->grid.ncx, 0, s->grid.ncy);
  particles_init(&s->p);
  struct sph_particles *p = &s->p;
  lcg = 777ULL;
  for (int iy = 0; iy < 14; iy++)
    for (int ix = 0; ix < 22; ix++) {
      const size_t i = particles_append(p);
      const int wall = iy < 3;
      p->kind[i] = wall ? sph_kind_wall : sph_kind_soil;
      p->wall[i] = wall ? 0 : -1;
      p->material[i] = wall ? -1 : 0;
      p->owned[i] = 1;
      p->gid[i] = (int64_t)i;
      const double j = wall ? 0.0 : 0.3 * dx; /* the top rows: a free surface */
      p->x[0][i] = p->xr[0][i] = (ix + 0.5) * dx + j * uni();
      p->x[1][i] = p->xr[1][i] = (iy + 0.5) * dx + j * uni();
      p->mass[i] = 1560 * dx * dx;
      p->rho[i] = 1560 * (1 + 0.01 * uni());
      p->v[0][i] = wall ? 0.0 : 0.05 * uni();
      p->v[1][i] = wall ? 0.0 : 0.05 * uni();
      for (int q = 0; q < 4; q++) p->sig[q][i] = -300 * (1 + uni());
      if (ix % 3 == 0) p->sig[S_XX][i] = 200 * (1 + uni()); /* tension: R != 0 */
      p->cell[i] = (int32_t)grid_local_cell(&s->grid, grid_column_of(&s->grid, p->xr[0][i]),
                                            grid_row_of(&s->grid, p->xr[1][i]));
    }
  grid_sort_particles(&s->grid, p);
  p->n_owned = p->n;
  sph_rates_reserve(SPH_RATES_IN(s));
  s->nlist.valid = 0; /* the cell walk: test_rates has the lists and lanes equal to it */
}

/* particle i's rates from the D = 2 operations, over the cell walk */
static void rates_2d(const struct sph_sim *s, size_t i, double l[2][2], double *drho,
                     double acc[2]) {
  const struct sph_particles *p = &s->p;
  const struct sph_kernel *k = &s->kern;
  const int art = s->cfg.artificial_stress;
  const struct mp_av av = {k->h, 0.01 * k->h * k->h, s->cfg.av_alpha, s->cfg.av_beta};
  const double supp2 = k->support * k->support, w_dx = kernel_w(k, s->spacing);
  const double xi[2] = {p->x[0][i], p->x[1][i]}, vi[2] = {p->v[0][i], p->v[1][i]};
  const double rhoi = p->rho[i], ir2 = 1.0 / (rhoi * rhoi), ci = s->mat[0].c_p;
  double Si[6] = {0}, Ri[6] = {0}, m[2][2] = {{0}};
  for (int q = 0; q < 6; q++) Si[q] = p->sig[q][i] * ir2;
  if (art) { Ri[S_XX] = p->as[0][i]; Ri[S_YY] = p->as[1][i]; Ri[S_XY] = p->as[2][i]; }
  memset(l, 0, 4 * sizeof(double));
  acc[0] = acc[1] = 0.0;
  struct grid_neighbour_ranges nr;
  grid_neighbour_ranges(&s->grid, p->cell[i], &nr);
  for (int rg = 0; rg < nr.n; rg++)
    for (size_t j = nr.begin[rg]; j < nr.end[rg]; j++) {
      if (j == i) continue;
      const double dx[2] = {xi[0] - p->x[0][j], xi[1] - p->x[1][j]};
      const double r2 = dx[0] * dx[0] + dx[1] * dx[1];
      if (r2 >= supp2) continue;
      const double r = sqrt(r2), F = kernel_f(k, r), gw[2] = {F * dx[0], F * dx[1]};
      const int wall = p->kind[j] == sph_kind_wall;
      const double rhoj = p->rho[j], jr2 = 1.0 / (rhoj * rhoj), Vj = p->mass[j] / rhoj;
      const double dv[2] = {(wall ? p->vw[0][j] : p->v[0][j]) - vi[0],
                            (wall ? p->vw[1][j] : p->v[1][j]) - vi[1]};
      double Sj[6], T[6] = {0};
      for (int q = 0; q < 6; q++) Sj[q] = p->sig[q][j] * jr2;
      mp_grad_pair_2d(l, m, 1, Vj, dv, dx, gw);
      mp_pair_stress_2d(T, Si, Sj);
      mp_viscosity_2d(T, &av, 1, mp_vdotx_2d(dv, dx), r2, ci, wall ? ci : s->mat[0].c_p, rhoi,
                      rhoj);
      if (art) {
        const double Rj[6] = {[S_XX] = p->as[0][j], [S_YY] = p->as[1][j], [S_XY] = p->as[2][j]};
        mp_artificial_pair_2d(T, Ri, Rj, pow(kernel_w(k, r) / w_dx, s->cfg.as_n));
      }
      mp_momentum_pair_2d(acc, 1, p->mass[j], T, gw);
    }
  if (s->cfg.bonet_lok) mp_bonet_lok_2d(l, m);
  *drho = -rhoi * mp_trace_2d(l);
  acc[0] = acc[0] + s->g[0] - s->damping * vi[0];
  acc[1] = acc[1] + s->g[1] - s->damping * vi[1];
}

static void test_rates_2d(void) {
  printf("(a) the D = 2 instance against today's 2-D code, bit for bit\n");
  static struct sph_sim s;
  const int kernels[2] = {sph_kernel_wendland_c2, sph_kernel_cubic_spline};
  for (int t = 0; t < 2; t++)
    for (int art = 0; art < 2; art++) {
      patch(&s, kernels[t], art);
      struct sph_particles *p = &s.p;
      sph_lanes_force(SPH_LANES_SCALAR);
      const struct walls_extrapolate_in wx = walls_extrapolate_input(&s);
      walls_extrapolate(&wx, 0, p->n);
      artificial_stress_compute(SPH_RATES_IN(&s), 0, p->n);
      sph_rates_prepare(SPH_RATES_IN(&s), 0, p->n);
      sph_rates_compute(SPH_RATES_IN(&s), 0, p->n);
      sph_lanes_force(SPH_LANES_NISA);
      size_t nsoil = 0, differ = 0, rdiffer = 0, tensile = 0;
      for (size_t i = 0; i < p->n; i++) {
        if (art) { /* R of every particle, walls included */
          double R[6];
          mp_artificial_stress_2d((const double[6]){p->sig[0][i], p->sig[1][i], p->sig[2][i],
                                                     p->sig[3][i], p->sig[4][i], p->sig[5][i]},
                                  p->rho[i], s.cfg.as_epsilon, R);
          const double want[3] = {p->as[0][i], p->as[1][i], p->as[2][i]};
          const double got[3] = {R[S_XX], R[S_YY], R[S_XY]};
          rdiffer += memcmp(want, got, sizeof want) != 0;
          tensile += R[S_XX] != 0.0;
        }
        if (p->kind[i] != sph_kind_soil) continue;
        nsoil++;
        double l[2][2], drho, acc[2];
        rates_2d(&s, i, l, &drho, acc);
        const double want[7] = {p->l[0][i], p->l[1][i], p->l[2][i], p->l[3][i],
                                p->drho[i], p->a[0][i], p->a[1][i]};
        const double got[7] = {l[0][0], l[0][1], l[1][0], l[1][1], drho, acc[0], acc[1]};
        differ += memcmp(want, got, sizeof want) != 0;
      }
      printf("  %s, artificial stress %s: %zu soil particles, l, drho/dt, a differ for %zu\n",
             t ? "cubic spline" : "Wendland C2", art ? "on" : "off", nsoil, differ);
      check(differ == 0 && nsoil > 0, "rates: mp_*_2d == sph_rates_compute (memcmp), particles",
            (double)differ, 0);
      if (art) {
        printf("  R of %zu particles (%zu tensile) differ for %zu\n", p->n, tensile, rdiffer);
        check(rdiffer == 0 && tensile > 0,
              "artificial stress: mp_artificial_stress_2d == artificial_stress_compute",
              (double)rdiffer, 0);
      }
      sph_rates_free(&s.pd);
      grid_free(&s.grid);
      particles_free(&s.p);
    }
}

/* strain, return and rotation of the integrator against the D = 2 ones */
static void test_integrator_2d(void) {
  enum { N = 397 };
  static struct sph_sim s;
  memset(&s, 0, sizeof s);
  particles_init(&s.p);
  const struct constitutive_input in = {.young = 2e5, .poisson = 0.3, .friction = 32,
                                        .dilation = 0, .cohesion = 10, .dp_match = 0};
  s.nmat = 1;
  s.mat[0].model = constitutive_model(constitutive_drucker_prager);
  s.mat[0].model->init(&s.mat[0].par, &in);
  s.mat[0].rho0 = 1560;
  s.cfg.density_min = 0.5;
  s.cfg.density_max = 1.5;
  s.dt = 2e-3; /* w ~ 0.05: the rotation's round-off shows in the stress */
  double sig0[N][6], l0[N][4];
  for (int k = 0; k < N; k++) {
    const size_t i = particles_append(&s.p);
    struct sph_particles *p = &s.p;
    p->kind[i] = sph_kind_soil;
    p->material[i] = 0;
    p->rho[i] = 1560;
    for (int q = 0; q < 4; q++) l0[k][q] = p->l[q][i] = 50 * uni();
    const double pr = (k % 7 == 0) ? 200.0 : -500.0 * (1.0 + uni()); /* tension: apex */
    sig0[k][S_XX] = p->sig[S_XX][i] = pr + 300 * uni();
    sig0[k][S_YY] = p->sig[S_YY][i] = pr + 300 * uni();
    sig0[k][S_ZZ] = p->sig[S_ZZ][i] = pr + 300 * uni();
    sig0[k][S_XY] = p->sig[S_XY][i] = 200 * uni();
    sig0[k][S_YZ] = sig0[k][S_XZ] = 0.0;
  }
  sph_lanes_force(SPH_LANES_SCALAR);
  const struct sph_advance_in adv = integrator_input(&s);
  sph_integrator_symplectic_euler.advance(&adv, 0, N);
  sph_lanes_force(SPH_LANES_NISA);
  int differ = 0, plastic = 0;
  for (int k = 0; k < N; k++) {
    const double l[2][2] = {{l0[k][0], l0[k][1]}, {l0[k][2], l0[k][3]}};
    double deps[6], w[3], sig[6], dep = 0.0;
    memcpy(sig, sig0[k], sizeof sig);
    mp_strain_spin_2d(l, s.dt, deps, w);
    /* the model's update of drucker_prager is dp_update on its params */
    plastic += dp_update((const struct dp_params *)s.mat[0].par.v, sig, deps, &dep) != 0;
    mp_jaumann_2d(sig, w);
    for (int q = 0; q < 6; q++) differ += memcmp(&sig[q], &s.p.sig[q][k], sizeof(double)) != 0;
  }
  printf("  integrator: %d particles (%d returned to the cone or apex), %d stress components "
         "differ\n", N, plastic, differ);
  check(differ == 0 && plastic > 0,
        "integrator: mp_strain_spin_2d + update + mp_jaumann_2d == advance (memcmp)",
        (double)differ, 0);
  particles_free(&s.p);
}

/* the D = 3 instance on a plane state gives the D = 2 values */
static void test_plane_3d(void) {
  int differ = 0;
  for (int t = 0; t < 200; t++) {
    const double l2[2][2] = {{uni(), uni()}, {uni(), uni()}};
    const double l3[3][3] = {{l2[0][0], l2[0][1], 0}, {l2[1][0], l2[1][1], 0}, {0, 0, 0}};
    double m2[2][2] = {{1 + 0.3 * uni(), 0.3 * uni()}, {0.3 * uni(), 1 + 0.3 * uni()}};
    double m3[3][3] = {{m2[0][0], m2[0][1], 0}, {m2[1][0], m2[1][1], 0}, {0, 0, 1}};
    double a2[2][2], a3[3][3];
    memcpy(a2, l2, sizeof a2);
    memcpy(a3, l3, sizeof a3);
    mp_bonet_lok_2d(a2, (const double(*)[2])m2);
    mp_bonet_lok_3d(a3, (const double(*)[3])m3);
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) differ += a2[i][j] != a3[i][j];
    double d2[6], d3[6], w2[3], w3[3];
    mp_strain_spin_2d(l2, 1e-3, d2, w2);
    mp_strain_spin_3d(l3, 1e-3, d3, w3);
    double s2[6] = {uni(), uni(), uni(), uni(), 0, 0}, s3[6];
    memcpy(s3, s2, sizeof s3);
    mp_jaumann_2d(s2, w2);
    mp_jaumann_3d(s3, w3);
    for (int q = 0; q < 6; q++) differ += (d2[q] != d3[q]) + (s2[q] != s3[q]);
    double R2[6], R3[6];
    mp_artificial_stress_2d(s2, 1.0, 0.3, R2);
    mp_artificial_stress_3d(s2, 1.0, 0.3, R3);
    const double rz = s2[S_ZZ] > 0 ? -0.3 * s2[S_ZZ] : 0.0;
    for (int q = 0; q < 6; q++) {
      const double want = q == S_ZZ ? rz : R2[q];
      differ += fabs(R3[q] - want) > 1e-12 * (fabs(s2[0]) + fabs(s2[1]) + fabs(s2[3]));
    }
  }
  printf("  200 random plane states: 3-D l M^-1, strain, spin, rotation == 2-D; R to 1e-12\n");
  check(differ == 0, "D = 3 on a plane state == D = 2 (values differing)", (double)differ, 0);
}

/* the D = 3 instance over 8 lanes gives each lane the scalar bits */
static void test_lanes_3d(void) {
  int differ = 0, skipped = 0;
  for (int t = 0; t < 20; t++) {
    double ls[8][3][3], ms[8][3][3], sg[8][6], dvs[8][3], dxs[8][3], gws[8][3], Vs[8];
    lane8 l[3][3], m[3][3], sig[6], dv[3], dx[3], gw[3], V;
    for (int k = 0; k < 8; k++) {
      Vs[k] = 1.0 + 0.1 * uni();
      V[k] = Vs[k];
      for (int i = 0; i < 3; i++) {
        dvs[k][i] = dv[i][k] = uni();
        dxs[k][i] = dx[i][k] = uni();
        gws[k][i] = gw[i][k] = uni();
        for (int j = 0; j < 3; j++) {
          ls[k][i][j] = l[i][j][k] = uni();
          /* lanes 5-7 near singular: the guard */
          ms[k][i][j] = m[i][j][k] = (i == j) * (k < 5 ? 1.0 : 0.2) + 0.2 * uni();
        }
      }
      for (int q = 0; q < 6; q++) sg[k][q] = sig[q][k] = uni();
    }
    const lmask8 on = lane8_mask_bits(0x7f); /* lane 7 off */
    mp_grad_pair_3d8(l, m, on, V, dv, dx, gw);
    const lmask8 bl = mp_bonet_lok_3d8(l, (const lane8(*)[3])m);
    lane8 deps[6], w[3], sr[6], T[6], a[3] = {{0}};
    mp_strain_spin_3d8((const lane8(*)[3])l, 2e-3, deps, w);
    memcpy(sr, sig, sizeof sr);
    mp_jaumann_3d8(sig, w);
    mp_jaumann_rotate_3d8(sr, w);
    const struct mp_av av = {0.01, 1e-6, 0.2, 0.4};
    const lane8 vd = mp_vdotx_3d8(dv, dx);
    mp_pair_stress_3d8(T, sig, sr);
    mp_viscosity_3d8(T, &av, on, vd, V, V, V, V, V);
    mp_momentum_pair_3d8(a, on, V, T, gw);
    for (int k = 0; k < 8; k++) {
      double l1[3][3], m1[3][3] = {{0}}, d1[6], w1[3], s1[6], r1[6], T1[6], a1[3] = {0};
      memcpy(l1, ls[k], sizeof l1);
      memcpy(m1, ms[k], sizeof m1);
      memcpy(s1, sg[k], sizeof s1);
      mp_grad_pair_3d(l1, m1, k < 7, Vs[k], dvs[k], dxs[k], gws[k]);
      const int corrected = mp_bonet_lok_3d(l1, (const double(*)[3])m1);
      skipped += !corrected;
      differ += lane8_mask_lane(bl, k) != corrected;
      mp_strain_spin_3d((const double(*)[3])l1, 2e-3, d1, w1);
      memcpy(r1, s1, sizeof r1);
      mp_jaumann_3d(s1, w1);
      mp_jaumann_rotate_3d(r1, w1);
      mp_pair_stress_3d(T1, s1, r1);
      mp_viscosity_3d(T1, &av, k < 7, mp_vdotx_3d(dvs[k], dxs[k]), Vs[k], Vs[k], Vs[k], Vs[k],
                      Vs[k]);
      mp_momentum_pair_3d(a1, k < 7, Vs[k], T1, gws[k]);
      for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) differ += memcmp(&l1[i][j], &((double *)&l[i][j])[k], 8) != 0;
        differ += memcmp(&a1[i], &((double *)&a[i])[k], 8) != 0;
      }
      for (int q = 0; q < 6; q++)
        differ += (memcmp(&s1[q], &((double *)&sig[q])[k], 8) != 0) +
                  (memcmp(&r1[q], &((double *)&sr[q])[k], 8) != 0) +
                  (memcmp(&d1[q], &((double *)&deps[q])[k], 8) != 0);
    }
  }
  printf("  MP_L = lane8: 20 x 8 lanes (%d with the correction skipped), values differing from the "
         "scalar instance: %d\n", skipped, differ);
  check(differ == 0 && skipped > 0, "D = 3 over lanes == D = 3 on doubles (memcmp)",
        (double)differ, 0);
}

/* ---- (b) rigid rotation ----------------------------------------------- */

static double pmean(const double s[6]) { return (s[0] + s[1] + s[2]) / 3.0; }
static double j2(const double s[6]) { /* J2 = s:s / 2 */
  const double p = pmean(s), a = s[0] - p, b = s[1] - p, c = s[2] - p;
  return 0.5 * (a * a + b * b + c * c) + s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
}
static void to_mat(const double s[6], double m[3][3]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) m[i][j] = s[mp_idx[i][j]];
}
/* Q m Q^T */
static void rotate(const double Q[3][3], const double s[6], double out[6]) {
  double m[3][3];
  to_mat(s, m);
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++) {
      double t = 0.0;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) t += Q[i][a] * m[a][b] * Q[j][b];
      out[mp_idx[i][j]] = t;
    }
}
/* the rotation by angle th about the unit axis n (Rodrigues) */
static void axis_rotation(const double n[3], double th, double Q[3][3]) {
  const double c = cos(th), s = sin(th);
  const double K[3][3] = {{0, -n[2], n[1]}, {n[2], 0, -n[0]}, {-n[1], n[0], 0}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double kk = 0.0;
      for (int k = 0; k < 3; k++) kk += K[i][k] * K[k][j];
      Q[i][j] = (i == j) + s * K[i][j] + (1.0 - c) * kk;
    }
}

static void test_rotation(void) {
  printf("(b) rigid rotation in 3-D: v = Omega n x x, Omega dt = 1e-3\n");
  const double s0[6] = {-1200.0, -700.0, -950.0, 180.0, -260.0, 90.0};
  const double n3 = 1.0 / sqrt(3.0);
  const double axes[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {n3, -n3, n3}};
  const char *names[4] = {"x", "y", "z", "(1,-1,1)/sqrt3"};
  const double a = 1e-3; /* Omega dt */
  for (int ax = 0; ax < 4; ax++) {
    const double *n = axes[ax];
    /* l = Omega [n]x, the gradient of v = Omega n x x */
    const double l[3][3] = {{0, -n[2], n[1]}, {n[2], 0, -n[0]}, {-n[1], n[0], 0}};
    double deps[6], w[3];
    mp_strain_spin_3d(l, a, deps, w);
    double dmax = 0.0;
    for (int q = 0; q < 6; q++) dmax = fmax(dmax, fabs(deps[q]));
    /* objective rotation, 20000 steps (3.2 turns) */
    const int N = 20000;
    double s[6];
    memcpy(s, s0, sizeof s);
    for (int k = 0; k < N; k++) mp_jaumann_rotate_3d(s, w);
    const double ep = fabs(pmean(s) / pmean(s0) - 1.0), ej = fabs(j2(s) / j2(s0) - 1.0);
    double Q[3][3], want[6], err = 0.0;
    axis_rotation(n, N * 2.0 * atan(0.5 * a), Q); /* the Cayley angle per step */
    rotate(Q, s0, want);
    for (int q = 0; q < 6; q++) err = fmax(err, fabs(s[q] - want[q]));
    printf("  axis %s: strain of the spin %.1e; after %d objective steps p %+.2e, J2 %+.2e, "
           "sig - Q sig0 Q^T %.2e Pa\n", names[ax], dmax, N, pmean(s) / pmean(s0) - 1.0,
           j2(s) / j2(s0) - 1.0, err);
    CHECK_LE("objective: |p/p0 - 1|", ep, 1e-12);
    CHECK_LE("objective: |J2/J2_0 - 1|", ej, 1e-12);
    CHECK_LE("objective: max |sig - exact rotation| / |p0|", err / fabs(pmean(s0)), 1e-12);
    if (ax == 3) continue;
    /* explicit first order (today's 2-D scheme): the plane of rotation is
     * (b, c), n = e_ax; ||s||^2 grows by (1 + 4a^2) in (d, s_bc), by
     * (1 + a^2) in (s_ab, s_ac) */
    const int N1 = 2000, b = (ax + 1) % 3, c = (ax + 2) % 3;
    double s1[6];
    memcpy(s1, s0, sizeof s1);
    for (int k = 0; k < N1; k++) mp_jaumann_3d(s1, w);
    const double d0 = 0.5 * (s0[mp_idx[b][b]] - s0[mp_idx[c][c]]), sbc = s0[mp_idx[b][c]];
    const double sab = s0[mp_idx[ax][b]], sac = s0[mp_idx[ax][c]];
    const double ns0 = 2.0 * j2(s0);
    const double ns_pred = ns0 + 2.0 * (d0 * d0 + sbc * sbc) * (pow(1.0 + 4.0 * a * a, N1) - 1.0) +
                           2.0 * (sab * sab + sac * sac) * (pow(1.0 + a * a, N1) - 1.0);
    printf("  axis %s: after %d first-order steps p %+.2e, ||s||^2 %+.4e (closed form %+.4e)\n",
           names[ax], N1, pmean(s1) / pmean(s0) - 1.0, 2.0 * j2(s1) / ns0 - 1.0,
           ns_pred / ns0 - 1.0);
    CHECK_LE("first order: |p/p0 - 1|", fabs(pmean(s1) / pmean(s0) - 1.0), 1e-12);
    CHECK_LE("first order: | ||s||^2 / closed form - 1 |", fabs(2.0 * j2(s1) / ns_pred - 1.0),
             1e-11);
  }
  /* the six first-order formulas against w sig - sig w of the matrices */
  double worst = 0.0;
  for (int t = 0; t < 100; t++) {
    double s[6], w[3], S[3][3], W[3][3] = {{0}};
    for (int q = 0; q < 6; q++) s[q] = uni();
    for (int q = 0; q < 3; q++) w[q] = uni();
    W[0][1] = w[0]; W[1][2] = w[1]; W[0][2] = w[2];
    W[1][0] = -w[0]; W[2][1] = -w[1]; W[2][0] = -w[2];
    to_mat(s, S);
    double got[6];
    memcpy(got, s, sizeof got);
    mp_jaumann_3d(got, w);
    for (int i = 0; i < 3; i++)
      for (int j = i; j < 3; j++) {
        double t2 = S[i][j];
        for (int k = 0; k < 3; k++) t2 += W[i][k] * S[k][j] - S[i][k] * W[k][j];
        worst = fmax(worst, fabs(got[mp_idx[i][j]] - t2));
      }
  }
  CHECK_LE("first order: the 6 formulas == sig + w sig - sig w (100 random, abs)", worst, 1e-14);
  /* the 3-D artificial stress turns with the stress */
  double Rw = 0.0, Rn = 0.0;
  for (int t = 0; t < 100; t++) {
    double s[6], Q[3][3], sr[6], R[6], Rr[6], QR[6];
    for (int q = 0; q < 6; q++) s[q] = 1000 * uni();
    double n[3] = {uni(), uni(), uni()}, nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int q = 0; q < 3; q++) n[q] /= nn;
    axis_rotation(n, 3.0 * uni(), Q);
    rotate(Q, s, sr);
    mp_artificial_stress_3d(s, 1500.0, 0.3, R);
    mp_artificial_stress_3d(sr, 1500.0, 0.3, Rr);
    rotate(Q, R, QR);
    for (int q = 0; q < 6; q++) {
      Rw = fmax(Rw, fabs(Rr[q] - QR[q]));
      Rn = fmax(Rn, fabs(R[q]));
    }
  }
  CHECK_LE("artificial stress 3-D: |R(Q sig Q^T) - Q R(sig) Q^T| / max|R| (100 random)",
           Rw / Rn, 1e-12);
}

/* ---- (c) linear velocity field on a 3-D lattice ---------------------- */

static void test_lattice(void) {
  printf("(c) v = v0 + G x on an 11^3 lattice, Wendland C2 3-D, h = 1.3 dx\n");
  enum { NL = 11, NP = NL * NL * NL };
  static double x[NP][3];
  const double dx = 0.01, G[3][3] = {{0.3, -1.1, 0.7}, {0.5, -0.2, 0.9}, {-0.8, 0.4, 0.6}};
  const double v0[3] = {0.02, -0.01, 0.03};
  struct sph_kernel k;
  kernel_init(&k, sph_kernel_wendland_c2, 3, 1.3 * dx);
  const int probe[4][3] = {{5, 5, 5}, {5, 5, 0}, {5, 0, 0}, {0, 0, 0}};
  const char *where[4] = {"inside", "face", "edge", "corner"};
  for (int jit = 0; jit < 2; jit++) {
    lcg = 99ULL;
    for (int i = 0; i < NP; i++) {
      const int c[3] = {i % NL, (i / NL) % NL, i / (NL * NL)};
      for (int q = 0; q < 3; q++) x[i][q] = (c[q] + (jit ? 0.2 * uni() : 0.0)) * dx;
    }
    for (int pr = 0; pr < 4; pr++) {
      const int a = probe[pr][0] + NL * (probe[pr][1] + NL * probe[pr][2]);
      double l[3][3] = {{0}}, m[3][3] = {{0}}, va[3];
      for (int q = 0; q < 3; q++)
        va[q] = v0[q] + G[q][0] * x[a][0] + G[q][1] * x[a][1] + G[q][2] * x[a][2];
      for (int b = 0; b < NP; b++) {
        if (b == a) continue;
        double d[3], dv[3], gw[3];
        for (int q = 0; q < 3; q++) d[q] = x[a][q] - x[b][q];
        const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (r2 >= k.support * k.support) continue;
        const double F = kernel_f(&k, sqrt(r2));
        for (int q = 0; q < 3; q++) {
          gw[q] = F * d[q];
          dv[q] = v0[q] + G[q][0] * x[b][0] + G[q][1] * x[b][1] + G[q][2] * x[b][2] - va[q];
        }
        mp_grad_pair_3d(l, m, 1, dx * dx * dx, dv, d, gw);
      }
      double raw = 0.0, err = 0.0;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) raw = fmax(raw, fabs(l[i][j] - G[i][j]));
      const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
      const int on = mp_bonet_lok_3d(l, (const double(*)[3])m);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) err = fmax(err, fabs(l[i][j] - G[i][j]));
      printf("  %s lattice, %-6s: det M = %.4f, |l - G| uncorrected %.2e, corrected %.2e%s\n",
             jit ? "jittered" : "regular", where[pr], det, raw / 1.1, err / 1.1,
             on ? "" : " (guard: not corrected)");
      if ((fabs(det) > 0.25) != on) {
        printf("  [FAIL] the guard disagrees with |det M| > 0.25\n");
        failures++;
      }
      if (on) CHECK_LE("corrected: max |l - G| / max |G|", err / 1.1, 1e-12);
    }
  }
}

/* ---- (d) Drucker-Prager element tests in 3-D ------------------------- */

/* The stress in the loading frame: Q^T sig Q (Q's columns the loading axes). */
static void to_local(const double Q[3][3], const double s[6], double out[6]) {
  const double Qt[3][3] = {{Q[0][0], Q[1][0], Q[2][0]}, {Q[0][1], Q[1][1], Q[2][1]},
                           {Q[0][2], Q[1][2], Q[2][2]}};
  rotate(Qt, s, out);
}
/* one step: local strains (ea, er, er) (triaxial) or (ea, er, 0) (plane
 * strain), er by secant so that local sig_yy = -p0; through l = Q D Q^T,
 * mp_strain_spin_3d and dp_update */
static int element_step(const struct dp_params *p, const double Q[3][3], double sig[6],
                        double ea, int plane, double p0, double *er_guess) {
  double x0 = *er_guess, x1 = x0 + 1e-8 + 0.1 * fabs(x0), r0 = 0.0;
  for (int it = 0; it < 60; it++) {
    const double er = it == 0 ? x0 : x1;
    const double dloc[3] = {ea, er, plane ? 0.0 : er};
    double l[3][3], deps[6], w[3], t[6], loc[6], dep;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        l[i][j] = Q[i][0] * dloc[0] * Q[j][0] + Q[i][1] * dloc[1] * Q[j][1] +
                  Q[i][2] * dloc[2] * Q[j][2];
    mp_strain_spin_3d(l, 1.0, deps, w);
    memcpy(t, sig, sizeof t);
    dp_update(p, t, deps, &dep);
    mp_jaumann_3d(t, w); /* w = 0: l is symmetric */
    to_local(Q, t, loc);
    const double r = loc[S_YY] + p0;
    if (it == 0) { r0 = r; continue; }
    if (fabs(r) <= 1e-13 * p0) {
      memcpy(sig, t, sizeof t);
      *er_guess = x1;
      return 0;
    }
    if (r == r0) break;
    const double x2 = x1 - r * (x1 - x0) / (r - r0);
    x0 = x1; r0 = r; x1 = x2;
  }
  return 1;
}

static void test_element(void) {
  printf("(d) Drucker-Prager element tests in 3-D, loading axes oblique, confinement p0 = 1 kPa\n");
  const double E = 5.0e6, nu = 0.3, p0 = 1000.0, phi = 32.0;
  { /* the match: plane_strain is the cone inscribed in the MC pyramid */
    double worst = 0.0;
    for (int f = 10; f <= 45; f += 5) {
      struct dp_params p;
      dp_params_from_mohr_coulomb(&p, E, nu, f, 0.0, 10.0, sph_dp_plane_strain);
      const double sf = sin(f * deg), dn = sqrt(3.0 + sf * sf);
      worst = fmax(worst, fabs(p.alpha_phi / (sqrt(6.0) * sf / dn) - 1.0));
      worst = fmax(worst, fabs(p.k / (sqrt(6.0) * 10.0 * cos(f * deg) / dn) - 1.0));
    }
    CHECK_LE("plane_strain == inscribed cone sqrt6 sin/sqrt(3+sin^2) (phi 10-45)", worst, 1e-14);
  }
  double Q[3][3];
  const double n[3] = {0.48, -0.6, 0.64}; /* a unit axis */
  axis_rotation(n, 0.9, Q);
  const double cs[2] = {0.0, 10.0}, psis[2] = {32.0, 0.0};
  for (int plane = 0; plane < 2; plane++)
    for (int ip = 0; ip < 2; ip++)
      for (int ic = 0; ic < 2; ic++) {
        const double psi = psis[ip], c = cs[ic];
        struct dp_params p;
        dp_params_from_mohr_coulomb(&p, E, nu, phi, psi, c, sph_dp_plane_strain);
        double sig[6] = {-p0, -p0, -p0, 0, 0, 0}, er = 0.0, q_prev = 0.0, loc[6];
        const int nsteps = 2000; /* 2 % axial strain */
        int bad = 0;
        for (int k = 0; k < nsteps && !bad; k++) {
          if (k == nsteps - 100) {
            to_local(Q, sig, loc);
            q_prev = loc[S_YY] - loc[S_XX];
          }
          bad = element_step(&p, Q, sig, -1e-5, plane, p0, &er);
        }
        if (bad) {
          printf("  [FAIL] the secant iteration on the lateral strain did not converge\n");
          failures++;
          continue;
        }
        to_local(Q, sig, loc);
        const double q = loc[S_YY] - loc[S_XX], a = p.alpha_phi;
        double shear = 0.0, full = INFINITY;
        for (int s = 3; s < 6; s++) {
          shear = fmax(shear, fabs(loc[s]));
          full = fmin(full, fabs(sig[s])); /* every global component is loaded */
        }
        double q_ref;
        const char *what;
        const double sf = sin(phi * deg), q_mc = 2.0 * (p0 * sf + c * cos(phi * deg)) / (1.0 - sf);
        if (!plane) {
          q_ref = (p.k + a * p0) / (sqrt(2.0 / 3.0) - a / 3.0);
          what = "(k + a p0)/(sqrt(2/3) - a/3)";
        } else {
          /* flow with d_zz = 0: R = S k / (sqrt2 (1 - a b/6)) - m sin(phi_eff)
           * (docs/theory.md), R = q/2, m = -p0 - q/2; = MC for psi = phi */
          const double b = p.alpha_psi, S = sqrt(1.0 - b * b / 6.0);
          const double sfe = a * S / (sqrt(2.0) * (1.0 - a * b / 6.0));
          const double A = S * p.k / (sqrt(2.0) * (1.0 - a * b / 6.0));
          q_ref = 2.0 * (A + p0 * sfe) / (1.0 - sfe);
          what = psi == phi ? "MC 2(p0 sin + c cos)/(1 - sin)" : "in-plane circle, sin phi_eff";
        }
        printf(" %s, psi %2.0f, c %2.0f: q = %.6f Pa, %s = %.6f Pa (MC %.3f, q/q_MC %.4f); "
               "least |global shear| %.1f Pa\n", plane ? "plane strain" : "triaxial", psi, c, q,
               what, q_ref, q_mc, q / q_mc, full);
        CHECK_LE("| q / analytic peak - 1 |", fabs(q / q_ref - 1.0), 1e-9);
        CHECK_LE("steady: |change of q| / q over the last 100 steps", fabs(q - q_prev) / q, 1e-10);
        CHECK_LE("loading frame principal: max |local shear| / p0", shear / p0, 1e-10);
        if (plane && psi == phi)
          CHECK_LE("associated plane strain: | q / q_MC - 1 |", fabs(q / q_mc - 1.0), 1e-9);
      }
}

int main(void) {
  test_rates_2d();
  test_integrator_2d();
  test_plane_3d();
  test_lanes_3d();
  test_rotation();
  test_lattice();
  test_element();
  if (failures) {
    printf("test_material_point: %d check(s) FAILED\n", failures);
    return 1;
  }
  printf("test_material_point: all checks passed\n");
  return 0;
}
