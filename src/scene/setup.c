/* The state of a run from its config: materials through their
 * constitutive model, kernel, gravity, grid, walls, the scene's particles
 * and the first decomposition. */
#include "sandsph/scene/setup.h"

#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/decomposition.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/parallel/step.h"
#include "sandsph/process/process.h"
#include "sandsph/scene/scene.h"
#include "sandsph/time/integrator.h"
#include "sandsph/walls/shapes.h"
#include "sandsph/walls/walls.h"

void sandsph_register_plugins(void) {
  config_register_models();
  walls_register_shapes();
  processes_register();
}

int scene_setup(struct sph_sim *s, const struct sph_config *cfg, MPI_Comm comm, int quiet) {
  memset(s, 0, sizeof *s);
  s->cfg = *cfg;
  s->comm = comm;
  s->quiet = quiet;
  MPI_Comm_rank(comm, &s->rank);
  MPI_Comm_size(comm, &s->nranks);
  particles_init(&s->p);
  s->nmat = cfg->nmaterials;
  s->c_max = 0.0;
  for (int m = 0; m < cfg->nmaterials; m++) {
    const struct sph_material_config *mc = &cfg->materials[m];
    struct sph_material *mat = &s->mat[m];
    struct constitutive_input in;
    config_constitutive_input(mc, &in);
    mat->model = constitutive_model(mc->model);
    if (!mat->model) sph_error("material %s: unknown constitutive model %d", mc->name, mc->model);
    mat->model->init(&mat->par, &in);
    struct constitutive_moduli el;
    mat->model->moduli(&mat->par, &el);
    mat->K = el.K;
    mat->G = el.G;
    mat->rho0 = mc->density;
    mat->c_p = sqrt((mat->K + 4.0 * mat->G / 3.0) / mc->density);
    /* the model's state arrays, once per model (materials of one model share them) */
    mat->state0 = -1;
    for (int o = 0; o < m && mat->state0 < 0; o++)
      if (s->mat[o].model == mat->model) mat->state0 = s->mat[o].state0;
    if (mat->state0 < 0) {
      mat->state0 = s->p.nstate;
      for (int k = 0; k < mat->model->nstate; k++) particles_add_state(&s->p, &mat->model->state[k]);
    }
    if (mat->c_p > s->c_max) s->c_max = mat->c_p;
  }
  s->integrator = integrator_select(cfg);
  if (!s->integrator) return 1;
  s->spacing = cfg->spacing;
  s->h = cfg->h_over_spacing * cfg->spacing;
  kernel_init(&s->kern, cfg->kernel, 2, s->h);
  sim_set_gravity(s, 0.0);
  s->wall_rho = cfg->materials[0].density;
  s->skin = s->kern.support * cfg->neighbour_skin;
  grid_init(&s->grid, cfg->domain, s->kern.support + s->skin, cfg->periodic_x);
  s->nwalls = walls_init(&s->cfg, s->walls);
  int nerr = 0;
  scene_build(s, &nerr);
  if (nerr) return nerr;
  halo_rebuild(s);
  double ylo = 1e300, yhi = -1e300;
  for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++)
    if (s->p.kind[i] == sph_kind_soil) {
      if (s->p.x[1][i] < ylo) ylo = s->p.x[1][i];
      if (s->p.x[1][i] > yhi) yhi = s->p.x[1][i];
    }
  yhi = -yhi;
  MPI_Allreduce(MPI_IN_PLACE, &ylo, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(MPI_IN_PLACE, &yhi, 1, MPI_DOUBLE, MPI_MIN, comm);
  s->domain_height = -yhi - ylo + s->spacing;
  MPI_Query_thread(&s->par.mpi_thread_level);
  step_init(s);
  s->stage = cfg->geostatic_enabled ? sph_stage_geostatic : sph_stage_push;
  walls_update(sim_walls(s), 0.0, &s->shortening); /* at rest */
  walls_move(sim_walls(s), &s->p, 0.0, sim_owned_begin(s), sim_owned_end(s));
  processes_setup(s); /* the ledger; a restart replaces it with the checkpoint's */
  return 0;
}

void scene_free(struct sph_sim *s) {
  particles_free(&s->p);
  grid_free(&s->grid);
  halo_free(&s->par.halo);
  decomposition_free(&s->par.dec);
  step_free(s);
}
