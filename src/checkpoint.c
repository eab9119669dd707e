/* Checkpoint files: every particle array of the owned particles (written
 * collectively at per-rank offsets) plus the scalar run state, with the
 * resolved config and the program version as attributes. A file becomes
 * visible under its final name only once complete (written as .tmp,
 * closed, fsynced, renamed), so a run killed mid-write leaves the previous
 * checkpoint as the newest valid one. */
#include "sandsph/checkpoint.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sandsph/error.h"
#include "sandsph/simulation.h"
#include "version.h"

#define CKPT_FORMAT "sandsph-checkpoint-1"

/* Scalar state, stored as one double array (exact for the integers used). */
enum {
  C_STAGE, C_STEP, C_TOTAL_STEPS, C_TIME, C_DT, C_VMAX, C_AMAX, C_DAMPING, C_SHORTENING,
  C_REBUILDS, C_REBALANCES, C_MIGRATED, C_NEXT_SH, C_NEXT_T, C_NSNAP, C_NEXT_CKPT_T,
  C_NRANKS, C_COUNT
};

static void state_pack(const struct sph_sim *s, double *v) {
  v[C_STAGE] = s->stage;
  v[C_STEP] = (double)s->step;
  v[C_TOTAL_STEPS] = (double)s->total_steps;
  v[C_TIME] = s->time;
  v[C_DT] = s->dt;
  v[C_VMAX] = s->v_max;
  v[C_AMAX] = s->a_max;
  v[C_DAMPING] = s->damping;
  v[C_SHORTENING] = s->shortening;
  v[C_REBUILDS] = (double)s->rebuilds;
  v[C_REBALANCES] = (double)s->rebalances;
  v[C_MIGRATED] = 0;
  v[C_NEXT_SH] = s->next_snap_shortening;
  v[C_NEXT_T] = s->next_snap_time;
  v[C_NSNAP] = s->snapshots_written;
  v[C_NEXT_CKPT_T] = s->next_ckpt_time;
  v[C_NRANKS] = s->nranks;
}

static void state_unpack(struct sph_sim *s, const double *v) {
  s->stage = (int)v[C_STAGE];
  s->step = (long)v[C_STEP];
  s->total_steps = (long)v[C_TOTAL_STEPS];
  s->time = v[C_TIME];
  s->dt = v[C_DT];
  s->v_max = v[C_VMAX];
  s->a_max = v[C_AMAX];
  s->damping = v[C_DAMPING];
  s->shortening = v[C_SHORTENING];
  s->rebuilds = (long)v[C_REBUILDS];
  s->rebalances = (long)v[C_REBALANCES];
  s->next_snap_shortening = v[C_NEXT_SH];
  s->next_snap_time = v[C_NEXT_T];
  s->snapshots_written = (int)v[C_NSNAP];
  s->next_ckpt_time = v[C_NEXT_CKPT_T];
  s->last_ckpt_step = s->total_steps;
}



static int h5ok(herr_t r) { return r >= 0; }

static int write_attr_string(hid_t loc, const char *name, const char *text) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, strlen(text) + 1);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  int ok = a >= 0 && h5ok(H5Awrite(a, t, text));
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  return ok;
}

static char *read_attr_string(hid_t loc, const char *name) {
  if (H5Aexists(loc, name) <= 0) return NULL;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  size_t n = H5Tget_size(t);
  char *buf = sph_calloc(n + 1, 1);
  hid_t mt = H5Tcopy(H5T_C_S1);
  H5Tset_size(mt, n);
  H5Aread(a, mt, buf);
  H5Tclose(mt);
  H5Tclose(t);
  H5Aclose(a);
  return buf;
}

/* Writes one column of n values of type mtype at this rank's offset. */
static int write_column(hid_t file, const char *name, hid_t ftype, hid_t mtype, const void *buf,
                        hsize_t total, hsize_t offset, hsize_t n, hid_t dxpl) {
  hid_t fs = H5Screate_simple(1, &total, NULL);
  hid_t d = H5Dcreate2(file, name, ftype, fs, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (d < 0) { H5Sclose(fs); return 0; }
  hid_t ms = H5Screate_simple(1, &n, NULL);
  if (n > 0) H5Sselect_hyperslab(fs, H5S_SELECT_SET, &offset, NULL, &n, NULL);
  else { H5Sselect_none(fs); H5Sselect_none(ms); }
  int ok = h5ok(H5Dwrite(d, mtype, ms, fs, dxpl, buf));
  H5Sclose(ms);
  H5Sclose(fs);
  H5Dclose(d);
  return ok;
}

static int read_column(hid_t file, const char *name, hid_t mtype, void *buf, hsize_t offset,
                       hsize_t n, hid_t dxpl) {
  hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  if (d < 0) return 0;
  hid_t fs = H5Dget_space(d);
  hid_t ms = H5Screate_simple(1, &n, NULL);
  if (n > 0) H5Sselect_hyperslab(fs, H5S_SELECT_SET, &offset, NULL, &n, NULL);
  else { H5Sselect_none(fs); H5Sselect_none(ms); }
  int ok = h5ok(H5Dread(d, mtype, ms, fs, dxpl, buf));
  H5Sclose(ms);
  H5Sclose(fs);
  H5Dclose(d);
  return ok;
}

static int mkdir_p(const char *dir) {
  char tmp[SPH_PATH_MAX + 64];
  snprintf(tmp, sizeof tmp, "%s", dir);
  for (char *q = tmp + 1; *q; q++)
    if (*q == '/') {
      *q = 0;
      if (mkdir(tmp, 0777) && errno != EEXIST) return -1;
      *q = '/';
    }
  return mkdir(tmp, 0777) && errno != EEXIST ? -1 : 0;
}

static int ckpt_name_cmp(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Sorted list of complete-looking checkpoint names in dir (caller frees). */
static int list_checkpoints(const char *dir, char ***names) {
  DIR *d = opendir(dir);
  *names = NULL;
  if (!d) return 0;
  int n = 0, cap = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    size_t L = strlen(e->d_name);
    if (strncmp(e->d_name, "ckpt_", 5) || L < 9 || strcmp(e->d_name + L - 3, ".h5")) continue;
    if (n == cap) {
      cap = cap ? 2 * cap : 16;
      *names = sph_realloc(*names, cap * sizeof(char *));
    }
    (*names)[n] = sph_malloc(L + 1);
    memcpy((*names)[n++], e->d_name, L + 1);
  }
  closedir(d);
  qsort(*names, n, sizeof(char *), ckpt_name_cmp);
  return n;
}

int checkpoint_write(struct sph_sim *s, const char *run_dir, const char *config_text) {
  struct sph_particles *p = &s->p;
  char dir[SPH_PATH_MAX + 32], path[SPH_PATH_MAX + 64], tmp[SPH_PATH_MAX + 72];
  snprintf(dir, sizeof dir, "%s/checkpoints", run_dir);
  snprintf(path, sizeof path, "%s/ckpt_%010ld.h5", dir, s->total_steps);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  int status = 0;
  if (s->rank == 0 && mkdir_p(dir)) {
    fprintf(stderr, "[0] error: cannot create %s: %s\n", dir, strerror(errno));
    status = 1;
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, s->comm);
  if (status) return 1;

  const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
  long long nloc = (long long)(e - b), off = 0, total = 0;
  MPI_Exscan(&nloc, &off, 1, MPI_LONG_LONG, MPI_SUM, s->comm);
  if (s->rank == 0) off = 0;
  MPI_Allreduce(&nloc, &total, 1, MPI_LONG_LONG, MPI_SUM, s->comm);

  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, s->comm, MPI_INFO_NULL);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  hid_t file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  int ok = file >= 0;
  hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  if (ok) {
    double **arr[SPH_MAX_FIELDS];
    int nd = particles_double_arrays(p, arr);
    const char *const *names = particles_double_field_names();
    /* fault injection for the tests: die half-way through the Nth checkpoint */
    static int written = 0;
    const char *kill_at = getenv("SANDSPH_FAULT_KILL_IN_CHECKPOINT");
    int die = kill_at && atoi(kill_at) == ++written;
    for (int f = 0; f < nd && ok; f++) {
      ok = write_column(file, names[f], H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, *arr[f] + b,
                        (hsize_t)total, (hsize_t)off, (hsize_t)nloc, dxpl);
      if (die && f == nd / 2) {
        H5Fflush(file, H5F_SCOPE_GLOBAL);
        raise(SIGKILL);
      }
    }
    ok = ok && write_column(file, "gid", H5T_STD_I64LE, H5T_NATIVE_INT64, p->gid + b,
                            (hsize_t)total, (hsize_t)off, (hsize_t)nloc, dxpl);
    ok = ok && write_column(file, "kind", H5T_STD_U8LE, H5T_NATIVE_UINT8, p->kind + b,
                            (hsize_t)total, (hsize_t)off, (hsize_t)nloc, dxpl);
    ok = ok && write_column(file, "material", H5T_STD_I16LE, H5T_NATIVE_INT16, p->material + b,
                            (hsize_t)total, (hsize_t)off, (hsize_t)nloc, dxpl);
    ok = ok && write_column(file, "wall", H5T_STD_I16LE, H5T_NATIVE_INT16, p->wall + b,
                            (hsize_t)total, (hsize_t)off, (hsize_t)nloc, dxpl);
    ok = ok && write_column(file, "marker", H5T_STD_I32LE, H5T_NATIVE_INT32, p->marker + b,
                            (hsize_t)total, (hsize_t)off, (hsize_t)nloc, dxpl);
    double st[C_COUNT];
    state_pack(s, st);
    hsize_t nst = C_COUNT;
    hid_t sp = H5Screate_simple(1, &nst, NULL);
    hid_t a = H5Acreate2(file, "state", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && a >= 0 && h5ok(H5Awrite(a, H5T_NATIVE_DOUBLE, st));
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    ok = ok && write_attr_string(file, "format", CKPT_FORMAT);
    ok = ok && write_attr_string(file, "version", SANDSPH_GIT_VERSION);
    ok = ok && write_attr_string(file, "config", config_text ? config_text : "");
    ok = ok && write_attr_string(file, "complete", "yes"); /* written last */
  }
  H5Pclose(dxpl);
  if (file >= 0 && H5Fclose(file) < 0) ok = 0;
  int all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, s->comm);
  if (s->rank == 0) {
    if (all_ok) {
      int fd = open(tmp, O_RDONLY);
      if (fd < 0 || fsync(fd) != 0) all_ok = 0;
      if (fd >= 0) close(fd);
      if (all_ok && rename(tmp, path) != 0) all_ok = 0;
      int dfd = open(dir, O_RDONLY);
      if (dfd >= 0) { fsync(dfd); close(dfd); }
    }
    if (!all_ok) {
      fprintf(stderr, "[0] error: writing checkpoint %s failed (%s); the previous checkpoints "
                      "are kept\n", path, strerror(errno));
      unlink(tmp);
    } else {
      char **names;
      int n = list_checkpoints(dir, &names);
      for (int i = 0; i < n; i++) {
        if (i < n - s->cfg.ckpt_keep) {
          char old[SPH_PATH_MAX + 64];
          snprintf(old, sizeof old, "%s/%s", dir, names[i]);
          unlink(old);
        }
        free(names[i]);
      }
      free(names);
    }
  }
  MPI_Bcast(&all_ok, 1, MPI_INT, 0, s->comm);
  if (all_ok) {
    s->last_ckpt_step = s->total_steps;
    sph_message("checkpoint %s (step %ld, %lld particles)", path, s->total_steps, total);
  }
  return !all_ok;
}

static int is_complete(const char *path) {
  hid_t file = -1;
  H5E_BEGIN_TRY { file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT); }
  H5E_END_TRY;
  if (file < 0) return 0;
  char *c = read_attr_string(file, "complete");
  int ok = c && !strcmp(c, "yes");
  free(c);
  H5Fclose(file);
  return ok;
}

int checkpoint_find(const char *dir_or_file, char *path, size_t n) {
  struct stat st;
  if (stat(dir_or_file, &st) != 0) {
    fprintf(stderr, "sandsph: --restart %s: %s\n", dir_or_file, strerror(errno));
    return 1;
  }
  if (S_ISREG(st.st_mode)) {
    snprintf(path, n, "%s", dir_or_file);
    if (!is_complete(path)) {
      fprintf(stderr, "sandsph: --restart %s: not a complete sandsph checkpoint\n", dir_or_file);
      return 1;
    }
    return 0;
  }
  /* a run directory (with checkpoints/) or the checkpoints directory itself */
  char dir[SPH_PATH_MAX + 32];
  snprintf(dir, sizeof dir, "%s/checkpoints", dir_or_file);
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) snprintf(dir, sizeof dir, "%s", dir_or_file);
  char **names;
  int cnt = list_checkpoints(dir, &names), found = 0;
  for (int i = cnt - 1; i >= 0 && !found; i--) {
    snprintf(path, n, "%s/%s", dir, names[i]);
    found = is_complete(path);
  }
  for (int i = 0; i < cnt; i++) free(names[i]);
  free(names);
  if (!found) fprintf(stderr, "sandsph: --restart %s: no complete checkpoint in %s\n", dir_or_file, dir);
  return !found;
}

/* Sections whose keys may change between a checkpoint and its restart. */
static int key_may_change(const char *section, const char *key) {
  /* [time]: a run that blew up may continue with a smaller step */
  if (!strcmp(section, "output") || !strcmp(section, "checkpoint") || !strcmp(section, "parallel") ||
      !strcmp(section, "time"))
    return 1;
  if (!strcmp(section, "run"))
    return strcmp(key, "dimension") != 0; /* limits, name, progress */
  return 0;
}

struct kv { char section[160], key[64], value[1024]; };

static int parse_ini(const char *text, struct kv **out) {
  int n = 0, cap = 0;
  char section[160] = "";
  *out = NULL;
  const char *q = text;
  while (q && *q) {
    const char *eol = strchr(q, '\n');
    size_t len = eol ? (size_t)(eol - q) : strlen(q);
    char line[1400];
    if (len >= sizeof line) len = sizeof line - 1;
    memcpy(line, q, len);
    line[len] = 0;
    q = eol ? eol + 1 : NULL;
    char *l = line;
    while (*l == ' ' || *l == '\t') l++;
    if (!*l || *l == ';' || *l == '#') continue;
    if (*l == '[') {
      char *r = strchr(l, ']');
      if (r) *r = 0;
      snprintf(section, sizeof section, "%s", l + 1);
      continue;
    }
    char *eq = strchr(l, '=');
    if (!eq) continue;
    *eq = 0;
    char *k = l, *v = eq + 1;
    for (char *t = eq - 1; t >= k && (*t == ' ' || *t == '\t'); t--) *t = 0;
    while (*v == ' ' || *v == '\t') v++;
    if (n == cap) {
      cap = cap ? 2 * cap : 64;
      *out = sph_realloc(*out, cap * sizeof **out);
    }
    snprintf((*out)[n].section, sizeof(*out)[n].section, "%.159s", section);
    snprintf((*out)[n].key, sizeof(*out)[n].key, "%.63s", k);
    snprintf((*out)[n].value, sizeof(*out)[n].value, "%.1023s", v);
    n++;
  }
  return n;
}

int checkpoint_config_diff(const char *saved, const char *now, char *report, size_t n) {
  struct kv *a, *b;
  int na = parse_ini(saved, &a), nb = parse_ini(now, &b), diffs = 0;
  size_t used = 0;
  if (n) report[0] = 0;
  for (int pass = 0; pass < 2; pass++) {
    struct kv *x = pass ? b : a, *y = pass ? a : b;
    int nx = pass ? nb : na, ny = pass ? na : nb;
    for (int i = 0; i < nx; i++) {
      const char *prefix_end = strchr(x[i].section, '.');
      char sec0[160];
      snprintf(sec0, sizeof sec0, "%.*s", prefix_end ? (int)(prefix_end - x[i].section) : 159,
               x[i].section);
      if (key_may_change(sec0, x[i].key)) continue;
      int j = 0;
      while (j < ny && (strcmp(x[i].section, y[j].section) || strcmp(x[i].key, y[j].key))) j++;
      const char *va = pass ? (j < ny ? y[j].value : NULL) : x[i].value;
      const char *vb = pass ? x[i].value : (j < ny ? y[j].value : NULL);
      if (pass == 1 && j < ny) continue; /* present in both: compared in pass 0 */
      if (va && vb && !strcmp(va, vb)) continue;
      diffs++;
      if (used < n)
        used += snprintf(report + used, n - used, "  [%s] %s: checkpoint '%s', now '%s'\n",
                         x[i].section, x[i].key, va ? va : "(absent)", vb ? vb : "(absent)");
    }
  }
  free(a);
  free(b);
  return diffs;
}

int checkpoint_read(struct sph_sim *s, const char *path, const char *config_text) {
  struct sph_particles *p = &s->p;
  int status = 0;
  char *saved_cfg = NULL;
  double st[C_COUNT];
  long long total = 0;
  if (s->rank == 0) {
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    char *fmt = file >= 0 ? read_attr_string(file, "format") : NULL;
    char *ver = file >= 0 ? read_attr_string(file, "version") : NULL;
    if (file < 0) {
      fprintf(stderr, "sandsph: --restart: cannot open %s\n", path);
      status = 1;
    } else if (!fmt || strcmp(fmt, CKPT_FORMAT)) {
      fprintf(stderr, "sandsph: --restart: %s has format '%s' (written by sandsph %s); this "
                      "sandsph (%s) reads '%s' only\n", path, fmt ? fmt : "?", ver ? ver : "?",
              SANDSPH_GIT_VERSION, CKPT_FORMAT);
      status = 1;
    } else {
      saved_cfg = read_attr_string(file, "config");
      char report[8192];
      int nd = checkpoint_config_diff(saved_cfg ? saved_cfg : "", config_text, report, sizeof report);
      if (nd) {
        fprintf(stderr, "sandsph: --restart: the config differs from the checkpoint's in %d "
                        "key(s) that change the physics:\n%s", nd, report);
        status = 1;
      }
      hid_t a = H5Aopen(file, "state", H5P_DEFAULT);
      if (a < 0 || H5Aread(a, H5T_NATIVE_DOUBLE, st) < 0) status = 1;
      if (a >= 0) H5Aclose(a);
      hid_t d = H5Dopen2(file, "gid", H5P_DEFAULT);
      hid_t sp = H5Dget_space(d);
      hsize_t dims;
      H5Sget_simple_extent_dims(sp, &dims, NULL);
      total = (long long)dims;
      H5Sclose(sp);
      H5Dclose(d);
    }
    free(fmt);
    free(ver);
    free(saved_cfg);
    if (file >= 0) H5Fclose(file);
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, s->comm);
  if (status) return status;
  MPI_Bcast(st, C_COUNT, MPI_DOUBLE, 0, s->comm);
  MPI_Bcast(&total, 1, MPI_LONG_LONG, 0, s->comm);

  /* each rank reads a contiguous share, then the rebuild migrates */
  long long lo = total * s->rank / s->nranks, hi = total * (s->rank + 1) / s->nranks;
  hsize_t n = (hsize_t)(hi - lo), off = (hsize_t)lo;
  p->n = 0;
  particles_reserve(p, (size_t)n + 1);
  for (hsize_t i = 0; i < n; i++) particles_append(p);
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, s->comm, MPI_INFO_NULL);
  hid_t file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  int ok = file >= 0;
  double **arr[SPH_MAX_FIELDS];
  int nd = particles_double_arrays(p, arr);
  const char *const *names = particles_double_field_names();
  for (int f = 0; f < nd && ok; f++) ok = read_column(file, names[f], H5T_NATIVE_DOUBLE, *arr[f], off, n, dxpl);
  ok = ok && read_column(file, "gid", H5T_NATIVE_INT64, p->gid, off, n, dxpl);
  ok = ok && read_column(file, "kind", H5T_NATIVE_UINT8, p->kind, off, n, dxpl);
  ok = ok && read_column(file, "material", H5T_NATIVE_INT16, p->material, off, n, dxpl);
  ok = ok && read_column(file, "wall", H5T_NATIVE_INT16, p->wall, off, n, dxpl);
  ok = ok && read_column(file, "marker", H5T_NATIVE_INT32, p->marker, off, n, dxpl);
  H5Pclose(dxpl);
  if (file >= 0) H5Fclose(file);
  int all_ok;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, s->comm);
  if (!all_ok) {
    if (s->rank == 0) fprintf(stderr, "sandsph: --restart: cannot read %s\n", path);
    return 1;
  }
  for (size_t i = 0; i < p->n; i++) p->owned[i] = 1;
  p->n_owned = p->n;
  state_unpack(s, st);
  s->resumed = 1;
  /* a fresh split from the reference positions (any rank count) */
  int ncx = s->grid.ncx;
  double *cost = sph_calloc(ncx, sizeof(double));
  for (size_t i = 0; i < p->n; i++) cost[grid_column_of(&s->grid, p->xr[0][i])] += 1.0;
  MPI_Allreduce(MPI_IN_PLACE, cost, ncx, MPI_DOUBLE, MPI_SUM, s->comm);
  decomposition_split(cost, ncx, s->nranks, s->col_bounds);
  free(cost);
  grid_set_columns(&s->grid, s->col_bounds[s->rank], s->col_bounds[s->rank + 1]);
  long rebuilds = s->rebuilds;
  halo_rebuild_from(s, 1);
  s->rebuilds = rebuilds;
  sph_message("restarted from %s: step %ld (%s), push time %.6g s, shortening %.4g cm",
              path, s->total_steps, s->stage == sph_stage_push ? "push" : "geostatic", s->time,
              100 * s->shortening);
  return 0;
}
