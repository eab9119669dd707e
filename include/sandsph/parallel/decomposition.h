/* Which rank owns which cells: slabs of cell columns along x, each cut
 * into runs of rows along y, at equal cost. */
#ifndef SANDSPH_PARALLEL_DECOMPOSITION_H
#define SANDSPH_PARALLEL_DECOMPOSITION_H

#include "sandsph/state/sim.h"

/* The ranks along y: [parallel] ranks_y, or (0) the fewest that leave every
 * slab >= 2 columns wide; 0 with the reason in why when nranks cannot be
 * split so on this grid. */
int decomposition_ranks_y(int requested, int nranks, int ncx, int ncy, char *why, size_t n);
/* Allocates d for px * py ranks. */
void decomposition_init(struct sph_decomposition *d, int nranks, int py);
void decomposition_free(struct sph_decomposition *d);
/* The partitioner: cost is per global cell (column-major: cost[col * ncy
 * + row]); slabs of whole columns of equal cost, then each slab's rows in
 * py runs of equal cost; every rank gets >= 1 column and >= 1 row. */
void decomposition_split(struct sph_decomposition *d, const double *cost, int ncx, int ncy);
/* Rank of the cell (col, row), col in [0, ncx). */
int decomposition_owner(const struct sph_decomposition *d, int col, int row);
/* Rectangle of rank r: columns [rect[0], rect[1]), rows [rect[2], rect[3]). */
void decomposition_rect(const struct sph_decomposition *d, int r, int rect[4]);
/* Sets s's grid to its rank's rectangle. */
void decomposition_apply(struct sph_sim *s);
/* Measures the cost per cell and re-splits when the imbalance exceeds
 * trigger; returns 1 if the split changed. Collective. */
int decomposition_balance(struct sph_sim *s, double trigger);
double decomposition_imbalance(struct sph_sim *s);

#endif
