/* Free slip: the normal part of the soil's velocity is mirrored, the
 * tangential part is the soil's, so the wall takes no shear rate. */
#include "sandsph/walls/conditions.h"

static void freeslip_apply(const struct sph_wall *w, const struct wall_condition_in *in, double sig[4],
                           double vw[2]) {
  (void)sig;
  wall_velocity_freeslip(w, in->v, in->vs, vw);
}

const struct wall_condition wall_condition_freeslip = {.id = sph_slip_freeslip,
                                                       .apply = freeslip_apply};
