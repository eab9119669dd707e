/* Unit test of the Drucker-Prager return mapping (src/constitutive/).
 * Tension positive, Voigt xx yy zz xy yz xz, tensor shear components. */
#include <math.h>
#include <stdio.h>

#include "sandsph/config/config.h"
#include "sandsph/constitutive/drucker_prager.h"

static int failures = 0;

static void check(int ok, const char *what, double value, double tol) {
  printf("  [%s] %-58s %.3e (tol %.1e)\n", ok ? "ok" : "FAIL", what, value,
         tol);
  if (!ok) failures++;
}
#define CHECK_LE(what, value, tol)                                 \
  do {                                                             \
    const double v_ = (value), t_ = (tol);                         \
    check(v_ <= t_ && v_ == v_, what, v_, t_);                     \
  } while (0)

static const double E = 5.0e6, NU = 0.3; /* paper Table 1 */
static const double deg = M_PI / 180.0;

static double tr3(const double a[6]) { return a[0] + a[1] + a[2]; }

/* Tensor norm, shear entries counted twice. */
static double tnorm(const double a[6]) {
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] +
              2.0 * (a[3] * a[3] + a[4] * a[4] + a[5] * a[5]));
}

static void deviator(const double a[6], double s[6]) {
  const double m = tr3(a) / 3.0;
  for (int i = 0; i < 6; i++) s[i] = a[i] - (i < 3 ? m : 0.0);
}

/* Hooke in Lame form (independent of the K/G split in the code). */
static void hooke(const struct dp_params *p, const double sig[6],
                  const double de[6], double out[6]) {
  const double lam = p->K - 2.0 * p->G / 3.0, t = tr3(de);
  for (int i = 0; i < 6; i++)
    out[i] = sig[i] + 2.0 * p->G * de[i] + (i < 3 ? lam * t : 0.0);
}

/* C^-1 : dsig = dev/(2G) + p/(3K) I */
static void compliance(const struct dp_params *p, const double ds[6],
                       double de[6]) {
  double s[6];
  deviator(ds, s);
  const double m = tr3(ds) / 3.0;
  for (int i = 0; i < 6; i++)
    de[i] = s[i] / (2.0 * p->G) + (i < 3 ? m / (3.0 * p->K) : 0.0);
}

/* |F| scaled by the size of its terms */
static double yield_rel(const struct dp_params *p, const double sig[6]) {
  double s[6];
  deviator(sig, s);
  const double scale = tnorm(s) + fabs(p->alpha_phi * tr3(sig) / 3.0) + p->k;
  return fabs(dp_yield(p, sig)) / (scale > 0.0 ? scale : 1.0);
}

static unsigned long long lcg_state = 12345;
static double lcg_uniform(void) { /* in [-1, 1) */
  lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(lcg_state >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/* (f) ||deps_p|| against ||C^-1:(sig_tr - sig)|| */
static void check_plastic_norm(const struct dp_params *p, const double trial[6],
                               const double sig[6], double dep_norm) {
  double ds[6], de[6];
  for (int i = 0; i < 6; i++) ds[i] = trial[i] - sig[i];
  compliance(p, ds, de);
  const double ref = tnorm(de);
  CHECK_LE("(f) | ||deps_p|| - ||C^-1:(sig_tr - sig)|| | / ref",
           fabs(dep_norm - ref) / ref, 1e-10);
}

/* The matches in the literature's invariant form sqrt(J2) + a I1 = kl
 * (e.g. Chen & Mizuno 1990; I1 = tr sigma, tension positive). With
 * ||s|| = sqrt(2 J2) and p = I1/3 this is the code's F divided by sqrt 2:
 * alpha = 3 sqrt(2) a, k = sqrt(2) kl. */
struct dp_ref { double alpha_phi, alpha_psi, k; };

static void lit_to_p_form(double a_phi, double a_psi, double kl,
                          struct dp_ref *r) {
  r->alpha_phi = 3.0 * sqrt(2.0) * a_phi;
  r->alpha_psi = 3.0 * sqrt(2.0) * a_psi;
  r->k = sqrt(2.0) * kl;
}

/* plane strain, associated flow: a = tan/sqrt(9 + 12 tan^2),
 * kl = 3c/sqrt(9 + 12 tan^2) */
static void ref_plane_strain(double phi, double psi, double c,
                             struct dp_ref *r) {
  const double tf = tan(phi * deg), tp = tan(psi * deg);
  lit_to_p_form(tf / sqrt(9.0 + 12.0 * tf * tf),
                tp / sqrt(9.0 + 12.0 * tp * tp),
                3.0 * c / sqrt(9.0 + 12.0 * tf * tf), r);
}

/* outer cone, through the MC compression meridian:
 * a = 2 sin/(sqrt 3 (3 - sin)), kl = 6 c cos/(sqrt 3 (3 - sin)) */
static void ref_compression_cone(double phi, double psi, double c,
                                 struct dp_ref *r) {
  const double sf = sin(phi * deg), sp = sin(psi * deg);
  lit_to_p_form(2.0 * sf / (sqrt(3.0) * (3.0 - sf)),
                2.0 * sp / (sqrt(3.0) * (3.0 - sp)),
                6.0 * c * cos(phi * deg) / (sqrt(3.0) * (3.0 - sf)), r);
}

/* One stress state of plane-strain plastic flow of potential slope apsi
 * (d_zz^p = 0: s_zz = -apsi ||s||/3) whose in-plane Mohr circle (mean m,
 * radius R) is rotated by th in xy. */
static void flow_state(double apsi, double m, double R, double th,
                       double sig[6]) {
  const double S = sqrt(1.0 - apsi * apsi / 6.0);
  const double ns = sqrt(2.0) * R / S, szz = -apsi * ns / 3.0;
  sig[0] = m + R * cos(2.0 * th);
  sig[1] = m - R * cos(2.0 * th);
  sig[2] = m + 1.5 * szz; /* sigma_zz = p + s_zz, p = m + s_zz/2 */
  sig[3] = R * sin(2.0 * th);
  sig[4] = sig[5] = 0.0;
}

/* plane_strain_flow, from what it must deliver rather than from its
 * formulas: alpha_psi gives the in-plane dilatancy sin(psi) =
 * alpha_psi / sqrt(2 (1 - alpha_psi^2/6)) (volumetric over principal
 * difference of n + alpha_psi/3 I with d_zz = 0), and F = 0 must hold on
 * two flow states whose circles touch the MC line R = c cos(phi) - m
 * sin(phi): two linear equations for alpha_phi and k. */
static void ref_plane_strain_flow(double phi, double psi, double c,
                                  struct dp_ref *r) {
  const double sp = sin(psi * deg), sf = sin(phi * deg), cf = cos(phi * deg);
  r->alpha_psi = sqrt(2.0) * sp / sqrt(1.0 + sp * sp / 3.0);
  const double m[2] = {-1000.0, -6000.0};
  double ns[2], pm[2];
  for (int i = 0; i < 2; i++) {
    double sig[6], s[6];
    flow_state(r->alpha_psi, m[i], c * cf - m[i] * sf, 0.3 + i, sig);
    deviator(sig, s);
    ns[i] = tnorm(s);
    pm[i] = tr3(sig) / 3.0;
  }
  r->alpha_phi = (ns[0] - ns[1]) / (pm[1] - pm[0]);
  r->k = ns[0] + r->alpha_phi * pm[0];
}

static double rel_err(double got, double want) {
  return want == 0.0 ? fabs(got) : fabs(got / want - 1.0);
}

/* alpha_phi, alpha_psi and k of every match against the closed forms above
 * (1e-12); a cohesion term off by any factor fails here. */
static void test_params(void) {
  printf("params: the three matches against their closed forms\n");
  struct dp_params p;
  dp_params_from_mohr_coulomb(&p, E, NU, 30.0, 30.0, 50.0, sph_dp_plane_strain);
  const double K = E / (3.0 * (1.0 - 2.0 * NU)), G = E / (2.0 * (1.0 + NU));
  CHECK_LE("K = E/(3(1-2nu)) rel. error", fabs(p.K - K) / K, 1e-15);
  CHECK_LE("G = E/(2(1+nu)) rel. error", fabs(p.G - G) / G, 1e-15);
  CHECK_LE("plane strain alpha_phi(30 deg) - 0.679 (docs/theory.md)",
           fabs(p.alpha_phi - 0.679), 5e-4);
  dp_params_from_mohr_coulomb(&p, E, NU, 32.0, 0.0, 10.0, sph_dp_plane_strain);
  CHECK_LE("Table 1, phi 32, c 10: |alpha_phi - 0.717| (theory.md)",
           fabs(p.alpha_phi - 0.717), 5e-4);
  CHECK_LE("Table 1, phi 32, c 10: |k - 11.47 Pa| (theory.md)",
           fabs(p.k - 11.47), 5e-3);
  static const char *names[3] = {"plane_strain", "compression_cone",
                                 "plane_strain_flow"};
  static const int matches[3] = {sph_dp_plane_strain, sph_dp_compression_cone,
                                 sph_dp_plane_strain_flow};
  const double phis[4] = {20.0, 30.0, 32.0, 45.0};
  const double cs[3] = {0.0, 10.0, 100.0};
  for (int im = 0; im < 3; im++) {
    double worst[3] = {0.0, 0.0, 0.0};
    int n = 0;
    for (int ifr = 0; ifr < 4; ifr++)
      for (int ip = 0; ip < 3; ip++)
        for (int ic = 0; ic < 3; ic++) {
          const double phi = phis[ifr], c = cs[ic];
          const double psi = ip == 0 ? 0.0 : ip == 1 ? 11.0 : phi;
          struct dp_ref r;
          if (im == 0) ref_plane_strain(phi, psi, c, &r);
          else if (im == 1) ref_compression_cone(phi, psi, c, &r);
          else ref_plane_strain_flow(phi, psi, c, &r);
          if (c == 0.0) r.k = 0.0;
          dp_params_from_mohr_coulomb(&p, E, NU, phi, psi, c, matches[im]);
          const double e[3] = {rel_err(p.alpha_phi, r.alpha_phi),
                               rel_err(p.alpha_psi, r.alpha_psi),
                               rel_err(p.k, r.k)};
          for (int q = 0; q < 3; q++) {
            if (!(e[q] <= 1e-12))
              printf("  %s phi %.0f psi %.0f c %.0f: alpha_phi %.15g (ref "
                     "%.15g), alpha_psi %.15g (%.15g), k %.15g (%.15g)\n",
                     names[im], phi, psi, c, p.alpha_phi, r.alpha_phi,
                     p.alpha_psi, r.alpha_psi, p.k, r.k);
            worst[q] = fmax(worst[q], e[q] == e[q] ? e[q] : INFINITY);
          }
          n++;
        }
    printf("  %s, %d sets (phi 20-45, psi 0/11/phi, c 0/10/100 Pa):\n",
           names[im], n);
    CHECK_LE("    max rel. error alpha_phi", worst[0], 1e-12);
    CHECK_LE("    max rel. error alpha_psi", worst[1], 1e-12);
    CHECK_LE("    max rel. error k (cohesion term)", worst[2], 1e-12);
  }
  /* plane_strain_flow at psi = phi is plane_strain (docs/theory.md) */
  struct dp_params f;
  dp_params_from_mohr_coulomb(&p, E, NU, 32.0, 32.0, 10.0, sph_dp_plane_strain);
  dp_params_from_mohr_coulomb(&f, E, NU, 32.0, 32.0, 10.0,
                              sph_dp_plane_strain_flow);
  CHECK_LE("plane_strain_flow(psi = phi) = plane_strain: max rel. diff",
           fmax(rel_err(f.alpha_phi, p.alpha_phi),
                fmax(rel_err(f.alpha_psi, p.alpha_psi), rel_err(f.k, p.k))),
           1e-12);
}

/* (a) elastic increments inside the cone reproduce Hooke */
static void test_elastic(void) {
  printf("(a) elastic increments inside the cone\n");
  struct dp_params p;
  dp_params_from_mohr_coulomb(&p, E, NU, 30.0, 10.0, 20.0, sph_dp_plane_strain);
  const double sig0[6] = {-2000.0, -1000.0, -1200.0, 150.0, -40.0, 60.0};
  double worst = 0.0;
  int nel = 0;
  for (int n = 0; n < 200; n++) {
    double de[6], sig[6], ref[6], dep = -1.0;
    for (int i = 0; i < 6; i++) de[i] = 5e-5 * lcg_uniform();
    hooke(&p, sig0, de, ref);
    if (dp_yield(&p, ref) >= 0.0) continue; /* keep increments that stay inside */
    for (int i = 0; i < 6; i++) sig[i] = sig0[i];
    const int rc = dp_update(&p, sig, de, &dep);
    if (rc != dp_elastic || dep != 0.0) {
      printf("  [FAIL] increment %d inside the cone not treated as elastic\n",
             n);
      failures++;
    }
    double err = 0.0, mag = 0.0;
    for (int i = 0; i < 6; i++) {
      err = fmax(err, fabs(sig[i] - ref[i]));
      mag = fmax(mag, fabs(ref[i]));
    }
    worst = fmax(worst, err / mag);
    nel++;
  }
  printf("  %d elastic increments of 200 random ones (|deps_i| <= 5e-5)\n", nel);
  check(nel >= 50, "enough elastic samples (count)", nel, 50);
  CHECK_LE("max |sig - Hooke| / max|sig|", worst, 1e-12);
}

/* (b) cone return, (f) plastic strain norm on the cone */
static void test_cone(void) {
  printf("(b) return to the cone (plane strain match, phi = 30)\n");
  const double psis[3] = {0.0, 11.0, 30.0};
  const double cs[2] = {0.0, 50.0};
  const double sig0[6] = {-1000.0, -1200.0, -900.0, 100.0, 0.0, -50.0};
  const double de[6] = {-2e-3, 1e-3, 2e-4, 5e-4, 1e-4, 2e-4};
  for (int ic = 0; ic < 2; ic++)
    for (int ip = 0; ip < 3; ip++) {
      struct dp_params p;
      dp_params_from_mohr_coulomb(&p, E, NU, 30.0, psis[ip], cs[ic],
                                  sph_dp_plane_strain);
      double trial[6], sig[6], dep;
      hooke(&p, sig0, de, trial);
      for (int i = 0; i < 6; i++) sig[i] = sig0[i];
      const int rc = dp_update(&p, sig, de, &dep);
      printf(" psi = %4.1f deg, c = %4.1f Pa: F_tr = %.1f Pa, rc = %d (cone = 1)\n",
             psis[ip], cs[ic], dp_yield(&p, trial), rc);
      if (rc != dp_cone) {
        printf("  [FAIL] expected a cone return\n");
        failures++;
        continue;
      }
      CHECK_LE("|F| / (||s|| + |alpha p| + k)", yield_rel(&p, sig), 1e-10);
      double dsig[6], dsd[6], st[6];
      for (int i = 0; i < 6; i++) dsig[i] = trial[i] - sig[i];
      deviator(dsig, dsd);
      deviator(trial, st);
      const double dp = tr3(dsig) / 3.0, nds = tnorm(dsd), nst = tnorm(st);
      const double expect = p.K * p.alpha_psi / (2.0 * p.G);
      printf("  dp/||ds|| = %.12f, K alpha_psi/(2G) = %.12f\n", dp / nds,
             expect);
      CHECK_LE("|dp/||ds|| - K alpha_psi/(2G)| / max(1, .)",
               fabs(dp / nds - expect) / fmax(1.0, expect), 1e-10);
      double par = 0.0;
      for (int i = 0; i < 6; i++) {
        const double d = dsd[i] / nds - st[i] / nst;
        par += (i < 3 ? 1.0 : 2.0) * d * d;
      }
      CHECK_LE("|| ds/||ds|| - s_tr/||s_tr|| || (flow along n_tr)", sqrt(par),
               1e-10);
      check_plastic_norm(&p, trial, sig, dep);
    }
}

/* (c) apex returns, (f) plastic strain norm at the apex */
static void test_apex(void) {
  printf("(c) return to the apex p = k/alpha_phi (plane strain match, phi = 30)\n");
  const double cs[2] = {0.0, 50.0};
  const double psis[2] = {0.0, 30.0};
  for (int ic = 0; ic < 2; ic++)
    for (int ip = 0; ip < 2; ip++)
      for (int kind = 0; kind < 3; kind++) {
        struct dp_params p;
        dp_params_from_mohr_coulomb(&p, E, NU, 30.0, psis[ip], cs[ic],
                                    sph_dp_plane_strain);
        /* 0: hydrostatic tension from rest; 1: small deviator with strong
         * tension (cone return would overshoot); 2: the same from a
         * compressive state */
        static const double de_[3][6] = {
            {1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0},
            {2e-4, 1.5e-4, 1e-4, 1e-5, 0.0, -5e-6},
            {6e-4, 5.5e-4, 5e-4, 1e-5, 3e-6, 0.0}};
        static const double sig0_[3][6] = {
            {0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
            {0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
            {-500.0, -700.0, -500.0, 30.0, 0.0, 0.0}};
        static const char *names[3] = {"hydrostatic tension", "overshoot",
                                       "overshoot from compression"};
        double trial[6], sig[6], dep, st[6];
        hooke(&p, sig0_[kind], de_[kind], trial);
        for (int i = 0; i < 6; i++) sig[i] = sig0_[kind][i];
        deviator(trial, st);
        const double ft = dp_yield(&p, trial);
        const double dg = ft / (2.0 * p.G + p.K * p.alpha_phi * p.alpha_psi);
        const double pa = p.k / p.alpha_phi;
        const int rc = dp_update(&p, sig, de_[kind], &dep);
        printf(" %s, psi = %.0f, c = %.0f: p_tr = %.1f, ||s_tr|| = %.1f, "
               "2G dgamma = %.1f, p_apex = %.4f, rc = %d (apex = 2)\n",
               names[kind], psis[ip], cs[ic], tr3(trial) / 3.0, tnorm(st),
               2.0 * p.G * dg, pa, rc);
        if (kind > 0 && !(tnorm(st) < 2.0 * p.G * dg && tnorm(st) > 0.0)) {
          printf("  [FAIL] test setup: the cone return does not overshoot\n");
          failures++;
        }
        int exact = rc == dp_apex;
        for (int i = 0; i < 3; i++) exact = exact && sig[i] == pa;
        for (int i = 3; i < 6; i++) exact = exact && sig[i] == 0.0;
        check(exact, "sig == p_apex I exactly (1 = yes)", exact, 1);
        /* plane strain match: the apex is MC's, p = c cot(phi) */
        CHECK_LE("|p_apex - c cot(phi)| / (c cot(phi) + 1e-3 Pa)",
                 fabs(pa - cs[ic] / tan(30.0 * deg)) /
                     (cs[ic] / tan(30.0 * deg) + 1e-3), 1e-12);
        const double f = dp_yield(&p, sig);
        CHECK_LE("F(sig) / (k + 1 Pa)", f / (p.k + 1.0), 1e-10);
        check_plastic_norm(&p, trial, sig, dep);
      }
}

/* One increment of the plane-strain biaxial path: deps_yy = dyy, deps_zz = 0,
 * deps_xx chosen (secant) so that sig_xx stays at sxx. */
static int biaxial_step(const struct dp_params *p, double sig[6], double dyy,
                        double sxx, double *dxx_guess) {
  double x0 = *dxx_guess, x1 = x0 + 1e-7 + 0.1 * fabs(x0);
  double t0[6], t1[6], dep;
  double de[6] = {x0, dyy, 0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < 6; i++) t0[i] = sig[i];
  dp_update(p, t0, de, &dep);
  double r0 = t0[0] - sxx;
  for (int it = 0; it < 50; it++) {
    de[0] = x1;
    for (int i = 0; i < 6; i++) t1[i] = sig[i];
    dp_update(p, t1, de, &dep);
    const double r1 = t1[0] - sxx;
    if (fabs(r1) <= 1e-10 * fabs(sxx)) {
      for (int i = 0; i < 6; i++) sig[i] = t1[i];
      *dxx_guess = x1;
      return 0;
    }
    if (r1 == r0) break;
    const double x2 = x1 - r1 * (x1 - x0) / (r1 - r0);
    x0 = x1;
    r0 = r1;
    x1 = x2;
  }
  return 1;
}

/* (d) plane-strain biaxial compression to steady flow. In steady flow the
 * stress is constant, so the whole increment is plastic: with the exact
 * match the in-plane circle touches MC, sig1 = sig3 N + 2c sqrt(N), and the
 * strain increments give the in-plane dilatancy (dxx + dyy)/(dxx - dyy) =
 * sin(psi) (docs/theory.md). plane_strain is exact for psi = phi,
 * plane_strain_flow for every psi; plane_strain with psi = 0 has s_zz = 0
 * and sig1 from the literature alpha, k: (sig3 (1 + a) + sqrt 2 k)/(1 - a),
 * a = alpha_phi/sqrt 2. Tolerance 1e-9: the steady state is reached exactly
 * (round-off only); a cohesion term 1.15x off moves sig1 by 0.9 %. */
static void test_biaxial(void) {
  printf("(d) plane-strain biaxial compression, confinement 1 kPa, phi = 30\n");
  const double s3 = 1000.0, phi = 30.0;
  const double sf = sin(phi * deg), Nphi = (1.0 + sf) / (1.0 - sf);
  const double cs[2] = {0.0, 50.0};
  struct { int match; double psi; const char *name; } cases[4] = {
      {sph_dp_plane_strain, 30.0, "plane_strain"},
      {sph_dp_plane_strain, 0.0, "plane_strain"},
      {sph_dp_plane_strain_flow, 0.0, "plane_strain_flow"},
      {sph_dp_plane_strain_flow, 11.0, "plane_strain_flow"}};
  for (int ip = 0; ip < 4; ip++)
    for (int ic = 0; ic < 2; ic++) {
      const double psi = cases[ip].psi, c = cs[ic];
      struct dp_params p;
      dp_params_from_mohr_coulomb(&p, E, NU, phi, psi, c, cases[ip].match);
      double sig[6] = {-s3, -s3, -s3, 0.0, 0.0, 0.0};
      double dxx = 0.0, syy_prev = 0.0;
      const int nsteps = 2000;
      const double dyy = -1e-5; /* 2% axial strain in all */
      int bad = 0;
      for (int n = 0; n < nsteps; n++) {
        if (n == nsteps - 100) syy_prev = sig[1];
        if (biaxial_step(&p, sig, dyy, -s3, &dxx)) {
          bad = 1;
          break;
        }
      }
      if (bad) {
        printf("  [FAIL] secant iteration on deps_xx did not converge\n");
        failures++;
        continue;
      }
      const double s1 = -sig[1];
      double s1_ref = s3 * Nphi + 2.0 * c * sqrt(Nphi);
      const char *what = "MC: sig3 N + 2c sqrt N";
      if (cases[ip].match == sph_dp_plane_strain && psi != phi) {
        struct dp_ref r;
        ref_plane_strain(phi, psi, c, &r);
        const double a = r.alpha_phi / sqrt(2.0);
        s1_ref = (s3 * (1.0 + a) + sqrt(2.0) * r.k) / (1.0 - a);
        what = "DP, s_zz = 0: (sig3(1+a) + sqrt2 k)/(1-a)";
      }
      const double drift = fabs(sig[1] - syy_prev) / s1;
      const double dil = (dxx + dyy) / (dxx - dyy);
      printf(" %s, psi = %2.0f, c = %2.0f: |sig_yy| = %.6f Pa, %s = %.6f Pa; "
             "(dxx + dyy)/(dxx - dyy) = %.9f, sin(psi) = %.9f\n",
             cases[ip].name, psi, c, s1, what, s1_ref, dil, sin(psi * deg));
      CHECK_LE("| |sig_yy| / prediction - 1 |", fabs(s1 / s1_ref - 1.0), 1e-9);
      CHECK_LE("steady: |change of sig_yy| / |sig_yy| over last 100 steps",
               drift, 1e-12);
      CHECK_LE("in-plane dilatancy: |(dxx+dyy)/(dxx-dyy) - sin(psi)|",
               fabs(dil - sin(psi * deg)), 1e-9);
    }
}

/* (e) compression-cone match on the MC triaxial-compression meridian */
static void test_compression_cone(void) {
  printf("(e) compression cone: triaxial compression on the MC limit\n");
  const double phis[3] = {20.0, 30.0, 40.0};
  const double cs[2] = {0.0, 50.0};
  for (int ifr = 0; ifr < 3; ifr++)
    for (int ic = 0; ic < 2; ic++) {
      struct dp_params p, q;
      dp_params_from_mohr_coulomb(&p, E, NU, phis[ifr], 0.0, cs[ic],
                                  sph_dp_compression_cone);
      dp_params_from_mohr_coulomb(&q, E, NU, phis[ifr], 0.0, cs[ic],
                                  sph_dp_plane_strain);
      const double sf = sin(phis[ifr] * deg), N = (1.0 + sf) / (1.0 - sf);
      const double s3 = 1000.0, s1 = s3 * N + 2.0 * cs[ic] * sqrt(N);
      /* sigma_1 along y, then the same state rotated by 30 deg about z */
      const double sig[6] = {-s3, -s1, -s3, 0.0, 0.0, 0.0};
      const double th = 30.0 * deg, c = cos(th), s = sin(th);
      const double rot[6] = {-(s3 * c * c + s1 * s * s),
                             -(s3 * s * s + s1 * c * c), -s3,
                             -(s3 - s1) * c * s, 0.0, 0.0};
      printf(" phi = %.0f, c = %.0f: sig1 = %.3f, sig3 = %.3f; "
             "F(plane-strain params) = %.3f Pa (inside)\n",
             phis[ifr], cs[ic], s1, s3, dp_yield(&q, sig));
      CHECK_LE("|F| / scale, compression cone", yield_rel(&p, sig), 1e-10);
      CHECK_LE("|F| / scale, same state rotated 30 deg in xy",
               yield_rel(&p, rot), 1e-10);
    }
}

int main(void) {
  test_params();
  test_elastic();
  test_cone();
  test_apex();
  test_biaxial();
  test_compression_cone();
  if (failures) {
    printf("test_drucker_prager: %d check(s) FAILED\n", failures);
    return 1;
  }
  printf("test_drucker_prager: all checks passed\n");
  return 0;
}
