/* The one stage loop (control/stage.h): step, blow-up checks, the stage's
 * hook, signals / wall-time limit / checkpoints, progress. */
#include "sandsph/control/stage.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "sandsph/control/control.h"
#include "sandsph/core/error.h"
#include "sandsph/core/progress.h"
#include "sandsph/parallel/stage_step.h"
#include "sandsph/parallel/step.h"

/* Where the fastest soil particle is, for the blow-up message: each rank
 * finds its own (owned cell columns), MPI_MAXLOC picks the rank (the
 * lowest on a tie), and that rank writes "particle ID at (x, y) with
 * velocity (vx, vy), material M" into where. Collective. */
static void fastest_particle(const struct sph_sim *s, char *where, size_t n) {
  const struct sph_particles *p = &s->p;
  size_t best = SIZE_MAX;
  double v2max = -1.0;
  for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    const double v2 = p->v[0][i] * p->v[0][i] + p->v[1][i] * p->v[1][i];
    if (v2 > v2max) v2max = v2, best = i;
  }
  struct { double v; int rank; } in = {v2max, s->rank}, out;
  MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, s->comm);
  where[0] = 0;
  if (out.rank == s->rank && best != SIZE_MAX)
    snprintf(where, n, "particle %lld at (%g, %g) with velocity (%g, %g) m/s, material '%s'",
             (long long)p->gid[best], p->x[0][best], p->x[1][best], p->v[0][best],
             p->v[1][best], s->cfg.materials[p->material[best]].name);
}

/* The blow-ups a step's own check (NaN, Inf, a particle out of the domain:
 * parallel/step.c) cannot see: kinetic energy growing without load, and a
 * collapsing time step. v_max and dt are global, so every rank decides
 * alike. */
struct blow_up_limits {
  double v_limit, dt_floor;
};

static struct blow_up_limits blow_up_limits(const struct sph_sim *s) {
  const struct sph_config *c = &s->cfg;
  double vwall = 0.0;
  for (int w = 0; w < s->nwalls; w++)
    vwall = fmax(vwall, hypot(s->walls[w].velocity[0], s->walls[w].velocity[1]));
  struct blow_up_limits l = {
      .v_limit = 10.0 * (vwall + sqrt(2.0 * c->gravity * s->domain_height) + 1e-3),
      .dt_floor = 1e-4 * c->cfl * s->h / s->c_max};
  return l;
}

static void check_blow_up(struct sph_sim *s, const struct blow_up_limits *l) {
  char why[768] = "";
  if (s->v_max > l->v_limit) {
    char where[256];
    fastest_particle(s, where, sizeof where); /* collective: v_max is global */
    if (where[0])
      snprintf(why, sizeof why, "numerical blow-up at step %ld (t = %g s, shortening %.4g cm): "
               "the fastest particle moves at %g m/s, more than 10x free fall from the domain "
               "height plus the wall speed (%g m/s): kinetic energy grows without load. It is "
               "%s. Reduce [time] cfl, or look at that place in the last snapshot.",
               s->total_steps, s->time, 100.0 * s->shortening, s->v_max, l->v_limit / 10, where);
    sph_fail_all(where[0] ? why : NULL); /* the owner of the fastest particle says it */
  }
  if (s->cfg.dt_fixed <= 0 && s->dt < l->dt_floor) {
    snprintf(why, sizeof why, "numerical blow-up at step %ld (t = %g s): the time step collapsed "
             "to %g s (< 1e-4 of the elastic CFL step); max |a| = %g m/s^2",
             s->total_steps, s->time, s->dt, s->a_max);
    sph_fail_all(s->rank == 0 ? why : NULL); /* dt: a global value */
  }
}

static int stage_loop(struct sph_sim *s, struct sph_output *out, const struct stage_ops *st) {
  const struct sph_config *c = &s->cfg;
  const struct blow_up_limits lim = blow_up_limits(s);
  struct sph_progress pr;
  progress_start(&pr, s->quiet ? 0 : c->progress_interval,
                 (double)(s->n_soil_global + s->n_wall_global), s->total_steps);
  s->par.tasks.overlap = st->overlap_reduction;
  int rc = 0;
  while (!st->done(s, st->ctx)) {
    stage_step(s);
    check_blow_up(s, &lim); /* the maxima reduced so far (one step late with the overlap) */
    if (st->after_step) st->after_step(s, out, st->ctx);
    control_after_step(s, out);
    if (s->ctl.stop_requested) {
      rc = -1;
      break;
    }
    progress_report(&pr, st->name, s->total_steps, s->time, s->shortening, s->dt,
                    st->fraction ? st->fraction(s, st->ctx) : -1.0, 0);
  }
  step_settle(s); /* the stage ends with its last step's results in */
  s->par.tasks.overlap = 0;
  return rc;
}

/* With the step's task graph and more than one thread, the whole stage
 * runs inside one parallel region: the main thread drives the loop (the
 * step's serial part, the hooks, output, MPI) and creates each step's
 * tasks; the other threads wait at the region's end, running tasks as
 * they come. A step then ends when its tasks are done, not when every
 * thread has reached a barrier: a thread whose core another process holds
 * delays the step only by the task it is running (a barrier per step
 * waited a whole time slice for it). The module loops with their own
 * `omp parallel for` (diagnostics, wall forces) run on the main thread
 * there; the neighbour-list build is a taskloop. */
int stage_run(struct sph_sim *s, struct sph_output *out, const struct stage_ops *st) {
  if (!step_uses_team(s)) return stage_loop(s, out, st);
  int rc = 0;
#pragma omp parallel
  {
#pragma omp master
    rc = stage_loop(s, out, st);
  }
  return rc;
}
