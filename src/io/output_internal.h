/* What the io/ files that make up struct sph_output share (not for the
 * rest of the code): the output state, and path joining. rundir.c opens
 * and closes it, snapshot.c writes snapshots, series.c rows, resume.c
 * continues a run directory after a restart. */
#ifndef SANDSPH_IO_OUTPUT_INTERNAL_H
#define SANDSPH_IO_OUTPUT_INTERNAL_H

#include <mpi.h>
#include <stddef.h>
#include <stdio.h>

#include "sandsph/io/output.h"

struct sph_output {
  MPI_Comm comm;
  int rank, nranks;
  char *dir;
  char *config;       /* resolved INI text, identical on every rank */
  FILE *series;       /* rank 0 only */
  struct sph_output_entry *snaps;
  int nsnap, snap_cap;
  size_t *idx;        /* indices of the owned particles */
  size_t idx_cap;
  void *buf;          /* packed values of one dataset */
  int compress;       /* gzip level, 0 = none */
  int vertex;         /* [process] sections: ids may have gaps, write "vertex" */
  char *provenance;   /* command line, host, start time, ranks x threads */
  size_t buf_bytes;
  long series_rows;   /* rows of series.csv (every rank counts) */
  /* the datasets of the last snapshot (the fixed ones until the first):
   * sph_output_fields and the state variables to output */
  struct sph_output_field fields[64];
  int nfields;
  char state_names[SPH_MAX_STATE][64]; /* of those a resume finds in a snapshot */
};

/* The datasets of the run's snapshots (o->fields, or the fixed ones). */
const struct sph_output_field *output_fields(const struct sph_output *o, int *n);

/* dir/name (malloc'ed). */
char *output_join(const char *dir, const char *name);

#endif
