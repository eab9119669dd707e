/* HDF5 snapshots, written collectively by every rank with MPI-IO (the run
 * directory they go into: rundir.c; continuing it on a restart: resume.c).
 *
 * Each rank packs its owned particles (owned and ghost particles may be
 * interleaved in the arrays) into one contiguous buffer, reused from call to
 * call, and writes them at offset MPI_Exscan(owned counts) of every dataset.
 * The file is written as snap_NNNNN.h5.tmp and renamed by rank 0 once
 * closed, so a half-written snapshot never carries the final name. */
#include <errno.h>
#include <hdf5.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sandsph/core/error.h"
#include "sandsph/io/h5.h"
#include "output_internal.h"
#include "sandsph/io/output.h"
#include "version.h"

#if !defined(H5_HAVE_PARALLEL)
#error "sandsph needs the parallel build of HDF5"
#endif

#define SNAPSHOT_FORMAT "sandsph-snapshot-1"

/* ---- the datasets -------------------------------------------------------- */

/* Values computed from a particle (FIELD lines without an array). */
static void stress_of(const struct sph_particles *p, size_t i, double *pr, double *q, double s1[3]) {
  double sig[6];
  for (int c = 0; c < S_N; c++) sig[c] = p->sig[c][i];
  output_stress_derived(sig, pr, q, s1);
}
static void c_pressure(const struct sph_particles *p, size_t i, void *out) {
  double q, s1[3];
  stress_of(p, i, out, &q, s1);
}
static void c_von_mises(const struct sph_particles *p, size_t i, void *out) {
  double pr, s1[3];
  stress_of(p, i, &pr, out, s1);
}
static void c_sigma1(const struct sph_particles *p, size_t i, void *out) {
  double pr, q;
  stress_of(p, i, &pr, &q, out);
}
static void c_dvol(const struct sph_particles *p, size_t i, void *out) {
  *(double *)out = p->l[0][i] + p->l[3][i];
}
static void c_dxy(const struct sph_particles *p, size_t i, void *out) {
  *(double *)out = 0.5 * (p->l[1][i] + p->l[2][i]);
}
static void c_gid(const struct sph_particles *p, size_t i, void *out) {
  *(int64_t *)out = p->gid[i];
}
static void c_kind(const struct sph_particles *p, size_t i, void *out) {
  *(int32_t *)out = p->kind[i];
}
static void c_material(const struct sph_particles *p, size_t i, void *out) {
  *(int32_t *)out = p->material[i];
}
static void c_marker(const struct sph_particles *p, size_t i, void *out) {
  *(int32_t *)out = p->marker[i];
}

/* One line per dataset: name, the particle arrays (first of ncomp) or the
 * function it is computed by, components, type, unit, XDMF attribute
 * type, doc. A new dataset is one line here (and a compute function if it
 * is not an array). */
#define ARRAY(name, first, n, unit, xdmf, doc) \
  {name, n, sph_output_f64, unit, doc, xdmf, sph_field_##first, NULL}
#define COMPUTED(name, fn, n, type, unit, xdmf, doc) {name, n, type, unit, doc, xdmf, -1, fn}
const struct sph_output_field sph_output_fields[] = {
    ARRAY("position", x_0, 3, "m", "Vector", "particle position x y z"),
    ARRAY("velocity", v_0, 3, "m/s", "Vector", "velocity"),
    ARRAY("density", rho, 1, "kg/m^3", "Scalar", "density"),
    ARRAY("stress", sig_0, 6, "Pa", "Tensor6", "Cauchy stress xx yy zz xy yz xz, tension positive"),
    ARRAY("plastic_strain", eps_p, 1, "1", "Scalar", "accumulated plastic strain"),
    ARRAY("plastic_rate", dplastic, 1, "1/s", "Scalar", "plastic strain rate |d^p| of the last step"),
    COMPUTED("pressure", c_pressure, 1, sph_output_f64, "Pa", "Scalar",
             "tr(stress)/3 (negative in compression)"),
    COMPUTED("von_mises", c_von_mises, 1, sph_output_f64, "Pa", "Scalar", "sqrt(3 J2)"),
    COMPUTED("sigma1", c_sigma1, 3, sph_output_f64, "1", "Vector",
             "unit vector of the most compressive in-plane principal stress"),
    COMPUTED("dvol", c_dvol, 1, sph_output_f64, "1/s", "Scalar", "volumetric rate l_xx + l_yy"),
    COMPUTED("dxy", c_dxy, 1, sph_output_f64, "1/s", "Scalar", "shear rate (l_xy + l_yx)/2"),
    COMPUTED("gid", c_gid, 1, sph_output_i64, "1", "Scalar", "global particle id"),
    COMPUTED("kind", c_kind, 1, sph_output_i32, "1", "Scalar", "0 = soil, 1 = wall"),
    COMPUTED("material", c_material, 1, sph_output_i32, "1", "Scalar",
             "material index (walls: -1)"),
    COMPUTED("marker", c_marker, 1, sph_output_i32, "1", "Scalar", "colour layer"),
};
#undef ARRAY
#undef COMPUTED
const int sph_output_nfields = (int)(sizeof sph_output_fields / sizeof *sph_output_fields);

const struct sph_output_field *output_fields(const struct sph_output *o, int *n) {
  *n = o->nfields ? o->nfields : sph_output_nfields;
  return o->nfields ? o->fields : sph_output_fields;
}

/* The run's datasets: the fixed ones, then the state variables to output. */
static void fields_of_run(struct sph_output *o, const struct sph_particles *p) {
  const int cap = (int)(sizeof o->fields / sizeof *o->fields);
  o->nfields = 0;
  for (int k = 0; k < sph_output_nfields; k++) o->fields[o->nfields++] = sph_output_fields[k];
  for (int k = 0; k < p->nstate; k++) {
    const struct sph_state_var *v = p->state_var[k];
    if (!v->output) continue;
    if (o->nfields == cap) sph_error("too many snapshot datasets (%d)", cap);
    o->fields[o->nfields++] = (struct sph_output_field){
        v->name, 1, sph_output_f64, v->unit, v->doc, "Scalar", sph_nfields + k, NULL};
  }
}

/* ---- small helpers ------------------------------------------------------- */

static hid_t hchk(hid_t r, const char *what, const char *file) {
  if (r < 0) sph_error("HDF5: %s failed for %s", what, file);
  return r;
}
#define HCHK(call, file) hchk((hid_t)(call), #call, (file))

/* The snapshot's policy on top of io/h5.c: a failed write stops the run
 * (every rank aborts together, MPI_Abort), naming the file. */
static void attr_double(hid_t loc, const char *name, double v, const char *file) {
  if (h5_attr_scalar_write(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v))
    sph_error("HDF5: writing attribute %s failed for %s", name, file);
}

static void attr_i64(hid_t loc, const char *name, int64_t v, const char *file) {
  if (h5_attr_scalar_write(loc, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v))
    sph_error("HDF5: writing attribute %s failed for %s", name, file);
}

static void attr_i32(hid_t loc, const char *name, int32_t v, const char *file) {
  if (h5_attr_scalar_write(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT32, &v))
    sph_error("HDF5: writing attribute %s failed for %s", name, file);
}

static void attr_string(hid_t loc, const char *name, const char *s, const char *file) {
  if (h5_attr_string_write(loc, name, s))
    sph_error("HDF5: writing attribute %s failed for %s", name, file);
}

/* Packs dataset f of the owned particles into o->buf (row major [n][ncomp]). */
static void pack(struct sph_output *o, const struct sph_particles *p,
                 const struct sph_output_field *f, size_t nloc) {
  const size_t *idx = o->idx;
  if (f->array >= 0) {
    double *d = o->buf;
    for (int c = 0; c < f->ncomp; c++) {
      const int a = f->array + c;
      const double *v = a < sph_nfields ? particles_field(p, a) : p->state[a - sph_nfields];
      for (size_t j = 0; j < nloc; j++) d[(size_t)f->ncomp * j + c] = v[idx[j]];
    }
    return;
  }
  const size_t bytes = (size_t)f->ncomp * (f->type == sph_output_i32 ? 4 : 8);
  for (size_t j = 0; j < nloc; j++) f->compute(p, idx[j], (char *)o->buf + bytes * j);
}

void output_snapshot(struct sph_output *o, const struct sph_particles *p,
                     const struct sph_diagnostics *d) {
  /* owned particles, in storage order */
  size_t nloc = 0;
  for (size_t i = 0; i < p->n; i++) nloc += p->owned[i] == 1;
  if (nloc > o->idx_cap) {
    o->idx_cap = nloc + nloc / 2;
    o->idx = sph_realloc(o->idx, o->idx_cap * sizeof *o->idx);
  }
  for (size_t i = 0, j = 0; i < p->n; i++)
    if (p->owned[i] == 1) o->idx[j++] = i;
  if (nloc * 6 * sizeof(double) > o->buf_bytes) {
    o->buf_bytes = (nloc + nloc / 2) * 6 * sizeof(double);
    o->buf = sph_realloc(o->buf, o->buf_bytes);
  }

  long long nl = (long long)nloc, off = 0, ntot = 0;
  MPI_Exscan(&nl, &off, 1, MPI_LONG_LONG, MPI_SUM, o->comm);
  if (o->rank == 0) off = 0; /* MPI_Exscan leaves rank 0's result undefined */
  MPI_Allreduce(&nl, &ntot, 1, MPI_LONG_LONG, MPI_SUM, o->comm);

  /* attribute values: rank 0's, so every rank writes identical metadata */
  double dv[4] = {d->time, d->shortening, d->gravity[0], d->gravity[1]};
  long long iv[2] = {d->step, d->stage};
  MPI_Bcast(dv, 4, MPI_DOUBLE, 0, o->comm);
  MPI_Bcast(iv, 2, MPI_LONG_LONG, 0, o->comm);

  struct sph_output_entry e;
  memset(&e, 0, sizeof e);
  snprintf(e.file, sizeof e.file, "snap_%05d.h5", o->nsnap);
  e.time = dv[0];
  e.shortening = dv[1];
  e.step = (long)iv[0];
  e.n = ntot;
  char *path = output_join(o->dir, e.file);
  size_t tl = strlen(path) + 5;
  char *tmp = sph_malloc(tl);
  snprintf(tmp, tl, "%s.tmp", path);
  const char *fn = tmp;
  fields_of_run(o, p);
  { /* room for the file first (see h5_space_check); every rank stops together */
    double per = 0.0; /* bytes per particle, from the dataset list */
    for (int k = 0; k < o->nfields; k++)
      per += o->fields[k].ncomp * (o->fields[k].type == sph_output_i32 ? 4.0 : 8.0);
    double bytes = (double)ntot * per + (o->config ? (double)strlen(o->config) : 0.0) +
                   (o->provenance ? (double)strlen(o->provenance) : 0.0);
    char why[SPH_PATH_MAX + 160] = "";
    int bad = o->rank == 0 && h5_space_check(o->dir, bytes, why, sizeof why);
    MPI_Bcast(&bad, 1, MPI_INT, 0, o->comm);
    if (bad) {
      char msg[SPH_PATH_MAX + 320];
      snprintf(msg, sizeof msg, "no snapshot %s at step %lld: not enough free space (disk full?): %s; "
               "the run stops here and its "
               "checkpoints are intact", e.file, iv[0], why);
      sph_fail_all(o->rank == 0 ? msg : NULL);
    }
  }

  hid_t fapl = HCHK(H5Pcreate(H5P_FILE_ACCESS), fn);
  HCHK(H5Pset_fapl_mpio(fapl, o->comm, MPI_INFO_NULL), fn);
  /* 1.8 object headers: attributes larger than 64 KiB (the config text) go
   * to dense storage; files stay readable by HDF5 >= 1.8. */
  HCHK(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), fn);
  HCHK(H5Pset_all_coll_metadata_ops(fapl, 1), fn);
  HCHK(H5Pset_coll_metadata_write(fapl, 1), fn);
  hid_t file = HCHK(H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl), fn);
  HCHK(H5Pclose(fapl), fn);

  hid_t dxpl = HCHK(H5Pcreate(H5P_DATASET_XFER), fn);
  HCHK(H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE), fn);
  hid_t dcpl = HCHK(H5Pcreate(H5P_DATASET_CREATE), fn);
  HCHK(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), fn);

  for (int k = 0; k < o->nfields; k++) {
    const struct sph_output_field *f = &o->fields[k];
    hid_t ftype, mtype;
    switch (f->type) {
    case sph_output_i64:
      ftype = H5T_STD_I64LE;
      mtype = H5T_NATIVE_INT64;
      break;
    case sph_output_i32:
      ftype = H5T_STD_I32LE;
      mtype = H5T_NATIVE_INT32;
      break;
    default:
      ftype = H5T_IEEE_F64LE;
      mtype = H5T_NATIVE_DOUBLE;
    }
    int rank = f->ncomp == 1 ? 1 : 2;
    hsize_t dims[2] = {(hsize_t)ntot, (hsize_t)f->ncomp};
    hid_t fspace = hchk(H5Screate_simple(rank, dims, NULL), f->name, fn);
    /* optional gzip (with shuffle) on chunks of 64k rows; HDF5 >= 1.10.2
     * writes filtered datasets collectively */
    hid_t zcpl = -1;
    if (o->compress > 0 && ntot > 0) {
      zcpl = HCHK(H5Pcopy(dcpl), fn);
      hsize_t chunk[2] = {(hsize_t)(ntot < 65536 ? ntot : 65536), (hsize_t)f->ncomp};
      HCHK(H5Pset_chunk(zcpl, rank, chunk), fn);
      HCHK(H5Pset_shuffle(zcpl), fn);
      HCHK(H5Pset_deflate(zcpl, (unsigned)o->compress), fn);
    }
    hid_t dset = hchk(H5Dcreate2(file, f->name, ftype, fspace, H5P_DEFAULT,
                                 zcpl >= 0 ? zcpl : dcpl, H5P_DEFAULT),
                      f->name, fn);
    if (zcpl >= 0) HCHK(H5Pclose(zcpl), fn);
    attr_string(dset, "unit", f->unit, fn);
    if (ntot > 0) {
      pack(o, p, f, nloc);
      hsize_t mdims[2] = {nloc ? (hsize_t)nloc : 1, (hsize_t)f->ncomp};
      hid_t mspace = hchk(H5Screate_simple(rank, mdims, NULL), f->name, fn);
      if (nloc > 0) {
        hsize_t start[2] = {(hsize_t)off, 0};
        hsize_t count[2] = {(hsize_t)nloc, (hsize_t)f->ncomp};
        hchk(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, count, NULL),
             f->name, fn);
      } else {
        hchk(H5Sselect_none(fspace), f->name, fn);
        hchk(H5Sselect_none(mspace), f->name, fn);
      }
      hchk(H5Dwrite(dset, mtype, mspace, fspace, dxpl, o->buf), f->name, fn);
      HCHK(H5Sclose(mspace), fn);
    }
    HCHK(H5Dclose(dset), fn);
    HCHK(H5Sclose(fspace), fn);
  }
  if (o->vertex) { /* the XDMF connectivity 0..n-1 (xdmf.c) where ids have gaps */
    int64_t *v = o->buf;
    for (size_t j = 0; j < nloc; j++) v[j] = (int64_t)(off + (long long)j);
    hsize_t dim = (hsize_t)ntot;
    hid_t fspace = hchk(H5Screate_simple(1, &dim, NULL), "vertex", fn);
    hid_t dset = hchk(H5Dcreate2(file, "vertex", H5T_STD_I64LE, fspace, H5P_DEFAULT, dcpl,
                                 H5P_DEFAULT), "vertex", fn);
    attr_string(dset, "unit", "1", fn);
    hsize_t mdim = nloc ? (hsize_t)nloc : 1;
    hid_t mspace = hchk(H5Screate_simple(1, &mdim, NULL), "vertex", fn);
    if (nloc > 0) {
      hsize_t start = (hsize_t)off, count = (hsize_t)nloc;
      hchk(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &start, NULL, &count, NULL), "vertex", fn);
    } else {
      hchk(H5Sselect_none(fspace), "vertex", fn);
      hchk(H5Sselect_none(mspace), "vertex", fn);
    }
    if (ntot > 0) hchk(H5Dwrite(dset, H5T_NATIVE_INT64, mspace, fspace, dxpl, v), "vertex", fn);
    HCHK(H5Sclose(mspace), fn);
    HCHK(H5Dclose(dset), fn);
    HCHK(H5Sclose(fspace), fn);
    e.vertex = 1;
  }
  HCHK(H5Pclose(dcpl), fn);
  HCHK(H5Pclose(dxpl), fn);

  attr_double(file, "time", dv[0], fn);
  attr_double(file, "shortening", dv[1], fn);
  attr_double(file, "gravity_x", dv[2], fn);
  attr_double(file, "gravity_y", dv[3], fn);
  /* the slope angle the analysis needs, from the gravity actually applied */
  attr_double(file, "gravity_tilt", atan2(dv[2], -dv[3]) * 180.0 / M_PI, fn);
  attr_i64(file, "step", iv[0], fn);
  attr_i32(file, "stage", (int32_t)iv[1], fn);
  attr_i64(file, "n_particles", ntot, fn);
  attr_i32(file, "n_ranks", o->nranks, fn);
  attr_string(file, "config", o->config, fn);
  attr_string(file, "provenance", o->provenance ? o->provenance : "", fn);
  attr_string(file, "version", SANDSPH_GIT_VERSION, fn);
  attr_string(file, "format", SNAPSHOT_FORMAT, fn);
  HCHK(H5Fclose(file), fn);

  if (o->rank == 0) {
    if (rename(tmp, path) != 0)
      sph_error("cannot rename %s to %s: %s", tmp, path, strerror(errno));
  }
  if (o->nsnap == o->snap_cap) {
    o->snap_cap = o->snap_cap ? 2 * o->snap_cap : 16;
    o->snaps = sph_realloc(o->snaps, (size_t)o->snap_cap * sizeof *o->snaps);
  }
  o->snaps[o->nsnap++] = e;
  if (o->rank == 0 && output_xdmf_write(o->dir, o->snaps, o->nsnap, o->fields, o->nfields) != 0)
    sph_error("cannot write %s/snapshots.xdmf: %s", o->dir, strerror(errno));
  free(tmp);
  free(path);
  /* on return every rank may rely on the snapshot and index being in place */
  MPI_Barrier(o->comm);
}

