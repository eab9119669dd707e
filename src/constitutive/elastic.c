/* Linear isotropic elasticity: sigma += K tr(deps) I + 2G dev(deps). No
 * yield: for elastic-layer tests, and as the operator of the implicit
 * geostatic method it is the exact model. */
#include "sandsph/constitutive/model.h"

enum { P_K, P_G };

static void elastic_init(struct constitutive_params *par, const struct constitutive_input *in) {
  par->v[P_K] = in->young / (3.0 * (1.0 - 2.0 * in->poisson));
  par->v[P_G] = in->young / (2.0 * (1.0 + in->poisson));
}

static void elastic_moduli(const struct constitutive_params *par, double *K, double *G) {
  *K = par->v[P_K];
  *G = par->v[P_G];
}

static int elastic_update(const struct constitutive_params *par, double sig[6],
                          const double deps[6], double eps_p, double *deps_p_norm) {
  (void)eps_p;
  const double K = par->v[P_K], G = par->v[P_G];
  const double ev = deps[0] + deps[1] + deps[2];
  for (int q = 0; q < 3; q++) sig[q] += K * ev + 2.0 * G * (deps[q] - ev / 3.0);
  for (int q = 3; q < 6; q++) sig[q] += 2.0 * G * deps[q];
  *deps_p_norm = 0.0;
  return constitutive_elastic_state;
}

const struct constitutive_model constitutive_model_elastic = {
    .name = "elastic", .init = elastic_init, .moduli = elastic_moduli,
    .update = elastic_update};
