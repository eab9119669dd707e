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

/* A box thinner than 3 layers that lies on another box wall, its back
 * face on that box's soil face and within it (the S-point's film on the
 * base), is as impenetrable as a thick one: soil can reach it from its
 * soil face only, and without the projection soil that gets between the
 * film and the base is squeezed there until it blows up (the double-length
 * S-point at 1.25 mm, particle 2031 at 25.8 cm, docs/results.md). */
static int box_backed(const struct sph_config *c, const struct sph_wall walls[], int w) {
  const struct sph_wall *a = &walls[w];
  const double tol = 0.1 * c->spacing;
  for (int o = 0; o < c->nwalls; o++) {
    const struct sph_wall *b = &walls[o];
    if (o == w || !b->is_box || c->walls[o].shape != sph_shape_box) continue;
    if (a->normal[1] != 0.0 && a->normal[1] == b->normal[1]) { /* both face up or down */
      const double back = a->normal[1] > 0 ? a->box[2] : a->box[3];
      const double face = b->normal[1] > 0 ? b->box[3] : b->box[2];
      if (fabs(back - face) < tol && a->box[0] >= b->box[0] - tol && a->box[1] <= b->box[1] + tol)
        return 1;
    }
    if (a->normal[0] != 0.0 && a->normal[0] == b->normal[0]) { /* both face sideways */
      const double back = a->normal[0] > 0 ? a->box[0] : a->box[1];
      const double face = b->normal[0] > 0 ? b->box[1] : b->box[0];
      if (fabs(back - face) < tol && a->box[2] >= b->box[2] - tol && a->box[3] <= b->box[3] + tol)
        return 1;
    }
  }
  return 0;
}

int walls_init(const struct sph_config *c, struct sph_wall walls[SPH_MAX_WALLS]) {
  for (int w = 0; w < c->nwalls; w++) {
    const struct sph_wall_config *wc = &c->walls[w];
    struct sph_wall *rw = &walls[w];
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
    rw->omega = wc->angular_velocity;
    rw->pivot[0] = wc->pivot[0];
    rw->pivot[1] = wc->pivot[1];
    rw->t_stop = config_wall_stop_time(wc);
    wall_shape_of(wc->shape)->setup(c, wc, rw);
  }
  /* the impenetrable box (time/) is an axis-aligned box moved by disp: a
   * rotating box is held by the repulsion only, and backs no other */
  for (int w = 0; w < c->nwalls; w++)
    if (walls[w].omega != 0.0) walls[w].is_box = 0;
  for (int w = 0; w < c->nwalls; w++)
    if (c->walls[w].shape == sph_shape_box && !walls[w].is_box && walls[w].omega == 0.0 &&
        box_backed(c, walls, w))
      walls[w].is_box = 2; /* impenetrable: thin, on another box */
  return c->nwalls;
}

