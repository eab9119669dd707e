/* The stage's clock around the step (parallel/stage_step.h). */
#include "sandsph/parallel/stage_step.h"

#include "sandsph/parallel/step.h"
#include "sandsph/walls/walls.h"

void stage_step(struct sph_sim *s) {
  const double t_new = step_advance(s, s->stage == sph_stage_push);
  s->time = t_new;
  if (s->cfg.gravity_tilt_rate != 0.0) sim_set_gravity(s, s->time);
  /* the wall particles moved in the step */
  walls_update(sim_walls(s), sim_wall_time(s, s->time), &s->shortening);
}
