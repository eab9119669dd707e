/* The run directory: output_open creates it, writes config.ini (the
 * resolved config) and series.csv's header, and keeps the state every
 * output of the run shares (io/output_internal.h). */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output_internal.h"
#include "sandsph/core/error.h"
#include "sandsph/io/h5.h"

char *output_join(const char *dir, const char *name) {
  size_t n = strlen(dir) + strlen(name) + 2;
  char *s = sph_malloc(n);
  snprintf(s, n, "%s/%s", dir, name);
  return s;
}

/* Rank 0's part of output_open. Returns 0 or an errno value after printing
 * the reason. */
static int open_root(const char *dir, const struct sph_config *cfg,
                     char **text, FILE **series, int resume) {
  *text = NULL;
  *series = NULL;
  if (h5_mkdir_p(dir) != 0) {
    int e = errno;
    sph_report_error("cannot create output directory %s: %s", dir,
            strerror(e));
    return e ? e : EIO;
  }

  /* the resolved config, kept as text for the snapshot attribute */
  size_t len = 0;
  char *buf = NULL;
  FILE *ms = open_memstream(&buf, &len);
  if (!ms) {
    int e = errno;
    sph_report_error("open_memstream: %s", strerror(e));
    return e ? e : ENOMEM;
  }
  int bad = cfg ? config_write_resolved(cfg, ms) != 0 : 0;
  if (fclose(ms) != 0 || bad || !buf) {
    sph_report_error("cannot format the resolved configuration");
    free(buf);
    return EIO;
  }
  *text = buf;

  char *path = output_join(dir, "config.ini");
  FILE *f = fopen(path, "w");
  int e = 0;
  if (!f) {
    e = errno;
  } else {
    if (fwrite(buf, 1, len, f) != len) e = errno ? errno : EIO;
    if (fclose(f) != 0 && !e) e = errno ? errno : EIO;
  }
  if (e) {
    sph_report_error("cannot write %s: %s", path, strerror(e));
    free(path);
    return e;
  }
  free(path);

  path = output_join(dir, "series.csv");
  f = fopen(path, resume ? "a" : "w");
  if (!f) {
    e = errno;
  } else if ((!resume && output_series_header(f, cfg) < 0) || fflush(f) != 0) {
    e = errno ? errno : EIO;
    fclose(f);
    f = NULL;
  }
  if (e) {
    sph_report_error("cannot write %s: %s", path, strerror(e));
    free(path);
    return e;
  }
  free(path);
  *series = f;
  return 0;
}

/* ---- interface ----------------------------------------------------------- */

struct sph_output *output_open(const char *dir, const struct sph_config *cfg,
                               MPI_Comm comm) {
  return output_open_mode(dir, cfg, comm, 0);
}

struct sph_output *output_open_mode(const char *dir, const struct sph_config *cfg,
                                    MPI_Comm comm, int resume) {
  int rank, nranks;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &nranks);

  char *text = NULL;
  FILE *series = NULL;
  int status = 0;
  if (rank == 0) status = open_root(dir, cfg, &text, &series, resume);
  MPI_Bcast(&status, 1, MPI_INT, 0, comm);
  if (status != 0) {
    if (series) fclose(series);
    free(text);
    return NULL;
  }

  long long len = rank == 0 ? (long long)strlen(text) : 0;
  MPI_Bcast(&len, 1, MPI_LONG_LONG, 0, comm);
  if (len >= INT_MAX) sph_error("resolved configuration too long (%lld bytes)", len);
  if (rank != 0) text = sph_malloc((size_t)len + 1);
  MPI_Bcast(text, (int)len + 1, MPI_CHAR, 0, comm);

  struct sph_output *o = sph_calloc(1, sizeof *o);
  o->comm = comm;
  o->rank = rank;
  o->nranks = nranks;
  o->dir = sph_malloc(strlen(dir) + 1);
  strcpy(o->dir, dir);
  o->config = text;
  o->series = series;
  o->compress = cfg ? cfg->compress : 0;
  o->vertex = cfg && cfg->nprocesses > 0;
  return o;
}

FILE *output_series_stream(struct sph_output *o) {
  return o && o->rank == 0 ? o->series : NULL;
}

int output_snapshot_count(const struct sph_output *o) { return o->nsnap; }

long output_series_rows(const struct sph_output *o) { return o ? o->series_rows : 0; }

void output_series_counted(struct sph_output *o) { o->series_rows++; }

long output_last_snapshot_step(const struct sph_output *o) {
  return o && o->nsnap > 0 ? o->snaps[o->nsnap - 1].step : -1;
}

const char *output_dir(const struct sph_output *o) { return o->dir; }

const char *output_config_text(const struct sph_output *o) { return o->config; }

void output_set_provenance(struct sph_output *o, const char *text) {
  free(o->provenance);
  o->provenance = sph_malloc(strlen(text) + 1);
  strcpy(o->provenance, text);
}

void output_close(struct sph_output *o) {
  if (!o) return;
  if (o->series && fclose(o->series) != 0)
    sph_error("cannot close %s/series.csv: %s", o->dir, strerror(errno));
  free(o->snaps);
  free(o->idx);
  free(o->buf);
  free(o->config);
  free(o->provenance);
  free(o->dir);
  free(o);
}

