/* The cell grid. Cells have an edge >= kernel support (plus a skin), so
 * neighbours of a particle lie in its 3x3 block of cells. A rank owns a
 * rectangle of cells (columns along x, the long axis of a sandbox, and
 * rows along y) and stores beside it the ring of cells around it that
 * lie in the domain (or are periodic images along x), filled with ghost
 * copies from their owners. Local cell numbers: the owned cells first,
 * column-major ((column - col_lo) * nyo + row - row_lo), so the owned
 * particles are one contiguous range; then the ring: its left column
 * (rows ry_lo..ry_hi-1), its right column, the cells below the owned
 * rows, the cells above them. With whole columns (nyo = ncy) there is no
 * ring below or above and every column is one range, as before. */
#ifndef SANDSPH_GRID_H
#define SANDSPH_GRID_H

#include <stddef.h>

struct sph_particles;

struct sph_grid {
  double origin[2];   /* domain xmin, ymin */
  double length[2];   /* domain extent */
  double edge[2];     /* cell edge in x and y (>= support * (1 + skin)) */
  int ncx, ncy;       /* global cell counts */
  int periodic_x;
  int col_lo, col_hi; /* owned global columns [col_lo, col_hi) */
  int row_lo, row_hi; /* owned global rows [row_lo, row_hi) */
  int nxo, nyo;       /* owned columns and rows */
  int ry_lo, ry_hi;   /* rows of the ring's columns: the owned rows and one more each way
                       * where the domain has it */
  int ncells_owned;   /* nxo * nyo: local cells [0, ncells_owned) */
  int ncells;         /* owned and ring cells */
  size_t *cell_start; /* ncells + 1 offsets into the particle arrays */
  size_t *scratch;    /* sorting work space */
  size_t scratch_cap;
};

void grid_init(struct sph_grid *g, const double domain[4], double min_edge,
               int periodic_x);
void grid_free(struct sph_grid *g);
/* Global column and row of a position (clamped to the grid). */
int grid_column_of(const struct sph_grid *g, double x);
int grid_row_of(const struct sph_grid *g, double y);
/* Sets the owned rectangle [col_lo, col_hi) x [row_lo, row_hi); allocates
 * cell offsets. */
void grid_set_rect(struct sph_grid *g, int col_lo, int col_hi, int row_lo, int row_hi);
/* The local cell of global row `row` and column `col`, where col may be
 * one past either end of the owned columns (the ring; below 0 or at ncx
 * for a periodic image); -1 if that cell is not stored here. */
int grid_local_cell(const struct sph_grid *g, int col, int row);
/* Global column (unwrapped: -1 or ncx for a periodic image) and row of a
 * local cell. */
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

/* The particles of owned column lc (0 <= lc < nxo). */
static inline size_t grid_column_begin(const struct sph_grid *g, int lc) {
  return g->cell_start[lc * g->nyo];
}
static inline size_t grid_column_end(const struct sph_grid *g, int lc) {
  return g->cell_start[(lc + 1) * g->nyo];
}

/* The one neighbour walk of the code. The 3 x 3 cells around an owned
 * cell, column by column (x-1, x, x+1) and in each column by row
 * (y-1..y+1), are at most nine particle ranges, merged where they are
 * adjacent in memory: one per column when the rank owns whole columns,
 * because owned cells are column-major and particles are sorted by
 * (cell, gid). Every pair loop visits its neighbours through these
 * ranges, in this order, so every sum runs in the same order (by global
 * cell, then gid) on any decomposition:
 *     struct grid_neighbour_ranges nr;
 *     grid_neighbour_ranges(g, p->cell[i], &nr);
 *     for (int r = 0; r < nr.n; r++)
 *       for (size_t j = nr.begin[r]; j < nr.end[r]; j++) ...            */
struct grid_neighbour_ranges {
  int n;
  size_t begin[9], end[9];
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
  const int nyo = g->nyo, lx = cell / nyo, ly = cell % nyo;
  const int nre = g->ry_hi - g->ry_lo, ring = g->ncells_owned;
  const int y0 = ly > g->ry_lo - g->row_lo ? ly - 1 : ly; /* rows relative to row_lo */
  const int y1 = ly + 1 < g->ry_hi - g->row_lo ? ly + 1 : ly;
  const size_t *cs = g->cell_start;
  r->n = 0;
  for (int cx = lx - 1; cx <= lx + 1; cx++) {
    if (cx < 0 || cx >= g->nxo) { /* a ring column: rows ry_lo.. in one run */
      const int base = ring + (cx < 0 ? 0 : nre) + g->row_lo - g->ry_lo;
      grid_range_add(r, cs[base + y0], cs[base + y1 + 1]);
      continue;
    }
    if (y0 < 0) grid_range_add(r, cs[ring + 2 * nre + cx], cs[ring + 2 * nre + cx + 1]);
    const int a = y0 < 0 ? 0 : y0, z = y1 >= nyo ? nyo - 1 : y1;
    grid_range_add(r, cs[cx * nyo + a], cs[cx * nyo + z + 1]);
    if (y1 >= nyo) {
      const int top = ring + 2 * nre + (g->row_lo > 0 ? g->nxo : 0) + cx;
      grid_range_add(r, cs[top], cs[top + 1]);
    }
  }
}

#endif
