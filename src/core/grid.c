#include "sandsph/core/grid.h"

#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/core/particles.h"

/* Cells tile the domain exactly along each axis (needed for the periodic
 * wraps). */
static void init(struct sph_grid *g, const double *domain, int dim, double min_edge,
                 int periodic_x, int periodic_z) {
  memset(g, 0, sizeof *g);
  int *count[3] = {&g->ncx, &g->ncy, &g->ncz};
  g->dim = dim;
  g->ncz = 1;
  for (int d = 0; d < dim; d++) {
    g->origin[d] = domain[2 * d];
    g->length[d] = domain[2 * d + 1] - domain[2 * d];
    int n = (int)floor(g->length[d] / min_edge);
    if (n < 1) n = 1;
    g->edge[d] = g->length[d] / n;
    *count[d] = n;
  }
  g->periodic_x = periodic_x;
  g->periodic_z = periodic_z;
  if (periodic_x && g->ncx < 3)
    sph_error("periodic x needs a domain at least 3 cells (3 x %g m) long",
              min_edge);
  if (periodic_z && g->ncz < 3)
    sph_error("periodic z needs a domain at least 3 cells (3 x %g m) wide", min_edge);
}

void grid_init(struct sph_grid *g, const double domain[4], double min_edge,
               int periodic_x) {
  init(g, domain, 2, min_edge, periodic_x, 0);
}

void grid_init3(struct sph_grid *g, const double domain[6], double min_edge,
                int periodic_x, int periodic_z) {
  init(g, domain, 3, min_edge, periodic_x, periodic_z != 0);
}

void grid_free(struct sph_grid *g) {
  free(g->cell_start);
  free(g->scratch);
  memset(g, 0, sizeof *g);
}

static int clamped_cell(double x, double origin, double edge, int n) {
  int c = (int)floor((x - origin) / edge);
  if (c < 0) c = 0;
  if (c >= n) c = n - 1;
  return c;
}

int grid_column_of(const struct sph_grid *g, double x) {
  return clamped_cell(x, g->origin[0], g->edge[0], g->ncx);
}

int grid_row_of(const struct sph_grid *g, double y) {
  return clamped_cell(y, g->origin[1], g->edge[1], g->ncy);
}

int grid_layer_of(const struct sph_grid *g, double z) {
  return g->ncz == 1 ? 0 : clamped_cell(z, g->origin[2], g->edge[2], g->ncz);
}

void grid_set_rect(struct sph_grid *g, int col_lo, int col_hi, int row_lo, int row_hi) {
  grid_set_rect3(g, col_lo, col_hi, 0, g->ncz, row_lo, row_hi);
}

void grid_set_rect3(struct sph_grid *g, int col_lo, int col_hi, int lay_lo, int lay_hi,
                    int row_lo, int row_hi) {
  if (col_lo < 0 || col_hi > g->ncx || col_lo >= col_hi || row_lo < 0 || row_hi > g->ncy ||
      row_lo >= row_hi || lay_lo < 0 || lay_hi > g->ncz || lay_lo >= lay_hi)
    sph_error("internal: rectangle columns %d..%d rows %d..%d layers %d..%d outside the "
              "%d x %d x %d cells",
              col_lo, col_hi, row_lo, row_hi, lay_lo, lay_hi, g->ncx, g->ncy, g->ncz);
  g->col_lo = col_lo;
  g->col_hi = col_hi;
  g->lay_lo = lay_lo;
  g->lay_hi = lay_hi;
  g->row_lo = row_lo;
  g->row_hi = row_hi;
  g->nxo = col_hi - col_lo;
  g->nzo = lay_hi - lay_lo;
  g->nyo = row_hi - row_lo;
  g->ry_lo = row_lo > 0 ? row_lo - 1 : 0;
  g->ry_hi = row_hi < g->ncy ? row_hi + 1 : g->ncy;
  g->rz_lo = lay_lo > 0 || g->periodic_z ? lay_lo - 1 : lay_lo;
  g->rz_hi = lay_hi < g->ncz || g->periodic_z ? lay_hi + 1 : lay_hi;
  g->ncols_owned = g->nxo * g->nzo;
  g->ncells_owned = g->ncols_owned * g->nyo;
  const int lower = g->rz_lo < lay_lo, upper = g->rz_hi > lay_hi;
  g->ring_layer[0] = 2 * g->nzo;
  g->ring_layer[1] = 2 * g->nzo + lower * (g->nxo + 2);
  g->nring_cols = 2 * g->nzo + (lower + upper) * (g->nxo + 2);
  g->below = g->ncells_owned + g->nring_cols * (g->ry_hi - g->ry_lo);
  g->above = g->below + (row_lo > 0 ? g->ncols_owned : 0);
  g->ncells = g->above + (row_hi < g->ncy ? g->ncols_owned : 0);
  g->cell_start = sph_realloc(g->cell_start, (g->ncells + 1) * sizeof(size_t));
}

int grid_local_cell3(const struct sph_grid *g, int col, int lay, int row) {
  if (row < g->ry_lo || row >= g->ry_hi || lay < g->rz_lo || lay >= g->rz_hi) return -1;
  const int lx = col - g->col_lo, lz = lay - g->lay_lo, ly = row - g->row_lo;
  const int nre = g->ry_hi - g->ry_lo;
  if (lx < -1 || lx > g->nxo) return -1;
  int ring_col = -1;
  if (lz < 0 || lz >= g->nzo) ring_col = g->ring_layer[lz >= 0] + lx + 1;
  else if (lx == -1 || lx == g->nxo) ring_col = 2 * lz + (lx >= 0);
  if (ring_col >= 0) return g->ncells_owned + ring_col * nre + row - g->ry_lo;
  const int lcol = lz * g->nxo + lx;
  if (ly >= 0 && ly < g->nyo) return lcol * g->nyo + ly;
  return (ly < 0 ? g->below : g->above) + lcol;
}

int grid_local_cell(const struct sph_grid *g, int col, int row) {
  return grid_local_cell3(g, col, g->lay_lo, row);
}

void grid_global_cell3(const struct sph_grid *g, int cell, int *col, int *lay, int *row) {
  const int nre = g->ry_hi - g->ry_lo;
  int c = cell - g->ncells_owned, lcol;
  if (c < 0) {
    lcol = cell / g->nyo;
    *row = g->row_lo + cell % g->nyo;
  } else if (c < g->nring_cols * nre) {
    const int k = c / nre;
    *row = g->ry_lo + c % nre;
    if (k < 2 * g->nzo) {
      *col = k % 2 ? g->col_hi : g->col_lo - 1;
      *lay = g->lay_lo + k / 2;
    } else {
      const int upper = k >= g->ring_layer[1];
      *col = g->col_lo - 1 + k - g->ring_layer[upper];
      *lay = upper ? g->lay_hi : g->lay_lo - 1;
    }
    return;
  } else {
    c = cell - g->below;
    const int below = g->above - g->below;
    lcol = c < below ? c : c - below;
    *row = c < below ? g->row_lo - 1 : g->row_hi;
  }
  *col = g->col_lo + lcol % g->nxo;
  *lay = g->lay_lo + lcol / g->nxo;
}

void grid_global_cell(const struct sph_grid *g, int cell, int *col, int *row) {
  int lay;
  grid_global_cell3(g, cell, col, &lay, row);
}

void grid_sort_particles(struct sph_grid *g, struct sph_particles *p) {
  const size_t n = p->n;
  const int nc = g->ncells;
  if (g->scratch_cap < n) {
    g->scratch = sph_realloc(g->scratch, n * sizeof(size_t));
    g->scratch_cap = n;
  }
  size_t *start = g->cell_start;
  memset(start, 0, (nc + 1) * sizeof(size_t));
  for (size_t i = 0; i < n; i++) {
    int c = p->cell[i];
    if (c < 0 || c >= nc)
      sph_error("particle %lld has cell %d outside 0..%d", (long long)p->gid[i],
                c, nc - 1);
    start[c + 1]++;
  }
  for (int c = 0; c < nc; c++) start[c + 1] += start[c];
  /* stable counting sort into perm, using start[] shifted as cursors */
  size_t *perm = g->scratch;
  for (size_t i = 0; i < n; i++) perm[start[p->cell[i]]++] = i;
  for (int c = nc; c > 0; c--) start[c] = start[c - 1];
  start[0] = 0;
  /* insertion sort by gid inside each cell */
  for (int c = 0; c < nc; c++) {
    for (size_t i = start[c] + 1; i < start[c + 1]; i++) {
      size_t v = perm[i];
      int64_t key = p->gid[v];
      size_t j = i;
      while (j > start[c] && p->gid[perm[j - 1]] > key) {
        perm[j] = perm[j - 1];
        j--;
      }
      perm[j] = v;
    }
  }
  particles_permute(p, perm, n);
}
