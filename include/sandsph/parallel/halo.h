/* Ghost particles and migration: a rank owns a rectangle of cells and
 * keeps the ring of cells around it as ghosts. */
#ifndef SANDSPH_PARALLEL_HALO_H
#define SANDSPH_PARALLEL_HALO_H

#include "sandsph/state/sim.h"

/* Field sets of the per-step exchange. */
enum { halo_state = 1, halo_walls = 2 };

/* Re-bins, migrates and rebuilds ghosts. keep_reference = 1 bins by the
 * positions of the last rebuild (restart), else the current positions
 * become the new reference. */
void halo_rebuild_from(struct sph_sim *s, int keep_reference);
void halo_rebuild(struct sph_sim *s);
/* Per-step exchange of a field set: post packs and starts the messages,
 * wait completes and unpacks; exchange does both. */
void halo_exchange(struct sph_sim *s, int fields);
void halo_post(struct sph_sim *s, int fields);
void halo_wait(struct sph_sim *s, int fields);
/* halo_wait if the messages have arrived (MPI_Testall): 1 when done. */
int halo_test(struct sph_sim *s, int fields);
/* Fills the ghosts' entries of a per-particle array val (w doubles per
 * particle) from their owners. Collective over the neighbours. */
void halo_exchange_values(struct sph_sim *s, double *val, int w);
void halo_free(struct sph_halo *h);

#endif
