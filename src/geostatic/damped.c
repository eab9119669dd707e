/* Damped relaxation under gravity (walls fixed) until the kinetic energy
 * and the residual acceleration fall below their tolerances: the stress
 * state the push starts from. Reports what it reached. */
#include <math.h>

#include "sandsph/control/control.h"
#include "sandsph/core/error.h"
#include "sandsph/core/progress.h"
#include "sandsph/geostatic/geostatic.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/parallel/step.h"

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

int geostatic_run(struct sph_sim *s, struct sph_output *out) {
  const struct sph_config *c = &s->cfg;
  s->stage = sph_stage_geostatic;
  s->damping = c->geo_damping * s->c_max / s->h;
  if (!s->resumed) { /* a restart continues the stage where it stopped */
    s->step = 0;
    s->time = 0.0;
  }
  const int check_every = 20;
  const double g = c->gravity > 0 ? c->gravity : 1.0;
  struct sph_diagnostics d = {0};
  struct sph_progress pr;
  progress_start(&pr, s->quiet ? 0 : c->progress_interval,
                 (double)(s->n_soil_global + s->n_wall_global), s->total_steps);
  double t0 = MPI_Wtime();
  int converged = 0;
  double ke_rel = 0, a_rel = 0;
  /* The convergence test of a step comes before its checkpoint, so a run
   * resumed from the checkpoint of step k repeats the test of k (state
   * only: its series row was written before the checkpoint) and, if it
   * converged there, continues exactly as the uninterrupted run did. */
  const int resume_check = s->resumed && s->step > 0 &&
                           (s->step % check_every == 0 || s->step == c->geo_max_steps);
  if (resume_check) {
    diagnostics_compute(s, &d);
    ke_rel = d.kinetic / (d.mass * g * s->domain_height + 1e-300);
    a_rel = d.a_rms / g;
    converged = s->step >= c->geo_min_steps && ke_rel < c->geo_ke_tol && a_rel < c->geo_force_tol;
  }
  while (!converged && s->step < c->geo_max_steps && !s->stop_requested) {
    step_advance(s);
    if (s->step % check_every == 0 || s->step == c->geo_max_steps) {
      diagnostics_compute(s, &d);
      ke_rel = d.kinetic / (d.mass * g * s->domain_height + 1e-300);
      a_rel = d.a_rms / g;
      if (out && s->step % (check_every * 10) == 0) output_series(out, &d);
      converged = s->step >= c->geo_min_steps && ke_rel < c->geo_ke_tol &&
                  a_rel < c->geo_force_tol;
    }
    control_after_step(s, out);
    if (converged) break;
    progress_report(&pr, "geostatic", s->total_steps, 0.0, 0.0, s->dt,
                    (double)s->step / c->geo_max_steps, 0);
  }
  if (s->stop_requested && !converged) return 0; /* checkpointed: a restart continues here */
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
      s->stop_requested = 1;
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
