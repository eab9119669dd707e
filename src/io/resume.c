/* Continuing a run directory after a restart (output_resume). */
#include <errno.h>
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output_internal.h"
#include "sandsph/core/error.h"

/* ---- restart ------------------------------------------------------------- */

/* Continues a run directory after a restart from a checkpoint taken at
 * `step` with `nsnap` snapshots written: later snapshots are removed, the
 * XDMF index is rebuilt from the kept ones, and the series keeps its rows
 * up to `step` (the continued run appends the rest). Collective. */
/* Copies file `name` from directory `from` to `to` (0 or -1, errno set). */
static int copy_file(const char *from, const char *to, const char *name) {
  char *src = output_join(from, name), *dst = output_join(to, name);
  FILE *in = fopen(src, "rb"), *out = in ? fopen(dst, "wb") : NULL;
  int rc = in && out ? 0 : -1;
  char buf[1 << 16];
  size_t n;
  while (rc == 0 && in && (n = fread(buf, 1, sizeof buf, in)) > 0)
    if (fwrite(buf, 1, n, out) != n) rc = -1;
  if (in && ferror(in)) rc = -1;
  if (in) fclose(in);
  if (out && fclose(out) != 0) rc = -1;
  free(src);
  free(dst);
  return rc;
}

/* A scalar attribute of a snapshot: 0, or -1 if absent or unreadable. */
static int attr_read(hid_t f, const char *name, hid_t mtype, void *v) {
  if (H5Aexists(f, name) <= 0) return -1;
  hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  const int rc = a >= 0 && H5Aread(a, mtype, v) >= 0 ? 0 : -1;
  if (a >= 0) H5Aclose(a);
  return rc;
}

/* The datasets of a kept snapshot past the fixed ones (its models' state
 * variables, scalars), so that the index rebuilt before the next snapshot
 * lists what the files hold; that snapshot rewrites it from the run's list. */
#if H5_VERSION_GE(1, 12, 0)
static herr_t state_field(hid_t g, const char *name, const H5L_info2_t *info, void *data) {
#else
static herr_t state_field(hid_t g, const char *name, const H5L_info_t *info, void *data) {
#endif
  (void)g, (void)info;
  struct sph_output *o = data;
  const int k = o->nfields - sph_output_nfields;
  if (!strcmp(name, "vertex") || k >= SPH_MAX_STATE) return 0;
  for (int j = 0; j < sph_output_nfields; j++)
    if (!strcmp(name, sph_output_fields[j].name)) return 0;
  snprintf(o->state_names[k], sizeof o->state_names[k], "%s", name);
  o->fields[o->nfields++] = (struct sph_output_field){o->state_names[k], 1, sph_output_f64, "1",
                                                      "", "Scalar", -1, NULL};
  return 0;
}

static void fields_of_snapshot(struct sph_output *o, hid_t f) {
  o->nfields = 0;
  for (int j = 0; j < sph_output_nfields; j++) o->fields[o->nfields++] = sph_output_fields[j];
#if H5_VERSION_GE(1, 12, 0)
  H5Literate2(f, H5_INDEX_NAME, H5_ITER_INC, NULL, state_field, o);
#else
  H5Literate(f, H5_INDEX_NAME, H5_ITER_INC, NULL, state_field, o);
#endif
}

int output_resume(struct sph_output *o, const char *from_dir, int nsnap, long step,
                  long series_rows) {
  int status = 0;
  long kept_rows = 0;
  struct stat sa, sb;
  const int elsewhere = from_dir && (stat(from_dir, &sa) != 0 || stat(o->dir, &sb) != 0 ||
                                     sa.st_dev != sb.st_dev || sa.st_ino != sb.st_ino);
  if (o->rank == 0) {
    /* a restart into another directory (a disk with space) starts it with
     * the run so far: the snapshots up to the checkpoint and series.csv */
    for (int k = 0; elsewhere && k < nsnap && !status; k++) {
      char name[32];
      snprintf(name, sizeof name, "snap_%05d.h5", k);
      if (copy_file(from_dir, o->dir, name)) {
        sph_report_error("restart: cannot copy %s/%s to %s: %s", from_dir, name,
                o->dir, strerror(errno));
        status = 1;
      }
    }
    if (elsewhere && !status && copy_file(from_dir, o->dir, "series.csv")) {
      sph_report_error("restart: cannot copy %s/series.csv to %s: %s", from_dir,
              o->dir, strerror(errno));
      status = 1;
    }
    for (int k = 0; k < nsnap && !status; k++) {
      struct sph_output_entry e;
      memset(&e, 0, sizeof e);
      snprintf(e.file, sizeof e.file, "snap_%05d.h5", k);
      char *path = output_join(o->dir, e.file);
      hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
      if (f < 0) {
        sph_report_error("restart: snapshot %s is missing", path);
        status = 1;
      } else {
        double t = 0, sh = 0;
        long long step = 0, n = 0;
        const char *bad = attr_read(f, "time", H5T_NATIVE_DOUBLE, &t)         ? "time"
                          : attr_read(f, "shortening", H5T_NATIVE_DOUBLE, &sh) ? "shortening"
                          : attr_read(f, "step", H5T_NATIVE_LLONG, &step)      ? "step"
                          : attr_read(f, "n_particles", H5T_NATIVE_LLONG, &n)  ? "n_particles"
                                                                              : NULL;
        e.vertex = !bad && H5Lexists(f, "vertex", H5P_DEFAULT) > 0;
        if (!bad && k == 0) fields_of_snapshot(o, f);
        H5Fclose(f);
        if (bad) {
          sph_report_error("restart: snapshot %s: attribute %s is missing or damaged",
                  path, bad);
          status = 1;
          free(path);
          break;
        }
        e.time = t, e.shortening = sh, e.step = (long)step, e.n = n;
        if (o->nsnap == o->snap_cap) {
          o->snap_cap = o->snap_cap ? 2 * o->snap_cap : 16;
          o->snaps = sph_realloc(o->snaps, o->snap_cap * sizeof *o->snaps);
        }
        o->snaps[o->nsnap++] = e;
      }
      free(path);
    }
    for (int k = nsnap;; k++) { /* snapshots written after the checkpoint */
      char name[32];
      snprintf(name, sizeof name, "snap_%05d.h5", k);
      char *path = output_join(o->dir, name);
      int gone = unlink(path) != 0;
      free(path);
      if (gone) break;
    }
    if (!status) {
      int nf;
      const struct sph_output_field *fl = output_fields(o, &nf);
      output_xdmf_write(o->dir, o->snaps, o->nsnap, fl, nf);
    }
    /* series.csv: keep the header and the rows up to the checkpoint step */
    char *path = output_join(o->dir, "series.csv");
    FILE *f = fopen(path, "r");
    char *keep = NULL;
    size_t kl = 0;
    FILE *ms = open_memstream(&keep, &kl);
    if (f && ms) {
      char line[4096];
      int first = 1;
      long rows = 0;
      while (fgets(line, sizeof line, f)) {
        /* the rows written before the checkpoint; a checkpoint from before
         * the count was kept: the rows of steps up to its step */
        int keep_row = first || (series_rows >= 0 ? rows < series_rows : atol(line) <= step);
        if (keep_row) fputs(line, ms);
        if (keep_row && !first) kept_rows++;
        if (!first) rows++;
        first = 0;
      }
    }
    if (f) fclose(f);
    if (ms) fclose(ms);
    if (o->series) fclose(o->series);
    o->series = fopen(path, "w");
    if (!o->series || (kl && fwrite(keep, 1, kl, o->series) != kl) || fflush(o->series)) {
      sph_report_error("restart: cannot rewrite %s", path);
      status = 1;
    }
    free(keep);
    free(path);
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, o->comm);
  if (o->rank != 0) { /* only rank 0 writes the index; every rank knows it */
    o->snap_cap = nsnap + 16;
    o->snaps = sph_realloc(o->snaps, (size_t)o->snap_cap * sizeof *o->snaps);
    memset(o->snaps, 0, (size_t)o->snap_cap * sizeof *o->snaps);
    o->nsnap = nsnap;
  }
  if (!status && nsnap > 0)
    MPI_Bcast(o->snaps, (int)(nsnap * sizeof *o->snaps), MPI_BYTE, 0, o->comm);
  MPI_Bcast(&kept_rows, 1, MPI_LONG, 0, o->comm);
  o->series_rows = kept_rows;
  return status;
}
