/* Unit test of drucker_prager_softening (src/constitutive/
 * drucker_prager_softening.c) through the constitutive interface, on the
 * elastic, cone and apex return paths, for the three dp_match fits:
 *   eps_p <= softening_start: bit for bit dp_update with the peak cone;
 *   eps_p >= softening_end:   bit for bit dp_update with the residual cone
 *                             (psi capped at the residual friction);
 *   in between: after a plastic return, F = 0 (to 1e-12 of the stress
 *   scale) for the cone of phi, c interpolated here linearly in eps_p, and
 *   the stress lies strictly between the peak and the residual cone.
 * Also: drucker_prager and elastic ignore eps_p (the interface change
 * keeps their bits). Numbers: Buiter et al. (2016) sand, phi 36 -> 31 deg
 * over eps_p 0.5 -> 1, with c 30 -> 5 Pa so that cohesion softening is
 * seen too. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sandsph/constitutive/drucker_prager.h"
#include "sandsph/constitutive/model.h"

static int failures = 0;

static void check(int ok, const char *what, double value, double tol) {
  printf("  [%s] %-64s %.3e (tol %.1e)\n", ok ? "ok" : "FAIL", what, value, tol);
  if (!ok) failures++;
}

/* from a prestressed state inside every cone used here: small (elastic),
 * pure shear and simple shear (cone), tension (apex) */
static const double sig0[6] = {-4000, -5000, -4300, 300, 0, 0};
static const double paths[4][6] = {{1e-6, -3e-6, 0, 2e-6, 0, 0},
                                   {-1e-2, 1e-2, 0, 0, 0, 0},
                                   {0, 0, 0, 5e-2, 0, 0},
                                   {1e-2, 1e-2, 0, 0, 0, 0}};
static const int expect_state[4] = {dp_elastic, dp_cone, dp_cone, dp_apex};

static double tnorm_dev(const double a[6]) {
  const double m = (a[0] + a[1] + a[2]) / 3.0;
  return sqrt((a[0] - m) * (a[0] - m) + (a[1] - m) * (a[1] - m) + (a[2] - m) * (a[2] - m) +
              2.0 * (a[3] * a[3] + a[4] * a[4] + a[5] * a[5]));
}

/* The model against dp_update with cone `ref`, bit for bit, on all paths. */
static int same_as_dp(const struct constitutive_model *m, const struct constitutive_params *par,
                      double eps_p, const struct dp_params *ref) {
  int same = 1;
  for (int k = 0; k < 4; k++) {
    double a[6], b[6], da = -1, db = -2;
    memcpy(a, sig0, sizeof a);
    memcpy(b, sig0, sizeof b);
    double st = eps_p; /* its state: advanced by the increment's ||deps^p|| */
    const int sa = m->update(par, a, paths[k], &st, &da);
    const int sb = dp_update(ref, b, paths[k], &db);
    same &= sa == sb && sa == expect_state[k] && !memcmp(a, b, sizeof a) && da == db &&
            st == eps_p + da;
  }
  return same;
}

/* Sets the model's own key `name` in in->par, where its key says. */
static void own_key(struct constitutive_input *in, const struct constitutive_model *m,
                    const char *name, double v) {
  for (int k = 0; k < m->nkeys; k++)
    if (!strcmp(m->keys[k].name, name)) {
      in->par[m->keys[k].offset / sizeof(double)] = v;
      return;
    }
  printf("FAIL: the model has no key %s\n", name);
  exit(1);
}

int main(void) {
  const char *match_name[3] = {"plane_strain", "compression_cone", "plane_strain_flow"};
  const double phi0 = 36, phi1 = 31, c0 = 30, c1 = 5, e0 = 0.5, e1 = 1.0;
  const struct constitutive_model *m = constitutive_model(constitutive_drucker_prager_softening);
  check(m == &constitutive_model_drucker_prager_softening && !m->update8[SPH_LANES_PORTABLE] &&
            !m->update8[SPH_LANES_AVX2] && !m->update8[SPH_LANES_AVX512] &&
            !strcmp(m->name, "drucker_prager_softening"),
        "registry: the entry, named, scalar update only", 0, 0);

  for (int match = 0; match < 3; match++)
    for (int pk = 0; pk < 2; pk++) {
      /* psi = 0 (the wedge benchmarks), and psi = 34 > phi1: capped */
      const double psi = pk ? 34.0 : 0.0;
      struct constitutive_input in = {.young = 5e6, .poisson = 0.3, .friction = phi0,
                                      .dilation = psi, .cohesion = c0, .dp_match = match};
      own_key(&in, m, "friction_residual", phi1);
      own_key(&in, m, "cohesion_residual", c1);
      own_key(&in, m, "softening_start", e0);
      own_key(&in, m, "softening_end", e1);
      printf("%s, psi = %g\n", match_name[match], psi);
      struct constitutive_params par;
      m->init(&par, &in);
      struct dp_params peak, res;
      dp_params_from_mohr_coulomb(&peak, in.young, in.poisson, phi0, psi, c0, match);
      dp_params_from_mohr_coulomb(&res, in.young, in.poisson, phi1, fmin(psi, phi1), c1, match);
      struct constitutive_moduli el;
      m->moduli(&par, &el);
      check(el.K == peak.K && el.G == peak.G && el.young == in.young && el.poisson == in.poisson,
            "moduli = drucker_prager's", 0, 0);

      const double below[3] = {0.0, 0.3, e0};
      int ok = 1;
      for (int j = 0; j < 3; j++) ok &= same_as_dp(m, &par, below[j], &peak);
      check(ok, "eps_p = 0, 0.3, start: = dp_update(peak), 4 paths, bits", 0, 0);
      const double beyond[3] = {e1, 1.7, 50.0};
      ok = 1;
      for (int j = 0; j < 3; j++) ok &= same_as_dp(m, &par, beyond[j], &res);
      check(ok, "eps_p = end, 1.7, 50: = dp_update(residual), 4 paths, bits", 0, 0);

      /* in between: the cone of the interpolated phi, c (psi capped) */
      const double mid[3] = {0.6, 0.75, 0.93};
      double worst_f = 0, worst_apex = 0;
      int states = 1, between = 1;
      for (int j = 0; j < 3; j++) {
        const double f = (mid[j] - e0) / (e1 - e0);
        const double phi = phi0 - f * (phi0 - phi1), c = c0 - f * (c0 - c1);
        struct dp_params now;
        dp_params_from_mohr_coulomb(&now, in.young, in.poisson, phi, fmin(psi, phi), c, match);
        for (int k = 0; k < 4; k++) {
          double a[6], dep = -1;
          memcpy(a, sig0, sizeof a);
          double e = mid[j];
          const int st = m->update(&par, a, paths[k], &e, &dep);
          states &= st == expect_state[k] && (st == dp_elastic) == (dep == 0.0);
          if (st == dp_elastic) continue;
          const double pm = (a[0] + a[1] + a[2]) / 3.0;
          const double scale = tnorm_dev(a) + fabs(now.alpha_phi * pm) + now.k;
          worst_f = fmax(worst_f, fabs(dp_yield(&now, a)) / scale);
          /* strictly inside the peak cone, outside the residual one */
          between &= dp_yield(&peak, a) < -1e-9 * scale && dp_yield(&res, a) > 1e-9 * scale;
          if (st == dp_apex)
            worst_apex = fmax(worst_apex, fabs(pm - now.k / now.alpha_phi) / (now.k / now.alpha_phi) +
                                              tnorm_dev(a) / scale);
        }
      }
      check(states, "eps_p = 0.6, 0.75, 0.93: elastic, cone, cone, apex", 0, 0);
      check(worst_f <= 1e-12, "  |F(phi(eps_p), c(eps_p))| / stress scale after return",
            worst_f, 1e-12);
      check(worst_apex <= 1e-12, "  apex: p = k/alpha_phi of the interpolated cone, s = 0",
            worst_apex, 1e-12);
      check(between, "  returned stress between the peak and the residual cone", 0, 0);

      /* continuous at both ends of the range: the law, not a jump */
      double jump = 0;
      for (int end = 0; end < 2; end++)
        for (int k = 1; k < 4; k++) {
          double a[6], b[6], da, db, e = end ? e1 * (1 - 1e-12) : e0 * (1 + 1e-12);
          memcpy(a, sig0, sizeof a);
          memcpy(b, sig0, sizeof b);
          m->update(&par, a, paths[k], &e, &da);
          dp_update(end ? &res : &peak, b, paths[k], &db);
          for (int q = 0; q < 6; q++) jump = fmax(jump, fabs(a[q] - b[q]) / (1.0 + fabs(b[q])));
        }
      check(jump <= 1e-9, "just inside start and end: = the peak and residual returns", jump, 1e-9);
    }

  printf("its state: one declared variable, checkpointed and output\n");
  const struct constitutive_model *dps = constitutive_model(constitutive_drucker_prager_softening);
  check(dps->nstate == 1 && !strcmp(dps->state[0].name, "softening_strain") &&
            dps->state[0].initial == 0.0 && dps->state[0].output,
        "softening_strain, initially 0, in snapshots", dps->nstate, 1);
  printf("stateless models ignore eps_p (bits)\n");
  const struct constitutive_input in = {.young = 5e6, .poisson = 0.3, .friction = 32,
                                        .dilation = 0, .cohesion = 10, .dp_match = 0};
  const int ids[2] = {constitutive_drucker_prager, constitutive_elastic};
  for (int n = 0; n < 2; n++) {
    const struct constitutive_model *s = constitutive_model(ids[n]);
    struct constitutive_params par;
    s->init(&par, &in);
    int same = 1;
    for (int k = 0; k < 4; k++) {
      double a[6], b[6], da = -1, db = -2;
      memcpy(a, sig0, sizeof a);
      memcpy(b, sig0, sizeof b);
      double ea = 0.0, eb = 7.5;
      const int sa = s->update(&par, a, paths[k], &ea, &da);
      const int sb = s->update(&par, b, paths[k], &eb, &db);
      same &= sa == sb && !memcmp(a, b, sizeof a) && da == db;
    }
    char what[96];
    snprintf(what, sizeof what, "%s: eps_p = 0 and 7.5 give the same bits", s->name);
    check(same, what, 0, 0);
  }

  printf("%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
