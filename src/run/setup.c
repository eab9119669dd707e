/* The state of a run from its config: the state below io (scene/setup.c)
 * and the control hooks. */
#include "sandsph/run/run.h"

#include "sandsph/control/control.h"
#include "sandsph/scene/setup.h"

/* The state below io (scene/setup.c) and the control hooks (the clocks
 * and signals sampled into the step's reduction). */
int simulation_init(struct sph_sim *s, const struct sph_config *cfg, MPI_Comm comm, int quiet) {
  const int nerr = scene_setup(s, cfg, comm, quiet);
  if (nerr) return nerr;
  control_attach(s);
  return 0;
}

void simulation_free(struct sph_sim *s) { scene_free(s); }
