/* A run: the geostatic stage (by [geostatic] method), then the push stage
 * with its stop criteria and its output cadence. */
#include "sandsph/run/run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/control/control.h"
#include "sandsph/control/stage.h"
#include "sandsph/core/error.h"
#include "sandsph/geostatic/geostatic.h"
#include "sandsph/io/timings.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/parallel/step.h"
#include "sandsph/parallel/wall_forces.h"
#include "sandsph/process/process.h"
#include "sandsph/walls/walls.h"

/* The push stage's own state (its hooks' context). */
struct push {
  long max_steps;  /* --max-steps (0: none) */
  int wrote_last;  /* a snapshot of the current step is written */
  struct sph_diagnostics d;
};

static int push_done(const struct sph_sim *s, long max_steps) {
  const struct sph_config *c = &s->cfg;
  if (max_steps > 0 && s->step >= max_steps) return 1;
  if (c->max_steps > 0 && s->step >= c->max_steps) return 1;
  if (c->shortening > 0 && s->shortening >= c->shortening) return 1;
  if (c->end_time > 0 && s->time >= c->end_time) return 1;
  return 0;
}

static double push_fraction(const struct sph_sim *s, long max_steps) {
  const struct sph_config *c = &s->cfg;
  double f = -1;
  if (c->shortening > 0) f = s->shortening / c->shortening;
  if (c->end_time > 0 && s->time / c->end_time > f) f = s->time / c->end_time;
  long ms = max_steps > 0 ? max_steps : c->max_steps;
  if (ms > 0 && (double)s->step / ms > f) f = (double)s->step / ms;
  return f;
}

/* The quasi-static regime ([run] quasi_static_check), at every series
 * row of the push: d is global, so every rank decides alike. The limits
 * are heuristics from the quick taper (docs/performance.md#quasi-static). */
static void quasi_static_check(struct sph_sim *s, const struct sph_diagnostics *d) {
  const struct sph_config *c = &s->cfg;
  if (c->qs_check == sph_qs_off || d->stage != sph_stage_push || d->time <= 0.0) return;
  s->qs.max_ratio = fmax(s->qs.max_ratio, d->kinetic_ratio);
  s->qs.max_inertial = fmax(s->qs.max_inertial, d->inertial);
  const int over = d->kinetic_ratio > c->qs_max_kinetic_ratio || d->inertial > c->qs_max_inertial;
  if (!over || (s->qs.warned && c->qs_check == sph_qs_warn)) return;
  char why[600];
  snprintf(why, sizeof why,
           "the run left the quasi-static regime at step %ld (t = %g s, shortening %.3g cm): "
           "kinetic/elastic energy %.3g (max_kinetic_ratio %.3g), inertial number %.3g "
           "(max_inertial_number %.3g); inertia now shapes the result: lower the wall speed "
           "(kinetic/elastic ~ V^2 E, inertial ~ V) or set [run] quasi_static_check",
           d->step, d->time, 100.0 * d->shortening, d->kinetic_ratio, c->qs_max_kinetic_ratio,
           d->inertial, c->qs_max_inertial);
  if (c->qs_check == sph_qs_stop) sph_fail_all(s->rank == 0 ? why : NULL);
  sph_warning("%s (warned once)", why); /* rank 0 */
  s->qs.warned = 1;
}

/* The push starts from rest at time 0, displacements measured from here. */
static void push_start(struct sph_sim *s, struct sph_output *out) {
  const struct sph_config *c = &s->cfg;
  struct sph_diagnostics d;
  s->stage = sph_stage_push;
  s->step = 0;
  s->time = 0.0;
  s->damping = 0.0;
  s->cadence.next_snap_shortening = c->snapshot_shortening > 0 ? c->snapshot_shortening : INFINITY;
  s->cadence.next_snap_time = c->snapshot_time > 0 ? c->snapshot_time : INFINITY;
  s->cadence.next_ckpt_time = c->ckpt_time > 0 ? c->ckpt_time : INFINITY;
  diagnostics_compute(s, &d);
  wall_forces_compute(s, &d);
  if (out) {
    output_series(out, &d);
    if (c->snapshot_geostatic) {
      output_snapshot(out, &s->p, &d);
      s->cadence.snapshots_written++;
    }
  }
}

static int push_stage_done(struct sph_sim *s, void *ctx) {
  return push_done(s, ((struct push *)ctx)->max_steps);
}

static double push_stage_fraction(const struct sph_sim *s, void *ctx) {
  return push_fraction(s, ((struct push *)ctx)->max_steps);
}

/* After each push step: the processes that fell due (they add or remove
 * particles, so before the row, the snapshot and the checkpoint of the
 * step), then the series row and the snapshot when due. */
static void push_after_step(struct sph_sim *s, struct sph_output *out, void *ctx) {
  const struct sph_config *c = &s->cfg;
  struct push *ps = ctx;
  ps->wrote_last = 0;
  if (c->nprocesses) {
    step_settle(s); /* processes add and remove particles */
    processes_after_step(s);
  }
  int snap = s->cadence.snap_wall_due;
  if (s->shortening >= s->cadence.next_snap_shortening - 1e-12) {
    snap = 1;
    control_cadence_advance(&s->cadence.next_snap_shortening, s->shortening, 1e-12,
                            c->snapshot_shortening);
  }
  if (s->time >= s->cadence.next_snap_time) {
    snap = 1;
    control_cadence_advance(&s->cadence.next_snap_time, s->time, 0.0, c->snapshot_time);
  }
  if (out && (snap || s->step % c->series_interval == 0)) {
    step_settle(s); /* the row and the snapshot of the step's rebuilt, reduced state */
    diagnostics_compute(s, &ps->d);
    wall_forces_compute(s, &ps->d);
    output_series(out, &ps->d);
    quasi_static_check(s, &ps->d);
    if (snap) {
      double t0 = MPI_Wtime();
      output_snapshot(out, &s->p, &ps->d);
      s->cadence.snapshots_written++;
      s->timers.output += MPI_Wtime() - t0;
      s->timers.snap += MPI_Wtime() - t0;
      s->timers.n_snap++;
      s->cadence.wall_last_snap = MPI_Wtime();
      ps->wrote_last = 1;
    }
  }
}

long simulation_run(struct sph_sim *s, struct sph_output *out, long max_steps) {
  const struct sph_config *c = &s->cfg;
  s->cadence.wall_start = s->cadence.wall_last_ckpt = s->cadence.wall_last_snap = MPI_Wtime();
  s->ctl.stop_requested = 0;
  const int resumed_in_push = s->resumed && s->stage == sph_stage_push;
  if (s->resumed) processes_resume(s); /* a removed wall stays removed */
  if (s->stage == sph_stage_geostatic) {
    geostatic_start(s, out); /* by [geostatic] method; a resumed stage continues */
    if (s->ctl.stop_requested) return -1;
    push_start(s, out);
  } else if (!s->resumed) {
    push_start(s, out);
  }
  sim_set_gravity(s, s->time); /* a restart continues a tilt ramp */
  /* and the walls' displacement (the box contact of its first step reads it) */
  if (resumed_in_push) walls_update(sim_walls(s), s->time, NULL);
  s->timers.halo = s->timers.compute = s->timers.rebuild = s->timers.output = 0.0; /* push stage only */
  s->timers.reduction = 0.0;
  step_reset_timers(s);
  s->timers.snap = s->timers.ckpt = 0.0;
  s->timers.n_snap = s->timers.n_ckpt = 0;
  s->par.halo.bytes_sent = 0.0;
  double t_start = MPI_Wtime();
  long steps_start = s->step;
  /* a run resumed from the checkpoint of its last step still owes its
   * final snapshot unless one was written at that step */
  struct push ps = {.max_steps = max_steps,
                    .wrote_last = !resumed_in_push ||
                                  output_last_snapshot_step(out) == s->total_steps};
  const struct stage_ops stage = {.name = "push", .ctx = &ps, .done = push_stage_done,
                                  .after_step = push_after_step,
                                  .fraction = push_stage_fraction, .overlap_reduction = 1};
  if (stage_run(s, out, &stage) < 0) return -1;
  double wall = MPI_Wtime() - t_start;
  if (out && !ps.wrote_last) {
    diagnostics_compute(s, &ps.d);
    wall_forces_compute(s, &ps.d);
    if (s->step % c->series_interval != 0) output_series(out, &ps.d); /* else just written */
    output_snapshot(out, &s->p, &ps.d);
    s->cadence.snapshots_written++;
  }
  long migrated = s->par.migrated, contacts = s->wall_contacts;
  MPI_Allreduce(MPI_IN_PLACE, &migrated, 1, MPI_LONG, MPI_SUM, s->comm);
  MPI_Allreduce(MPI_IN_PLACE, &contacts, 1, MPI_LONG, MPI_SUM, s->comm);
  sph_message("walls: %ld times a soil particle was put back on a box wall face", contacts);
  if (c->qs_check != sph_qs_off && out)
    sph_message("quasi-static: largest kinetic/elastic energy %.3g (limit %.3g), inertial number "
                "%.3g (limit %.3g) over the series rows of this push",
                s->qs.max_ratio, c->qs_max_kinetic_ratio, s->qs.max_inertial, c->qs_max_inertial);
  sph_message("decomposition: %ld rebalances, last imbalance %.3f (max/mean cost - 1)",
              s->par.rebalances, s->par.imbalance);
  long steps = s->step - steps_start;
  double pps = steps * (double)(s->n_soil_global + s->n_wall_global) / (wall + 1e-12);
  sph_message("push done: %ld steps, t = %.5g s, shortening = %.4g cm, %.1f s wall, "
              "%.3g particle-steps/s (%d ranks), %ld rebuilds, %ld migrations, halo %.1f%%",
              s->step, s->time, 100 * s->shortening, wall, pps, s->nranks, s->rebuilds, migrated,
              100.0 * s->timers.halo /
                  (s->timers.halo + s->timers.reduction + s->timers.compute + s->timers.rebuild + 1e-12));
  if (out) timings_write(s, out, wall, pps, migrated);
  return s->step;
}
