/* Particle storage: structure of arrays, owned particles and ghosts in one
 * set of arrays, sorted by (cell, global id) so every neighbour sum runs in
 * the same order on any decomposition. */
#ifndef SANDSPH_PARTICLES_H
#define SANDSPH_PARTICLES_H

#include <stddef.h>
#include <stdint.h>

enum sph_kind { sph_kind_soil = 0, sph_kind_wall = 1 };

/* Symmetric 3x3 stress, always full (sigma_zz is tracked in plane strain).
 * Voigt order: xx yy zz xy yz xz. */
enum { S_XX = 0, S_YY, S_ZZ, S_XY, S_YZ, S_XZ, S_N };

/* A per-particle state variable a constitutive model declares (its
 * `state` in constitutive/model.h, CB-Geo's state_vars): one double array
 * each, which travels with the particle like every other (migration,
 * ghosts, permutation) and is checkpointed under its name, so a restart
 * continues it bit for bit (there is no "not checkpointed": a value a
 * restart may lose is not state). */
struct sph_state_var {
  const char *name;  /* its dataset in checkpoints and snapshots */
  const char *unit;  /* SI unit ("1" for dimensionless) */
  const char *doc;   /* one line */
  double initial;    /* every new particle's value */
  int output;        /* 1: a dataset of every snapshot too */
};
#define SPH_MAX_STATE 8

struct sph_particles {
  size_t n;          /* particles stored (owned + ghosts) */
  size_t n_owned;    /* owned particles: those whose state this rank advances */
  size_t capacity;

  /* identity */
  int64_t *gid;      /* global id, unique, decomposition independent */
  uint8_t *kind;     /* enum sph_kind */
  uint8_t *owned;    /* 1 = owned, 0 = ghost copy (halo or periodic image) */
  int16_t *material; /* soil: material index; wall: -1 */
  int16_t *wall;     /* wall: wall index; soil: -1 */
  int32_t *marker;   /* colour layer */
  int32_t *cell;     /* local cell index at the last rebuild */

  /* state advanced in time */
  double *x[3], *v[3];
  double *rho;
  double *sig[S_N];
  double *eps_p;     /* accumulated plastic strain */
  double *x0[3];     /* position at the start of pushing (displacement) */
  double *xr[3];     /* position at the last neighbour rebuild (skin check) */

  /* constants */
  double *mass;

  /* per-step work arrays (not exchanged unless noted) */
  double *a[3];      /* acceleration */
  double *drho;      /* density rate */
  double *l[4];      /* velocity gradient (2D: xx xy yx yy), l_ij = dv_i/dx_j */
  double *as[3];     /* artificial stress R (xx yy xy), Gray-Monaghan */
  double *vw[3];     /* wall: velocity seen by soil (slip condition applied) */
  double *dplastic;  /* |d^p| of the last step, 1/s (thrust detection) */

  /* the run's models' state variables (particles_add_state), slot k of
   * variable state_var[k]; a particle uses the slots of its material's model */
  int nstate;
  const struct sph_state_var *state_var[SPH_MAX_STATE];
  double *state[SPH_MAX_STATE];
};

void particles_init(struct sph_particles *p);
void particles_free(struct sph_particles *p);
void particles_reserve(struct sph_particles *p, size_t capacity);
/* Appends one zeroed particle, returns its index. */
size_t particles_append(struct sph_particles *p);
/* Reorders every array by perm (new[i] = old[perm[i]]) using scratch memory
 * held by the module (no allocation once capacity is reached). */
void particles_permute(struct sph_particles *p, const size_t *perm, size_t n_new);
/* Copies particle src to dst (all fields). */
void particles_copy(struct sph_particles *p, size_t dst, size_t src);
/* Adds the array of a state variable, before any particle exists; returns
 * its slot (p->state[slot]). */
int particles_add_state(struct sph_particles *p, const struct sph_state_var *v);

/* Every array of the struct, listed once. X(id, member): the double
 * arrays; the identity arrays that travel with a particle (migration,
 * ghosts, checkpoints) X(member, type); the rank-local ones likewise.
 * Append, copy, permute, the halo records, the per-step halo packs and
 * the checkpoint columns are all generated from these lists. */
#define SPH_PARTICLE_DOUBLE_FIELDS(X)                                          \
  X(x_0, x[0]) X(x_1, x[1]) X(x_2, x[2]) X(v_0, v[0]) X(v_1, v[1])            \
  X(v_2, v[2]) X(rho, rho) X(sig_0, sig[0]) X(sig_1, sig[1]) X(sig_2, sig[2])  \
  X(sig_3, sig[3]) X(sig_4, sig[4]) X(sig_5, sig[5]) X(eps_p, eps_p)           \
  X(x0_0, x0[0]) X(x0_1, x0[1]) X(x0_2, x0[2]) X(xr_0, xr[0]) X(xr_1, xr[1])   \
  X(xr_2, xr[2]) X(mass, mass) X(a_0, a[0]) X(a_1, a[1]) X(a_2, a[2])          \
  X(drho, drho) X(l_0, l[0]) X(l_1, l[1]) X(l_2, l[2]) X(l_3, l[3])           \
  X(as_0, as[0]) X(as_1, as[1]) X(as_2, as[2]) X(vw_0, vw[0]) X(vw_1, vw[1])   \
  X(vw_2, vw[2]) X(dplastic, dplastic)
#define SPH_PARTICLE_ID_FIELDS(X)                                              \
  X(gid, int64_t) X(kind, uint8_t) X(material, int16_t) X(wall, int16_t)       \
  X(marker, int32_t)
#define SPH_PARTICLE_LOCAL_FIELDS(X) X(owned, uint8_t) X(cell, int32_t)

/* One value per double array, in list order: sph_field_x_0, ... */
enum sph_field {
#define SPH_FIELD_ENUM(id, member) sph_field_##id,
  SPH_PARTICLE_DOUBLE_FIELDS(SPH_FIELD_ENUM)
#undef SPH_FIELD_ENUM
  sph_nfields
};
/* The array of a field, e.g. particles_field(p, sph_field_sig_3)[i]. */
double *particles_field(const struct sph_particles *p, enum sph_field f);

/* Fills fields[] with the address of every double array (for pack loops
 * that must not forget a field): the fixed ones in list order, then the
 * state variables; returns their number (<= SPH_MAX_FIELDS). */
#define SPH_MAX_FIELDS 64
int particles_double_arrays(struct sph_particles *p, double **fields[SPH_MAX_FIELDS]);
/* The names of the fixed ones, in the same order, NULL-terminated ("x[0]",
 * "sig[3]", ...). */
const char *const *particles_double_field_names(void);
/* The name of array f of particles_double_arrays (fixed or state). */
const char *particles_double_field_name(const struct sph_particles *p, int f);

#endif
