/* One explicit step of the current stage: halo, wall extrapolation, rates
 * and the integrator's update as OpenMP tasks with dependencies over
 * blocks of cells, then the blow-up check, the one Allreduce of the step
 * and the neighbour rebuild.
 * The stage around it owns the clock (parallel/stage_step.c): it says
 * whether its time runs; the step takes dt from the reduced maxima and
 * moves the wall particles to the end time; it advances the particles
 * only (not s->time, gravity or the walls' poses). */
#ifndef SANDSPH_PARALLEL_STEP_H
#define SANDSPH_PARALLEL_STEP_H

#include "sandsph/state/sim.h"

/* Returns the time at the end of the step; time_runs: the stage's time
 * advances with the step (the push) or stays (the geostatic stages). It
 * sets s->dt from the maxima of the step before, once they are reduced. */
double step_advance(struct sph_sim *s, int time_runs);
/* Completes the reduction of the last step if it is still in flight
 * (tasks.overlap: it then completes during the next step) and does what
 * it decides: a stop on a failure, the rebuild. Whoever reads the step's
 * global results (v_max, a_max, the control flags of that step), writes
 * output or a checkpoint, or changes the particles between steps calls it
 * first. Collective; nothing when none is in flight. */
void step_settle(struct sph_sim *s);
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
