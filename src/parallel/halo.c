/* Ghost particles and migration between ranks. Each rank owns a slab of
 * cell columns and keeps one halo column on each side, filled with copies
 * of the neighbour's boundary column (or with periodic images). Both sides
 * hold those particles sorted by (cell, gid), so after a rebuild a per-step
 * exchange is a contiguous pack and unpack of a few fields. */
#include "sandsph/parallel/halo.h"

#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/sph/rates.h"

enum { tag_rightward = 101, tag_leftward = 102, tag_count = 103 };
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

static int owner_of_column(const struct sph_sim *s, int col) {
  int lo = 0, hi = s->nranks - 1;
  while (lo < hi) {
    int mid = (lo + hi + 1) / 2;
    if (s->par.col_bounds[mid] <= col) lo = mid; else hi = mid - 1;
  }
  return lo;
}

/* Cells come from the reference positions xr (= x at a normal rebuild). */
static void set_owned_cells(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  for (size_t i = 0; i < p->n; i++) {
    int col = grid_column_of(g, p->xr[0][i]);
    int lc = col - g->col_lo + 1;
    if (lc < 1 || lc > g->ncx_local - 2)
      sph_error("owned particle %lld at x = %g is in column %d outside the "
                "rank's columns %d..%d", (long long)p->gid[i], p->x[0][i], col,
                g->col_lo, g->col_hi - 1);
    p->cell[i] = lc * g->ncy + grid_row_of(g, p->xr[1][i]);
  }
}

/* Sends the owned particles that left the slab to their owners. */
static void migrate(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  const int nr = s->nranks, rs = record_size(p);
  int *scount = sph_calloc(nr, sizeof(int)), *rcount = sph_calloc(nr, sizeof(int));
  int *sdisp = sph_calloc(nr + 1, sizeof(int)), *rdisp = sph_calloc(nr + 1, sizeof(int));
  int *dest = sph_malloc((p->n + 1) * sizeof(int));
  for (size_t i = 0; i < p->n; i++) {
    int r = owner_of_column(s, grid_column_of(&s->grid, p->xr[0][i]));
    dest[i] = r;
    if (r != s->rank) scount[r]++;
  }
  MPI_Alltoall(scount, 1, MPI_INT, rcount, 1, MPI_INT, s->comm);
  for (int r = 0; r < nr; r++) {
    sdisp[r + 1] = sdisp[r] + scount[r] * rs;
    rdisp[r + 1] = rdisp[r] + rcount[r] * rs;
  }
  double *sbuf = sph_malloc((sdisp[nr] + 1) * sizeof(double));
  double *rbuf = sph_malloc((rdisp[nr] + 1) * sizeof(double));
  int *fill = sph_calloc(nr, sizeof(int));
  size_t keep = 0;
  for (size_t i = 0; i < p->n; i++) {
    if (dest[i] != s->rank) {
      pack_record(p, i, sbuf + sdisp[dest[i]] + (size_t)fill[dest[i]] * rs);
      fill[dest[i]]++;
    } else {
      if (keep != i) particles_copy(p, keep, i);
      keep++;
    }
  }
  p->n = keep;
  for (int r = 0; r < nr; r++) {
    scount[r] *= rs;
    rcount[r] *= rs;
  }
  MPI_Alltoallv(sbuf, scount, sdisp, MPI_DOUBLE, rbuf, rcount, rdisp, MPI_DOUBLE,
                s->comm);
  for (int k = 0; k < rdisp[nr] / rs; k++) unpack_record(p, rbuf + (size_t)k * rs);
  s->par.migrated += rdisp[nr] / rs;
  free(scount); free(rcount); free(sdisp); free(rdisp); free(dest);
  free(sbuf); free(rbuf); free(fill);
}

void halo_rebuild(struct sph_sim *s) { halo_rebuild_from(s, 0); }

void halo_rebuild_from(struct sph_sim *s, int keep_reference) {
  struct sph_particles *p = &s->p;
  struct sph_grid *g = &s->grid;
  struct sph_halo *h = &s->par.halo;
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

  /* 5. ghosts: boundary columns to the neighbours */
  const int ncy = g->ncy;
  size_t col_first_b = g->cell_start[ncy], col_first_e = g->cell_start[2 * ncy];
  size_t col_last_b = g->cell_start[(g->ncx_local - 2) * ncy];
  size_t col_last_e = g->cell_start[(g->ncx_local - 1) * ncy];
  h->nb_rank[0] = h->nb_rank[1] = -1;
  h->shift[0] = h->shift[1] = 0.0;
  if (g->col_lo > 0) h->nb_rank[0] = s->rank - 1;
  else if (g->periodic_x) { h->nb_rank[0] = s->nranks - 1; h->shift[0] = -g->length[0]; }
  if (g->col_hi < g->ncx) h->nb_rank[1] = s->rank + 1;
  else if (g->periodic_x) { h->nb_rank[1] = 0; h->shift[1] = g->length[0]; }

  const int rs = record_size(p);
  size_t sb[2] = {col_first_b, col_last_b}, se[2] = {col_first_e, col_last_e};
  int scnt[2] = {0, 0}, rcnt[2] = {0, 0};
  MPI_Request req[8];
  int nreq = 0;
  for (int side = 0; side < 2; side++) {
    if (h->nb_rank[side] < 0) continue;
    scnt[side] = (int)(se[side] - sb[side]);
    int tag = side == 0 ? tag_leftward : tag_rightward;
    int rtag = side == 0 ? tag_rightward : tag_leftward;
    MPI_Irecv(&rcnt[side], 1, MPI_INT, h->nb_rank[side], rtag + 10, s->comm, &req[nreq++]);
    MPI_Isend(&scnt[side], 1, MPI_INT, h->nb_rank[side], tag + 10, s->comm, &req[nreq++]);
  }
  MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
  nreq = 0;
  double *sbuf[2], *rbuf[2];
  for (int side = 0; side < 2; side++) {
    sbuf[side] = sph_malloc(((size_t)scnt[side] * rs + 1) * sizeof(double));
    rbuf[side] = sph_malloc(((size_t)rcnt[side] * rs + 1) * sizeof(double));
    for (int k = 0; k < scnt[side]; k++) pack_record(p, sb[side] + k, sbuf[side] + (size_t)k * rs);
  }
  for (int side = 0; side < 2; side++) {
    if (h->nb_rank[side] < 0) continue;
    int tag = side == 0 ? tag_leftward : tag_rightward;
    int rtag = side == 0 ? tag_rightward : tag_leftward;
    MPI_Irecv(rbuf[side], rcnt[side] * rs, MPI_DOUBLE, h->nb_rank[side], rtag, s->comm, &req[nreq++]);
    MPI_Isend(sbuf[side], scnt[side] * rs, MPI_DOUBLE, h->nb_rank[side], tag, s->comm, &req[nreq++]);
  }
  MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
  for (int side = 0; side < 2; side++) {
    int lc = side == 0 ? 0 : g->ncx_local - 1;
    for (int k = 0; k < rcnt[side]; k++) {
      size_t i = unpack_record(p, rbuf[side] + (size_t)k * rs);
      p->owned[i] = 0;
      p->x[0][i] += h->shift[side];
      p->xr[0][i] += h->shift[side];
      p->cell[i] = lc * ncy + grid_row_of(g, p->xr[1][i]);
    }
    free(sbuf[side]);
    free(rbuf[side]);
  }
  /* 6. one sort for all: left ghosts, owned, right ghosts */
  grid_sort_particles(g, p);
  h->send_begin[0] = g->cell_start[ncy];
  h->send_end[0] = g->cell_start[2 * ncy];
  h->send_begin[1] = g->cell_start[(g->ncx_local - 2) * ncy];
  h->send_end[1] = g->cell_start[(g->ncx_local - 1) * ncy];
  h->recv_begin[0] = 0;
  h->recv_end[0] = g->cell_start[ncy];
  h->recv_begin[1] = g->cell_start[(g->ncx_local - 1) * ncy];
  h->recv_end[1] = g->cell_start[g->ncells];
  s->rebuilds++;
  sph_rates_reserve(s);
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

static int pack_fields(const struct sph_particles *p, int fields, size_t b,
                       size_t e, double *buf) {
  const enum sph_field *list;
  const int nf = field_list(fields, &list);
  double *arr[SPH_MAX_FIELDS];
  for (int f = 0; f < nf; f++) arr[f] = particles_field(p, list[f]);
  int n = 0;
  for (size_t i = b; i < e; i++) {
    if (fields == halo_walls && p->kind[i] != sph_kind_wall) continue;
    for (int f = 0; f < nf; f++) buf[n++] = arr[f][i];
  }
  return n;
}

/* shift: added to x of the state (periodic images). */
static void unpack_fields(struct sph_particles *p, int fields, size_t b,
                          size_t e, const double *buf, double shift) {
  const enum sph_field *list;
  const int nf = field_list(fields, &list);
  double *arr[SPH_MAX_FIELDS];
  for (int f = 0; f < nf; f++) arr[f] = particles_field(p, list[f]);
  int n = 0;
  for (size_t i = b; i < e; i++) {
    if (fields == halo_walls && p->kind[i] != sph_kind_wall) continue;
    for (int f = 0; f < nf; f++) arr[f][i] = buf[n++];
    if (fields == halo_state) p->x[0][i] += shift;
  }
}

/* Packs the boundary columns and posts the non-blocking sends and receives;
 * halo_wait completes them and unpacks into the halo columns. Between the
 * two, interior work proceeds. */
void halo_post(struct sph_sim *s, int fields) {
  struct sph_particles *p = &s->p;
  struct sph_halo *h = &s->par.halo;
  const enum sph_field *list;
  const int per = field_list(fields, &list);
  h->nreq = 0;
  for (int side = 0; side < 2; side++) {
    if (h->nb_rank[side] < 0) continue;
    ensure(&h->sendbuf[side], &h->sendcap[side], (h->send_end[side] - h->send_begin[side]) * per + 1);
    ensure(&h->recvbuf[side], &h->recvcap[side], (h->recv_end[side] - h->recv_begin[side]) * per + 1);
    int slen = pack_fields(p, fields, h->send_begin[side], h->send_end[side], h->sendbuf[side]);
    int tag = side == 0 ? tag_leftward : tag_rightward;
    int rtag = side == 0 ? tag_rightward : tag_leftward;
    MPI_Irecv(h->recvbuf[side], (int)h->recvcap[side], MPI_DOUBLE, h->nb_rank[side], rtag,
              s->comm, &h->req[h->nreq++]);
    MPI_Isend(h->sendbuf[side], slen, MPI_DOUBLE, h->nb_rank[side], tag, s->comm,
              &h->req[h->nreq++]);
    h->bytes_sent += slen * sizeof(double);
  }
}

static void halo_unpack(struct sph_sim *s, int fields) {
  struct sph_particles *p = &s->p;
  struct sph_halo *h = &s->par.halo;
  h->nreq = 0;
  for (int side = 0; side < 2; side++) {
    if (h->nb_rank[side] < 0) continue;
    unpack_fields(p, fields, h->recv_begin[side], h->recv_end[side], h->recvbuf[side],
                  fields == halo_state ? h->shift[side] : 0.0);
  }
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

void halo_free(struct sph_halo *h) {
  for (int side = 0; side < 2; side++) {
    free(h->sendbuf[side]);
    free(h->recvbuf[side]);
  }
  memset(h, 0, sizeof *h);
}
