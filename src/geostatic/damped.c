/* Damped relaxation under gravity (walls fixed) until the kinetic energy
 * and the residual acceleration fall below their tolerances: the stress
 * state the push starts from. Reports what it reached. */
#include <math.h>

#include "sandsph/control/control.h"
#include "sandsph/control/stage.h"
#include "sandsph/core/error.h"
#include "sandsph/geostatic/geostatic.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/parallel/wall_forces.h"

/* The push starts from rest; displacements are measured from here. */
void geostatic_come_to_rest(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  for (size_t i = 0; i < p->n; i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    p->v[0][i] = p->v[1][i] = 0.0;
    p->x0[0][i] = p->x[0][i];
    p->x0[1][i] = p->x[1][i];
  }
  s->v_max = 0.0;
}

/* The damped stage's own state (its hooks' context). */
struct damped {
  int converged;
  double ke_rel, a_rel; /* kinetic/(M g H), rms residual acceleration / g: last test */
  struct sph_diagnostics d;
};

enum { check_every = 20 }; /* steps between convergence tests */

static void damped_test(struct sph_sim *s, struct damped *ds) {
  const struct sph_config *c = &s->cfg;
  const double g = c->gravity > 0 ? c->gravity : 1.0;
  diagnostics_compute(s, &ds->d);
  ds->ke_rel = ds->d.kinetic / (ds->d.mass * g * s->domain_height + 1e-300);
  ds->a_rel = ds->d.a_rms / g;
  ds->converged = s->step >= c->geo_min_steps && ds->ke_rel < c->geo_ke_tol &&
                  ds->a_rel < c->geo_force_tol;
}

static int damped_done(struct sph_sim *s, void *ctx) {
  return ((struct damped *)ctx)->converged || s->step >= s->cfg.geo_max_steps;
}

static void damped_after_step(struct sph_sim *s, struct sph_output *out, void *ctx) {
  struct damped *ds = ctx;
  if (s->step % check_every != 0 && s->step != s->cfg.geo_max_steps) return;
  damped_test(s, ds);
  if (out && s->step % (check_every * 10) == 0) {
    wall_forces_compute(s, &ds->d);
    output_series(out, &ds->d);
  }
}

static double damped_fraction(const struct sph_sim *s, void *ctx) {
  (void)ctx;
  return (double)s->step / s->cfg.geo_max_steps;
}

int geostatic_run(struct sph_sim *s, struct sph_output *out) {
  const struct sph_config *c = &s->cfg;
  s->stage = sph_stage_geostatic;
  s->damping = c->geo_damping * s->c_max / s->h;
  if (!s->resumed) { /* a restart continues the stage where it stopped */
    s->step = 0;
    s->time = 0.0;
  }
  double t0 = MPI_Wtime();
  struct damped ds = {0};
  /* The convergence test of a step comes before its checkpoint, so a run
   * resumed from the checkpoint of step k repeats the test of k (state
   * only: its series row was written before the checkpoint) and, if it
   * converged there, continues exactly as the uninterrupted run did. */
  if (s->resumed && s->step > 0 && (s->step % check_every == 0 || s->step == c->geo_max_steps))
    damped_test(s, &ds);
  const struct stage_ops stage = {.name = "geostatic", .ctx = &ds, .done = damped_done,
                                  .after_step = damped_after_step, .fraction = damped_fraction};
  const int stopped = stage_run(s, out, &stage) < 0;
  const int converged = ds.converged;
  const double ke_rel = ds.ke_rel, a_rel = ds.a_rel;
  struct sph_diagnostics d = ds.d;
  if (stopped && !converged) return 0; /* checkpointed: a restart continues here */
  wall_forces_compute(s, &d); /* collective */
  if (out) output_series(out, &d);
  char what[320];
  snprintf(what, sizeof what, "after %ld steps (%.1f s wall): kinetic/(M g H) = %.3g (tol %.3g), "
           "rms residual acceleration = %.3g g (tol %.3g)", s->step, MPI_Wtime() - t0, ke_rel,
           c->geo_ke_tol, a_rel, c->geo_force_tol);
  if (converged) {
    sph_message("geostatic converged %s", what);
  } else if (c->geo_on_not_converged == sph_geo_unconverged_stop) {
    /* the relaxation so far is kept before the soil is stopped: a restart
     * with a larger max_steps continues it (max_steps may change, config/write.c) */
    char why[SPH_PATH_MAX + 640];
    int n = snprintf(why, sizeof why, "geostatic stage NOT converged (max_steps = %ld reached) %s; "
                     "[geostatic] on_not_converged = stop", c->geo_max_steps, what);
    if (out) {
      s->ctl.stop_requested = 1;
      control_after_step(s, out); /* collective: the checkpoint of this step */
      snprintf(why + n, sizeof why - n, ": a checkpoint of step %ld is in %s/checkpoints; "
               "continue the relaxation with a larger [geostatic] max_steps and --restart %s",
               s->total_steps, output_dir(out), output_dir(out));
    }
    sph_fail_all(s->rank == 0 ? why : NULL); /* every rank reduced the same diagnostics */
  } else {
    sph_warning("geostatic stage NOT converged (max_steps = %ld reached) %s; the push starts "
                "from a state that is not at rest ([geostatic] on_not_converged = stop ends the "
                "run here instead)", c->geo_max_steps, what);
  }
  geostatic_come_to_rest(s);
  return converged;
}

int geostatic_damped_run(struct sph_sim *s, struct sph_output *out,
                         struct sph_geostatic_report *r) {
  (void)r;
  return geostatic_run(s, out);
}
