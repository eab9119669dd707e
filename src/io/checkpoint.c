/* Checkpoint files: every particle array of the owned particles (written
 * collectively at per-rank offsets) plus the scalar run state, with the
 * resolved config and the program version as attributes. A file becomes
 * visible under its final name only once complete (written as .tmp,
 * closed, fsynced, renamed), so a run killed mid-write leaves the previous
 * checkpoint as the newest valid one. */
#include "sandsph/io/checkpoint.h"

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

#include "sandsph/config/config.h"
#include "sandsph/core/error.h"
#include "sandsph/io/h5.h"
#include "sandsph/parallel/decomposition.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/state/sim.h"
#include "version.h"

#define CKPT_FORMAT "sandsph-checkpoint-1"

/* Scalar state, stored as one double array (exact for the integers used),
 * with its entry names in the attribute "state_names" (for tools and the
 * tests: tests/restartcheck.py reads the entries by name). New entries go
 * at the end: an older file holds fewer. */
#define CKPT_STATE(X)                                                                          \
  X(STAGE, stage) X(STEP, step) X(TOTAL_STEPS, total_steps) X(TIME, time) X(DT, dt)           \
  X(VMAX, v_max) X(AMAX, a_max) X(DAMPING, damping) X(SHORTENING, shortening)                 \
  X(REBUILDS, rebuilds) X(REBALANCES, rebalances) X(MIGRATED, migrated)                       \
  X(NEXT_SH, next_snap_shortening) X(NEXT_T, next_snap_time) X(NSNAP, snapshots_written)      \
  X(NEXT_CKPT_T, next_ckpt_time) X(NRANKS, nranks) X(SERIES_ROWS, series_rows)                \
  X(SETTLING, settling) X(NEXT_GID, next_gid) X(N_INITIAL, n_initial) X(N_ADDED, n_added)     \
  X(N_REMOVED, n_removed) X(M_INITIAL, m_initial) X(M_ADDED, m_added) X(M_REMOVED, m_removed)
enum {
#define STATE_ENUM(id, name) C_##id,
  CKPT_STATE(STATE_ENUM)
#undef STATE_ENUM
  C_COUNT
};
#define STATE_NAME(id, name) #name ","
static const char state_names[] = CKPT_STATE(STATE_NAME);
#undef STATE_NAME

/* A checksum of the scalar state (the columns carry HDF5's Fletcher32). */
static unsigned long long state_checksum(const double *v, int n) {
  unsigned long long h = 1469598103934665603ULL;
  for (int i = 0; i < n; i++) {
    unsigned long long w;
    memcpy(&w, &v[i], sizeof w);
    h = (h ^ w) * 1099511628211ULL;
    h ^= h >> 29;
  }
  return h;
}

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
  v[C_REBALANCES] = (double)s->par.rebalances;
  v[C_MIGRATED] = 0;
  v[C_NEXT_SH] = s->cadence.next_snap_shortening;
  v[C_NEXT_T] = s->cadence.next_snap_time;
  v[C_NSNAP] = s->cadence.snapshots_written;
  v[C_NEXT_CKPT_T] = s->cadence.next_ckpt_time;
  v[C_NRANKS] = s->nranks;
  v[C_SERIES_ROWS] = (double)s->cadence.series_rows;
  v[C_SETTLING] = s->settling;
  /* the particle ledger (process/) */
  v[C_NEXT_GID] = (double)s->ledger.next_gid;
  v[C_N_INITIAL] = (double)s->ledger.n_initial;
  v[C_N_ADDED] = (double)s->ledger.n_added;
  v[C_N_REMOVED] = (double)s->ledger.n_removed;
  v[C_M_INITIAL] = s->ledger.m_initial;
  v[C_M_ADDED] = s->ledger.m_added;
  v[C_M_REMOVED] = s->ledger.m_removed;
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
  s->par.rebalances = (long)v[C_REBALANCES];
  s->cadence.next_snap_shortening = v[C_NEXT_SH];
  s->cadence.next_snap_time = v[C_NEXT_T];
  s->cadence.snapshots_written = (int)v[C_NSNAP];
  s->cadence.next_ckpt_time = v[C_NEXT_CKPT_T];
  s->cadence.last_ckpt_step = s->total_steps;
  s->cadence.series_rows = (long)v[C_SERIES_ROWS]; /* -1: a checkpoint from before it was kept */
  s->settling = v[C_SETTLING] > 0;         /* -1 (older files): not in a settle */
  if (v[C_N_INITIAL] >= 0) { /* older files: the scene's ledger (scene_setup) holds */
    s->ledger.next_gid = (int64_t)v[C_NEXT_GID];
    s->ledger.n_initial = (int64_t)v[C_N_INITIAL];
    s->ledger.n_added = (int64_t)v[C_N_ADDED];
    s->ledger.n_removed = (int64_t)v[C_N_REMOVED];
    s->ledger.m_initial = v[C_M_INITIAL];
    s->ledger.m_added = v[C_M_ADDED];
    s->ledger.m_removed = v[C_M_REMOVED];
  }
}

/* The processes' schedules, one line each: "name next_due actions added
 * removed" (%.17g: the doubles come back exact). */
static char *processes_pack(const struct sph_sim *s) {
  const size_t cap = (size_t)SPH_MAX_PROCESSES * (SPH_NAME_MAX + 100) + 1;
  char *t = sph_malloc(cap);
  size_t used = 0;
  t[0] = 0;
  for (int k = 0; k < s->cfg.nprocesses; k++) {
    const struct sph_process_state *st = &s->ledger.proc[k];
    used += (size_t)snprintf(t + used, cap - used, "%s %.17g %ld %ld %ld\n",
                             s->cfg.processes[k].name, st->next_due, st->actions, st->added,
                             st->removed);
  }
  return t;
}

/* The schedules back by name. A process of the config that the checkpoint
 * does not have was added for the restart: allowed when it first acts at
 * or after the checkpoint (it has not missed an action the config says it
 * did), and when the checkpoint's run had a process (series.csv has the
 * ledger columns); it then starts from its `start`. Returns 0, or 1 with
 * the reason on stderr (rank 0). config_diff refuses a process removed or
 * changed (its actions are in the state). */
static int processes_unpack(struct sph_sim *s, const char *text) {
  int status = 0;
  if (!*text && s->cfg.nprocesses > 0) { /* physics would allow it; the output cannot */
    if (s->rank == 0)
      sph_report_error("--restart: the checkpoint's run has no [process] section, so "
                       "its series.csv has no particle-ledger columns to continue; add a process "
                       "on restart only to a run that had one from the start (one that starts "
                       "late will do)");
    return 1;
  }
  for (int k = 0; k < s->cfg.nprocesses; k++) {
    const struct sph_process_config *pc = &s->cfg.processes[k];
    struct sph_process_state *st = &s->ledger.proc[k];
    const char *line = text;
    int found = 0;
    while (line && *line && !found) {
      char name[SPH_NAME_MAX];
      double due;
      long actions, added, removed;
      if (sscanf(line, "%63s %lf %ld %ld %ld", name, &due, &actions, &added, &removed) == 5 &&
          !strcmp(name, pc->name)) {
        *st = (struct sph_process_state){due, actions, added, removed};
        found = 1;
      }
      line = strchr(line, '\n');
      if (line) line++;
    }
    if (found) continue;
    const double pos = pc->every == sph_every_time ? s->time : s->shortening;
    *st = (struct sph_process_state){.next_due = pc->start};
    if (s->stage == sph_stage_push && pc->start < pos - 1e-12) {
      if (s->rank == 0)
        sph_report_error("--restart: [process.%s] is not in the checkpoint and starts "
                         "at %s %g, before the checkpoint's %g: it would have acted already. "
                         "A process added on restart must have start >= %g", pc->name,
                pc->every == sph_every_time ? "time" : "shortening", pc->start, pos, pos);
      status = 1;
    }
  }
  return status;
}



/* HDF5 types of the identity columns, by C type. */
#define H5_FILE_TYPE_int64_t H5T_STD_I64LE
#define H5_FILE_TYPE_uint8_t H5T_STD_U8LE
#define H5_FILE_TYPE_int16_t H5T_STD_I16LE
#define H5_FILE_TYPE_int32_t H5T_STD_I32LE
#define H5_MEM_TYPE_int64_t H5T_NATIVE_INT64
#define H5_MEM_TYPE_uint8_t H5T_NATIVE_UINT8
#define H5_MEM_TYPE_int16_t H5T_NATIVE_INT16
#define H5_MEM_TYPE_int32_t H5T_NATIVE_INT32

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
  if (s->rank == 0 && h5_mkdir_p(dir)) {
    sph_report_error("cannot create %s: %s", dir, strerror(errno));
    status = 1;
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, s->comm);
  if (status) return 1;

  const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
  long long nloc = (long long)(e - b), off = 0, total = 0;
  MPI_Exscan(&nloc, &off, 1, MPI_LONG_LONG, MPI_SUM, s->comm);
  if (s->rank == 0) off = 0;
  MPI_Allreduce(&nloc, &total, 1, MPI_LONG_LONG, MPI_SUM, s->comm);

  /* room for the whole file first: a parallel HDF5 file that runs out of
   * space on one rank can hang the others inside H5Fclose */
  {
    double **arr[SPH_MAX_FIELDS];
    const double bytes = (double)total * (8.0 * particles_double_arrays(p, arr) + 17.0) +
                         (config_text ? (double)strlen(config_text) : 0.0);
    char why[SPH_PATH_MAX + 160] = "";
    if (s->rank == 0 && h5_space_check(dir, bytes, why, sizeof why)) {
      sph_report_error("no checkpoint at step %ld: not enough free space (disk "
                       "full?): %s; the previous checkpoints "
                       "are intact", s->total_steps, why);
      status = 1;
    }
    MPI_Bcast(&status, 1, MPI_INT, 0, s->comm);
    if (status) return 1;
  }

  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, s->comm, MPI_INFO_NULL);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  hid_t file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  int ok = h5_agree(file >= 0, s->comm);
  hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  if (ok) {
    double **arr[SPH_MAX_FIELDS];
    int nd = particles_double_arrays(p, arr); /* the fixed arrays, then the models' state */
    /* fault injection for the tests: die half-way through the Nth checkpoint */
    static int written = 0;
    const char *kill_at = getenv("SANDSPH_FAULT_KILL_IN_CHECKPOINT");
    int die = kill_at && atoi(kill_at) == ++written;
    /* every rank takes every collective step, and all agree on each */
    for (int f = 0; f < nd && ok; f++) {
      ok = h5_agree(!h5_column_write(file, particles_double_field_name(p, f), H5T_IEEE_F64LE,
                                     H5T_NATIVE_DOUBLE,
                                     *arr[f] + b, (hsize_t)total, (hsize_t)off, (hsize_t)nloc,
                                     dxpl, 1), s->comm);
      if (die && f == nd / 2) {
        H5Fflush(file, H5F_SCOPE_GLOBAL);
        raise(SIGKILL);
      }
    }
#define WRITE_ID(f, t)                                                                   \
  if (ok)                                                                                  \
    ok = h5_agree(!h5_column_write(file, #f, H5_FILE_TYPE_##t, H5_MEM_TYPE_##t, p->f + b,   \
                                   (hsize_t)total, (hsize_t)off, (hsize_t)nloc, dxpl, 1),   \
                  s->comm);
    SPH_PARTICLE_ID_FIELDS(WRITE_ID)
#undef WRITE_ID
    double st[C_COUNT];
    state_pack(s, st);
    hsize_t nst = C_COUNT;
    hid_t sp = H5Screate_simple(1, &nst, NULL);
    hid_t a = H5Acreate2(file, "state", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && a >= 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, st) >= 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    const unsigned long long sum = state_checksum(st, C_COUNT);
    ok = ok && !h5_attr_scalar_write(file, "state_checksum", H5T_STD_U64LE, H5T_NATIVE_ULLONG, &sum);
    ok = ok && !h5_attr_string_write(file, "state_names", state_names);
    if (s->cfg.nprocesses > 0) {
      char *pt = processes_pack(s);
      ok = ok && !h5_attr_string_write(file, "processes", pt);
      free(pt);
    }
    ok = ok && !h5_attr_string_write(file, "format", CKPT_FORMAT);
    ok = ok && !h5_attr_string_write(file, "version", SANDSPH_GIT_VERSION);
    ok = ok && !h5_attr_string_write(file, "config", config_text ? config_text : "");
    ok = ok && !h5_attr_string_write(file, "complete", "yes"); /* written last */
    ok = h5_agree(ok, s->comm);
  }
  if (!ok) { /* closing a file that failed on some rank can hang: stop here */
    if (s->rank == 0) {
      sph_report_error("writing checkpoint %s failed at step %ld (disk full?); "
                       "the previous checkpoints are intact", path, s->total_steps);
      unlink(tmp);
    }
    fflush(stderr);
    MPI_Abort(s->comm, 1);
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
      sph_report_error("writing checkpoint %s failed (%s); the previous checkpoints "
                      "are kept", path, strerror(errno));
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
    s->cadence.last_ckpt_step = s->total_steps;
    sph_message("checkpoint %s (step %ld, %lld particles)", path, s->total_steps, total);
  }
  return !all_ok;
}

int checkpoint_candidates(const char *dir_or_file, char ***paths) {
  struct stat st;
  *paths = NULL;
  if (stat(dir_or_file, &st) != 0) {
    sph_report_error("--restart %s: %s", dir_or_file, strerror(errno));
    return 0;
  }
  if (S_ISREG(st.st_mode)) {
    *paths = sph_malloc(sizeof **paths);
    (*paths)[0] = sph_malloc(strlen(dir_or_file) + 1);
    strcpy((*paths)[0], dir_or_file);
    return 1;
  }
  char dir[SPH_PATH_MAX + 32];
  snprintf(dir, sizeof dir, "%s/checkpoints", dir_or_file);
  if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) snprintf(dir, sizeof dir, "%s", dir_or_file);
  char **names;
  int cnt = list_checkpoints(dir, &names), k = 0;
  *paths = sph_malloc((cnt + 1) * sizeof **paths);
  for (int i = cnt - 1; i >= 0; i--) { /* newest first */
    size_t L = strlen(dir) + strlen(names[i]) + 2;
    (*paths)[k] = sph_malloc(L);
    snprintf((*paths)[k++], L, "%s/%s", dir, names[i]);
    free(names[i]);
  }
  free(names);
  if (!k) sph_report_error("--restart %s: no checkpoint in %s", dir_or_file, dir);
  return k;
}

/* Rank 0, before the collective read: what the per-column checksums cannot
 * see. Every particle column must hold exactly `total` values (a longer
 * one would be read short, silently), and the ids must be a permutation of
 * 0 .. total-1 (a repeated id would become two particles with one
 * identity: the sort by (cell, gid) and every bit-identity claim rest on
 * ids being unique). 0, or 2 (damaged) with the reason on stderr. */
static int check_columns(const struct sph_particles *p, hid_t file, const char *path,
                         long long total, long long gid_end) {
  const char *ids[] = {
#define ID_NAME(f, t) #f,
      SPH_PARTICLE_ID_FIELDS(ID_NAME)
#undef ID_NAME
  };
  const int nd = sph_nfields + p->nstate, ni = (int)(sizeof ids / sizeof *ids);
  for (int f = 0; f < nd + ni; f++) {
    const char *name = f < nd ? particles_double_field_name(p, f) : ids[f - nd];
    hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    hsize_t dims = 0;
    const int rank = sp >= 0 ? H5Sget_simple_extent_dims(sp, &dims, NULL) : -1;
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    if (d < 0 || rank != 1) {
      sph_report_error("--restart: %s: dataset %s is missing or damaged", path, name);
      return 2;
    }
    if ((long long)dims != total) {
      sph_report_error("--restart: %s: dataset %s holds %llu values for %lld particles",
              path, name, (unsigned long long)dims, total);
      return 2;
    }
  }
  int64_t *gid = sph_malloc(((size_t)total + 1) * sizeof *gid);
  unsigned char *seen = sph_calloc((size_t)gid_end + 1, 1);
  int status = h5_column_read(file, "gid", H5T_NATIVE_INT64, gid, 0, (hsize_t)total, H5P_DEFAULT)
                   ? 2 : 0;
  if (status)
    sph_report_error("--restart: %s: dataset gid is damaged (failed its Fletcher32 "
                     "checksum or cannot be read)", path);
  for (long long i = 0; !status && i < total; i++) {
    if (gid[i] < 0 || gid[i] >= gid_end) {
      sph_report_error("--restart: %s: particle %lld has id %lld, outside 0..%lld", path,
              i, (long long)gid[i], gid_end - 1);
      status = 2;
    } else if (seen[gid[i]]++) {
      sph_report_error("--restart: %s: id %lld is held by two particles", path,
              (long long)gid[i]);
      status = 2;
    }
  }
  free(gid);
  free(seen);
  return status;
}

int checkpoint_read(struct sph_sim *s, const char *path) {
  struct sph_particles *p = &s->p;
  int status = 0;
  /* damage is reported in one line, not as HDF5's error stack */
  H5E_auto2_t old_func;
  void *old_data;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  char *saved_cfg = NULL;
  double st[C_COUNT];
  for (int q = 0; q < C_COUNT; q++) st[q] = -1.0; /* older files hold fewer entries */
  long long total = 0, gid_end = 0;
  char *proc_text = NULL;
  if (s->rank == 0) {
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    char *fmt = file >= 0 ? h5_attr_string_read(file, "format") : NULL;
    char *ver = file >= 0 ? h5_attr_string_read(file, "version") : NULL;
    char *cmp = NULL;
    if (file < 0) {
      sph_report_error("--restart: %s cannot be opened as HDF5 (damaged or cut)", path);
      status = 2;
    } else if (!(cmp = h5_attr_string_read(file, "complete")) || strcmp(cmp, "yes")) {
      sph_report_error("--restart: %s is not a complete checkpoint", path);
      status = 2;
    } else if (!fmt || strcmp(fmt, CKPT_FORMAT)) {
      sph_report_error("--restart: %s has format '%s' (written by sandsph %s); this "
                       "sandsph (%s) reads '%s' only", path, fmt ? fmt : "?", ver ? ver : "?",
              SANDSPH_GIT_VERSION, CKPT_FORMAT);
      status = 1;
    } else {
      saved_cfg = h5_attr_string_read(file, "config");
      char report[8192];
      struct sph_config *saved = sph_malloc(sizeof *saved);
      FILE *quiet = fopen("/dev/null", "w");
      int bad = config_load_text(saved, saved_cfg ? saved_cfg : "", path, quiet);
      if (quiet) fclose(quiet);
      int nd = bad ? 0 : config_diff(saved, &s->cfg, report, sizeof report);
      free(saved);
      if (bad) {
        sph_report_error("--restart: the configuration stored in %s is not valid for "
                         "this sandsph (%s)", path, SANDSPH_GIT_VERSION);
        status = 1;
      } else if (nd) {
        const int len = (int)strlen(report); /* its lines end in \n: not the last */
        sph_report_error("--restart: the config differs from the checkpoint's in %d "
                         "key(s) that change the physics:\n%.*s", nd, len - 1, report);
        status = 1;
      }
      hid_t a = H5Aopen(file, "state", H5P_DEFAULT);
      hid_t asp = a >= 0 ? H5Aget_space(a) : -1;
      hssize_t nst = asp >= 0 ? H5Sget_simple_extent_npoints(asp) : -1;
      if (asp >= 0) H5Sclose(asp);
      if (!status && (a < 0 || nst < 1 || nst > C_COUNT || H5Aread(a, H5T_NATIVE_DOUBLE, st) < 0)) {
        sph_report_error("--restart: %s: the run state attribute is damaged", path);
        status = 2;
      }
      if (a >= 0) H5Aclose(a);
      unsigned long long sum = 0;
      if (!status && H5Aexists(file, "state_checksum") > 0) { /* older files have none */
        hid_t c = H5Aopen(file, "state_checksum", H5P_DEFAULT);
        if (c < 0 || H5Aread(c, H5T_NATIVE_ULLONG, &sum) < 0 || sum != state_checksum(st, (int)nst)) {
          sph_report_error("--restart: %s: the run state fails its checksum", path);
          status = 2;
        }
        if (c >= 0) H5Aclose(c);
      }
      hid_t d = status ? -1 : H5Dopen2(file, "gid", H5P_DEFAULT);
      hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
      hsize_t dims = 0;
      if (sp < 0 || H5Sget_simple_extent_dims(sp, &dims, NULL) != 1) {
        if (!status) sph_report_error("--restart: %s: dataset gid is damaged", path);
        status = status ? status : 2;
      }
      total = (long long)dims;
      if (sp >= 0) H5Sclose(sp);
      if (d >= 0) H5Dclose(d);
      /* ids are below the ledger's next id (0 .. total - 1 without processes) */
      gid_end = st[C_NEXT_GID] >= 0 ? (long long)st[C_NEXT_GID] : total;
      if (!status && gid_end < total) {
        sph_report_error("--restart: %s: %lld particles but ids end at %lld", path,
                total, gid_end);
        status = 2;
      }
      if (!status) status = check_columns(&s->p, file, path, total, gid_end);
      if (!status && H5Aexists(file, "processes") > 0) proc_text = h5_attr_string_read(file, "processes");
    }
    free(fmt);
    free(ver);
    free(cmp);
    free(saved_cfg);
    if (file >= 0) H5Fclose(file);
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, s->comm);
  if (status) {
    H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
    return status;
  }
  MPI_Bcast(st, C_COUNT, MPI_DOUBLE, 0, s->comm);
  MPI_Bcast(&total, 1, MPI_LONG_LONG, 0, s->comm);
  MPI_Bcast(&gid_end, 1, MPI_LONG_LONG, 0, s->comm);
  int proc_len = proc_text ? (int)strlen(proc_text) + 1 : 0;
  MPI_Bcast(&proc_len, 1, MPI_INT, 0, s->comm);
  if (s->rank != 0) proc_text = proc_len ? sph_malloc((size_t)proc_len) : NULL;
  if (proc_len) MPI_Bcast(proc_text, proc_len, MPI_CHAR, 0, s->comm);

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
  for (int f = 0; f < nd && ok; f++)
    ok = !h5_column_read(file, particles_double_field_name(p, f), H5T_NATIVE_DOUBLE, *arr[f], off,
                         n, dxpl);
#define READ_ID(f, t) ok = ok && !h5_column_read(file, #f, H5_MEM_TYPE_##t, p->f, off, n, dxpl);
  SPH_PARTICLE_ID_FIELDS(READ_ID)
#undef READ_ID
  H5Pclose(dxpl);
  if (file >= 0) H5Fclose(file);
  /* what a checksum cannot see: identities that no run could have made */
  long bad_ids = 0;
  for (size_t i = 0; ok && i < p->n; i++)
    bad_ids += p->kind[i] > sph_kind_wall || p->gid[i] < 0 || p->gid[i] >= gid_end ||
               (p->kind[i] == sph_kind_soil ? p->material[i] < 0 || p->material[i] >= s->nmat
                                            : p->wall[i] < 0 || p->wall[i] >= s->nwalls);
  int all_ok = h5_agree(ok, s->comm);
  MPI_Allreduce(MPI_IN_PLACE, &bad_ids, 1, MPI_LONG, MPI_SUM, s->comm);
  H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
  if (!all_ok || bad_ids) {
    if (s->rank == 0) {
      if (!all_ok)
        sph_report_error("--restart: %s: a dataset is damaged (failed its Fletcher32 "
                         "checksum or cannot be read)", path);
      else
        sph_report_error("--restart: %s: %ld particles with impossible kind, material, "
                         "wall or id", path, bad_ids);
    }
    p->n = p->n_owned = 0;
    return 2;
  }
  for (size_t i = 0; i < p->n; i++) p->owned[i] = 1;
  p->n_owned = p->n;
  state_unpack(s, st);
  const int proc_status = processes_unpack(s, proc_text ? proc_text : "");
  free(proc_text);
  if (proc_status) {
    p->n = p->n_owned = 0;
    return 1;
  }
  s->resumed = 1;
  /* a fresh split from the reference positions (any rank count) */
  const int ncx = s->grid.ncx, ncy = s->grid.ncy;
  double *cost = sph_calloc((size_t)ncx * ncy + 1, sizeof(double));
  for (size_t i = 0; i < p->n; i++)
    cost[(size_t)grid_column_of(&s->grid, p->xr[0][i]) * ncy + grid_row_of(&s->grid, p->xr[1][i])] += 1.0;
  MPI_Allreduce(MPI_IN_PLACE, cost, ncx * ncy, MPI_DOUBLE, MPI_SUM, s->comm);
  decomposition_split(&s->par.dec, cost, ncx, ncy);
  free(cost);
  decomposition_apply(s);
  long rebuilds = s->rebuilds;
  halo_rebuild_from(s, 1);
  s->rebuilds = rebuilds;
  sph_message("restarted from %s: step %ld (%s), push time %.6g s, shortening %.4g cm",
              path, s->total_steps, s->stage == sph_stage_push ? "push" : "geostatic", s->time,
              100 * s->shortening);
  return 0;
}
