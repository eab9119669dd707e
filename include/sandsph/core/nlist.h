/* Neighbour lists: the one neighbour walk (grid.h) done once per rebuild
 * and kept. For every owned particle, the particles of its 3 x 3 cells
 * (3-D: 3 x 3 x 3, grid_init3) that lie within `radius` of it at the
 * reference positions xr (x and y; 3-D: and z), in the
 * walk's (cell, gid) order (soil: every particle but itself; wall: soil
 * only). With radius = support + skin, a pair closer than the support now
 * is in the list as long as no particle has moved skin/2 from xr, so a
 * pair loop over the list visits exactly the pairs, in the same order,
 * that the cell walk would pass its distance test: the same bits.
 *
 * `valid` says whether that holds: set by nlist_build (the caller checks
 * the displacements), cleared by the step when a particle has moved skin/2
 * since (parallel/step.c) and by any code that moves particles outside
 * the step (geostatic/implicit). Pair loops fall back to the cell walk
 * when it is 0. The environment variable SANDSPH_NO_NLIST (any value)
 * turns the lists off (for tests: the same bits either way). */
#ifndef SANDSPH_CORE_NLIST_H
#define SANDSPH_CORE_NLIST_H

#include <stddef.h>
#include <stdint.h>

struct sph_grid;
struct sph_particles;

#define NLIST_LANES 8

/* Lists for vector loops: the particles of each cell column (the owned
 * columns in local order, grid.h; 3-D: layer by layer) in groups of
 * NLIST_LANES (soil in index order, walls by decreasing list length), a
 * group's lists interleaved row by row
 * (j[NLIST_LANES * row + lane]), padded with the index n (the pair data's
 * sentinel). Empty lanes have particle index n. A group never spans two
 * columns. */
struct nlist_groups {
  size_t n, cap, cap_j;
  uint32_t *i;       /* NLIST_LANES per group: the lane particles */
  uint32_t *first, *last; /* per group: its smallest and largest particle index */
  size_t *row;       /* n + 1: first row of each group in j */
  uint32_t *j;
};

struct sph_nlist {
  int valid;
  double radius;     /* the list radius (support + skin, plus rounding margin) */
  size_t n;          /* particles covered: local indices [0, n) */
  size_t *start;     /* n + 1 offsets into j; empty for ghosts */
  uint32_t *j;       /* neighbour indices */
  size_t cap_start, cap_j;
  /* The same lists for vector loops: `soil` the owned soil, `walls` the
   * owned walls with a non-empty list. */
  struct nlist_groups soil, walls;
  /* the owned walls with an empty list (no soil near), ascending */
  size_t nfar, cap_far;
  uint32_t *far;
  long builds;       /* statistics */
  size_t pairs_in_support; /* entries within the support at the build (xr) */
};

/* Builds the lists of the owned particles [owned_begin, owned_end) of n
 * local particles, sorted by (cell, gid), from the reference positions
 * xr. Sets valid = 1. */
void nlist_build(struct sph_nlist *nl, const struct sph_grid *g,
                 const struct sph_particles *p, size_t owned_begin,
                 size_t owned_end, double radius, double support);
void nlist_free(struct sph_nlist *nl);
/* 1 if the particle index b starts a cell column (or is n). */
int nlist_column_boundary(const struct sph_grid *g, const struct sph_particles *p, size_t b);
/* The groups [*g0, *g1) that hold particles of [begin, end); exact for
 * the soil groups, and for the wall groups when begin and end are column
 * boundaries (nlist_column_aligned). */
void nlist_group_range(const struct nlist_groups *gr, size_t begin, size_t end, size_t *g0,
                       size_t *g1);
/* 1 unless SANDSPH_NO_NLIST is set. */
int nlist_enabled(void);

#endif
