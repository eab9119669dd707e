/* Which rank owns which columns of cells: contiguous slabs along x (the
 * long axis of a sandbox) with equal measured cost (the seconds of the
 * step's tasks per cell). A recursive bisection
 * or graph partitioner would replace decomposition_split alone. */
#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/decomposition.h"

/* bounds[r]..bounds[r+1] = columns of rank r; every rank gets >= 1 column. */
void decomposition_split(const double *cost, int ncol, int nranks, int *bounds) {
  if (ncol < nranks)
    sph_error("the domain has %d cell columns, fewer than the %d ranks: use "
              "fewer ranks or a longer domain", ncol, nranks);
  double total = 0.0;
  for (int c = 0; c < ncol; c++) total += cost[c] + 1e-9; /* empty columns cost a little */
  bounds[0] = 0;
  double acc = 0.0;
  int c = 0;
  for (int r = 1; r < nranks; r++) {
    double target = total * r / nranks;
    while (c < ncol && acc + 0.5 * (cost[c] + 1e-9) < target) acc += cost[c++] + 1e-9;
    int lo = bounds[r - 1] + 1, hi = ncol - (nranks - r);
    bounds[r] = c < lo ? lo : (c > hi ? hi : c);
    if (bounds[r] != c) {
      acc = 0.0;
      for (int k = 0; k < bounds[r]; k++) acc += cost[k] + 1e-9;
      c = bounds[r];
    }
  }
  bounds[nranks] = ncol;
}

/* Cost per column: the seconds the step's tasks measured for its cells
 * (parallel/step.c, smoothed over steps) where every rank has measured its
 * present columns, else the owned particles (soil weighs more: it runs the
 * full momentum loop, walls only the extrapolation). Each column is owned
 * by one rank and the others add 0, so the sum is exact in any order and
 * every rank computes the same split. */
static void column_costs(struct sph_sim *s, double *cost) {
  const struct sph_grid *g = &s->grid;
  const struct sph_tasks *tk = &s->par.tasks;
  int ncx = g->ncx;
  double *local = sph_calloc(ncx, sizeof(double));
  int measured = tk->cost_ncells == g->ncells && tk->cost_col_lo == g->col_lo;
  MPI_Allreduce(MPI_IN_PLACE, &measured, 1, MPI_INT, MPI_MIN, s->comm);
  if (measured) {
    for (int c = g->ncy; c < g->ncells - g->ncy; c++)
      local[g->col_lo + c / g->ncy - 1] += tk->cell_cost[c];
  } else {
    const struct sph_particles *p = &s->p;
    for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++)
      local[grid_column_of(g, p->x[0][i])] += p->kind[i] == sph_kind_soil ? 1.0 : 0.3;
  }
  MPI_Allreduce(local, cost, ncx, MPI_DOUBLE, MPI_SUM, s->comm);
  free(local);
}

/* max/mean - 1 of the per-rank sums of a column cost. */
static double imbalance_of(const struct sph_sim *s, const double *cost) {
  double total = 0.0, worst = 0.0;
  for (int r = 0; r < s->nranks; r++) {
    double sum = 0.0;
    for (int c = s->par.col_bounds[r]; c < s->par.col_bounds[r + 1]; c++) sum += cost[c];
    total += sum;
    if (sum > worst) worst = sum;
  }
  return total > 0 ? worst / (total / s->nranks) - 1.0 : 0.0;
}

double decomposition_imbalance(struct sph_sim *s) {
  double *cost = sph_malloc(s->grid.ncx * sizeof(double));
  column_costs(s, cost);
  double imbalance = imbalance_of(s, cost);
  free(cost);
  return imbalance;
}

/* Re-split when the imbalance passes the trigger; the caller rebuilds
 * (migrating the particles). Returns whether the split changed. */
int decomposition_balance(struct sph_sim *s, double trigger) {
  if (s->nranks == 1) return 0;
  int ncx = s->grid.ncx;
  double *cost = sph_malloc(ncx * sizeof(double));
  column_costs(s, cost);
  s->par.imbalance = imbalance_of(s, cost);
  int changed = 0;
  if (s->par.imbalance > trigger) {
    int *old = sph_malloc((s->nranks + 1) * sizeof(int));
    memcpy(old, s->par.col_bounds, (s->nranks + 1) * sizeof(int));
    decomposition_split(cost, ncx, s->nranks, s->par.col_bounds);
    changed = memcmp(old, s->par.col_bounds, (s->nranks + 1) * sizeof(int)) != 0;
    free(old);
    if (changed) grid_set_columns(&s->grid, s->par.col_bounds[s->rank], s->par.col_bounds[s->rank + 1]);
  }
  free(cost);
  return changed;
}
