/* Time integrators: an ops table per scheme, chosen by [time] integrator.
 * Adding one: src/time/<name>.c defining
 *     const struct sph_integrator sph_integrator_<name>
 * and X(<name>) in SPH_INTEGRATORS. */
#ifndef SANDSPH_TIME_INTEGRATOR_H
#define SANDSPH_TIME_INTEGRATOR_H

#include <stddef.h>

#include "sandsph/state/sim.h"

#define SPH_INTEGRATORS(X) X(symplectic_euler)

/* What an integrator reads and advances: the particles, their materials
 * (p->material indexes mat), the walls (the impenetrable boxes), the step
 * and the density bounds, and where it counts the box contacts. */
struct sph_advance_in {
  struct sph_particles *p;
  const struct sph_material *mat;
  struct sph_wall_set walls;
  double dt;
  double density_min, density_max; /* [sph]: rho stays in [min, max] rho0 */
  long *wall_contacts;             /* += soil particles put back on a box face (atomic) */
};

struct sph_integrator {
  const char *name;
  /* Advances the soil of [begin, end) by in->dt from the rates of the
   * step (positions, velocities, density, stress through the material's
   * constitutive model). Per-particle work only: threads run it on their blocks. */
  void (*advance)(const struct sph_advance_in *in, size_t begin, size_t end);
};

/* The integrator's input from the run's state, at its step. */
static inline struct sph_advance_in integrator_input(struct sph_sim *s) {
  return (struct sph_advance_in){.p = &s->p, .mat = s->mat, .walls = sim_walls(s), .dt = s->dt,
                                 .density_min = s->cfg.density_min,
                                 .density_max = s->cfg.density_max,
                                 .wall_contacts = &s->wall_contacts};
}

#define SPH_INTEGRATOR_DECLARE(name) extern const struct sph_integrator sph_integrator_##name;
SPH_INTEGRATORS(SPH_INTEGRATOR_DECLARE)
#undef SPH_INTEGRATOR_DECLARE

/* The integrator named by [time] integrator, or NULL after reporting the
 * input error as file:line. */
const struct sph_integrator *integrator_select(const struct sph_config *cfg);

/* dt from the P-wave CFL condition and the acceleration limit ([time]
 * cfl, smoothing length h, largest P-wave speed c_max, the last step's
 * largest soil speed v_max and acceleration a_max), or [time] dt. */
double timestep_compute(const struct sph_config *cfg, double h, double c_max, double v_max,
                        double a_max);

#endif
