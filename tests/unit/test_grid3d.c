/* Unit test of the cell grid and the neighbour lists in 3-D and 2-D
 * (core/grid.h, core/nlist.h): one source, two dimensions.
 *
 * 3-D: a jittered lattice (spacing 1, h = 1.3, support 2h, list radius
 * support * 1.05) in 12 x 10 x 8 cells, with particles on purpose within
 * 1e-3 of every face and a wall particle in seven. On the whole box and on
 * sub-rectangles of columns in (x, z) (one with its rows split, so the
 * ring has cells below and above), with z periodic and not, every owned
 * particle's list must be
 *   (a) the brute-force set: every particle (or its periodic image along
 *       z, shifted by the domain's width) closer than the radius, walls
 *       seeing soil only;
 *   (b) in the walk's order: by global (layer, column, row), unwrapped,
 *       then gid;
 *   (c) the same with z not periodic (no images).
 * The ring numbering is checked too: grid_local_cell3 and
 * grid_global_cell3 are inverse on every stored cell.
 * 2-D: (d) a jittered 2-D lattice, periodic along x, whole and split
 * rectangles: the cell numbering, the neighbour ranges of every owned cell
 * and the lists are those of the 2-D code before 3-D (frozen below as
 * old_*: the code of e86f658), and the lists are the brute-force sets in
 * walk order.
 * Also printed (not checked): particles per list and in the support in
 * 3-D, and the build time per particle in 3-D and 2-D (one thread). */
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/core/grid.h"
#include "sandsph/core/nlist.h"
#include "sandsph/core/particles.h"

static int failures = 0;
static void check(int ok, const char *what) {
  printf("%s: %s\n", ok ? "PASS" : "FAIL", what);
  if (!ok) failures++;
}

/* The numbers of the lattice: spacing 1, h = 1.3 spacings. */
static const double h = 1.3, support = 2.6, radius = 2.6 * 1.05;

static uint64_t rng = 88172645463325252ull;
static double uniform(void) { /* xorshift64, [0, 1) */
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) / 9007199254740992.0;
}

/* The global particle set. */
struct cloud {
  int n, dim;
  double *x[3];
  int64_t *gid;
  uint8_t *kind;
  /* the brute force's candidates: bins along x of width >= radius tiling
   * [0, L), each sorted by y */
  int nbin, *bin_start, *by_bin;
  double binw;
};

static int bin_of(const struct cloud *c, double x) {
  const int b = (int)floor(x / c->binw);
  return b < 0 ? 0 : b >= c->nbin ? c->nbin - 1 : b;
}

static const struct cloud *sort_cloud;
static int cmp_y(const void *a, const void *b) {
  const double ya = sort_cloud->x[1][*(const int *)a], yb = sort_cloud->x[1][*(const int *)b];
  return (ya > yb) - (ya < yb);
}

/* A jittered lattice in [0, L) (z only in 3-D) plus particles within 1e-3
 * of every face; gids a shuffle, so gid order is not lattice order. */
static void make_cloud(struct cloud *c, int dim, const double L[3]) {
  int m[3] = {1, 1, 1};
  for (int d = 0; d < dim; d++) m[d] = (int)floor(L[d]);
  const int nlat = m[0] * m[1] * m[2], nface = 2 * dim * 40;
  memset(c, 0, sizeof *c);
  c->dim = dim;
  for (int d = 0; d < 3; d++) c->x[d] = sph_calloc((size_t)(nlat + nface), sizeof(double));
  c->gid = sph_malloc((size_t)(nlat + nface) * sizeof *c->gid);
  c->kind = sph_malloc((size_t)(nlat + nface));
  int *by_y = sph_malloc((size_t)(nlat + nface) * sizeof(int));
  int n = 0;
  for (int i = 0; i < m[0]; i++)
    for (int j = 0; j < m[1]; j++)
      for (int k = 0; k < m[2]; k++, n++) {
        const int ijk[3] = {i, j, k};
        for (int d = 0; d < dim; d++) c->x[d][n] = ijk[d] + 0.5 + 0.6 * (uniform() - 0.5);
      }
  for (int f = 0; f < 2 * dim; f++) /* near face f: axis f / 2, low or high side */
    for (int q = 0; q < 40; q++, n++) {
      for (int d = 0; d < dim; d++) c->x[d][n] = L[d] * uniform();
      const double off = 1e-3 * uniform();
      c->x[f / 2][n] = f % 2 ? L[f / 2] - 1e-9 - off : off;
    }
  c->n = n;
  for (int q = 0; q < n; q++) c->gid[q] = q;
  for (int q = n - 1; q > 0; q--) { /* Fisher-Yates */
    const int r = (int)(uniform() * (q + 1));
    const int64_t t = c->gid[q];
    c->gid[q] = c->gid[r];
    c->gid[r] = t;
  }
  for (int q = 0; q < n; q++) {
    c->kind[q] = c->gid[q] % 7 == 0 ? sph_kind_wall : sph_kind_soil;
    by_y[q] = q;
  }
  sort_cloud = c;
  qsort(by_y, (size_t)n, sizeof(int), cmp_y);
  c->nbin = (int)floor(L[0] / radius);
  c->binw = L[0] / c->nbin;
  c->bin_start = sph_calloc((size_t)c->nbin + 1, sizeof(int));
  c->by_bin = sph_malloc((size_t)n * sizeof(int));
  for (int q = 0; q < n; q++) c->bin_start[bin_of(c, c->x[0][q]) + 1]++;
  for (int b = 0; b < c->nbin; b++) c->bin_start[b + 1] += c->bin_start[b];
  int *fill = sph_malloc((size_t)c->nbin * sizeof(int));
  memcpy(fill, c->bin_start, (size_t)c->nbin * sizeof(int));
  for (int s = 0; s < n; s++) c->by_bin[fill[bin_of(c, c->x[0][by_y[s]])]++] = by_y[s];
  free(fill);
  free(by_y);
}

static void free_cloud(struct cloud *c) {
  for (int d = 0; d < 3; d++) free(c->x[d]);
  free(c->gid);
  free(c->kind);
  free(c->bin_start);
  free(c->by_bin);
}

/* The periodic axes the test asks for (not the grid's flags: a grid that
 * drops one must fail). */
static int wx, wz;

/* The local particles of grid g's rectangle: every particle and periodic
 * image (along x if wx, z if wz) whose cell is stored here, as the halo
 * would place them; sorted by (cell, gid). Returns the owned count. */
static size_t fill_local(struct sph_particles *p, struct sph_grid *g, const struct cloud *c) {
  particles_free(p);
  particles_init(p);
  for (int q = 0; q < c->n; q++)
    for (int sx = -wx; sx <= wx; sx++)
      for (int sz = -wz; sz <= wz; sz++) {
        const int col = grid_column_of(g, c->x[0][q]) + sx * g->ncx;
        const int lay = grid_layer_of(g, c->x[2][q]) + sz * g->ncz;
        const int lc = grid_local_cell3(g, col, lay, grid_row_of(g, c->x[1][q]));
        if (lc < 0) continue;
        const size_t i = particles_append(p);
        const double x[3] = {c->x[0][q] + sx * g->length[0], c->x[1][q],
                             c->x[2][q] + sz * g->length[2]};
        for (int d = 0; d < 3; d++) p->x[d][i] = p->xr[d][i] = x[d];
        p->gid[i] = c->gid[q];
        p->kind[i] = c->kind[q];
        p->cell[i] = lc;
        p->owned[i] = lc < g->ncells_owned;
      }
  grid_sort_particles(g, p);
  p->n_owned = g->cell_start[g->ncells_owned];
  return p->n_owned;
}

/* The brute-force neighbours of owned particle i (their gids): every
 * particle and image in range, with the walk's arithmetic, among the
 * x-bins of i and its two neighbours (wrapped: the images) and there in
 * the slab |y - yi| < radius. */
static size_t brute(const struct sph_particles *p, size_t i, const struct sph_grid *g,
                    const struct cloud *c, int64_t *out) {
  const double r2max = radius * radius;
  const double xi = p->xr[0][i], yi = p->xr[1][i], zi = p->xr[2][i];
  const int bi = bin_of(c, xi);
  size_t n = 0;
  for (int db = -1; db <= 1; db++) {
    const int b = (bi + db + c->nbin) % c->nbin, *q0 = c->by_bin + c->bin_start[b];
    int lo = 0, hi = c->bin_start[b + 1] - c->bin_start[b], end = hi;
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      if (c->x[1][q0[mid]] <= yi - radius) lo = mid + 1; else hi = mid;
    }
    for (int s = lo; s < end && c->x[1][q0[s]] < yi + radius; s++) {
      const int q = q0[s];
      if (c->gid[q] == p->gid[i]) continue;
      if (p->kind[i] != sph_kind_soil && c->kind[q] != sph_kind_soil) continue;
      for (int sx = -wx; sx <= wx; sx++)
        for (int sz = -wz; sz <= wz; sz++) {
          const double dx = xi - (c->x[0][q] + sx * g->length[0]), dy = yi - c->x[1][q];
          double r2 = dx * dx + dy * dy;
          if (c->dim == 3) {
            const double dz = zi - (c->x[2][q] + sz * g->length[2]);
            r2 += dz * dz;
          }
          if (r2 < r2max) out[n++] = c->gid[q];
        }
    }
  }
  return n;
}

/* The owned soil farther than the radius from every wall-less face: its
 * mean list length and pairs within the support (the last check_lists). */
static double interior_list, interior_support;

/* (a) and (b) on the current rectangle of g. */
static void check_lists(const char *name, struct sph_grid *g, const struct cloud *c,
                          struct sph_particles *p, struct sph_nlist *nl) {
  const size_t nown = fill_local(p, g, c);
  nlist_build(nl, g, p, 0, nown, radius, support);
  int64_t *want = sph_malloc(4096 * sizeof *want);
  long *seen = sph_calloc((size_t)c->n, sizeof *seen); /* gid -> i + 1: expected, -(i + 1): found */
  size_t wrong_set = 0, wrong_order = 0, soil = 0, entries = 0, in_support = 0;
  for (size_t i = 0; i < nown; i++) {
    const size_t b = nl->start[i], e = nl->start[i + 1];
    const size_t nw = brute(p, i, g, c, want);
    int key_prev[4] = {-(1 << 30), 0, 0, 0};
    int ordered = 1;
    for (size_t k = b; k < e; k++) {
      const uint32_t j = nl->j[k];
      int col, lay, row;
      grid_global_cell3(g, p->cell[j], &col, &lay, &row);
      const int key[4] = {lay, col, row, (int)p->gid[j]};
      int cmp = 0;
      for (int d = 0; d < 4 && !cmp; d++) cmp = (key[d] > key_prev[d]) - (key[d] < key_prev[d]);
      ordered &= cmp > 0;
      memcpy(key_prev, key, sizeof key);
    }
    const long mark = (long)i + 1;
    for (size_t k = 0; k < nw; k++) seen[want[k]] = mark;
    int same = nw == e - b;
    for (size_t k = b; k < e; k++) { /* each expected one once */
      same &= seen[p->gid[nl->j[k]]] == mark;
      seen[p->gid[nl->j[k]]] = -mark;
    }
    if (!same) {
      if (wrong_set < 3)
        printf("  %s: particle gid %lld at (%.4f %.4f %.4f): %zu in its list, %zu by brute force\n",
               name, (long long)p->gid[i], p->x[0][i], p->x[1][i], p->x[2][i], e - b, nw);
      wrong_set++;
    }
    wrong_order += !ordered;
    int inside = p->kind[i] == sph_kind_soil;
    for (int d = 0; d < c->dim; d++) {
      const int periodic = d == 0 ? wx : d == 2 ? wz : 0;
      const double xd = p->xr[d][i] - g->origin[d];
      inside &= periodic || (xd > radius && xd < g->length[d] - radius);
    }
    if (inside) {
      soil++;
      entries += e - b;
      for (size_t k = b; k < e; k++) {
        double r2 = 0;
        for (int d = 0; d < 3; d++) {
          const double dd = p->xr[d][i] - p->xr[d][nl->j[k]];
          r2 += dd * dd;
        }
        in_support += r2 < support * support;
      }
    }
  }
  char what[256];
  snprintf(what, sizeof what, "%s: %zu owned particles' lists = brute force (%zu differ)", name,
           nown, wrong_set);
  check(nown > 0 && wrong_set == 0, what);
  snprintf(what, sizeof what, "%s: lists in (layer, column, row, gid) order (%zu not)", name,
           wrong_order);
  check(wrong_order == 0, what);
  free(want);
  free(seen);
  interior_list = soil ? (double)entries / soil : 0.0;
  interior_support = soil ? (double)in_support / soil : 0.0;
}

/* Every stored cell's global (col, lay, row) maps back to it. */
static void check_numbering(const char *name, const struct sph_grid *g) {
  int bad = 0;
  for (int c = 0; c < g->ncells; c++) {
    int col, lay, row;
    grid_global_cell3(g, c, &col, &lay, &row);
    bad += grid_local_cell3(g, col, lay, row) != c;
  }
  char what[160];
  snprintf(what, sizeof what, "%s: local and global cell numbers inverse on %d cells (%d not)",
           name, g->ncells, bad);
  check(bad == 0, what);
}

/* ---- the 2-D grid code of e86f658, frozen: the reference for (d) ---- */
static int old_ncells(const struct sph_grid *g) {
  return g->nxo * g->nyo + 2 * (g->ry_hi - g->ry_lo) +
         g->nxo * ((g->row_lo > 0) + (g->row_hi < g->ncy));
}
static int old_local_cell(const struct sph_grid *g, int col, int row) {
  if (row < g->ry_lo || row >= g->ry_hi) return -1;
  const int lx = col - g->col_lo, ly = row - g->row_lo, nre = g->ry_hi - g->ry_lo;
  if (lx < -1 || lx > g->nxo) return -1;
  if (lx == -1) return g->ncells_owned + row - g->ry_lo;
  if (lx == g->nxo) return g->ncells_owned + nre + row - g->ry_lo;
  if (ly >= 0 && ly < g->nyo) return lx * g->nyo + ly;
  const int below = g->ncells_owned + 2 * nre;
  return ly < 0 ? below + lx : below + (g->row_lo > 0 ? g->nxo : 0) + lx;
}
static void old_neighbour_ranges(const struct sph_grid *g, int cell,
                                 struct grid_neighbour_ranges *r) {
  const int nyo = g->nyo, lx = cell / nyo, ly = cell % nyo;
  const int nre = g->ry_hi - g->ry_lo, ring = g->ncells_owned;
  const int y0 = ly > g->ry_lo - g->row_lo ? ly - 1 : ly;
  const int y1 = ly + 1 < g->ry_hi - g->row_lo ? ly + 1 : ly;
  const size_t *cs = g->cell_start;
  r->n = 0;
  for (int cx = lx - 1; cx <= lx + 1; cx++) {
    if (cx < 0 || cx >= g->nxo) {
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
/* ---- end of the frozen code ---- */

/* (d): numbering, ranges and lists as the old 2-D code makes them. */
static void check_2d_as_before(const char *name, const struct sph_grid *g,
                               const struct sph_particles *p, const struct sph_nlist *nl) {
  int bad_cells = old_ncells(g) != g->ncells, bad_ranges = 0;
  for (int col = g->col_lo - 2; col <= g->col_hi + 1; col++)
    for (int row = -1; row <= g->ncy; row++)
      bad_cells += old_local_cell(g, col, row) != grid_local_cell(g, col, row);
  for (int c = 0; c < g->ncells_owned; c++) {
    struct grid_neighbour_ranges a, b;
    old_neighbour_ranges(g, c, &a);
    grid_neighbour_ranges(g, c, &b);
    int same = a.n == b.n;
    for (int r = 0; same && r < a.n; r++) same = a.begin[r] == b.begin[r] && a.end[r] == b.end[r];
    bad_ranges += !same;
  }
  /* the lists of the old walk: its ranges, its distance test */
  size_t bad_lists = 0;
  const double r2max = radius * radius;
  for (size_t i = 0; i < p->n_owned; i++) {
    struct grid_neighbour_ranges nr;
    old_neighbour_ranges(g, p->cell[i], &nr);
    size_t k = nl->start[i];
    int same = 1;
    for (int rg = 0; rg < nr.n; rg++)
      for (size_t j = nr.begin[rg]; j < nr.end[rg]; j++) {
        if (j == i || (p->kind[i] != sph_kind_soil && p->kind[j] != sph_kind_soil)) continue;
        const double dx = p->xr[0][i] - p->xr[0][j], dy = p->xr[1][i] - p->xr[1][j];
        if (dx * dx + dy * dy >= r2max) continue;
        same &= k < nl->start[i + 1] && nl->j[k] == j;
        k++;
      }
    bad_lists += !same || k != nl->start[i + 1];
  }
  char what[200];
  snprintf(what, sizeof what, "%s: 2-D cell numbering as before (%d cells differ)", name,
           bad_cells);
  check(bad_cells == 0, what);
  snprintf(what, sizeof what, "%s: 2-D neighbour ranges as before (%d of %d cells differ)", name,
           bad_ranges, g->ncells_owned);
  check(bad_ranges == 0, what);
  snprintf(what, sizeof what, "%s: 2-D lists as the old walk builds them (%zu differ)", name,
           bad_lists);
  check(bad_lists == 0, what);
}

/* Seconds per particle of nlist_build on all owned particles (best of 3). */
static double build_time(const struct sph_grid *g, const struct sph_particles *p,
                         struct sph_nlist *nl) {
  double best = INFINITY;
  for (int r = 0; r < 3; r++) {
    const double t0 = omp_get_wtime();
    nlist_build(nl, g, p, 0, p->n_owned, radius, support);
    const double t = omp_get_wtime() - t0;
    if (t < best) best = t;
  }
  return best / (double)p->n_owned;
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0); /* every line out before a crash */
  omp_set_num_threads(1); /* the timings per particle; the lists do not depend on it */
  struct sph_particles p;
  particles_init(&p);
  struct sph_nlist nl;
  memset(&nl, 0, sizeof nl);
  const double edge = radius * 1.001; /* the cells: L / edge cells exactly */

  /* 3-D: 12 x 10 x 8 cells */
  const double L3[3] = {12 * edge, 10 * edge, 8 * edge};
  const double dom3[6] = {0, L3[0], 0, L3[1], 0, L3[2]};
  struct cloud c3;
  make_cloud(&c3, 3, L3);
  printf("3-D: %d particles, h = %.2f spacings, support %.2f, list radius %.3f\n", c3.n, h,
         support, radius);
  struct sph_grid g;
  double per_list = 0, t3 = 0, in_support = 0;
  for (int periodic = 1; periodic >= 0; periodic--) {
    grid_init3(&g, dom3, radius, 0, periodic);
    wx = 0;
    wz = periodic;
    check(g.ncx == 12 && g.ncy == 10 && g.ncz == 8 && g.dim == 3, "3-D grid: 12 x 10 x 8 cells");
    /* the whole box, a corner block of columns touching z = 0, and a block
     * with its rows split (ring cells below and above) */
    const int rect[3][6] = {{0, 12, 0, 8, 0, 10}, {3, 8, 0, 3, 0, 10}, {0, 5, 4, 8, 2, 7}};
    for (int r = 0; r < 3; r++) {
      char name[96];
      snprintf(name, sizeof name, "3-D z %s, columns %d..%d layers %d..%d rows %d..%d",
               periodic ? "periodic" : "walled", rect[r][0], rect[r][1] - 1, rect[r][2],
               rect[r][3] - 1, rect[r][4], rect[r][5] - 1);
      grid_set_rect3(&g, rect[r][0], rect[r][1], rect[r][2], rect[r][3], rect[r][4], rect[r][5]);
      check_numbering(name, &g);
      check_lists(name, &g, &c3, &p, &nl);
      if (r == 0 && periodic) {
        per_list = interior_list;
        in_support = interior_support;
        t3 = build_time(&g, &p, &nl);
      }
    }
    grid_free(&g);
  }
  free_cloud(&c3);

  /* 2-D: 40 x 12 cells, periodic along x */
  const double L2[3] = {40 * edge, 12 * edge, 0};
  const double dom2[4] = {0, L2[0], 0, L2[1]};
  struct cloud c2;
  make_cloud(&c2, 2, L2);
  double t2 = 0, per_list2 = 0;
  grid_init(&g, dom2, radius, 1);
  wx = 1;
  wz = 0;
  check(g.ncx == 40 && g.ncy == 12 && g.ncz == 1 && g.dim == 2, "2-D grid: 40 x 12 cells, one layer");
  const int rect2[3][4] = {{0, 40, 0, 12}, {10, 25, 0, 12}, {0, 13, 3, 8}};
  for (int r = 0; r < 3; r++) {
    char name[96];
    snprintf(name, sizeof name, "2-D x periodic, columns %d..%d rows %d..%d", rect2[r][0],
             rect2[r][1] - 1, rect2[r][2], rect2[r][3] - 1);
    grid_set_rect(&g, rect2[r][0], rect2[r][1], rect2[r][2], rect2[r][3]);
    check_numbering(name, &g);
    check_lists(name, &g, &c2, &p, &nl);
    check_2d_as_before(name, &g, &p, &nl);
    if (r == 0) {
      per_list2 = interior_list;
      t2 = build_time(&g, &p, &nl);
    }
  }
  grid_free(&g);
  free_cloud(&c2);

  printf("interior soil: 3-D %.1f particles per list (radius %.3f), %.1f within the support 2h"
         " (4/3 pi (2h)^3 = %.1f); 2-D %.1f per list\n",
         per_list, radius, in_support, 4.0 / 3.0 * M_PI * support * support * support, per_list2);
  printf("nlist_build, one thread: 3-D %.0f ns per particle, 2-D %.0f ns per particle (x %.2f)\n",
         1e9 * t3, 1e9 * t2, t3 / t2);
  particles_free(&p);
  nlist_free(&nl);
  printf("%d failed\n", failures);
  return failures ? 1 : 0;
}
