/* The one stage loop of a run. Every stage (the damped geostatic
 * relaxation, the settle after k0 / implicit, the push, and whatever comes
 * next) is this loop with its own hooks; what must hold in every stage
 * lives here once: the explicit step, the blow-up checks, the stop on a
 * signal or the wall-time limit, the checkpoint cadence and the progress
 * line. */
#ifndef SANDSPH_CONTROL_STAGE_H
#define SANDSPH_CONTROL_STAGE_H

#include "sandsph/io/output.h"
#include "sandsph/state/sim.h"

struct stage_ops {
  const char *name; /* in progress lines: "geostatic", "settle", "push" */
  void *ctx;        /* the stage's own state, passed to every hook */
  /* 1 when the stage is over; asked before every step (also the first, so
   * a resumed stage that is already over takes no step). */
  int (*done)(struct sph_sim *s, void *ctx);
  /* After each step and its blow-up checks, before the control (signals,
   * checkpoints): the stage's own output and convergence test. NULL: none. */
  void (*after_step)(struct sph_sim *s, struct sph_output *out, void *ctx);
  /* Fraction done in [0, 1] for the progress line (negative: unknown).
   * NULL: unknown. */
  double (*fraction)(const struct sph_sim *s, void *ctx);
  /* 1: a step's reduction may complete during the next step ([parallel]
   * overlap_reduction); the hooks then call step_settle before they read
   * that step's global results or write. */
  int overlap_reduction;
};

/* Steps until st->done, or until a signal or [run] max_wall_time stops
 * the run (its checkpoint written by control_after_step). Returns 0 when
 * the stage is over, -1 when stopped. A blow-up ends the run on every
 * rank (sph_fail_all) with the step, the particle and the reason.
 * Collective. */
int stage_run(struct sph_sim *s, struct sph_output *out, const struct stage_ops *st);

#endif
