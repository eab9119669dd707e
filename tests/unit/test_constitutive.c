/* Unit test of the constitutive interface (include/sandsph/constitutive/model.h): the
 * registry, and the linear elastic model against Hooke's law in Lame form
 * on hand-computed strain paths; the Drucker-Prager entry against
 * dp_update directly (the interface must not change a bit). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/constitutive/drucker_prager.h"
#include "sandsph/constitutive/model.h"

static int failures = 0;

static void check(int ok, const char *what, double value, double tol) {
  printf("  [%s] %-58s %.3e (tol %.1e)\n", ok ? "ok" : "FAIL", what, value, tol);
  if (!ok) failures++;
}

int main(void) {
  const struct constitutive_input in = {.young = 5e6, .poisson = 0.3, .friction = 32,
                                        .dilation = 0, .cohesion = 10,
                                        .dp_match = sph_dp_plane_strain};
  const double E = in.young, nu = in.poisson;
  const double lam = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));

  printf("registry\n");
  check(constitutive_model(constitutive_elastic) == &constitutive_model_elastic,
        "constitutive_model(elastic) is the elastic entry", 0, 0);
  check(constitutive_model(constitutive_drucker_prager) == &constitutive_model_drucker_prager,
        "constitutive_model(drucker_prager) is the DP entry", 0, 0);
  check(constitutive_model(constitutive_nmodels) == NULL, "an unknown id gives NULL", 0, 0);
  int named = 0;
  for (const struct sph_named *n = constitutive_model_names; n->name; n++)
    named += !strcmp(n->name, constitutive_model(n->value)->name);
  check(named == constitutive_nmodels, "every name maps to its model", named, constitutive_nmodels);

  printf("elastic: Hooke's law sigma = lambda tr(eps) I + 2 mu eps\n");
  const struct constitutive_model *m = constitutive_model(constitutive_elastic);
  struct constitutive_params par;
  m->init(&par, &in);
  struct constitutive_moduli el;
  m->moduli(&par, &el);
  const double K = el.K, G = el.G;
  check(el.young == E && el.poisson == nu, "E and nu as given", 0, 0);
  check(fabs(K - E / (3 * (1 - 2 * nu))) / K < 1e-15, "K = E/(3(1-2nu))",
        fabs(K - E / (3 * (1 - 2 * nu))) / K, 1e-15);
  check(fabs(G - mu) / G < 1e-15, "G = E/(2(1+nu))", fabs(G - mu) / G, 1e-15);
  /* a general increment from a prestressed state, and the same large
   * compression that would yield Drucker-Prager: elastic never yields */
  const double sig0[6] = {-2000, -5000, -2100, 300, 0, 0};
  /* small (elastic for DP), compression and shear (cone), tension (apex) */
  const double paths[4][6] = {{1e-6, -3e-6, 0, 2e-6, 0, 0},
                              {-1e-2, 0, 0, 0, 0, 0},
                              {0, 0, 0, 5e-2, 0, 0},
                              {1e-2, 1e-2, 0, 0, 0, 0}};
  for (int k = 0; k < 4; k++) {
    double sig[6], want[6], dep = -1;
    memcpy(sig, sig0, sizeof sig);
    const double *de = paths[k];
    const double tr = de[0] + de[1] + de[2];
    for (int q = 0; q < 6; q++) want[q] = sig0[q] + 2 * mu * de[q] + (q < 3 ? lam * tr : 0.0);
    int st = m->update(&par, sig, de, NULL, &dep); /* no state */
    double err = 0;
    for (int q = 0; q < 6; q++) err = fmax(err, fabs(sig[q] - want[q]) / (fabs(want[q]) + 1.0));
    char what[96];
    snprintf(what, sizeof what, "path %d: stress = Hooke (rel.)", k);
    check(err < 1e-12, what, err, 1e-12);
    snprintf(what, sizeof what, "path %d: elastic state, no plastic strain", k);
    check(st == constitutive_elastic_state && dep == 0.0, what, dep, 0);
  }

  printf("drucker_prager entry = dp_update, bit for bit\n");
  const struct constitutive_model *dp = constitutive_model(constitutive_drucker_prager);
  struct constitutive_params dpar;
  dp->init(&dpar, &in);
  struct dp_params direct;
  dp_params_from_mohr_coulomb(&direct, in.young, in.poisson, in.friction, in.dilation,
                              in.cohesion, in.dp_match);
  int same = 1, seen[3] = {0, 0, 0};
  for (int k = 0; k < 4; k++) {
    double a[6], b[6], da = 0, db = 0;
    memcpy(a, sig0, sizeof a);
    memcpy(b, sig0, sizeof b);
    int sa = dp->update(&dpar, a, paths[k], NULL, &da), sb = dp_update(&direct, b, paths[k], &db);
    same &= sa == sb && !memcmp(a, b, sizeof a) && da == db;
    if (sa >= 0 && sa < 3) seen[sa] = 1;
  }
  check(same, "4 paths identical", 0, 0);
  check(seen[dp_elastic] && seen[dp_cone] && seen[dp_apex],
        "the paths reach the elastic, cone and apex returns", 0, 0);
  dp->moduli(&dpar, &el);
  check(el.K == direct.K && el.G == direct.G && el.young == in.young && el.poisson == in.poisson,
        "moduli identical", 0, 0);

  printf("%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
