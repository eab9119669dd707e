/* One step of the current stage with the stage's clock around it: the
 * particles (step_advance, which takes the time step), then the stage's time (push
 * time runs in the push stage only; the geostatic stages relax at the
 * push's t = 0 under walls at rest), gravity on a tilt ramp and the walls'
 * poses at the new time. The stage loop (control/stage.c) calls it; it
 * lives in parallel/ so that the SMPI build, which has no io or control,
 * times the same step (benchmarks/scaling_sim/step_bench.c). Collective. */
#ifndef SANDSPH_PARALLEL_STAGE_STEP_H
#define SANDSPH_PARALLEL_STAGE_STEP_H

#include "sandsph/state/sim.h"

void stage_step(struct sph_sim *s);

#endif
