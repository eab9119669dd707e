/* Gray-Monaghan artificial stress R (tension instability): per particle
 * from its principal stresses; the pair term is in rates.c. */
#include <math.h>

#include "sandsph/core/omp_loop.h"
#include "sandsph/sph/rates.h"

/* Gray-Monaghan R from the stress of the particles [begin, end): for a
 * block right after its wall stresses are extrapolated, for the ghosts
 * once the wall halo is in. */
void artificial_stress_compute(struct sph_sim *s, size_t begin, size_t end) {
  struct sph_particles *p = &s->p;
  const double eps = s->cfg.as_epsilon;
  if (!s->cfg.artificial_stress) return;
  SPH_PARALLEL_FOR("omp parallel for schedule(static)",
  for (size_t i = begin; i < end; i++) {
    double sxx = p->sig[S_XX][i], syy = p->sig[S_YY][i], sxy = p->sig[S_XY][i];
    double c = 0.5 * (sxx + syy), d = 0.5 * (sxx - syy);
    double r = sqrt(d * d + sxy * sxy);
    double s1 = c + r, s2 = c - r;
    double th = 0.5 * atan2(2.0 * sxy, sxx - syy);
    double ct = cos(th), st = sin(th);
    double ir2 = 1.0 / (p->rho[i] * p->rho[i]);
    double R1 = s1 > 0 ? -eps * s1 * ir2 : 0.0, R2 = s2 > 0 ? -eps * s2 * ir2 : 0.0;
    p->as[0][i] = ct * ct * R1 + st * st * R2;
    p->as[1][i] = st * st * R1 + ct * ct * R2;
    p->as[2][i] = ct * st * (R1 - R2);
  });
}
