/* The table of process kinds (process/process.h): one line per kind, and
 * what every kind shares: the schedule, the surface, applying an action's
 * changes to the particle arrays and the ledger. */
#include "sandsph/parallel/decomposition.h"
#include "sandsph/process/process.h"

#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/halo.h"

#define PROCESS_KINDS(X) X(sedimentation) X(erosion) X(remove_wall)

#define DECLARE(name) extern const struct sph_process_kind process_kind_##name;
PROCESS_KINDS(DECLARE)
#undef DECLARE

static const struct sph_process_kind *const kinds[] = {
#define ENTRY(name) &process_kind_##name,
    PROCESS_KINDS(ENTRY)
#undef ENTRY
};
enum { nkinds = sizeof kinds / sizeof kinds[0] };

void processes_register(void) {
  for (int i = 0; i < nkinds; i++)
    if (config_register_plugin(&kinds[i]->config) != i)
      sph_error("process kind %s registered out of order", kinds[i]->config.name);
}

const struct sph_process_kind *process_kind_of(int id) {
  return id >= 0 && id < nkinds ? kinds[id] : NULL;
}

/* A soil particle's mass, as the scene gives it (scene/scene.c). */
static double soil_mass(const struct sph_sim *s, int m) {
  return s->mat[m].rho0 * s->spacing * s->spacing;
}

void processes_setup(struct sph_sim *s) {
  struct sph_ledger *l = &s->ledger;
  memset(l, 0, sizeof *l);
  l->n_initial = s->n_soil_global + s->n_wall_global;
  l->next_gid = l->n_initial; /* the scene's ids are 0 .. n - 1 */
  /* the soil mass from counts per material: exact, in a fixed order */
  long cnt[SPH_MAX_MATERIALS] = {0};
  const struct sph_particles *p = &s->p;
  for (size_t i = 0; i < p->n; i++)
    if (p->owned[i] && p->kind[i] == sph_kind_soil) cnt[p->material[i]]++;
  MPI_Allreduce(MPI_IN_PLACE, cnt, SPH_MAX_MATERIALS, MPI_LONG, MPI_SUM, s->comm);
  for (int m = 0; m < s->nmat; m++) l->m_initial += (double)cnt[m] * soil_mass(s, m);
  for (int k = 0; k < s->cfg.nprocesses; k++) l->proc[k].next_due = s->cfg.processes[k].start;
}

void processes_resume(struct sph_sim *s) {
  for (int k = 0; k < s->cfg.nprocesses; k++) {
    const struct sph_process_kind *kd = process_kind_of(s->cfg.processes[k].kind);
    if (s->ledger.proc[k].actions > 0 && kd->resume) kd->resume(s, &s->cfg.processes[k]);
  }
}

int process_surface(const struct sph_sim *s, double **top, double **wall_top) {
  const double *dom = s->cfg.domain, dx = s->spacing;
  const int nx = (int)floor((dom[1] - dom[0]) / dx + 1e-9);
  double *t = sph_malloc(2 * (size_t)nx * sizeof *t + 1);
  for (int i = 0; i < 2 * nx; i++) t[i] = -HUGE_VAL;
  const struct sph_particles *p = &s->p;
  for (size_t i = 0; i < p->n; i++) {
    if (!p->owned[i]) continue;
    /* the columns whose centre is within 0.9 dx: u - 1.4 < k < u + 0.4 */
    const double u = (p->x[0][i] - dom[0]) / dx;
    int lo = (int)floor(u - 1.4) + 1, hi = (int)ceil(u + 0.4) - 1;
    if (lo < 0) lo = 0;
    if (hi > nx - 1) hi = nx - 1;
    double *arr = p->kind[i] == sph_kind_soil ? t : t + nx;
    for (int k = lo; k <= hi; k++)
      if (p->x[1][i] > arr[k]) arr[k] = p->x[1][i];
  }
  MPI_Allreduce(MPI_IN_PLACE, t, 2 * nx, MPI_DOUBLE, MPI_MAX, s->comm); /* MAX: exact */
  *top = t;
  *wall_top = sph_malloc((size_t)nx * sizeof **wall_top + 1);
  memcpy(*wall_top, t + nx, (size_t)nx * sizeof *t);
  return nx;
}

double process_level(const struct sph_process_config *pc, double x, double ymax) {
  switch (pc->surface) {
  case sph_surface_slope: return pc->level + tan(pc->slope * M_PI / 180.0) * (x - pc->point_x);
  case sph_surface_fill_lows: return ymax - pc->margin;
  default: return pc->level;
  }
}

void process_change_add(struct process_change *ch, double x, double y, double syy) {
  if (ch->nadd == ch->cap) {
    ch->cap = ch->cap ? 2 * ch->cap : 256;
    ch->xy = sph_realloc(ch->xy, 2 * ch->cap * sizeof *ch->xy);
    ch->syy = sph_realloc(ch->syy, ch->cap * sizeof *ch->syy);
  }
  ch->xy[2 * ch->nadd] = x;
  ch->xy[2 * ch->nadd + 1] = y;
  ch->syy[ch->nadd++] = syy;
}

/* The action's changes into the arrays (owned particles removed, the new
 * ones appended by the rank owning their column) and into the ledger;
 * returns the particles that came and went (global). */
static long apply(struct sph_sim *s, struct sph_process_state *st, const struct process_change *ch) {
  struct sph_particles *p = &s->p;
  struct sph_ledger *l = &s->ledger;
  long cnt[SPH_MAX_MATERIALS + 1] = {0}; /* removed per material, [SPH_MAX_MATERIALS]: walls */
  size_t keep = 0;
  for (size_t i = 0; i < p->n; i++) {
    if (ch->remove[i] && p->owned[i]) {
      cnt[p->kind[i] == sph_kind_soil ? p->material[i] : SPH_MAX_MATERIALS]++;
      continue;
    }
    if (keep != i) particles_copy(p, keep, i);
    keep++;
  }
  p->n = keep;
  MPI_Allreduce(MPI_IN_PLACE, cnt, SPH_MAX_MATERIALS + 1, MPI_LONG, MPI_SUM, s->comm);
  long removed = cnt[SPH_MAX_MATERIALS], soil_removed = 0;
  for (int m = 0; m < s->nmat; m++) {
    removed += cnt[m];
    soil_removed += cnt[m];
    l->m_removed += (double)cnt[m] * soil_mass(s, m);
  }
  const double dx = s->spacing;
  for (size_t k = 0; k < ch->nadd; k++) {
    const double x = ch->xy[2 * k], y = ch->xy[2 * k + 1];
    if (decomposition_owner(&s->par.dec, grid_column_of(&s->grid, x), grid_row_of(&s->grid, y)) !=
        s->rank)
      continue;
    size_t i = particles_append(p);
    p->gid[i] = l->next_gid + (int64_t)k; /* x then y: the same ids on any decomposition */
    p->kind[i] = sph_kind_soil;
    p->material[i] = (int16_t)ch->material;
    p->marker[i] = ch->marker;
    p->x[0][i] = p->x0[0][i] = p->xr[0][i] = x;
    p->x[1][i] = p->x0[1][i] = p->xr[1][i] = y;
    p->rho[i] = s->mat[ch->material].rho0;
    p->mass[i] = p->rho[i] * dx * dx;
    p->sig[S_YY][i] = ch->syy[k];
    p->sig[S_XX][i] = p->sig[S_ZZ][i] = ch->k0 * ch->syy[k];
  }
  if (ch->nadd) l->m_added += (double)ch->nadd * soil_mass(s, ch->material);
  l->next_gid += (int64_t)ch->nadd;
  l->n_added += (int64_t)ch->nadd;
  l->n_removed += removed;
  st->added += (long)ch->nadd;
  st->removed += removed;
  s->n_soil_global += (int64_t)ch->nadd - soil_removed;
  s->n_wall_global -= removed - soil_removed;
  return (long)ch->nadd + removed;
}

int processes_after_step(struct sph_sim *s) {
  const struct sph_config *c = &s->cfg;
  int acted = 0;
  long changed = 0;
  for (int k = 0; k < c->nprocesses; k++) {
    const struct sph_process_config *pc = &c->processes[k];
    struct sph_process_state *st = &s->ledger.proc[k];
    const double pos = pc->every == sph_every_time ? s->time : s->shortening;
    if (!(pos >= st->next_due - 1e-12)) continue; /* the snapshots' tolerance (run/push.c) */
    struct process_change ch = {.material = -1};
    ch.remove = sph_calloc(s->p.n + 1, 1);
    process_kind_of(pc->kind)->act(s, pc, &ch);
    const long n = apply(s, st, &ch);
    changed += n;
    free(ch.remove);
    free(ch.xy);
    free(ch.syy);
    st->actions++;
    acted++;
    if (pc->interval > 0)
      while (st->next_due <= pos + 1e-12) st->next_due += pc->interval;
    else
      st->next_due = HUGE_VAL;
    sph_message("process %s (%s) at step %ld, %s %.6g: %ld particles added, %ld removed",
                pc->name, process_kind_of(pc->kind)->config.name, s->total_steps,
                pc->every == sph_every_time ? "time" : "shortening", pos,
                (long)ch.nadd, n - (long)ch.nadd);
  }
  if (changed) halo_rebuild(s); /* the arrays changed: drop ghosts, migrate, sort, lists */
  return acted;
}
