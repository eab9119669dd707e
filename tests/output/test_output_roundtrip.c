/* Output read-back: synthetic particles (owned and ghosts interleaved, every
 * value a known function of the global id) are written as two snapshots and
 * a few series rows, then read back with the serial HDF5 library on rank 0:
 * datasets, shapes and types, every gid once, bit-exact values, derived
 * fields against independent formulas and hand-computed directions,
 * attributes, the XDMF index, no temporary files, series.csv. Also checks
 * that output_open fails on every rank (no hang) for an impossible path.
 *
 * Usage: test_output_roundtrip OUTDIR   (OUTDIR is emptied of run files and
 * kept afterwards for the Python checks). */
#include <dirent.h>
#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sandsph/config/config.h"
#include "sandsph/io/output.h"
#include "sandsph/state/sim.h"
#include "sandsph/core/particles.h"
#include "version.h"

static int fails = 0;
#define CHECK(cond, ...)                                                   \
  do {                                                                     \
    if (!(cond)) {                                                         \
      fails++;                                                             \
      if (fails < 40) {                                                    \
        fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);               \
        fprintf(stderr, __VA_ARGS__);                                      \
        fputc('\n', stderr);                                               \
      }                                                                    \
    }                                                                      \
  } while (0)

/* ---- the synthetic particles ------------------------------------------- */

enum { NSNAP = 2 };
static const long n_of_snap[NSNAP] = {40, 57};

static int owner(long g, int s, int nranks) { return s == 0 ? (int)(g % nranks) : 0; }

struct values {
  double x[3], v[3], rho, sig[6], eps_p, dplastic, l[4];
  int kind, material, marker;
};

static void values_of(long g, int s, struct values *o) {
  double G = (double)g;
  o->x[0] = 0.01 * G + 0.1 * s + 1e-3 * sin(G);
  o->x[1] = 0.005 * (double)(g % 7) + 1e-4 * cos(G);
  o->x[2] = 0.0;
  o->v[0] = 1e-3 * G;
  o->v[1] = -2e-3 * G + s;
  o->v[2] = 0.5 * s;
  o->rho = 1600.0 + G + 0.25 * s;
  o->sig[S_XX] = -1000.0 - 10.0 * G - s;
  o->sig[S_YY] = -2000.0 + 3.0 * G;
  o->sig[S_ZZ] = -1500.0 + 100.0 * sin(G);
  o->sig[S_XY] = 50.0 * cos(G);
  o->sig[S_YZ] = 0.1 * G;
  o->sig[S_XZ] = -0.2 * G;
  /* hand cases: in-plane stresses with a known most compressive direction */
  static const double hand[5][3] = {
      {-3.0, -1.0, 0.0},  /* gid 0: horizontal          -> (1, 0)      */
      {-2.0, -2.0, -1.0}, /* gid 1: sxy < 0             -> (1, 1)/sqrt2 */
      {-1.0, -3.0, 0.0},  /* gid 2: vertical            -> (0, 1)      */
      {-2.0, -2.0, 1.0},  /* gid 3: sxy > 0             -> (-1, 1)/sqrt2 */
      {-5.0, -5.0, 0.0},  /* gid 4: isotropic in plane  -> (0, 1)      */
  };
  if (g < 5) {
    o->sig[S_XX] = hand[g][0];
    o->sig[S_YY] = hand[g][1];
    o->sig[S_XY] = hand[g][2];
    o->sig[S_ZZ] = -2.0;
    o->sig[S_YZ] = o->sig[S_XZ] = 0.0;
  }
  o->eps_p = 1e-3 * G * (s + 1);
  o->dplastic = 1e-4 * G + 1e-7 * s;
  o->l[0] = 1e-3 * G;
  o->l[1] = 2e-3 + 1e-5 * G;
  o->l[2] = -1e-3 * G;
  o->l[3] = 0.5e-3 * s;
  o->kind = g % 5 == 4 ? sph_kind_wall : sph_kind_soil;
  o->material = o->kind == sph_kind_wall ? -1 : (int)(g % 3);
  o->marker = (int)(g / 4);
}

static void set_particle(struct sph_particles *p, size_t i, long g, int s,
                         int owned) {
  struct values v;
  values_of(g, s, &v);
  if (!owned) { /* a ghost: same gid, garbage values that must not appear */
    for (int c = 0; c < 3; c++) v.x[c] = v.v[c] = -999.0;
    v.rho = -1.0;
    for (int c = 0; c < 6; c++) v.sig[c] = 12345.0;
    v.marker = -77;
  }
  p->gid[i] = g;
  p->owned[i] = (uint8_t)owned;
  p->kind[i] = (uint8_t)v.kind;
  p->material[i] = (int16_t)v.material;
  p->wall[i] = v.kind == sph_kind_wall ? 0 : -1;
  p->marker[i] = v.marker;
  for (int c = 0; c < 3; c++) {
    p->x[c][i] = v.x[c];
    p->v[c][i] = v.v[c];
    p->x0[c][i] = v.x[c];
  }
  p->rho[i] = v.rho;
  for (int c = 0; c < 6; c++) p->sig[c][i] = v.sig[c];
  p->eps_p[i] = v.eps_p;
  p->dplastic[i] = v.dplastic;
  for (int c = 0; c < 4; c++) p->l[c][i] = v.l[c];
  p->mass[i] = 1.0;
}

/* Owned particles of this rank with ghosts interleaved: after every 4th gid
 * a ghost copy (a periodic image of our own particle or a halo copy of a
 * neighbour's). */
static void build(struct sph_particles *p, int s, int rank, int nranks) {
  p->n = 0;
  p->n_owned = 0;
  for (long g = 0; g < n_of_snap[s]; g++) {
    if (owner(g, s, nranks) == rank) {
      set_particle(p, particles_append(p), g, s, 1);
      p->n_owned++;
    }
    if (g % 4 == 1) set_particle(p, particles_append(p), g, s, 0);
  }
}

static void diag_of(int s, struct sph_diagnostics *d) {
  memset(d, 0, sizeof *d);
  d->step = 100 * (s + 1);
  d->stage = s == 0 ? sph_stage_geostatic : sph_stage_push;
  d->time = 0.5 * s - 0.25;
  d->shortening = 0.001 * s;
  d->dt = 1e-5 * (s + 1);
  d->kinetic = 0.1 / (s + 1);
  d->w_internal = -2.5 * s;
  d->w_gravity = 1.0 / 3.0;
  d->v_rms = 1e-4 * (s + 1);
  d->v_max = 2e-4;
  d->a_rms = 1e-3;
  d->mass = 123.456;
  d->area = 0.0785;
  d->n_soil = 48;
  d->n_wall = 9;
}

/* ---- reading back -------------------------------------------------------- */

static void *read_dataset(hid_t f, const char *name, int ncomp, long n, int type) {
  if (H5Lexists(f, name, H5P_DEFAULT) <= 0) {
    CHECK(0, "dataset %s missing", name);
    return NULL;
  }
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  int rank = H5Sget_simple_extent_ndims(sp);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(sp, dims, NULL);
  CHECK(rank == (ncomp == 1 ? 1 : 2), "%s: rank %d", name, rank);
  CHECK((long)dims[0] == n, "%s: %llu rows, want %ld", name,
        (unsigned long long)dims[0], n);
  if (ncomp > 1) CHECK((int)dims[1] == ncomp, "%s: %llu columns", name,
                       (unsigned long long)dims[1]);
  hid_t t = H5Dget_type(d);
  hid_t mtype;
  size_t size;
  if (type == sph_output_f64) {
    CHECK(H5Tget_class(t) == H5T_FLOAT && H5Tget_size(t) == 8, "%s: not double", name);
    mtype = H5T_NATIVE_DOUBLE;
    size = 8;
  } else {
    size = type == sph_output_i64 ? 8 : 4;
    CHECK(H5Tget_class(t) == H5T_INTEGER && H5Tget_size(t) == size &&
              H5Tget_sign(t) == H5T_SGN_2,
          "%s: not int%zu", name, 8 * size);
    mtype = type == sph_output_i64 ? H5T_NATIVE_INT64 : H5T_NATIVE_INT32;
  }
  CHECK(H5Aexists(d, "unit") > 0, "%s: no unit attribute", name);
  if ((long)dims[0] != n || (ncomp > 1 && (int)dims[1] != ncomp) ||
      rank != (ncomp == 1 ? 1 : 2)) { /* wrong shape: do not read */
    H5Tclose(t);
    H5Sclose(sp);
    H5Dclose(d);
    return NULL;
  }
  void *buf = calloc((size_t)(n ? n : 1) * (size_t)ncomp, size);
  CHECK(H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0, "%s: read", name);
  H5Tclose(t);
  H5Sclose(sp);
  H5Dclose(d);
  return buf;
}

static double attr_double(hid_t f, const char *name) {
  double v = NAN;
  if (H5Aexists(f, name) <= 0) {
    CHECK(0, "attribute %s missing", name);
    return v;
  }
  hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  CHECK(H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0, "attribute %s: read", name);
  H5Aclose(a);
  return v;
}

static long long attr_int(hid_t f, const char *name, size_t want_size) {
  long long v = -1;
  if (H5Aexists(f, name) <= 0) {
    CHECK(0, "attribute %s missing", name);
    return v;
  }
  hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  CHECK(H5Tget_class(t) == H5T_INTEGER && H5Tget_size(t) == want_size,
        "attribute %s: not a %zu-byte integer", name, want_size);
  CHECK(H5Aread(a, H5T_NATIVE_LLONG, &v) >= 0, "attribute %s: read", name);
  H5Tclose(t);
  H5Aclose(a);
  return v;
}

static char *attr_string(hid_t f, const char *name) {
  if (H5Aexists(f, name) <= 0) {
    CHECK(0, "attribute %s missing", name);
    return calloc(1, 1);
  }
  hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  CHECK(H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t),
        "attribute %s: not a fixed-length string", name);
  size_t n = H5Tget_size(t);
  char *s = calloc(n + 1, 1);
  CHECK(H5Aread(a, t, s) >= 0, "attribute %s: read", name);
  H5Tclose(t);
  H5Aclose(a);
  return s;
}

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }
static int close12(double a, double b) {
  return fabs(a - b) <= 1e-12 * fmax(1.0, fabs(b));
}

static void check_snapshot(const char *dir, int s, int nranks, const char *config) {
  char path[4096];
  snprintf(path, sizeof path, "%s/snap_%05d.h5", dir, s);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    CHECK(0, "cannot open %s", path);
    return;
  }
  long n = n_of_snap[s];
  void *buf[64] = {0};
  for (int k = 0; k < sph_output_nfields; k++) {
    const struct sph_output_field *fl = &sph_output_fields[k];
    buf[k] = read_dataset(f, fl->name, fl->ncomp, n, fl->type);
  }
  hsize_t nobj = 0;
  H5Gget_num_objs(f, &nobj);
  CHECK((int)nobj == sph_output_nfields, "%llu objects in /, want %d",
        (unsigned long long)nobj, sph_output_nfields);
  int k_pos = -1, k_vel = -1, k_rho = -1, k_sig = -1, k_eps = -1, k_rate = -1,
      k_p = -1, k_q = -1, k_s1 = -1, k_dvol = -1, k_dxy = -1, k_gid = -1,
      k_kind = -1, k_mat = -1, k_mark = -1;
  for (int k = 0; k < sph_output_nfields; k++) {
    const char *nm = sph_output_fields[k].name;
    if (!strcmp(nm, "position")) k_pos = k;
    if (!strcmp(nm, "velocity")) k_vel = k;
    if (!strcmp(nm, "density")) k_rho = k;
    if (!strcmp(nm, "stress")) k_sig = k;
    if (!strcmp(nm, "plastic_strain")) k_eps = k;
    if (!strcmp(nm, "plastic_rate")) k_rate = k;
    if (!strcmp(nm, "pressure")) k_p = k;
    if (!strcmp(nm, "von_mises")) k_q = k;
    if (!strcmp(nm, "sigma1")) k_s1 = k;
    if (!strcmp(nm, "dvol")) k_dvol = k;
    if (!strcmp(nm, "dxy")) k_dxy = k;
    if (!strcmp(nm, "gid")) k_gid = k;
    if (!strcmp(nm, "kind")) k_kind = k;
    if (!strcmp(nm, "material")) k_mat = k;
    if (!strcmp(nm, "marker")) k_mark = k;
  }
  int ks[] = {k_pos, k_vel, k_rho, k_sig, k_eps, k_rate, k_p, k_q,
              k_s1, k_dvol, k_dxy, k_gid, k_kind, k_mat, k_mark};
  for (size_t j = 0; j < sizeof ks / sizeof ks[0]; j++) {
    if (ks[j] < 0 || !buf[ks[j]]) {
      CHECK(0, "snapshot %d: a dataset of the interface is missing", s);
      goto out;
    }
  }

  const double *pos = buf[k_pos], *vel = buf[k_vel], *rho = buf[k_rho],
               *sig = buf[k_sig], *eps = buf[k_eps], *rate = buf[k_rate],
               *pr = buf[k_p], *q = buf[k_q], *s1 = buf[k_s1],
               *dvol = buf[k_dvol], *dxy = buf[k_dxy];
  const int64_t *gid = buf[k_gid];
  const int32_t *kind = buf[k_kind], *mat = buf[k_mat], *mark = buf[k_mark];
  int *seen = calloc((size_t)n, sizeof *seen);
  for (long r = 0; r < n; r++) {
    long g = (long)gid[r];
    if (g < 0 || g >= n) {
      CHECK(0, "snapshot %d row %ld: gid %ld out of range", s, r, g);
      continue;
    }
    seen[g]++;
    struct values v;
    values_of(g, s, &v);
    int ok = 1;
    for (int c = 0; c < 3; c++)
      ok &= same(pos[3 * r + c], v.x[c]) && same(vel[3 * r + c], v.v[c]);
    for (int c = 0; c < 6; c++) ok &= same(sig[6 * r + c], v.sig[c]);
    ok &= same(rho[r], v.rho) && same(eps[r], v.eps_p) && same(rate[r], v.dplastic);
    ok &= kind[r] == v.kind && mat[r] == v.material && mark[r] == v.marker;
    CHECK(ok, "snapshot %d gid %ld: stored values differ", s, g);

    /* derived fields, from independent formulas */
    const double *S = v.sig;
    double p = (S[0] + S[1] + S[2]) / 3.0;
    double vm = sqrt(0.5 * ((S[0] - S[1]) * (S[0] - S[1]) +
                            (S[1] - S[2]) * (S[1] - S[2]) +
                            (S[2] - S[0]) * (S[2] - S[0])) +
                     3.0 * (S[3] * S[3] + S[4] * S[4] + S[5] * S[5]));
    CHECK(close12(pr[r], p), "gid %ld: pressure %.17g, want %.17g", g, pr[r], p);
    CHECK(close12(q[r], vm), "gid %ld: von_mises %.17g, want %.17g", g, q[r], vm);
    CHECK(close12(dvol[r], v.l[0] + v.l[3]), "gid %ld: dvol", g);
    CHECK(close12(dxy[r], 0.5 * (v.l[1] + v.l[2])), "gid %ld: dxy", g);
    const double *e = &s1[3 * r];
    double c = 0.5 * (S[0] + S[1]);
    double rad = sqrt(0.25 * (S[0] - S[1]) * (S[0] - S[1]) + S[3] * S[3]);
    double lmin = c - rad;
    double scale = fabs(c) + rad;
    CHECK(e[2] == 0.0, "gid %ld: sigma1 z = %g", g, e[2]);
    CHECK(fabs(hypot(e[0], e[1]) - 1.0) <= 1e-12, "gid %ld: sigma1 not unit", g);
    CHECK(fabs(S[0] * e[0] + S[3] * e[1] - lmin * e[0]) <= 1e-12 * scale &&
              fabs(S[3] * e[0] + S[1] * e[1] - lmin * e[1]) <= 1e-12 * scale,
          "gid %ld: sigma1 (%g, %g) is not the most compressive direction", g,
          e[0], e[1]);
    CHECK(e[1] > 0.0 || (e[1] == 0.0 && e[0] > 0.0), "gid %ld: sigma1 sign", g);
    if (g < 5) {
      const double h = sqrt(0.5);
      static const double want[5][2] = {{1, 0}, {0, 0}, {0, 1}, {0, 0}, {0, 1}};
      double wx = want[g][0], wy = want[g][1];
      if (g == 1) wx = wy = h;
      if (g == 3) wx = -h, wy = h;
      CHECK(fabs(e[0] - wx) <= 1e-12 && fabs(e[1] - wy) <= 1e-12,
            "gid %ld: sigma1 (%.17g, %.17g), want (%.17g, %.17g)", g, e[0], e[1],
            wx, wy);
    }
  }
  for (long g = 0; g < n; g++)
    CHECK(seen[g] == 1, "snapshot %d: gid %ld appears %d times", s, g, seen[g]);
  free(seen);

  {
    struct sph_diagnostics d;
    diag_of(s, &d);
    CHECK(same(attr_double(f, "time"), d.time), "attribute time");
    CHECK(same(attr_double(f, "shortening"), d.shortening), "attribute shortening");
    CHECK(attr_int(f, "step", 8) == d.step, "attribute step");
    CHECK(attr_int(f, "stage", 4) == d.stage, "attribute stage");
    CHECK(attr_int(f, "n_particles", 8) == n, "attribute n_particles");
    CHECK(attr_int(f, "n_ranks", 4) == nranks, "attribute n_ranks");
    char *t = attr_string(f, "config");
    CHECK(strcmp(t, config) == 0, "attribute config differs from config.ini text");
    free(t);
    t = attr_string(f, "version");
    CHECK(strcmp(t, SANDSPH_GIT_VERSION) == 0 && t[0], "attribute version '%s'", t);
    free(t);
    t = attr_string(f, "format");
    CHECK(strcmp(t, "sandsph-snapshot-1") == 0, "attribute format '%s'", t);
    free(t);
  }
out:
  for (int k = 0; k < sph_output_nfields; k++) free(buf[k]);
  H5Fclose(f);
}

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, n = 0;
  char *s = malloc(cap);
  size_t r;
  while ((r = fread(s + n, 1, cap - n - 1, f)) > 0) {
    n += r;
    if (cap - n < 2) s = realloc(s, cap *= 2);
  }
  fclose(f);
  s[n] = '\0';
  if (len) *len = n;
  return s;
}

static int count(const char *hay, const char *needle) {
  int c = 0;
  for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle)) c++;
  return c;
}

static void check_files(const char *dir, const char *config) {
  char path[4096];
  /* the XDMF index */
  snprintf(path, sizeof path, "%s/snapshots.xdmf", dir);
  char *x = slurp(path, NULL);
  CHECK(x != NULL, "cannot read %s", path);
  if (x) {
    CHECK(strncmp(x, "<?xml", 5) == 0, "xdmf: no XML declaration");
    CHECK(strstr(x, "</Xdmf>") != NULL, "xdmf: not closed");
    CHECK(count(x, "CollectionType=\"Temporal\"") == 1, "xdmf: temporal collection");
    CHECK(count(x, "GridType=\"Uniform\"") == NSNAP, "xdmf: %d grids",
          count(x, "GridType=\"Uniform\""));
    CHECK(count(x, "TopologyType=\"Polyvertex\"") == NSNAP, "xdmf: topology");
    CHECK(count(x, "<Time Value=") == NSNAP, "xdmf: time values");
    CHECK(count(x, "AttributeType=\"Tensor6\"") == NSNAP, "xdmf: stress tensor");
    CHECK(strstr(x, "snap_00000.h5:/position") && strstr(x, "snap_00001.h5:/stress"),
          "xdmf: dataset references");
    char want[128];
    snprintf(want, sizeof want, "NumberOfElements=\"%ld\"", n_of_snap[1]);
    CHECK(strstr(x, want) != NULL, "xdmf: %s", want);
    CHECK(count(x, "<Attribute ") == NSNAP * sph_output_nfields, "xdmf: attributes");
    free(x);
  }
  /* no temporary files */
  DIR *dd = opendir(dir);
  CHECK(dd != NULL, "cannot list %s", dir);
  int nsnapfiles = 0;
  if (dd) {
    struct dirent *de;
    while ((de = readdir(dd))) {
      size_t l = strlen(de->d_name);
      CHECK(!(l > 4 && strcmp(de->d_name + l - 4, ".tmp") == 0),
            "temporary file left: %s", de->d_name);
      if (strncmp(de->d_name, "snap_", 5) == 0) nsnapfiles++;
    }
    closedir(dd);
  }
  CHECK(nsnapfiles == NSNAP, "%d snapshot files", nsnapfiles);
  /* config.ini */
  snprintf(path, sizeof path, "%s/config.ini", dir);
  char *c = slurp(path, NULL);
  CHECK(c && strcmp(c, config) == 0, "config.ini differs from config_write_resolved");
  free(c);
  /* series.csv: header + 3 rows */
  snprintf(path, sizeof path, "%s/series.csv", dir);
  char *csv = slurp(path, NULL);
  CHECK(csv != NULL, "cannot read %s", path);
  if (csv) {
    size_t hl = strlen(sph_output_series_header);
    CHECK(strncmp(csv, sph_output_series_header, hl) == 0 && csv[hl] == '\n',
          "series.csv header");
    CHECK(strncmp(csv, "step,stage,time,shortening,dt,kinetic,w_internal,"
                       "w_gravity,v_rms,v_max,a_rms,mass,area,n_soil,n_wall,elastic,"
                       "kinetic_ratio,inertial\n",
                  hl + 1) == 0,
          "series.csv header is not the documented one");
    CHECK(count(csv, "\n") == 1 + 3, "series.csv: %d lines", count(csv, "\n"));
    const char *row = strchr(csv, '\n') + 1;
    const char *want_row = "100,0,-0.25,0,1e-05,0.1,-0,0.3333333333,0.0001,0.0002,"
                           "0.001,123.456,0.0785,48,9,0,0,0\n";
    CHECK(strncmp(row, want_row, strlen(want_row)) == 0,
          "series.csv first row: %.120s", row);
    CHECK(count(row, ",") == 3 * 17, "series.csv: columns");
    free(csv);
  }
}

static void remove_run_files(const char *dir) {
  DIR *dd = opendir(dir);
  if (!dd) return;
  struct dirent *de;
  char path[4096];
  while ((de = readdir(dd))) {
    const char *n = de->d_name;
    if (strncmp(n, "snap_", 5) == 0 || strncmp(n, "snapshots.xdmf", 14) == 0 ||
        strcmp(n, "config.ini") == 0 || strcmp(n, "series.csv") == 0) {
      snprintf(path, sizeof path, "%s/%s", dir, n);
      unlink(path);
    }
  }
  closedir(dd);
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  int rank, nranks;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &nranks);
  if (argc < 2) {
    if (rank == 0) fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    MPI_Finalize();
    return 2;
  }
  const char *dir = argv[1];
  if (rank == 0) remove_run_files(dir);

  struct sph_config cfg;
  memset(&cfg, 0, sizeof cfg);
  snprintf(cfg.name, sizeof cfg.name, "roundtrip");
  snprintf(cfg.output_dir, sizeof cfg.output_dir, "%s", dir);
  cfg.dimension = 2;
  cfg.spacing = 0.01;
  cfg.h_over_spacing = 1.3;
  cfg.domain[0] = -0.1, cfg.domain[1] = 1.0, cfg.domain[2] = -0.1, cfg.domain[3] = 0.5;
  cfg.gravity = 9.81;
  cfg.cfl = 0.2;
  cfg.series_interval = 1;

  /* an impossible directory (below a regular file): NULL on every rank */
  char blocker[4096], bad[4200];
  snprintf(blocker, sizeof blocker, "%s.blocker", dir);
  snprintf(bad, sizeof bad, "%s/sub", blocker);
  if (rank == 0) {
    FILE *b = fopen(blocker, "w");
    if (b) fclose(b);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) fprintf(stderr, "(an error message about %s is expected)\n", bad);
  struct sph_output *o = output_open(bad, &cfg, MPI_COMM_WORLD);
  CHECK(o == NULL, "output_open succeeded below a regular file");
  if (o) output_close(o);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) unlink(blocker);

  o = output_open(dir, &cfg, MPI_COMM_WORLD);
  CHECK(o != NULL, "output_open(%s) failed", dir);
  if (!o) MPI_Abort(MPI_COMM_WORLD, 1);
  CHECK(strcmp(output_dir(o), dir) == 0, "output_dir");
  CHECK(output_snapshot_count(o) == 0, "snapshot count at start");

  struct sph_particles p;
  particles_init(&p);
  struct sph_diagnostics d;
  for (int s = 0; s < NSNAP; s++) {
    build(&p, s, rank, nranks);
    diag_of(s, &d);
    output_series(o, &d);
    output_snapshot(o, &p, &d);
    if (s == 0) output_series(o, &d);
  }
  CHECK(output_snapshot_count(o) == NSNAP, "snapshot count %d",
        output_snapshot_count(o));
  output_close(o);
  particles_free(&p);

  if (rank == 0) {
    /* the text config.ini and the attribute must hold */
    char *text = NULL;
    size_t len = 0;
    FILE *ms = open_memstream(&text, &len);
    config_write_resolved(&cfg, ms);
    fclose(ms);
    for (int s = 0; s < NSNAP; s++) check_snapshot(dir, s, nranks, text);
    check_files(dir, text);
    free(text);
  }
  MPI_Bcast(&fails, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (rank == 0)
    printf("%s: %d ranks, %d failure(s)\n", fails ? "FAIL" : "ok", nranks, fails);
  MPI_Finalize();
  return fails ? 1 : 0;
}

