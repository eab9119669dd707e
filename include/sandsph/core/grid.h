/* The cell grid. Cells have an edge >= kernel support (plus a skin), so
 * neighbours of a particle lie in its 3 x 3 (3-D: 3 x 3 x 3) block of
 * cells. A column is the stack of cells at one (x, z): x along
 * shortening, z along strike (3-D only), y vertical; a 2-D grid is one
 * z-layer of columns (ncz = 1). A rank owns a rectangle of columns (and
 * of rows) and stores beside it the ring of cells around it that lie in
 * the domain (or are periodic images along x or z), filled with ghost
 * copies from their owners.
 *
 * Local cell numbers: the owned cells first, column-major with layers of
 * columns, (((layer - lay_lo) * nxo + column - col_lo) * nyo + row -
 * row_lo), so the owned particles are one contiguous range; then the ring
 * columns (rows ry_lo..ry_hi-1 each): in every owned layer its left and
 * its right column; then, where stored, the layer of columns below the
 * owned layers and the one above them (nxo + 2 columns each, x from
 * col_lo - 1); then the cells below the owned rows (one per owned column)
 * and those above them. In 2-D (one layer, no ring layers) that is the
 * left column, the right column, the cells below, the cells above. With
 * whole columns (nyo = ncy) there is no ring below or above and every
 * column is one range. */
#ifndef SANDSPH_GRID_H
#define SANDSPH_GRID_H

#include <stddef.h>

struct sph_particles;

struct sph_grid {
  int dim;            /* 2 (grid_init) or 3 (grid_init3) */
  double origin[3];   /* domain xmin, ymin, zmin (2-D: zmin = 0) */
  double length[3];   /* domain extent (2-D: z 0) */
  double edge[3];     /* cell edge in x, y, z (>= support * (1 + skin); 2-D: z 0) */
  int ncx, ncy, ncz;  /* global cell counts (2-D: ncz = 1) */
  int periodic_x, periodic_z;
  int col_lo, col_hi; /* owned global columns [col_lo, col_hi) along x */
  int lay_lo, lay_hi; /* owned global layers [lay_lo, lay_hi) along z */
  int row_lo, row_hi; /* owned global rows [row_lo, row_hi) */
  int nxo, nzo, nyo;  /* owned columns along x, layers, rows */
  int ry_lo, ry_hi;   /* rows of the ring's columns: the owned rows and one more each way
                       * where the domain has it */
  int rz_lo, rz_hi;   /* layers stored: the owned ones and one more each way where the
                       * domain has it or z is periodic (-1 and ncz: images) */
  int ncols_owned;    /* nxo * nzo: owned columns, local column = layer * nxo + x */
  int nring_cols;     /* ring columns: 2 * nzo + (nxo + 2) per ring layer */
  int ring_layer[2];  /* the first ring column of the layer below / above */
  int below, above;   /* the first local cell below / above the owned rows */
  int ncells_owned;   /* ncols_owned * nyo: local cells [0, ncells_owned) */
  int ncells;         /* owned and ring cells */
  size_t *cell_start; /* ncells + 1 offsets into the particle arrays */
  size_t *scratch;    /* sorting work space */
  size_t scratch_cap;
};

/* 2-D: domain = xmin xmax ymin ymax. */
void grid_init(struct sph_grid *g, const double domain[4], double min_edge,
               int periodic_x);
/* 3-D: domain = xmin xmax ymin ymax zmin zmax. */
void grid_init3(struct sph_grid *g, const double domain[6], double min_edge,
                int periodic_x, int periodic_z);
void grid_free(struct sph_grid *g);
/* Global column, row and layer of a position (clamped to the grid; the
 * layer is 0 in 2-D). */
int grid_column_of(const struct sph_grid *g, double x);
int grid_row_of(const struct sph_grid *g, double y);
int grid_layer_of(const struct sph_grid *g, double z);
/* Sets the owned rectangle [col_lo, col_hi) x [row_lo, row_hi) (all
 * layers); allocates cell offsets. */
void grid_set_rect(struct sph_grid *g, int col_lo, int col_hi, int row_lo, int row_hi);
/* The same with the layers [lay_lo, lay_hi) (the x-z decomposition). */
void grid_set_rect3(struct sph_grid *g, int col_lo, int col_hi, int lay_lo, int lay_hi,
                    int row_lo, int row_hi);
/* The local cell of global column `col`, layer `lay` and row `row`, where
 * col may be one past either end of the owned columns (the ring; below 0
 * or at ncx for a periodic image) and lay one past either end of the
 * owned layers where stored (-1 or ncz: a periodic image); -1 if that cell
 * is not stored here. grid_local_cell: layer lay_lo (2-D: the one). */
int grid_local_cell3(const struct sph_grid *g, int col, int lay, int row);
int grid_local_cell(const struct sph_grid *g, int col, int row);
/* Global column and layer (unwrapped: -1 or ncx, -1 or ncz for a periodic
 * image) and row of a local cell. */
void grid_global_cell3(const struct sph_grid *g, int cell, int *col, int *lay, int *row);
void grid_global_cell(const struct sph_grid *g, int cell, int *col, int *row);
/* Sorts all particles by (local cell, gid) with a stable counting sort
 * followed by an insertion sort inside each cell (cells stay nearly sorted
 * between rebuilds), and fills cell_start. p->cell must be set. */
void grid_sort_particles(struct sph_grid *g, struct sph_particles *p);

/* Particle range of local cell c. */
static inline size_t grid_cell_begin(const struct sph_grid *g, int c) {
  return g->cell_start[c];
}
static inline size_t grid_cell_end(const struct sph_grid *g, int c) {
  return g->cell_start[c + 1];
}

/* The particles of owned column lc (0 <= lc < ncols_owned; 2-D: nxo). */
static inline size_t grid_column_begin(const struct sph_grid *g, int lc) {
  return g->cell_start[lc * g->nyo];
}
static inline size_t grid_column_end(const struct sph_grid *g, int lc) {
  return g->cell_start[(lc + 1) * g->nyo];
}

/* The one neighbour walk of the code. The 3 x 3 (x 3) cells around an
 * owned cell, layer by layer (z-1, z, z+1; 2-D: the one), in each column
 * by column (x-1, x, x+1) and in each column by row (y-1..y+1), are at
 * most 27 particle ranges (2-D: 9), merged where they are adjacent in
 * memory: one per column when the rank owns whole columns, because owned
 * cells are column-major and particles are sorted by (cell, gid). Every
 * pair loop visits its neighbours through these ranges, in this order, so
 * every sum runs in the same order (by global cell, then gid) on any
 * decomposition:
 *     struct grid_neighbour_ranges nr;
 *     grid_neighbour_ranges(g, p->cell[i], &nr);
 *     for (int r = 0; r < nr.n; r++)
 *       for (size_t j = nr.begin[r]; j < nr.end[r]; j++) ...            */
#define GRID_MAX_RANGES 27
struct grid_neighbour_ranges {
  int n;
  size_t begin[GRID_MAX_RANGES], end[GRID_MAX_RANGES];
};
static inline void grid_range_add(struct grid_neighbour_ranges *r, size_t b, size_t e) {
  if (b == e) return;
  if (r->n > 0 && r->end[r->n - 1] == b) {
    r->end[r->n - 1] = e;
    return;
  }
  r->begin[r->n] = b;
  r->end[r->n] = e;
  r->n++;
}
static inline void grid_neighbour_ranges(const struct sph_grid *g, int cell,
                                         struct grid_neighbour_ranges *r) {
  const int nyo = g->nyo, nxo = g->nxo, lcol = cell / nyo, ly = cell % nyo;
  const int lz = g->nzo == 1 ? 0 : lcol / nxo, lx = lcol - lz * nxo;
  const int nre = g->ry_hi - g->ry_lo, ring = g->ncells_owned + g->row_lo - g->ry_lo;
  const int y0 = ly > g->ry_lo - g->row_lo ? ly - 1 : ly; /* rows relative to row_lo */
  const int y1 = ly + 1 < g->ry_hi - g->row_lo ? ly + 1 : ly;
  const int z0 = lz > g->rz_lo - g->lay_lo ? lz - 1 : lz; /* layers relative to lay_lo */
  const int z1 = lz + 1 < g->rz_hi - g->lay_lo ? lz + 1 : lz;
  const size_t *cs = g->cell_start;
  r->n = 0;
  for (int cz = z0; cz <= z1; cz++) {
    if (cz < 0 || cz >= g->nzo) { /* a ring layer: its columns x-1..x+1, rows ry_lo.. in one run */
      const int k = g->ring_layer[cz >= 0] + lx; /* ring column of x - 1 */
      for (int q = k; q < k + 3; q++)
        grid_range_add(r, cs[ring + q * nre + y0], cs[ring + q * nre + y1 + 1]);
      continue;
    }
    for (int cx = lx - 1; cx <= lx + 1; cx++) {
      if (cx < 0 || cx >= nxo) { /* a ring column: rows ry_lo.. in one run */
        const int base = ring + (2 * cz + (cx >= 0)) * nre;
        grid_range_add(r, cs[base + y0], cs[base + y1 + 1]);
        continue;
      }
      const int col = cz * nxo + cx;
      if (y0 < 0) grid_range_add(r, cs[g->below + col], cs[g->below + col + 1]);
      const int a = y0 < 0 ? 0 : y0, z = y1 >= nyo ? nyo - 1 : y1;
      grid_range_add(r, cs[col * nyo + a], cs[col * nyo + z + 1]);
      if (y1 >= nyo) grid_range_add(r, cs[g->above + col], cs[g->above + col + 1]);
    }
  }
}

#endif
