/* Ghost particles and migration between ranks. Each rank owns a rectangle
 * of cells (parallel/decomposition.c) and keeps the ring of cells around
 * it, filled with copies of the particles of their owners (or with
 * periodic images along x). A link is one (neighbour rank, wrap) pair;
 * both sides of a link list its particles in gid order at a rebuild, so a
 * per-step exchange is a pack and an unpack by index of a few fields. */
#include "sandsph/parallel/halo.h"

#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/decomposition.h"
#include "sandsph/sph/rates.h"

/* tags: + wrap + 1 (a rank pair can have a link per wrap) */
enum { tag_state = 110, tag_walls = 120, tag_values = 130, tag_count = 140, tag_record = 150,
       tag_migrate = 170 };
/* A full record (migration, ghosts): every double array, then the
 * identity fields, all as doubles (exact for the integers used). */
#define ID_COUNT(f, t) +1
enum { n_id_fields = 0 SPH_PARTICLE_ID_FIELDS(ID_COUNT) };
#undef ID_COUNT

static int record_size(struct sph_particles *p) {
  double **arr[SPH_MAX_FIELDS];
  return particles_double_arrays(p, arr) + n_id_fields;
}

static void pack_record(struct sph_particles *p, size_t i, double *buf) {
  double **arr[SPH_MAX_FIELDS];
  int nd = particles_double_arrays(p, arr);
  for (int f = 0; f < nd; f++) buf[f] = (*arr[f])[i];
  double *q = buf + nd;
#define PACK_ID(f, t) *q++ = (double)p->f[i];
  SPH_PARTICLE_ID_FIELDS(PACK_ID)
#undef PACK_ID
}

static size_t unpack_record(struct sph_particles *p, const double *buf) {
  size_t i = particles_append(p);
  double **arr[SPH_MAX_FIELDS];
  int nd = particles_double_arrays(p, arr);
  for (int f = 0; f < nd; f++) (*arr[f])[i] = buf[f];
  const double *q = buf + nd;
#define UNPACK_ID(f, t) p->f[i] = (t)*q++;
  SPH_PARTICLE_ID_FIELDS(UNPACK_ID)
#undef UNPACK_ID
  return i;
}

static void ensure(double **buf, size_t *cap, size_t n) {
  if (*cap >= n) return;
  *cap = n > 2 * *cap ? n : 2 * *cap;
  *buf = sph_realloc(*buf, *cap * sizeof(double));
}


static void ensure_idx(size_t **v, size_t *cap, size_t n) {
  if (*cap >= n) return;
  *cap = n > 2 * *cap ? n : 2 * *cap;
  *v = sph_realloc(*v, *cap * sizeof(size_t));
}

/* The global cell of a particle's reference position. */
static void cell_of(const struct sph_sim *s, size_t i, int *col, int *row) {
  *col = grid_column_of(&s->grid, s->p.xr[0][i]);
  *row = grid_row_of(&s->grid, s->p.xr[1][i]);
}

/* Cells come from the reference positions xr (= x at a normal rebuild). */
static void set_owned_cells(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  for (size_t i = 0; i < p->n; i++) {
    int col, row;
    cell_of(s, i, &col, &row);
    const int lc = grid_local_cell(g, col, row);
    if (lc < 0 || lc >= g->ncells_owned)
      sph_error("owned particle %lld at (%g, %g) is in cell (%d, %d) outside the rank's "
                "columns %d..%d, rows %d..%d", (long long)p->gid[i], p->x[0][i], p->x[1][i],
                col, row, g->col_lo, g->col_hi - 1, g->row_lo, g->row_hi - 1);
    p->cell[i] = lc;
  }
}

/* The distinct ranks of the current links but this one, ascending: the
 * neighbours, the same relation on both ends (links are symmetric). */
static int neighbour_ranks(const struct sph_sim *s, int *nb) {
  const struct sph_halo *h = &s->par.halo;
  int n = 0;
  for (int k = 0; k < h->nlinks; k++) {
    const int r = h->link[k].rank;
    if (r == s->rank) continue;
    int at = n;
    for (int q = 0; q < n; q++)
      if (nb[q] >= r) { at = q; break; }
    if (at < n && nb[at] == r) continue;
    memmove(nb + at + 1, nb + at, (size_t)(n - at) * sizeof *nb);
    nb[at] = r;
    n++;
  }
  return n;
}

/* Sends the owned particles that left the rectangle to their owners. At a
 * rebuild between re-splits a particle has moved less than skin/2 since the
 * last one, so its new owner is a neighbour: counts and records go to the
 * neighbours only (no message to every rank, which at 1 024 ranks was most
 * of a rebuild, docs/parallel.md). Where any rank has a particle for a
 * rank that is not its neighbour (the first split, a re-split), all ranks
 * take the all-to-all path; one MAX reduction decides, the same on all. */
static void migrate(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  const int nr = s->nranks, rs = record_size(p);
  int *dest = sph_malloc((p->n + 1) * sizeof(int));
  int *nb = sph_malloc(((size_t)s->par.halo.nlinks + 1) * sizeof(int));
  const int nn = neighbour_ranks(s, nb);
  int far = 0;
  for (size_t i = 0; i < p->n; i++) {
    int col, row;
    cell_of(s, i, &col, &row);
    const int r = decomposition_owner(&s->par.dec, col, row);
    dest[i] = r;
    if (r != s->rank && !far) {
      far = 1;
      for (int q = 0; q < nn; q++)
        if (nb[q] == r) { far = 0; break; }
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, &far, 1, MPI_INT, MPI_MAX, s->comm);
  /* the peers: every rank, or the neighbours; slot[r] = r's place among them */
  const int np = far ? nr : nn;
  int *peer = sph_malloc(((size_t)np + 1) * sizeof(int));
  int *slot = sph_malloc((size_t)nr * sizeof(int));
  for (int r = 0; r < nr; r++) slot[r] = -1;
  for (int q = 0; q < np; q++) {
    peer[q] = far ? q : nb[q];
    slot[peer[q]] = q;
  }
  int *scount = sph_calloc((size_t)np + 1, sizeof(int)), *rcount = sph_calloc((size_t)np + 1, sizeof(int));
  int *sdisp = sph_calloc((size_t)np + 2, sizeof(int)), *rdisp = sph_calloc((size_t)np + 2, sizeof(int));
  for (size_t i = 0; i < p->n; i++)
    if (dest[i] != s->rank) scount[slot[dest[i]]]++;
  MPI_Request *req = sph_malloc((2 * (size_t)np + 1) * sizeof *req);
  int nreq = 0;
  if (far) {
    MPI_Alltoall(scount, 1, MPI_INT, rcount, 1, MPI_INT, s->comm);
  } else {
    for (int q = 0; q < np; q++) {
      MPI_Irecv(&rcount[q], 1, MPI_INT, peer[q], tag_migrate, s->comm, &req[nreq++]);
      MPI_Isend(&scount[q], 1, MPI_INT, peer[q], tag_migrate, s->comm, &req[nreq++]);
    }
    MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
  }
  for (int q = 0; q < np; q++) {
    sdisp[q + 1] = sdisp[q] + scount[q] * rs;
    rdisp[q + 1] = rdisp[q] + rcount[q] * rs;
  }
  double *sbuf = sph_malloc(((size_t)sdisp[np] + 1) * sizeof(double));
  double *rbuf = sph_malloc(((size_t)rdisp[np] + 1) * sizeof(double));
  int *fill = sph_calloc((size_t)np + 1, sizeof(int));
  size_t keep = 0;
  for (size_t i = 0; i < p->n; i++) {
    if (dest[i] != s->rank) {
      const int q = slot[dest[i]];
      pack_record(p, i, sbuf + sdisp[q] + (size_t)fill[q] * rs);
      fill[q]++;
    } else {
      if (keep != i) particles_copy(p, keep, i);
      keep++;
    }
  }
  p->n = keep;
  for (int q = 0; q < np; q++) {
    scount[q] *= rs;
    rcount[q] *= rs;
  }
  if (far) {
    MPI_Alltoallv(sbuf, scount, sdisp, MPI_DOUBLE, rbuf, rcount, rdisp, MPI_DOUBLE, s->comm);
  } else {
    nreq = 0;
    for (int q = 0; q < np; q++) {
      MPI_Irecv(rbuf + rdisp[q], rcount[q], MPI_DOUBLE, peer[q], tag_migrate + 1, s->comm,
                &req[nreq++]);
      MPI_Isend(sbuf + sdisp[q], scount[q], MPI_DOUBLE, peer[q], tag_migrate + 1, s->comm,
                &req[nreq++]);
    }
    MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
  }
  for (int k = 0; k < rdisp[np] / rs; k++) unpack_record(p, rbuf + (size_t)k * rs);
  s->par.migrated += rdisp[np] / rs;
  free(scount); free(rcount); free(sdisp); free(rdisp); free(dest); free(nb);
  free(peer); free(slot); free(req); free(sbuf); free(rbuf); free(fill);
}

/* The cells of rank `from`'s rectangle that, shifted by wrap * ncx
 * columns, lie in the ring of rank `to`'s rectangle, in `from`'s own
 * columns: box = columns [0], [1), rows [2], [3). 0 if none. Both ends
 * of a link compute it alike. */
static int ring_box(const struct sph_sim *s, int from, int to, int wrap, int box[4]) {
  const struct sph_grid *g = &s->grid;
  int a[4], b[4];
  decomposition_rect(&s->par.dec, from, a);
  decomposition_rect(&s->par.dec, to, b);
  if (from == to && wrap == 0) return 0;
  const int sh = wrap * g->ncx;
  const int c0 = a[0] + sh > b[0] - 1 ? a[0] + sh : b[0] - 1;
  const int c1 = a[1] + sh < b[1] + 1 ? a[1] + sh : b[1] + 1;
  const int rb0 = b[2] > 0 ? b[2] - 1 : 0, rb1 = b[3] < g->ncy ? b[3] + 1 : g->ncy;
  const int r0 = a[2] > rb0 ? a[2] : rb0, r1 = a[3] < rb1 ? a[3] : rb1;
  if (c0 >= c1 || r0 >= r1) return 0;
  box[0] = c0 - sh;
  box[1] = c1 - sh;
  box[2] = r0;
  box[3] = r1;
  return 1;
}

/* A list of particle indices in gid order (gids are unique, so the order is
 * total): sorted as (gid, index) pairs, since qsort passes no context. */
struct gid_index {
  int64_t gid;
  size_t i;
};
static int by_gid(const void *a, const void *b) {
  const int64_t x = ((const struct gid_index *)a)->gid, y = ((const struct gid_index *)b)->gid;
  return (x > y) - (x < y);
}
static void sort_by_gid(const struct sph_particles *p, size_t *v, size_t n) {
  struct gid_index *t = sph_malloc((n + 1) * sizeof *t);
  for (size_t k = 0; k < n; k++) t[k] = (struct gid_index){p->gid[v[k]], v[k]};
  qsort(t, n, sizeof *t, by_gid);
  for (size_t k = 0; k < n; k++) v[k] = t[k].i;
  free(t);
}

/* The wall particles of a list, in its order. */
static void wall_list(const struct sph_particles *p, const size_t *v, size_t n, size_t **w,
                      size_t *nw, size_t *cap) {
  ensure_idx(w, cap, n + 1);
  *nw = 0;
  for (size_t k = 0; k < n; k++)
    if (p->kind[v[k]] == sph_kind_wall) (*w)[(*nw)++] = v[k];
}

static struct sph_halo_link *add_link(struct sph_halo *h, int rank, int wrap) {
  if (h->nlinks == h->cap_links) {
    const int old = h->cap_links;
    h->cap_links = old ? 2 * old : 8;
    h->link = sph_realloc(h->link, (size_t)h->cap_links * sizeof *h->link);
    memset(h->link + old, 0, (size_t)(h->cap_links - old) * sizeof *h->link);
    h->req = sph_realloc(h->req, 2 * (size_t)h->cap_links * sizeof *h->req);
  }
  struct sph_halo_link *l = &h->link[h->nlinks++];
  l->rank = rank;
  l->wrap = wrap;
  l->nsend = l->nrecv = 0;
  return l;
}

static int find_link(const struct sph_halo *h, int rank, int wrap) {
  for (int k = 0; k < h->nlinks; k++)
    if (h->link[k].rank == rank && h->link[k].wrap == wrap) return k;
  return -1;
}

/* The links of this rank and the particles it sends on each (its owned
 * particles in the box, in gid order). A link exists where a box is
 * non-empty in either direction; boxes are symmetric in their existence
 * (a cell of A in B's ring means a cell of B in A's ring), so both ends
 * list the same links. */
static void find_links(struct sph_sim *s) {
  struct sph_halo *h = &s->par.halo;
  const struct sph_grid *g = &s->grid;
  struct sph_particles *p = &s->p;
  h->nlinks = 0;
  const int wmax = g->periodic_x ? 1 : 0;
  for (int r = 0; r < s->nranks; r++)
    for (int w = -wmax; w <= wmax; w++) {
      int box[4], rbox[4];
      const int out = ring_box(s, s->rank, r, w, box);
      const int in = ring_box(s, r, s->rank, w, rbox);
      if (!out && !in) continue;
      struct sph_halo_link *l = add_link(h, r, w);
      if (!out) continue;
      size_t n = 0;
      for (int c = box[0]; c < box[1]; c++)
        for (int y = box[2]; y < box[3]; y++) {
          const int lc = grid_local_cell(g, c, y);
          n += g->cell_start[lc + 1] - g->cell_start[lc];
        }
      ensure_idx(&l->send, &l->cap_send, n + 1);
      for (int c = box[0]; c < box[1]; c++)
        for (int y = box[2]; y < box[3]; y++) {
          const int lc = grid_local_cell(g, c, y);
          for (size_t i = g->cell_start[lc]; i < g->cell_start[lc + 1]; i++) l->send[l->nsend++] = i;
        }
      sort_by_gid(p, l->send, l->nsend);
    }
}

/* Ghost records to and from every link; the received ones get their ring
 * cell (their owner's cell shifted by the link's wrap). */
static void exchange_ghosts(struct sph_sim *s) {
  struct sph_halo *h = &s->par.halo;
  struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  const int rs = record_size(p), nl = h->nlinks;
  int *scnt = sph_calloc((size_t)nl + 1, sizeof(int)), *rcnt = sph_calloc((size_t)nl + 1, sizeof(int));
  int nreq = 0;
  for (int k = 0; k < nl; k++) {
    const struct sph_halo_link *l = &h->link[k];
    scnt[k] = (int)l->nsend;
    MPI_Irecv(&rcnt[k], 1, MPI_INT, l->rank, tag_count + l->wrap + 1, s->comm, &h->req[nreq++]);
    MPI_Isend(&scnt[k], 1, MPI_INT, l->rank, tag_count + l->wrap + 1, s->comm, &h->req[nreq++]);
  }
  MPI_Waitall(nreq, h->req, MPI_STATUSES_IGNORE);
  size_t *soff = sph_calloc((size_t)nl + 1, sizeof(size_t)), *roff = sph_calloc((size_t)nl + 1, sizeof(size_t));
  for (int k = 0; k < nl; k++) {
    soff[k + 1] = soff[k] + (size_t)scnt[k] * rs;
    roff[k + 1] = roff[k] + (size_t)rcnt[k] * rs;
  }
  double *sbuf = sph_malloc((soff[nl] + 1) * sizeof(double));
  double *rbuf = sph_malloc((roff[nl] + 1) * sizeof(double));
  for (int k = 0; k < nl; k++)
    for (int q = 0; q < scnt[k]; q++) pack_record(p, h->link[k].send[q], sbuf + soff[k] + (size_t)q * rs);
  nreq = 0;
  for (int k = 0; k < nl; k++) {
    const struct sph_halo_link *l = &h->link[k];
    MPI_Irecv(rbuf + roff[k], rcnt[k] * rs, MPI_DOUBLE, l->rank, tag_record + l->wrap + 1, s->comm,
              &h->req[nreq++]);
    MPI_Isend(sbuf + soff[k], scnt[k] * rs, MPI_DOUBLE, l->rank, tag_record + l->wrap + 1, s->comm,
              &h->req[nreq++]);
  }
  MPI_Waitall(nreq, h->req, MPI_STATUSES_IGNORE);
  for (int k = 0; k < nl; k++) {
    const double shift = h->link[k].wrap * g->length[0];
    for (int q = 0; q < rcnt[k]; q++) {
      const size_t i = unpack_record(p, rbuf + roff[k] + (size_t)q * rs);
      int col, row;
      cell_of(s, i, &col, &row); /* the owner's cell, before the shift */
      const int lc = grid_local_cell(g, col + h->link[k].wrap * g->ncx, row);
      if (lc < g->ncells_owned)
        sph_error("internal: ghost %lld from rank %d lands in cell (%d, %d), not in the ring",
                  (long long)p->gid[i], h->link[k].rank, col, row);
      p->owned[i] = 0;
      p->x[0][i] += shift;
      p->xr[0][i] += shift;
      p->cell[i] = lc;
    }
  }
  free(scnt); free(rcnt); free(soff); free(roff); free(sbuf); free(rbuf);
}

/* After the final sort: each link's received ghosts (those whose ring cell
 * its rank owns under its wrap) in gid order, the send lists at their new
 * indices, and the wall sub-lists. */
static void index_links(struct sph_sim *s, const size_t *old_to_new) {
  struct sph_halo *h = &s->par.halo;
  struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  for (int k = 0; k < h->nlinks; k++) {
    struct sph_halo_link *l = &h->link[k];
    for (size_t q = 0; q < l->nsend; q++) l->send[q] = old_to_new[l->send[q]];
    l->nrecv = 0;
  }
  for (size_t i = p->n_owned; i < p->n; i++) {
    int col, row;
    grid_global_cell(g, p->cell[i], &col, &row);
    const int wc = ((col % g->ncx) + g->ncx) % g->ncx, wrap = (col - wc) / g->ncx;
    const int k = find_link(h, decomposition_owner(&s->par.dec, wc, row), wrap);
    if (k < 0) sph_error("internal: ghost %lld has no link", (long long)p->gid[i]);
    struct sph_halo_link *l = &h->link[k];
    ensure_idx(&l->recv, &l->cap_recv, l->nrecv + 1);
    l->recv[l->nrecv++] = i;
  }
  for (int k = 0; k < h->nlinks; k++) {
    struct sph_halo_link *l = &h->link[k];
    sort_by_gid(p, l->recv, l->nrecv);
    wall_list(p, l->send, l->nsend, &l->send_w, &l->nsend_w, &l->cap_send_w);
    wall_list(p, l->recv, l->nrecv, &l->recv_w, &l->nrecv_w, &l->cap_recv_w);
  }
}

void halo_rebuild(struct sph_sim *s) { halo_rebuild_from(s, 0); }

void halo_rebuild_from(struct sph_sim *s, int keep_reference) {
  struct sph_particles *p = &s->p;
  struct sph_grid *g = &s->grid;
  /* 1. drop ghosts */
  size_t keep = 0;
  for (size_t i = 0; i < p->n; i++)
    if (p->owned[i]) {
      if (keep != i) particles_copy(p, keep, i);
      keep++;
    }
  p->n = keep;
  /* 2. periodic wrap (the same operation on every decomposition) */
  if (g->periodic_x && !keep_reference) {
    const double x0 = g->origin[0], L = g->length[0];
    for (size_t i = 0; i < p->n; i++) {
      double sh = 0.0;
      if (p->x[0][i] < x0) sh = L;
      else if (p->x[0][i] >= x0 + L) sh = -L;
      if (sh != 0.0) {
        p->x[0][i] += sh;
        p->x0[0][i] += sh;
      }
    }
  }
  /* 3. migration, 4. sort the owned particles */
  if (!keep_reference)
    for (size_t i = 0; i < p->n; i++) {
      p->xr[0][i] = p->x[0][i];
      p->xr[1][i] = p->x[1][i];
    }
  if (s->nranks > 1) migrate(s);
  set_owned_cells(s);
  grid_sort_particles(g, p);
  p->n_owned = p->n;

  /* 5. ghosts: the owned cells in each neighbour's ring, to it */
  find_links(s);
  exchange_ghosts(s);
  /* 6. one sort for all: owned (unmoved: they are sorted), then the ring */
  const size_t n_before = p->n;
  grid_sort_particles(g, p);
  size_t *old_to_new = sph_malloc((n_before + 1) * sizeof(size_t));
  for (size_t i = 0; i < n_before; i++) old_to_new[g->scratch[i]] = i;
  index_links(s, old_to_new);
  free(old_to_new);
  s->rebuilds++;
  const struct sph_rates_in ri = sph_rates_input(s);
  sph_rates_reserve(&ri);
  /* 7. the neighbour lists of the new order, valid while every particle is
   * within skin/2 of xr (rounding margin on the radius); with a restart's
   * kept reference that is checked here */
  s->nlist.valid = 0;
  if (s->skin > 0.0 && nlist_enabled()) {
    const double supp = s->kern.support;
    nlist_build(&s->nlist, g, p, sim_owned_begin(s), sim_owned_end(s),
                (supp + s->skin) * (1.0 + 1e-6), supp);
    double d2 = 0.0;
    for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++) {
      const double dx = p->x[0][i] - p->xr[0][i], dy = p->x[1][i] - p->xr[1][i];
      if (dx * dx + dy * dy > d2) d2 = dx * dx + dy * dy;
    }
    MPI_Allreduce(MPI_IN_PLACE, &d2, 1, MPI_DOUBLE, MPI_MAX, s->comm);
    s->nlist.valid = 2.0 * sqrt(d2) < s->skin;
  }
}

/* The fields of the per-step exchanges: what the neighbours read of a
 * ghost (state: every particle), and of a wall particle once its stress is
 * extrapolated (walls: wall particles only). */
static const enum sph_field state_fields[] = {
    sph_field_x_0, sph_field_x_1, sph_field_v_0, sph_field_v_1, sph_field_rho,
    sph_field_sig_0, sph_field_sig_1, sph_field_sig_2, sph_field_sig_3};
static const enum sph_field wall_fields[] = {
    sph_field_rho, sph_field_sig_0, sph_field_sig_1, sph_field_sig_2, sph_field_sig_3,
    sph_field_vw_0, sph_field_vw_1};
#define NFIELDS(a) ((int)(sizeof(a) / sizeof((a)[0])))

static int field_list(int fields, const enum sph_field **list) {
  *list = fields == halo_state ? state_fields : wall_fields;
  return fields == halo_state ? NFIELDS(state_fields) : NFIELDS(wall_fields);
}


/* Packs the listed particles' fields and posts the non-blocking sends and
 * receives of every link; halo_wait completes them and unpacks into the
 * ghosts. Between the two, interior work proceeds. */
void halo_post(struct sph_sim *s, int fields) {
  struct sph_particles *p = &s->p;
  struct sph_halo *h = &s->par.halo;
  const enum sph_field *list;
  const int nf = field_list(fields, &list);
  const int tag = fields == halo_state ? tag_state : tag_walls;
  double *arr[SPH_MAX_FIELDS];
  for (int f = 0; f < nf; f++) arr[f] = particles_field(p, list[f]);
  h->nreq = 0;
  for (int k = 0; k < h->nlinks; k++) {
    struct sph_halo_link *l = &h->link[k];
    const size_t *sv = fields == halo_state ? l->send : l->send_w;
    const size_t ns = fields == halo_state ? l->nsend : l->nsend_w;
    const size_t nr = fields == halo_state ? l->nrecv : l->nrecv_w;
    ensure(&l->sendbuf, &l->sendcap, ns * nf + 1);
    ensure(&l->recvbuf, &l->recvcap, nr * nf + 1);
    double *buf = l->sendbuf;
    for (size_t q = 0; q < ns; q++)
      for (int f = 0; f < nf; f++) *buf++ = arr[f][sv[q]];
    MPI_Irecv(l->recvbuf, (int)(nr * nf), MPI_DOUBLE, l->rank, tag + l->wrap + 1, s->comm,
              &h->req[h->nreq++]);
    MPI_Isend(l->sendbuf, (int)(ns * nf), MPI_DOUBLE, l->rank, tag + l->wrap + 1, s->comm,
              &h->req[h->nreq++]);
    h->bytes_sent += (double)(ns * nf * sizeof(double));
  }
}

static void halo_unpack(struct sph_sim *s, int fields) {
  struct sph_particles *p = &s->p;
  struct sph_halo *h = &s->par.halo;
  const enum sph_field *list;
  const int nf = field_list(fields, &list);
  double *arr[SPH_MAX_FIELDS];
  for (int f = 0; f < nf; f++) arr[f] = particles_field(p, list[f]);
  for (int k = 0; k < h->nlinks; k++) {
    const struct sph_halo_link *l = &h->link[k];
    const size_t *rv = fields == halo_state ? l->recv : l->recv_w;
    const size_t nr = fields == halo_state ? l->nrecv : l->nrecv_w;
    const double shift = fields == halo_state ? l->wrap * s->grid.length[0] : 0.0;
    const double *buf = l->recvbuf;
    for (size_t q = 0; q < nr; q++) {
      for (int f = 0; f < nf; f++) arr[f][rv[q]] = *buf++;
      if (fields == halo_state) p->x[0][rv[q]] += shift;
    }
  }
  h->nreq = 0;
}

void halo_wait(struct sph_sim *s, int fields) {
  struct sph_halo *h = &s->par.halo;
  MPI_Waitall(h->nreq, h->req, MPI_STATUSES_IGNORE);
  halo_unpack(s, fields);
}

int halo_test(struct sph_sim *s, int fields) {
  struct sph_halo *h = &s->par.halo;
  int done = 1;
  if (h->nreq > 0) MPI_Testall(h->nreq, h->req, &done, MPI_STATUSES_IGNORE);
  if (done) halo_unpack(s, fields);
  return done;
}

void halo_exchange(struct sph_sim *s, int fields) {
  halo_post(s, fields);
  halo_wait(s, fields);
}

void halo_exchange_values(struct sph_sim *s, double *val, int w) {
  struct sph_halo *h = &s->par.halo;
  const int nl = h->nlinks;
  double **sb = sph_calloc((size_t)nl + 1, sizeof *sb), **rb = sph_calloc((size_t)nl + 1, sizeof *rb);
  int nreq = 0;
  for (int k = 0; k < nl; k++) {
    const struct sph_halo_link *l = &h->link[k];
    sb[k] = sph_malloc((l->nsend * w + 1) * sizeof(double));
    rb[k] = sph_malloc((l->nrecv * w + 1) * sizeof(double));
    for (size_t q = 0; q < l->nsend; q++)
      memcpy(sb[k] + q * w, val + l->send[q] * w, (size_t)w * sizeof(double));
    MPI_Irecv(rb[k], (int)(l->nrecv * w), MPI_DOUBLE, l->rank, tag_values + l->wrap + 1, s->comm,
              &h->req[nreq++]);
    MPI_Isend(sb[k], (int)(l->nsend * w), MPI_DOUBLE, l->rank, tag_values + l->wrap + 1, s->comm,
              &h->req[nreq++]);
  }
  MPI_Waitall(nreq, h->req, MPI_STATUSES_IGNORE);
  for (int k = 0; k < nl; k++) {
    const struct sph_halo_link *l = &h->link[k];
    for (size_t q = 0; q < l->nrecv; q++)
      memcpy(val + l->recv[q] * w, rb[k] + q * w, (size_t)w * sizeof(double));
    free(sb[k]);
    free(rb[k]);
  }
  free(sb);
  free(rb);
}

void halo_free(struct sph_halo *h) {
  for (int k = 0; k < h->cap_links; k++) {
    struct sph_halo_link *l = &h->link[k];
    free(l->send); free(l->recv); free(l->send_w); free(l->recv_w);
    free(l->sendbuf); free(l->recvbuf);
  }
  free(h->link);
  free(h->req);
  memset(h, 0, sizeof *h);
}
