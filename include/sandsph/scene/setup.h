/* The state of a run from its config, below io: what `sandsph run` and
 * the I/O-free benchmarks (benchmarks/scaling_sim) both start from. */
#ifndef SANDSPH_SCENE_SETUP_H
#define SANDSPH_SCENE_SETUP_H

#include "sandsph/state/sim.h"

/* Registers the plug-ins that own config keys (the constitutive models,
 * the wall shapes) with the schema: first thing in any program that loads
 * or documents a config. */
void sandsph_register_plugins(void);

/* Materials, kernel, gravity, grid, walls, the scene's particles, the
 * first decomposition and halo, and the step's bookkeeping; the stage is
 * the config's, the walls at t = 0. No control hooks (run/ adds them).
 * Input errors are reported as file:line and make it return non-zero on
 * every rank. */
int scene_setup(struct sph_sim *s, const struct sph_config *cfg, MPI_Comm comm, int quiet);
void scene_free(struct sph_sim *s);

#endif
