/* Gray-Monaghan artificial stress R (tension instability): per particle
 * from its principal stresses (the D = 2 material-point operation,
 * sph/material_point_dim.h); the pair term is in rates.c. */
#include <math.h>

#include "sandsph/core/omp_loop.h"
#include "sandsph/sph/material_point.h"
#include "sandsph/sph/rates.h"

/* Gray-Monaghan R from the stress of the particles [begin, end): for a
 * block right after its wall stresses are extrapolated, for the ghosts
 * once the wall halo is in. */
void artificial_stress_compute(const struct sph_rates_in *in, size_t begin, size_t end) {
  struct sph_particles *p = in->p;
  const double eps = in->cfg->as_epsilon;
  if (!in->cfg->artificial_stress) return;
  SPH_PARALLEL_FOR("omp parallel for schedule(static)",
  for (size_t i = begin; i < end; i++) {
    const double sig[6] = {p->sig[0][i], p->sig[1][i], p->sig[2][i],
                           p->sig[3][i], p->sig[4][i], p->sig[5][i]};
    double R[6];
    mp_artificial_stress_2d(sig, p->rho[i], eps, R);
    p->as[0][i] = R[S_XX];
    p->as[1][i] = R[S_YY];
    p->as[2][i] = R[S_XY];
  });
}
