/* No slip (Adami et al. 2012): the ghost velocity 2 v_wall - v~ makes the
 * soil's velocity vanish, relative to the wall, on the wall; the stress is
 * the extrapolated one. The soil then shears next to the wall, and its
 * friction there is the soil's own (the tilting table, docs/results.md). */
#include "sandsph/walls/conditions.h"

static void noslip_apply(const struct sph_wall *w, const struct wall_condition_in *in, double sig[4],
                         double vw[2]) {
  (void)w;
  (void)sig;
  wall_velocity_noslip(in->v, in->vs, vw);
}

const struct wall_condition wall_condition_noslip = {.id = sph_slip_noslip,
                                                     .apply = noslip_apply};
