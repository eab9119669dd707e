/* A run: set-up of the state from a config, the geostatic stage, and the
 * push stage with its stop criteria and output cadence. */
#ifndef SANDSPH_RUN_RUN_H
#define SANDSPH_RUN_RUN_H

#include "sandsph/io/output.h"
#include "sandsph/state/sim.h"

/* sandsph_register_plugins: first thing in any program that loads or
 * documents a config (scene/setup.h). */
#include "sandsph/scene/setup.h"

/* Builds the particles of the scene and the decomposition. Input errors
 * are reported as file:line and make it return non-zero on every rank. */
int simulation_init(struct sph_sim *s, const struct sph_config *cfg, MPI_Comm comm, int quiet);
void simulation_free(struct sph_sim *s);

/* Geostatic stage then push; writes through `out` (may be NULL). Returns
 * the number of push steps taken, or -1 when it stopped early on a signal
 * or run.max_wall_time (after writing a checkpoint). max_steps > 0 limits
 * the push steps. */
long simulation_run(struct sph_sim *s, struct sph_output *out, long max_steps);

#endif
