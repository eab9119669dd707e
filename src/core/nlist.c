/* Neighbour lists from the one neighbour walk (core/nlist.h). */
#include "sandsph/core/nlist.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/core/grid.h"
#include "sandsph/core/particles.h"

int nlist_enabled(void) { return getenv("SANDSPH_NO_NLIST") == NULL; }

/* The walk of particle i, filtered: count (out == NULL) or fill. One
 * source for both dimensions: `dim` is a constant at each call (walk),
 * so the 2-D instance has no z term and no per-pair branch. */
static inline size_t walk_dim(const int dim, const struct sph_grid *g,
                              const struct sph_particles *p, size_t i, double r2max,
                              double s2, uint32_t *out, size_t *in_support) {
  const double xi = p->xr[0][i], yi = p->xr[1][i], zi = dim == 3 ? p->xr[2][i] : 0.0;
  const int soil_only = p->kind[i] != sph_kind_soil;
  size_t n = 0, ns = 0;
  struct grid_neighbour_ranges nr;
  grid_neighbour_ranges(g, p->cell[i], &nr);
  for (int rg = 0; rg < nr.n; rg++)
    for (size_t j = nr.begin[rg]; j < nr.end[rg]; j++) {
      if (j == i || (soil_only && p->kind[j] != sph_kind_soil)) continue;
      const double dx = xi - p->xr[0][j], dy = yi - p->xr[1][j];
      double r2 = dx * dx + dy * dy;
      if (dim == 3) {
        const double dz = zi - p->xr[2][j];
        r2 += dz * dz;
      }
      if (r2 >= r2max) continue;
      if (out) out[n] = (uint32_t)j;
      n++;
      ns += r2 < s2;
    }
  if (in_support) *in_support = ns;
  return n;
}

static size_t walk(const struct sph_grid *g, const struct sph_particles *p, size_t i,
                   double r2max, double s2, uint32_t *out, size_t *in_support) {
  return g->dim == 3 ? walk_dim(3, g, p, i, r2max, s2, out, in_support)
                     : walk_dim(2, g, p, i, r2max, s2, out, in_support);
}

/* The vector layout of the lists of the owned soil (walls = 0) or of the
 * owned walls with a non-empty list (walls = 1), column by column. */
/* Insertion sort of particle indices by decreasing list length, then
 * index (a column's walls: a few hundred). */
static void sort_by_length(uint32_t *v, size_t n, const size_t *start) {
  for (size_t a = 1; a < n; a++) {
    const uint32_t x = v[a];
    const size_t lx = start[x + 1] - start[x];
    size_t b = a;
    while (b > 0) {
      const uint32_t y = v[b - 1];
      const size_t ly = start[y + 1] - start[y];
      if (ly > lx || (ly == lx && y < x)) break;
      v[b] = y;
      b--;
    }
    v[b] = x;
  }
}

static void build_groups(struct nlist_groups *gr, const struct sph_nlist *nl,
                         const struct sph_grid *g, const struct sph_particles *p, int walls) {
  const int L = NLIST_LANES;
  size_t maxcol = 0;
  for (int col = 0; col < g->ncols_owned; col++) {
    const size_t c = grid_column_end(g, col) - grid_column_begin(g, col);
    if (c > maxcol) maxcol = c;
  }
  uint32_t *scratch = sph_malloc((maxcol + 1) * sizeof *scratch);
  const uint32_t pad = (uint32_t)p->n;
  size_t ng = 0, rows = 0;
  for (int pass = 0; pass < 2; pass++) {
    ng = rows = 0;
    for (int col = 0; col < g->ncols_owned; col++) {
      const size_t b = grid_column_begin(g, col), e = grid_column_end(g, col);
      /* the column's particles of this kind; walls by decreasing list
       * length, so that a group's lanes have lists of similar length */
      size_t nc = 0;
      for (size_t i = b; i < e; i++) {
        const int take = walls ? p->kind[i] == sph_kind_wall && nl->start[i + 1] > nl->start[i]
                               : p->kind[i] == sph_kind_soil;
        if (take) scratch[nc++] = (uint32_t)i;
      }
      if (walls) sort_by_length(scratch, nc, nl->start);
      size_t i = 0;
      while (i < nc) {
        uint32_t lane[NLIST_LANES];
        int nlanes = 0;
        for (; i < nc && nlanes < L; i++) lane[nlanes++] = scratch[i];
        size_t len = 0;
        for (int l = 0; l < nlanes; l++) {
          const size_t c = nl->start[lane[l] + 1] - nl->start[lane[l]];
          if (c > len) len = c;
        }
        if (pass == 1) {
          gr->row[ng] = rows;
          gr->first[ng] = gr->last[ng] = lane[0];
          for (int l = 1; l < nlanes; l++) {
            if (lane[l] < gr->first[ng]) gr->first[ng] = lane[l];
            if (lane[l] > gr->last[ng]) gr->last[ng] = lane[l];
          }
          for (int l = 0; l < L; l++) {
            const uint32_t il = l < nlanes ? lane[l] : pad;
            gr->i[(size_t)L * ng + l] = il;
            const size_t s0 = l < nlanes ? nl->start[il] : 0;
            const size_t c = l < nlanes ? nl->start[il + 1] - s0 : 0;
            for (size_t r = 0; r < len; r++)
              gr->j[(size_t)L * (rows + r) + l] = r < c ? nl->j[s0 + r] : pad;
          }
        }
        ng++;
        rows += len;
      }
    }
    if (pass == 0) {
      if (gr->cap < ng + 1) {
        gr->cap = ng + ng / 8 + 1;
        gr->i = sph_realloc(gr->i, gr->cap * L * sizeof *gr->i);
        gr->last = sph_realloc(gr->last, gr->cap * sizeof *gr->last);
        gr->first = sph_realloc(gr->first, gr->cap * sizeof *gr->first);
        gr->row = sph_realloc(gr->row, (gr->cap + 1) * sizeof *gr->row);
      }
      if (gr->cap_j < rows * L + 1) {
        gr->cap_j = rows * L + rows * L / 8 + 1;
        gr->j = sph_realloc(gr->j, gr->cap_j * sizeof *gr->j);
      }
    }
  }
  gr->n = ng;
  gr->row[ng] = rows;
  free(scratch);
}

void nlist_group_range(const struct nlist_groups *gr, size_t begin, size_t end, size_t *g0,
                       size_t *g1) {
  size_t lo = 0, hi = gr->n; /* first group whose last particle >= begin */
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (gr->last[mid] < begin) lo = mid + 1; else hi = mid;
  }
  *g0 = lo;
  hi = gr->n; /* first group whose first particle >= end */
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (gr->first[mid] < end) lo = mid + 1; else hi = mid;
  }
  *g1 = lo;
}

int nlist_column_boundary(const struct sph_grid *g, const struct sph_particles *p, size_t b) {
  if (b >= p->n || p->cell[b] >= g->ncells_owned) return 1; /* the end of the owned ones */
  return grid_column_begin(g, p->cell[b] / g->nyo) == b;
}

static void free_groups(struct nlist_groups *gr) {
  free(gr->i);
  free(gr->last);
  free(gr->first);
  free(gr->row);
  free(gr->j);
}

void nlist_build(struct sph_nlist *nl, const struct sph_grid *g,
                 const struct sph_particles *p, size_t owned_begin,
                 size_t owned_end, double radius, double support) {
  const size_t n = p->n;
  if (n > UINT32_MAX) sph_error("neighbour lists: %zu particles on one rank (at most 2^32)", n);
  if (nl->cap_start < n + 1) {
    nl->cap_start = n + 1;
    nl->start = sph_realloc(nl->start, nl->cap_start * sizeof *nl->start);
  }
  nl->n = n;
  nl->radius = radius;
  const double r2max = radius * radius, s2 = support * support;
  size_t *start = nl->start;
  start[0] = 0;
  size_t insup = 0;
  /* Inside the stage's team (control/stage.c: only its main thread runs
   * here) the loops are taskloops, which the waiting threads run; else
   * parallel loops. Either way each i is walked alone: the same lists. */
#define COUNT_ONE(i)                                                          \
  do {                                                                        \
    size_t c = 0, ns = 0;                                                     \
    if ((i) >= owned_begin && (i) < owned_end) c = walk(g, p, (i), r2max, s2, NULL, &ns); \
    start[(i) + 1] = c;                                                       \
    insup += ns;                                                              \
  } while (0)
  if (omp_in_parallel()) {
#pragma omp taskloop grainsize(256) reduction(+ : insup)
    for (size_t i = 0; i < n; i++) COUNT_ONE(i);
  } else {
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : insup)
    for (size_t i = 0; i < n; i++) COUNT_ONE(i);
  }
#undef COUNT_ONE
  for (size_t i = 0; i < n; i++) start[i + 1] += start[i];
  if (nl->cap_j < start[n] + 1) {
    nl->cap_j = start[n] + start[n] / 8 + 1;
    nl->j = sph_realloc(nl->j, nl->cap_j * sizeof *nl->j);
  }
  if (omp_in_parallel()) {
#pragma omp taskloop grainsize(256)
    for (size_t i = owned_begin; i < owned_end; i++)
      walk(g, p, i, r2max, s2, nl->j + start[i], NULL);
  } else {
#pragma omp parallel for schedule(dynamic, 256)
    for (size_t i = owned_begin; i < owned_end; i++)
      walk(g, p, i, r2max, s2, nl->j + start[i], NULL);
  }
  nl->pairs_in_support = insup;
  build_groups(&nl->soil, nl, g, p, 0);
  build_groups(&nl->walls, nl, g, p, 1);
  nl->nfar = 0;
  for (size_t i = owned_begin; i < owned_end; i++)
    if (p->kind[i] == sph_kind_wall && start[i + 1] == start[i]) {
      if (nl->nfar == nl->cap_far) {
        nl->cap_far = 2 * nl->cap_far + 64;
        nl->far = sph_realloc(nl->far, nl->cap_far * sizeof *nl->far);
      }
      nl->far[nl->nfar++] = (uint32_t)i;
    }
  nl->builds++;
  nl->valid = 1;
}

void nlist_free(struct sph_nlist *nl) {
  free(nl->start);
  free(nl->j);
  free_groups(&nl->soil);
  free_groups(&nl->walls);
  free(nl->far);
  memset(nl, 0, sizeof *nl);
}
