/* Time integrators: an ops table per scheme, chosen by [time] integrator.
 * Adding one: src/time/<name>.c defining
 *     const struct sph_integrator sph_integrator_<name>
 * and X(<name>) in SPH_INTEGRATORS. */
#ifndef SANDSPH_TIME_INTEGRATOR_H
#define SANDSPH_TIME_INTEGRATOR_H

#include <stddef.h>

#include "sandsph/state/sim.h"

#define SPH_INTEGRATORS(X) X(symplectic_euler)

struct sph_integrator {
  const char *name;
  /* Advances the soil of [begin, end) by s->dt from the rates of the step
   * (positions, velocities, density, stress through the material's
   * constitutive model). Per-particle work only: threads run it on their blocks. */
  void (*advance)(struct sph_sim *s, size_t begin, size_t end);
};

#define SPH_INTEGRATOR_DECLARE(name) extern const struct sph_integrator sph_integrator_##name;
SPH_INTEGRATORS(SPH_INTEGRATOR_DECLARE)
#undef SPH_INTEGRATOR_DECLARE

/* The integrator named by [time] integrator, or NULL after reporting the
 * input error as file:line. */
const struct sph_integrator *integrator_select(const struct sph_config *cfg);

/* dt from the P-wave CFL condition and the acceleration limit, or fixed. */
double timestep_compute(const struct sph_sim *s);

#endif
