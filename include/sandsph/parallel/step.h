/* One explicit step of the current stage: halo, wall extrapolation, rates
 * and the integrator's update as OpenMP tasks with dependencies over
 * blocks of cells, then the blow-up check, the one Allreduce of the step
 * and the neighbour rebuild.
 * The stage around it owns the clock (control/stage.c, stage_step): it
 * sets s->dt and says the time t_new at the end of the step, to which the
 * blocks move the wall particles; the step advances the particles only
 * (not s->time, gravity or the walls' poses). */
#ifndef SANDSPH_PARALLEL_STEP_H
#define SANDSPH_PARALLEL_STEP_H

#include "sandsph/state/sim.h"

void step_advance(struct sph_sim *s, double t_new);
/* Whether a stage should run inside one parallel region whose main thread
 * calls step_advance (the task graph with more than one thread): see
 * control/stage.c. */
int step_uses_team(const struct sph_sim *s);
/* Allocates the task bookkeeping (after the grid is set). */
void step_init(struct sph_sim *s);
void step_free(struct sph_sim *s);
/* Zeroes the per-thread phase times and the trace (the push stage's start). */
void step_reset_timers(struct sph_sim *s);

#endif
