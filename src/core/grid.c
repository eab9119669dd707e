#include "sandsph/core/grid.h"

#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/core/particles.h"

void grid_init(struct sph_grid *g, const double domain[4], double min_edge,
               int periodic_x) {
  memset(g, 0, sizeof *g);
  g->origin[0] = domain[0];
  g->origin[1] = domain[2];
  g->length[0] = domain[1] - domain[0];
  g->length[1] = domain[3] - domain[2];
  g->periodic_x = periodic_x;
  /* Cells tile the domain exactly (needed for the periodic wrap). */
  for (int d = 0; d < 2; d++) {
    int n = (int)floor(g->length[d] / min_edge);
    if (n < 1) n = 1;
    g->edge[d] = g->length[d] / n;
    if (d == 0) g->ncx = n; else g->ncy = n;
  }
  if (periodic_x && g->ncx < 3)
    sph_error("periodic x needs a domain at least 3 cells (3 x %g m) long",
              min_edge);
}

void grid_free(struct sph_grid *g) {
  free(g->cell_start);
  free(g->scratch);
  memset(g, 0, sizeof *g);
}

int grid_column_of(const struct sph_grid *g, double x) {
  int c = (int)floor((x - g->origin[0]) / g->edge[0]);
  if (c < 0) c = 0;
  if (c >= g->ncx) c = g->ncx - 1;
  return c;
}

int grid_row_of(const struct sph_grid *g, double y) {
  int c = (int)floor((y - g->origin[1]) / g->edge[1]);
  if (c < 0) c = 0;
  if (c >= g->ncy) c = g->ncy - 1;
  return c;
}

void grid_set_rect(struct sph_grid *g, int col_lo, int col_hi, int row_lo, int row_hi) {
  if (col_lo < 0 || col_hi > g->ncx || col_lo >= col_hi || row_lo < 0 || row_hi > g->ncy ||
      row_lo >= row_hi)
    sph_error("internal: rectangle columns %d..%d rows %d..%d outside the %d x %d cells",
              col_lo, col_hi, row_lo, row_hi, g->ncx, g->ncy);
  g->col_lo = col_lo;
  g->col_hi = col_hi;
  g->row_lo = row_lo;
  g->row_hi = row_hi;
  g->nxo = col_hi - col_lo;
  g->nyo = row_hi - row_lo;
  g->ry_lo = row_lo > 0 ? row_lo - 1 : 0;
  g->ry_hi = row_hi < g->ncy ? row_hi + 1 : g->ncy;
  g->ncells_owned = g->nxo * g->nyo;
  g->ncells = g->ncells_owned + 2 * (g->ry_hi - g->ry_lo) +
              g->nxo * ((row_lo > 0) + (row_hi < g->ncy));
  g->cell_start = sph_realloc(g->cell_start, (g->ncells + 1) * sizeof(size_t));
}

int grid_local_cell(const struct sph_grid *g, int col, int row) {
  if (row < g->ry_lo || row >= g->ry_hi) return -1;
  const int lx = col - g->col_lo, ly = row - g->row_lo, nre = g->ry_hi - g->ry_lo;
  if (lx < -1 || lx > g->nxo) return -1;
  if (lx == -1) return g->ncells_owned + row - g->ry_lo;
  if (lx == g->nxo) return g->ncells_owned + nre + row - g->ry_lo;
  if (ly >= 0 && ly < g->nyo) return lx * g->nyo + ly;
  const int below = g->ncells_owned + 2 * nre;
  return ly < 0 ? below + lx : below + (g->row_lo > 0 ? g->nxo : 0) + lx;
}

void grid_global_cell(const struct sph_grid *g, int cell, int *col, int *row) {
  const int nre = g->ry_hi - g->ry_lo;
  int c = cell - g->ncells_owned;
  if (c < 0) {
    *col = g->col_lo + cell / g->nyo;
    *row = g->row_lo + cell % g->nyo;
  } else if (c < 2 * nre) {
    *col = c < nre ? g->col_lo - 1 : g->col_hi;
    *row = g->ry_lo + c % nre;
  } else {
    c -= 2 * nre;
    const int below = g->row_lo > 0 ? g->nxo : 0;
    *col = g->col_lo + (c < below ? c : c - below);
    *row = c < below ? g->row_lo - 1 : g->row_hi;
  }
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
