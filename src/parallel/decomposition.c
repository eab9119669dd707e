/* Which rank owns which cells: px slabs of whole cell columns along x (the
 * long axis of a sandbox) at equal cost, each slab cut into py runs of
 * rows at equal cost within it (a two-level recursive bisection on the
 * measured cost: the seconds of the step's tasks per cell). With py = 1
 * these are the column slabs of before; py > 1 lets more ranks than half
 * the columns work (a rank then has up to 6 neighbours, 8 at corners of
 * slabs whose row cuts line up). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/decomposition.h"

int decomposition_ranks_y(int requested, int nranks, int ncx, int ncy, char *why, size_t n) {
  if (requested > 0) {
    if (nranks % requested) {
      snprintf(why, n, "%d does not divide the %d ranks", requested, nranks);
      return 0;
    }
    if (nranks / requested > ncx || requested > ncy) {
      snprintf(why, n, "%d x %d ranks (x by y) do not fit the %d x %d cells: use fewer ranks, "
               "another ranks_y, or a larger domain", nranks / requested, requested, ncx, ncy);
      return 0;
    }
    return requested;
  }
  for (int py = 1; py <= nranks; py++)
    if (nranks % py == 0 && 2 * (nranks / py) <= ncx && py <= ncy) return py;
  for (int py = 1; py <= nranks; py++)
    if (nranks % py == 0 && nranks / py <= ncx && py <= ncy) return py;
  snprintf(why, n, "the domain has %d x %d cells, too few for %d ranks: use fewer ranks or a "
           "larger domain", ncx, ncy, nranks);
  return 0;
}

void decomposition_init(struct sph_decomposition *d, int nranks, int py) {
  d->py = py;
  d->px = nranks / py;
  d->xb = sph_calloc((size_t)d->px + 1, sizeof(int));
  d->yb = sph_calloc((size_t)d->px * (py + 1), sizeof(int));
}

void decomposition_free(struct sph_decomposition *d) {
  free(d->xb);
  free(d->yb);
  memset(d, 0, sizeof *d);
}

/* bounds[r]..bounds[r+1] = the items of part r; every part gets >= 1 item. */
static void split_line(const double *cost, int n, int parts, int *bounds) {
  double total = 0.0;
  for (int c = 0; c < n; c++) total += cost[c] + 1e-9; /* empty items cost a little */
  bounds[0] = 0;
  double acc = 0.0;
  int c = 0;
  for (int r = 1; r < parts; r++) {
    double target = total * r / parts;
    while (c < n && acc + 0.5 * (cost[c] + 1e-9) < target) acc += cost[c++] + 1e-9;
    int lo = bounds[r - 1] + 1, hi = n - (parts - r);
    bounds[r] = c < lo ? lo : (c > hi ? hi : c);
    if (bounds[r] != c) {
      acc = 0.0;
      for (int k = 0; k < bounds[r]; k++) acc += cost[k] + 1e-9;
      c = bounds[r];
    }
  }
  bounds[parts] = n;
}

void decomposition_split(struct sph_decomposition *d, const double *cost, int ncx, int ncy) {
  if (ncx < d->px || ncy < d->py)
    sph_error("the domain has %d x %d cells, fewer than the %d x %d ranks (x by y): use "
              "fewer ranks or a larger domain", ncx, ncy, d->px, d->py);
  double *line = sph_calloc((size_t)(ncx > ncy ? ncx : ncy) + 1, sizeof(double));
  for (int c = 0; c < ncx; c++)
    for (int r = 0; r < ncy; r++) line[c] += cost[(size_t)c * ncy + r];
  split_line(line, ncx, d->px, d->xb);
  for (int ix = 0; ix < d->px; ix++) {
    memset(line, 0, (size_t)ncy * sizeof(double));
    for (int c = d->xb[ix]; c < d->xb[ix + 1]; c++)
      for (int r = 0; r < ncy; r++) line[r] += cost[(size_t)c * ncy + r];
    split_line(line, ncy, d->py, d->yb + (size_t)ix * (d->py + 1));
  }
  free(line);
}

/* the last b[k] <= v of the n + 1 bounds b */
static int find_bound(const int *b, int n, int v) {
  int lo = 0, hi = n - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (b[mid] <= v) lo = mid; else hi = mid - 1;
  }
  return lo;
}

int decomposition_owner(const struct sph_decomposition *d, int col, int row) {
  const int ix = find_bound(d->xb, d->px, col);
  return ix * d->py + find_bound(d->yb + (size_t)ix * (d->py + 1), d->py, row);
}

void decomposition_rect(const struct sph_decomposition *d, int r, int rect[4]) {
  const int ix = r / d->py, iy = r % d->py;
  const int *yb = d->yb + (size_t)ix * (d->py + 1);
  rect[0] = d->xb[ix];
  rect[1] = d->xb[ix + 1];
  rect[2] = yb[iy];
  rect[3] = yb[iy + 1];
}

void decomposition_apply(struct sph_sim *s) {
  int r[4];
  decomposition_rect(&s->par.dec, s->rank, r);
  grid_set_rect(&s->grid, r[0], r[1], r[2], r[3]);
}

/* Cost per global cell: the seconds the step's tasks measured for it
 * (parallel/step.c, smoothed over steps) where every rank has measured its
 * present cells, else the owned particles (soil weighs more: it runs the
 * full momentum loop, walls only the extrapolation). Each cell is owned by
 * one rank and the others add 0, so the sum is exact in any order and
 * every rank computes the same split. */
static void cell_costs(struct sph_sim *s, double *cost) {
  const struct sph_grid *g = &s->grid;
  const struct sph_tasks *tk = &s->par.tasks;
  const size_t ncell = (size_t)g->ncx * g->ncy;
  double *local = sph_calloc(ncell + 1, sizeof(double));
  int measured = tk->cost_rect[0] == g->col_lo && tk->cost_rect[1] == g->col_hi &&
                 tk->cost_rect[2] == g->row_lo && tk->cost_rect[3] == g->row_hi;
  MPI_Allreduce(MPI_IN_PLACE, &measured, 1, MPI_INT, MPI_MIN, s->comm);
  if (measured) {
    for (int c = 0; c < g->ncells_owned; c++) {
      int col, row;
      grid_global_cell(g, c, &col, &row);
      local[(size_t)col * g->ncy + row] += tk->cell_cost[c];
    }
  } else {
    const struct sph_particles *p = &s->p;
    for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++)
      local[(size_t)grid_column_of(g, p->x[0][i]) * g->ncy + grid_row_of(g, p->x[1][i])] +=
          p->kind[i] == sph_kind_soil ? 1.0 : 0.3;
  }
  MPI_Allreduce(local, cost, (int)ncell, MPI_DOUBLE, MPI_SUM, s->comm);
  free(local);
}

/* max/mean - 1 of the per-rank sums of a cell cost. */
static double imbalance_of(const struct sph_sim *s, const double *cost) {
  double total = 0.0, worst = 0.0;
  const int ncy = s->grid.ncy;
  for (int r = 0; r < s->nranks; r++) {
    int b[4];
    decomposition_rect(&s->par.dec, r, b);
    double sum = 0.0;
    for (int c = b[0]; c < b[1]; c++)
      for (int y = b[2]; y < b[3]; y++) sum += cost[(size_t)c * ncy + y];
    total += sum;
    if (sum > worst) worst = sum;
  }
  return total > 0 ? worst / (total / s->nranks) - 1.0 : 0.0;
}

double decomposition_imbalance(struct sph_sim *s) {
  double *cost = sph_malloc(((size_t)s->grid.ncx * s->grid.ncy + 1) * sizeof(double));
  cell_costs(s, cost);
  double imbalance = imbalance_of(s, cost);
  free(cost);
  return imbalance;
}

/* Re-split when the imbalance passes the trigger; the caller rebuilds
 * (migrating the particles). Returns whether the split changed. */
int decomposition_balance(struct sph_sim *s, double trigger) {
  if (s->nranks == 1) return 0;
  struct sph_decomposition *d = &s->par.dec;
  const int ncx = s->grid.ncx, ncy = s->grid.ncy;
  double *cost = sph_malloc(((size_t)ncx * ncy + 1) * sizeof(double));
  cell_costs(s, cost);
  s->par.imbalance = imbalance_of(s, cost);
  int changed = 0;
  if (s->par.imbalance > trigger) {
    const size_t nx = (size_t)d->px + 1, ny = (size_t)d->px * (d->py + 1);
    int *old = sph_malloc((nx + ny) * sizeof(int));
    memcpy(old, d->xb, nx * sizeof(int));
    memcpy(old + nx, d->yb, ny * sizeof(int));
    decomposition_split(d, cost, ncx, ncy);
    changed = memcmp(old, d->xb, nx * sizeof(int)) != 0 ||
              memcmp(old + nx, d->yb, ny * sizeof(int)) != 0;
    free(old);
    if (changed) decomposition_apply(s);
  }
  free(cost);
  return changed;
}
