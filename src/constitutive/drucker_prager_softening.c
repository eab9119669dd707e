/* Drucker-Prager with linear strain softening of friction and cohesion:
 * the strain-softening sand of most wedge codes in Buiter et al. (2016,
 * J. Struct. Geol. 92; e.g. quartz sand phi 36 -> 31 deg over a strain of
 * 0.5 -> 1.0, c not softened).
 *
 * Law, with e = the model's own state variable softening_strain (the sum
 * of ||deps^p||, tensor norm, over the explicit steps: the same sum as the
 * accumulated plastic strain eps_p every particle carries, kept by the
 * model itself, checkpointed and written to snapshots under its name) and
 * t = (e - e0) / (e1 - e0) clipped to [0, 1]:
 *   phi(e) = phi0 + t (phi1 - phi0),   c(e) = c0 + t (c1 - c0),
 * e0, e1 = softening_start, softening_end; phi0, c0 = friction, cohesion
 * (peak); phi1, c1 = friction_residual, cohesion_residual.
 * Dilation: psi(e) = min(psi, phi(e)): kept as given (the usual psi = 0
 * unchanged) but never above the current friction, because a dilatancy
 * slope above the friction slope is not admissible and the
 * plane_strain_flow fit assumes psi <= phi; the config only checks
 * psi <= phi0.
 *
 * Return: the perfectly plastic closed-form return of drucker_prager.c
 * (dp_update) with the cone that the material's dp_match fit gives for
 * phi(e), psi(e), c(e) (dp_params_from_mohr_coulomb). e is the value before
 * the increment (explicit in the state: the strength of a step is that of
 * the strain reached at its start; no iteration on e + deps_p, whose change
 * in one step is ~1e-5). Below e0 the stored peak cone and beyond e1 the
 * stored residual cone are used, so there the result is drucker_prager's
 * with those values, bit for bit; in between the cone is re-fitted per
 * particle per update (one dp_params_from_mohr_coulomb: ~4 transcendental
 * calls and 3 square roots, some 50-100 ns, about the cost of the return
 * itself), only for the particles inside the softening range.
 *
 * No update8: the cone differs per lane, so the integrator runs the scalar
 * update lane by lane for this model. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include "sandsph/constitutive/drucker_prager.h"
#include "sandsph/constitutive/model.h"

/* Its own keys, required with `model = drucker_prager_softening`, stored in
 * constitutive_input.par in this order (no defaults: the strength it
 * softens to and the strain range are the scene's to state). */
enum { K_FRICTION_RESIDUAL, K_COHESION_RESIDUAL, K_START, K_END, K_COUNT };
#define PAR(k) ((k) * sizeof(double))
static const struct config_key dps_keys[K_COUNT] = {
    {.name = "friction_residual", .type = config_type_double, .unit = "deg",
     .bounds = config_has_min | config_has_max, .min = 0, .max = 89,
     .offset = PAR(K_FRICTION_RESIDUAL),
     .doc = "drucker_prager_softening: friction angle once eps_p >= softening_end, <= "
            "friction (Buiter et al. 2016 sand: 36 -> 31)"},
    {.name = "cohesion_residual", .type = config_type_double, .unit = "Pa",
     .bounds = config_has_min, .min = 0, .offset = PAR(K_COHESION_RESIDUAL),
     .doc = "drucker_prager_softening: cohesion once eps_p >= softening_end, <= cohesion"},
    {.name = "softening_start", .type = config_type_double, .unit = "",
     .bounds = config_has_min, .min = 0, .offset = PAR(K_START),
     .doc = "drucker_prager_softening: accumulated plastic strain eps_p (sum of ||deps^p||, "
            "tensor norm) where softening starts; peak strength below"},
    {.name = "softening_end", .type = config_type_double, .unit = "",
     .bounds = config_has_min | config_min_open, .min = 0, .offset = PAR(K_END),
     .doc = "drucker_prager_softening: plastic strain where the residual strength is "
            "reached, > softening_start"},
};

static const char *dps_check(const struct constitutive_input *in, char *msg, size_t n) {
  const double *v = in->par;
  if (v[K_FRICTION_RESIDUAL] > in->friction) {
    snprintf(msg, n, "must not exceed friction (%g deg, the peak), got %g", in->friction,
             v[K_FRICTION_RESIDUAL]);
    return "friction_residual";
  }
  if (v[K_COHESION_RESIDUAL] > in->cohesion) {
    snprintf(msg, n, "must not exceed cohesion (%g Pa, the peak), got %g", in->cohesion,
             v[K_COHESION_RESIDUAL]);
    return "cohesion_residual";
  }
  if (!(v[K_START] < v[K_END])) {
    snprintf(msg, n, "must be greater than softening_start (%g), got %g", v[K_START], v[K_END]);
    return "softening_end";
  }
  return NULL;
}

/* The layout of constitutive_params.v */
struct dps_params {
  struct dp_params peak, residual; /* the fits at e <= e0 and e >= e1 */
  double young, poisson;
  double phi0, phi1, psi, c0, c1; /* deg, deg, deg, Pa, Pa */
  double e0, e1;
  double match; /* enum sph_dp_match */
};

_Static_assert(sizeof(struct dps_params) <= sizeof(struct constitutive_params),
               "dps_params must fit struct constitutive_params");

/* The cone for friction phi and cohesion c (psi capped at phi). */
static void dps_fit(struct dp_params *out, const struct dps_params *q, double phi, double c) {
  dp_params_from_mohr_coulomb(out, q->young, q->poisson, phi, fmin(q->psi, phi), c,
                              (int)q->match);
}

static void dps_init(struct constitutive_params *par, const struct constitutive_input *in) {
  struct dps_params *q = (struct dps_params *)par->v;
  q->young = in->young;
  q->poisson = in->poisson;
  q->phi0 = in->friction;
  q->phi1 = in->par[K_FRICTION_RESIDUAL];
  q->psi = in->dilation;
  q->c0 = in->cohesion;
  q->c1 = in->par[K_COHESION_RESIDUAL];
  q->e0 = in->par[K_START];
  q->e1 = in->par[K_END];
  q->match = in->dp_match;
  dps_fit(&q->peak, q, q->phi0, q->c0);
  dps_fit(&q->residual, q, q->phi1, q->c1);
}

static void dps_moduli(const struct constitutive_params *par, struct constitutive_moduli *el) {
  const struct dps_params *q = (const struct dps_params *)par->v;
  *el = (struct constitutive_moduli){.K = q->peak.K, .G = q->peak.G, .young = q->young,
                                     .poisson = q->poisson};
}

/* Its state: one variable, the plastic strain that drives the softening. */
enum { S_SOFTENING_STRAIN, S_COUNT };
static const struct sph_state_var dps_state[S_COUNT] = {
    {.name = "softening_strain", .unit = "1", .initial = 0.0, .output = 1,
     .doc = "drucker_prager_softening: plastic strain sum ||deps^p|| driving the softening"},
};

static int dps_return(const struct dps_params *q, double e, double sig[6], const double deps[6],
                      double *deps_p_norm) {
  if (e <= q->e0) return dp_update(&q->peak, sig, deps, deps_p_norm);
  if (e >= q->e1) return dp_update(&q->residual, sig, deps, deps_p_norm);
  const double t = (e - q->e0) / (q->e1 - q->e0);
  struct dp_params now;
  dps_fit(&now, q, q->phi0 + t * (q->phi1 - q->phi0), q->c0 + t * (q->c1 - q->c0));
  return dp_update(&now, sig, deps, deps_p_norm);
}

static int dps_update(const struct constitutive_params *par, double sig[6], const double deps[6],
                      double *state, double *deps_p_norm) {
  const int st = dps_return((const struct dps_params *)par->v, state[S_SOFTENING_STRAIN], sig,
                            deps, deps_p_norm);
  state[S_SOFTENING_STRAIN] += *deps_p_norm;
  return st;
}

const struct constitutive_model constitutive_model_drucker_prager_softening = {
    .name = "drucker_prager_softening", .keys = dps_keys, .nkeys = K_COUNT,
    .check = dps_check, .init = dps_init, .moduli = dps_moduli, .state = dps_state,
    .nstate = S_COUNT, .update = dps_update};
