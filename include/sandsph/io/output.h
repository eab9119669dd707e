/* Results of a run: HDF5 snapshots (one file per output, written
 * collectively by all ranks with MPI-IO), an XDMF index that ParaView
 * opens, the resolved config, and a CSV time series of global measures. */
#ifndef SANDSPH_IO_OUTPUT_H
#define SANDSPH_IO_OUTPUT_H

#include <mpi.h>
#include <stdio.h>

#include "sandsph/config/config.h"
#include "sandsph/core/particles.h"
#include "sandsph/parallel/diagnostics.h"

struct sph_output;

/* Creates `dir` (and parents) on rank 0, writes dir/config.ini (resolved
 * config) and dir/series.csv's header. Collective. Returns NULL and prints
 * a message on failure (every rank learns of it). */
struct sph_output *output_open(const char *dir, const struct sph_config *cfg,
                               MPI_Comm comm);

/* Writes dir/snap_NNNNN.h5 with the owned particles of every rank and
 * rewrites dir/snapshots.xdmf to index all snapshots so far. Collective.
 * Datasets (n = total particles): position[n][3], velocity[n][3],
 * density[n], stress[n][6] (xx yy zz xy yz xz), plastic_strain[n],
 * plastic_rate[n], pressure[n], von_mises[n], sigma1[n][3] (unit vector of
 * the most compressive principal stress), dvol[n], dxy[n], gid[n] (int64),
 * kind[n], material[n], marker[n] (int32), then every state variable of
 * the run's models that asks for output ([n], by its name). Attributes on "/": time,
 * shortening, step, stage, config (the resolved INI text), version. */
void output_snapshot(struct sph_output *o, const struct sph_particles *p,
                     const struct sph_diagnostics *d);

/* Appends one row to series.csv (rank 0 writes; values already reduced). */
void output_series(struct sph_output *o, const struct sph_diagnostics *d);

/* output_open for a restart (resume = 1): series.csv is kept, not truncated. */
struct sph_output *output_open_mode(const char *dir, const struct sph_config *cfg,
                                    MPI_Comm comm, int resume);
/* Continues a run directory after a restart: the snapshots 0..nsnap-1
 * (copied from from_dir when that is another directory), series.csv cut
 * to its first series_rows rows (< 0: to the rows of steps <= step), the
 * later snapshots removed. Collective. */
int output_resume(struct sph_output *o, const char *from_dir, int nsnap, long step,
                  long series_rows);

/* Number of snapshots written so far. */
int output_snapshot_count(const struct sph_output *o);
/* Rows written to series.csv so far (a checkpoint keeps it, so that a
 * restart keeps exactly the rows written before the checkpoint). */
long output_series_rows(const struct sph_output *o);
/* The step of the newest snapshot (-1 if none; NULL o: -1). */
long output_last_snapshot_step(const struct sph_output *o);
const char *output_dir(const struct sph_output *o);
/* Provenance text stored in every snapshot (same on every rank). */
void output_set_provenance(struct sph_output *o, const char *text);
/* The resolved config text stored in every file. */
const char *output_config_text(const struct sph_output *o);

void output_close(struct sph_output *o);

/* ---- Shared by the three output sources (not for the rest of the code) ---- */

/* One dataset of a snapshot, in file order: one table line each
 * (snapshot.c, SWIFT's io_make_output_field), from which the HDF5 dataset
 * and its XDMF attribute (xdmf.c) are both made. */
enum sph_output_type { sph_output_f64 = 0, sph_output_i64 = 1, sph_output_i32 = 2 };
struct sph_output_field {
  const char *name;  /* dataset name under "/" */
  int ncomp;         /* 1 = [n], else [n][ncomp] */
  int type;          /* enum sph_output_type */
  const char *unit;  /* SI unit ("1" for dimensionless) */
  const char *doc;   /* one line */
  const char *xdmf;  /* XDMF AttributeType: Scalar, Vector, Tensor6 */
  /* the values: the double arrays array .. array + ncomp - 1 (indices into
   * particles_double_arrays: enum sph_field, or sph_nfields + a state
   * slot), or (array < 0) compute, which writes particle i's ncomp values
   * of `type` to out */
  int array;
  void (*compute)(const struct sph_particles *p, size_t i, void *out);
};
/* The fixed datasets; a run's snapshots add its models' state variables
 * that ask for output (struct sph_state_var), after these. */
extern const struct sph_output_field sph_output_fields[];
extern const int sph_output_nfields;

/* One snapshot written so far (kept in memory to rewrite the XDMF index). */
struct sph_output_entry {
  double time;
  double shortening;
  long step;
  long long n;       /* particles in the file */
  char file[32];     /* "snap_NNNNN.h5", relative to the run directory */
  int vertex;        /* it has a "vertex" dataset 0..n-1 (ids with gaps: processes) */
};

/* Writes dir/snapshots.xdmf (via dir/snapshots.xdmf.tmp and rename) for
 * the `count` entries. Rank 0 only. Returns 0, or -1 with errno set. */
int output_xdmf_write(const char *dir, const struct sph_output_entry *e, int count,
                      const struct sph_output_field *fields, int nfields);

/* The CSV header line (no newline) and the stream of series.csv: NULL on
 * ranks other than 0. */
extern const char sph_output_series_header[];
/* Writes the header line of series.csv: sph_output_series_header, then
 * F_x.NAME, F_y.NAME, M.NAME of every wall of cfg (none without cfg), and
 * a newline. Returns fprintf's sign. */
int output_series_header(FILE *f, const struct sph_config *cfg);
FILE *output_series_stream(struct sph_output *o);
/* Counts one row (every rank). */
void output_series_counted(struct sph_output *o);

/* Derived fields of a stress (Voigt xx yy zz xy yz xz): p = tr(sigma)/3,
 * q = sqrt(3 J2), and the unit vector (z = 0) of the most compressive
 * in-plane principal stress, with sign chosen so that y > 0, or x > 0
 * when y = 0 (isotropic in-plane stress gives (0, 1, 0)). */
void output_stress_derived(const double sig[6], double *pressure,
                           double *von_mises, double sigma1[3]);


#endif
