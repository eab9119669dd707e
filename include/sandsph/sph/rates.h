/* The SPH rates of soil particles: velocity gradient, continuity and
 * momentum (Bui's form, Monaghan viscosity, Gray-Monaghan artificial
 * stress, wall repulsion), in gather form over the one neighbour walk. */
#ifndef SANDSPH_SPH_RATES_H
#define SANDSPH_SPH_RATES_H

#include <stddef.h>

#include "sandsph/state/sim.h"

/* What the rates read and write, and nothing else of a run: the
 * particles (state in, rates and the artificial stress out), their pair
 * data, the cells and lists, the kernel, the materials, the [sph] keys
 * (cfg), gravity and damping of the stage, and for the corrected scheme's
 * ghosts the halo's links. sph_rates_input builds it from a sim at the
 * call (the lists only while valid). */
struct sph_rates_in {
  struct sph_particles *p;
  struct sph_pair_data *pd;
  const struct sph_grid *grid;
  const struct sph_nlist *nlist; /* NULL: the cell walk */
  const struct sph_kernel *kern;
  const struct sph_material *mat;
  const struct sph_config *cfg;
  const struct sph_halo *halo;
  double g[2], damping, spacing, c_max;
  size_t owned_end;              /* the owned particles end here, the ghosts follow */
  int rank, nranks;
};

static inline struct sph_rates_in sph_rates_input(struct sph_sim *s) {
  return (struct sph_rates_in){.p = &s->p, .pd = &s->pd, .grid = &s->grid,
                               .nlist = s->nlist.valid ? &s->nlist : NULL, .kern = &s->kern,
                               .mat = s->mat, .cfg = &s->cfg, .halo = &s->par.halo,
                               .g = {s->g[0], s->g[1]}, .damping = s->damping,
                               .spacing = s->spacing, .c_max = s->c_max,
                               .owned_end = sim_owned_end(s), .rank = s->rank,
                               .nranks = s->nranks};
}

/* sph_rates_input(s) as the argument of one call (a compound literal),
 * for callers that make one call in a place (tests) */
#define SPH_RATES_IN(s) ((const struct sph_rates_in[]){sph_rates_input(s)})

/* Velocity gradient l, density rate and acceleration of the soil of
 * [begin, end). Reads the pair data (in->pd) of every neighbour: call
 * sph_rates_prepare on all of them first, once their density, stress and
 * (walls) extrapolated velocity are final for the step. */
void sph_rates_compute(const struct sph_rates_in *in, size_t begin, size_t end);
/* The pair data of particles [begin, end) (soil and walls, owned and
 * ghosts). */
void sph_rates_prepare(const struct sph_rates_in *in, size_t begin, size_t end);
/* Room for the pair data of in->p->n particles (after a rebuild). */
void sph_rates_reserve(const struct sph_rates_in *in);
void sph_rates_free(struct sph_pair_data *pd);
/* Gray-Monaghan artificial stress R from the stresses of [begin, end). */
void artificial_stress_compute(const struct sph_rates_in *in, size_t begin, size_t end);

#endif
