/* Runtime wall data from the config: target velocities, the condition, the normal
 * into the soil and the impenetrable boxes, by the wall's shape
 * (walls/shapes.h). */
#include <math.h>
#include <string.h>

#include "sandsph/walls/conditions.h"
#include "sandsph/walls/shapes.h"
#include "sandsph/walls/walls.h"

/* The slip speed a Coulomb wall calls sliding: 1 % of the scene's
 * velocity scale, the fastest wall, or where none moves the speed
 * sqrt(g dx) of a particle that falls one spacing. */
static double coulomb_slip_velocity(const struct sph_config *c) {
  double v = 0.0;
  for (int w = 0; w < c->nwalls; w++)
    v = fmax(v, hypot(c->walls[w].velocity[0], c->walls[w].velocity[1]));
  if (v <= 0.0) v = sqrt(c->gravity * c->spacing);
  return 0.01 * v;
}

void walls_init(struct sph_sim *s) {
  const struct sph_config *c = &s->cfg;
  s->nwalls = c->nwalls;
  for (int w = 0; w < c->nwalls; w++) {
    const struct sph_wall_config *wc = &c->walls[w];
    struct sph_wall *rw = &s->walls[w];
    memset(rw, 0, sizeof *rw);
    rw->velocity[0] = wc->velocity[0];
    rw->velocity[1] = wc->velocity[1];
    rw->ramp_time = wc->ramp_time;
    rw->slip = wc->slip;
    rw->condition = wall_condition_of(wc->slip);
    if (wc->slip == sph_slip_coulomb) {
      rw->friction_mu = tan(wc->friction_angle * (M_PI / 180.0));
      rw->friction_cohesion = wc->friction_cohesion;
      rw->friction_vslip = coulomb_slip_velocity(c);
    }
    rw->mobile = wc->mobile; /* derived once, by the config */
    wall_shape_of(wc->shape)->setup(c, wc, rw);
  }
}

