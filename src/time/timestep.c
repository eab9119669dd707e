/* Time step from the P-wave CFL condition and the acceleration limit
 * (docs/theory.md): dt = C h / (c_p + |v|max), dt <= 0.25 sqrt(h / |a|max);
 * or fixed. Both maxima are global (MPI_MAX is exact), so every rank and
 * decomposition takes the same step. */
#include <math.h>

#include "sandsph/time/integrator.h"

double timestep_compute(const struct sph_config *cfg, double h, double c_max, double v_max,
                        double a_max) {
  if (cfg->dt_fixed > 0.0) return cfg->dt_fixed;
  double dt = cfg->cfl * h / (c_max + v_max);
  if (a_max > 0.0) {
    double da = 0.25 * sqrt(h / a_max);
    if (da < dt) dt = da;
  }
  return dt;
}
