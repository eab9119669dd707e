#include "sandsph/core/particles.h"

#include <string.h>

#include "sandsph/core/error.h"

#include <stddef.h>

#define DOUBLE_FIELDS(X) SPH_PARTICLE_DOUBLE_FIELDS(X)
#define INT_FIELDS(X) SPH_PARTICLE_ID_FIELDS(X) SPH_PARTICLE_LOCAL_FIELDS(X)

double *particles_field(const struct sph_particles *p, enum sph_field f) {
  static const size_t offset[sph_nfields] = {
#define OFFSET_D(id, member) [sph_field_##id] = offsetof(struct sph_particles, member),
      DOUBLE_FIELDS(OFFSET_D)};
  return *(double *const *)((const char *)p + offset[f]);
}

static void *scratch = NULL;
static size_t scratch_bytes = 0;

void particles_init(struct sph_particles *p) { memset(p, 0, sizeof *p); }

void particles_free(struct sph_particles *p) {
#define FREE_D(id, f) free(p->f);
#define FREE_I(f, t) free(p->f);
  DOUBLE_FIELDS(FREE_D)
  INT_FIELDS(FREE_I)
  for (int k = 0; k < p->nstate; k++) free(p->state[k]);
  memset(p, 0, sizeof *p);
  free(scratch);
  scratch = NULL;
  scratch_bytes = 0;
}

int particles_double_arrays(struct sph_particles *p, double **fields[SPH_MAX_FIELDS]) {
  int n = 0;
#define LIST_D(id, f) fields[n++] = &p->f;
  DOUBLE_FIELDS(LIST_D)
  for (int k = 0; k < p->nstate; k++) fields[n++] = &p->state[k];
  return n;
}

int particles_add_state(struct sph_particles *p, const struct sph_state_var *v) {
  if (p->n || p->nstate == SPH_MAX_STATE || sph_nfields + p->nstate >= SPH_MAX_FIELDS)
    sph_error("state variable %s: %s", v->name,
              p->n ? "added after the particles" : "too many state variables");
  for (int f = 0; f < sph_nfields + p->nstate; f++)
    if (!strcmp(particles_double_field_name(p, f), v->name))
      sph_error("state variable %s: the name of another particle array", v->name);
  const int k = p->nstate++;
  p->state_var[k] = v;
  p->state[k] = p->capacity ? sph_realloc(NULL, p->capacity * sizeof(double)) : NULL;
  return k;
}

const char *const *particles_double_field_names(void) {
#define NAME_D(id, f) #f,
  static const char *const names[] = {DOUBLE_FIELDS(NAME_D) NULL};
  return names;
}

const char *particles_double_field_name(const struct sph_particles *p, int f) {
  return f < sph_nfields ? particles_double_field_names()[f] : p->state_var[f - sph_nfields]->name;
}

void particles_reserve(struct sph_particles *p, size_t cap) {
  if (cap <= p->capacity) return;
  size_t c = p->capacity ? p->capacity : 1024;
  while (c < cap) c *= 2;
#define GROW_D(id, f) p->f = sph_realloc(p->f, c * sizeof(double));
#define GROW_I(f, t) p->f = sph_realloc(p->f, c * sizeof(t));
  DOUBLE_FIELDS(GROW_D)
  INT_FIELDS(GROW_I)
  for (int k = 0; k < p->nstate; k++) p->state[k] = sph_realloc(p->state[k], c * sizeof(double));
  p->capacity = c;
}

size_t particles_append(struct sph_particles *p) {
  particles_reserve(p, p->n + 1);
  size_t i = p->n++;
#define ZERO_D(id, f) p->f[i] = 0.0;
#define ZERO_I(f, t) p->f[i] = 0;
  DOUBLE_FIELDS(ZERO_D)
  INT_FIELDS(ZERO_I)
  for (int k = 0; k < p->nstate; k++) p->state[k][i] = p->state_var[k]->initial;
  p->material[i] = -1;
  p->wall[i] = -1;
  p->owned[i] = 1;
  return i;
}

void particles_copy(struct sph_particles *p, size_t dst, size_t src) {
#define COPY_D(id, f) p->f[dst] = p->f[src];
#define COPY_I(f, t) p->f[dst] = p->f[src];
  DOUBLE_FIELDS(COPY_D)
  INT_FIELDS(COPY_I)
  for (int k = 0; k < p->nstate; k++) p->state[k][dst] = p->state[k][src];
}

void particles_permute(struct sph_particles *p, const size_t *perm, size_t n_new) {
  size_t need = n_new * sizeof(double);
  if (need > scratch_bytes) {
    scratch = sph_realloc(scratch, need);
    scratch_bytes = need;
  }
#define PERM_D(id, f)                                                        \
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
  for (int k = 0; k < p->nstate; k++) PERM_D(, state[k])
  p->n = n_new;
}
