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

/* Fills fields[] with the address of every double array (for pack loops
 * that must not forget a field); returns their number (<= SPH_MAX_FIELDS). */
#define SPH_MAX_FIELDS 64
int particles_double_arrays(struct sph_particles *p, double **fields[SPH_MAX_FIELDS]);
/* Their names, in the same order, NULL-terminated ("x[0]", "sig[3]", ...). */
const char *const *particles_double_field_names(void);

#endif
