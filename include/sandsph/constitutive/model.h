/* The constitutive model interface: what the rest of the code asks of a
 * material (CB-Geo's material interface, PETSc's ops table). A model is
 * one file, src/constitutive/<name>.c, that defines
 *     const struct constitutive_model constitutive_model_<name>
 * and one line X(<name>) in CONSTITUTIVE_MODELS below; [material.NAME]
 * model = <name> then selects it. The explicit step, the K0 and implicit
 * geostatic methods and the time step all go through this table.
 *
 * Conventions: Voigt order xx yy zz xy yz xz, tension positive, tensor
 * (not engineering) shear components. */
#ifndef SANDSPH_CONSTITUTIVE_MODEL_H
#define SANDSPH_CONSTITUTIVE_MODEL_H

#include <stddef.h>

#include "sandsph/core/keys.h"
#include "sandsph/core/named.h"
#include "sandsph/core/particles.h"
#include "sandsph/core/simd.h"

/* The registry, in the order of enum constitutive_model_id. */
#define CONSTITUTIVE_MODELS(X) X(drucker_prager) X(elastic) X(drucker_prager_softening)

enum constitutive_model_id {
#define CONSTITUTIVE_ENUM(name) constitutive_##name,
  CONSTITUTIVE_MODELS(CONSTITUTIVE_ENUM)
#undef CONSTITUTIVE_ENUM
  constitutive_nmodels
};

/* Doubles of a model's own [material] keys. */
#define CONSTITUTIVE_KEYS_MAX 8

/* The material keys of [material.NAME] a model may read. */
struct constitutive_input {
  double young, poisson;      /* Pa, - */
  double friction, dilation;  /* deg */
  double cohesion;            /* Pa */
  int dp_match;               /* enum dp_match */
  /* the values of the model's own keys (struct constitutive_model keys),
   * in the layout its keys' offsets give */
  double par[CONSTITUTIVE_KEYS_MAX];
};

/* Parameters of one material, in the model's own layout. */
#define CONSTITUTIVE_PARAMS_MAX 24
struct constitutive_params {
  double v[CONSTITUTIVE_PARAMS_MAX];
};

/* The elastic constants of a model's elastic part, every one a caller
 * needs, so that none is derived from another past the model (each
 * conversion rounds on its own): K0 = nu/(1-nu), the implicit operator's
 * lambda, the P-wave speed. */
struct constitutive_moduli {
  double K, G;           /* bulk and shear modulus, Pa */
  double young, poisson; /* E, Pa, and nu: the material's given values */
};

/* Isotropic elasticity from E and nu (every model with isotropic
 * elasticity takes its K and G from here). */
static inline struct constitutive_moduli constitutive_isotropic(double young, double poisson) {
  return (struct constitutive_moduli){.K = young / (3.0 * (1.0 - 2.0 * poisson)),
                                      .G = young / (2.0 * (1.0 + poisson)),
                                      .young = young, .poisson = poisson};
}

/* Results of update. */
enum constitutive_state { constitutive_elastic_state = 0, constitutive_plastic_cone = 1,
                          constitutive_plastic_apex = 2 };

struct constitutive_model {
  const char *name;
  /* The model's own [material.NAME] keys (none: NULL, 0), each a double at
   * `offset` bytes into constitutive_input.par; the schema adds them
   * (config/schema.c), required when `model = <name>`, refused otherwise. */
  const struct config_key *keys;
  int nkeys;
  /* Checks the values of its keys with the common ones (NULL: none): NULL
   * if fine, else the key at fault, with the reason in msg. */
  const char *(*check)(const struct constitutive_input *in, char *msg, size_t n);
  /* Fills par from the keys; the keys were range-checked by the config. */
  void (*init)(struct constitutive_params *par, const struct constitutive_input *in);
  /* The moduli of the elastic part (time step, viscosity, K0, the implicit
   * geostatic operator, the wall-speed check). */
  void (*moduli)(const struct constitutive_params *par, struct constitutive_moduli *el);
  /* Its per-particle state variables (none: NULL, 0): each an array of
   * every particle (core/particles.h struct sph_state_var: name, unit,
   * initial value, whether a snapshot holds it; always checkpointed).
   * The run gives each model of its materials its own slots
   * (scene/setup.c); update reads and advances them. */
  const struct sph_state_var *state;
  int nstate;
  /* One strain increment deps (= dt d): sig (in/out) <- return(sig +
   * C:deps); *deps_p_norm = ||deps^p|| (tensor norm). state (in/out): the
   * particle's values of the model's variables (nstate of them, in the
   * order of `state`) before the increment, advanced by it; models
   * without state ignore it. A geostatic projection (no strain) passes a
   * copy it drops. Returns an enum constitutive_state.
   * Pure: it runs in parallel on many particles. */
  int (*update)(const struct constitutive_params *par, double sig[6], const double deps[6],
                double *state, double *deps_p_norm);
  /* Optional, per lane variant (enum sph_lanes_isa, core/simd.h; a NULL
   * entry: the integrator's variant runs update lane by lane): update of
   * 8 particles at once, component q of particle l in sig[q][l],
   * deps[q][l], eps_p[l], dep[l], for the lanes l set in `lanes` (others
   * untouched); with the operations of update per lane, so the same bits.
   * Only for a model without state variables (eps_p is the shared
   * accumulated plastic strain, not the model's state).
   * Entry v is compiled for variant v's instruction set and called only by
   * the integrator's variant v (time/advance_lanes.h); written once over
   * lanes (core/lanes.h) as constitutive/drucker_prager_lanes.h is. */
  void (*update8[SPH_LANES_NISA])(const struct constitutive_params *par, double sig[6][8],
                                  const double deps[6][8], const double eps_p[8], double dep[8],
                                  unsigned lanes);
};

#define CONSTITUTIVE_DECLARE(name) extern const struct constitutive_model constitutive_model_##name;
CONSTITUTIVE_MODELS(CONSTITUTIVE_DECLARE)
#undef CONSTITUTIVE_DECLARE

/* The model of an enum constitutive_model_id. */
const struct constitutive_model *constitutive_model(int id);
/* Names for the config schema (NULL-terminated). */
extern const struct sph_named constitutive_model_names[];

#endif
