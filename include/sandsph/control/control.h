/* Control of a run between steps: signals (SIGTERM, SIGINT, SIGUSR1), the
 * wall-clock limits, and the checkpoint cadence, agreed by all ranks. */
#ifndef SANDSPH_CONTROL_CONTROL_H
#define SANDSPH_CONTROL_CONTROL_H

#include "sandsph/io/output.h"
#include "sandsph/state/sim.h"

/* SIGTERM, SIGINT, SIGHUP, SIGUSR1, SIGUSR2: checkpoint at the next step
 * and stop (exit 0). Installed first thing in main, before MPI starts, so
 * no early signal kills a rank. */
void control_install_signal_handlers(void);
/* Lets the step reduce this rank's control flags with its maxima. */
void control_attach(struct sph_sim *s);
/* After every step of either stage: stop requests and checkpoints (by
 * steps, push time and wall clock). */
void control_after_step(struct sph_sim *s, struct sph_output *out);
/* An output cadence (snapshots by shortening or time, checkpoints by push
 * time): next <- the first point of the cadence beyond x + slack, by the
 * same additions as always (so output steps do not change); an interval
 * too small to advance next in double precision stops after 1000
 * additions with next just beyond x: at most one output per step, never a
 * hang. */
void control_cadence_advance(double *next, double x, double slack, double interval);

#endif
