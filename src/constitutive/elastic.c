/* Linear isotropic elasticity: sigma += K tr(deps) I + 2G dev(deps). No
 * yield: for elastic-layer tests, and as the operator of the implicit
 * geostatic method it is the exact model. */
#include "sandsph/constitutive/model.h"

/* The layout of constitutive_params.v: the moduli, nothing else. */
_Static_assert(sizeof(struct constitutive_moduli) <= sizeof(struct constitutive_params),
               "the moduli must fit struct constitutive_params");

static void elastic_init(struct constitutive_params *par, const struct constitutive_input *in) {
  *(struct constitutive_moduli *)par->v = constitutive_isotropic(in->young, in->poisson);
}

static void elastic_moduli(const struct constitutive_params *par, struct constitutive_moduli *el) {
  *el = *(const struct constitutive_moduli *)par->v;
}

static int elastic_update(const struct constitutive_params *par, double sig[6],
                          const double deps[6], double *state, double *deps_p_norm) {
  (void)state;
  const struct constitutive_moduli *el = (const struct constitutive_moduli *)par->v;
  const double K = el->K, G = el->G;
  const double ev = deps[0] + deps[1] + deps[2];
  for (int q = 0; q < 3; q++) sig[q] += K * ev + 2.0 * G * (deps[q] - ev / 3.0);
  for (int q = 3; q < 6; q++) sig[q] += 2.0 * G * deps[q];
  *deps_p_norm = 0.0;
  return constitutive_elastic_state;
}

const struct constitutive_model constitutive_model_elastic = {
    .name = "elastic", .init = elastic_init, .moduli = elastic_moduli,
    .update = elastic_update};
