#include "sandsph/particles.h"

#include <string.h>

#include "sandsph/error.h"

/* Every double array of the struct, in one place, so append/permute/copy
 * and the halo packing cannot forget a field. */
#define DOUBLE_FIELDS(X)                                                    \
  X(x[0]) X(x[1]) X(x[2]) X(v[0]) X(v[1]) X(v[2]) X(rho) X(sig[0])          \
  X(sig[1]) X(sig[2]) X(sig[3]) X(sig[4]) X(sig[5]) X(eps_p) X(x0[0])        \
  X(x0[1]) X(x0[2]) X(xr[0]) X(xr[1]) X(xr[2]) X(mass) X(a[0]) X(a[1])       \
  X(a[2]) X(drho) X(l[0]) X(l[1]) X(l[2]) X(l[3]) X(as[0]) X(as[1])      \
  X(as[2]) X(vw[0]) X(vw[1]) X(vw[2]) X(dplastic)

#define INT_FIELDS(X)                                                       \
  X(gid, int64_t) X(kind, uint8_t) X(owned, uint8_t) X(material, int16_t)    \
  X(wall, int16_t) X(marker, int32_t) X(cell, int32_t)

static void *scratch = NULL;
static size_t scratch_bytes = 0;

void particles_init(struct sph_particles *p) { memset(p, 0, sizeof *p); }

void particles_free(struct sph_particles *p) {
#define FREE_D(f) free(p->f);
#define FREE_I(f, t) free(p->f);
  DOUBLE_FIELDS(FREE_D)
  INT_FIELDS(FREE_I)
  memset(p, 0, sizeof *p);
  free(scratch);
  scratch = NULL;
  scratch_bytes = 0;
}

int particles_double_arrays(struct sph_particles *p, double **fields[SPH_MAX_FIELDS]) {
  int n = 0;
#define LIST_D(f) fields[n++] = &p->f;
  DOUBLE_FIELDS(LIST_D)
  return n;
}

const char *const *particles_double_field_names(void) {
#define NAME_D(f) #f,
  static const char *const names[] = {DOUBLE_FIELDS(NAME_D) NULL};
  return names;
}

void particles_reserve(struct sph_particles *p, size_t cap) {
  if (cap <= p->capacity) return;
  size_t c = p->capacity ? p->capacity : 1024;
  while (c < cap) c *= 2;
#define GROW_D(f) p->f = sph_realloc(p->f, c * sizeof(double));
#define GROW_I(f, t) p->f = sph_realloc(p->f, c * sizeof(t));
  DOUBLE_FIELDS(GROW_D)
  INT_FIELDS(GROW_I)
  p->capacity = c;
}

size_t particles_append(struct sph_particles *p) {
  particles_reserve(p, p->n + 1);
  size_t i = p->n++;
#define ZERO_D(f) p->f[i] = 0.0;
#define ZERO_I(f, t) p->f[i] = 0;
  DOUBLE_FIELDS(ZERO_D)
  INT_FIELDS(ZERO_I)
  p->material[i] = -1;
  p->wall[i] = -1;
  p->owned[i] = 1;
  return i;
}

void particles_copy(struct sph_particles *p, size_t dst, size_t src) {
#define COPY_D(f) p->f[dst] = p->f[src];
#define COPY_I(f, t) p->f[dst] = p->f[src];
  DOUBLE_FIELDS(COPY_D)
  INT_FIELDS(COPY_I)
}

void particles_permute(struct sph_particles *p, const size_t *perm, size_t n_new) {
  size_t need = n_new * sizeof(double);
  if (need > scratch_bytes) {
    scratch = sph_realloc(scratch, need);
    scratch_bytes = need;
  }
#define PERM_D(f)                                                          \
  {                                                                        \
    double *s = scratch;                                                   \
    for (size_t i = 0; i < n_new; i++) s[i] = p->f[perm[i]];               \
    memcpy(p->f, s, n_new * sizeof(double));                               \
  }
#define PERM_I(f, t)                                                       \
  {                                                                        \
    t *s = scratch;                                                        \
    for (size_t i = 0; i < n_new; i++) s[i] = p->f[perm[i]];               \
    memcpy(p->f, s, n_new * sizeof(t));                                    \
  }
  DOUBLE_FIELDS(PERM_D)
  INT_FIELDS(PERM_I)
  p->n = n_new;
}
