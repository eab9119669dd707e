/* The geostatic stage by method ([geostatic] method, docs/geostatic.md):
 * the table of methods, the run of the chosen one, and its report (the
 * residual acceleration the push starts with). A method is one file and
 * one line in `methods` below (and its name in the config schema). */
#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/geostatic/geostatic.h"
#include "sandsph_config.h"

struct geostatic_method {
  int id; /* enum sph_geo_method */
  const char *name;
  int (*run)(struct sph_sim *s, struct sph_output *out, struct sph_geostatic_report *r);
};

static const struct geostatic_method methods[] = {
    {sph_geo_damped, "damped", geostatic_damped_run},
    {sph_geo_k0, "k0", geostatic_k0_run},
#if SANDSPH_HAVE_HYPRE
    {sph_geo_implicit, "implicit", geostatic_implicit_run},
#endif
};

static const struct geostatic_method *method_of(int id) {
  for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++)
    if (methods[i].id == id) return &methods[i];
  return NULL;
}

static struct sph_geostatic_report last_report;

const struct sph_geostatic_report *geostatic_last_report(void) { return &last_report; }

int geostatic_start(struct sph_sim *s, struct sph_output *out) {
  const struct sph_config *c = &s->cfg;
  struct sph_geostatic_report *r = &last_report;
  memset(r, 0, sizeof *r);
  r->method = c->geo_method;
  const double t0 = MPI_Wtime();
  const struct geostatic_method *m = method_of(c->geo_method);
  if (!m) /* config_load rejects an unknown or unbuilt method before */
    sph_error("internal: [geostatic] method %d is not in this build", c->geo_method);
  int ok;
  if (s->resumed && s->settling) { /* a restart inside the settle of k0 / implicit */
    sph_message("geostatic %s: continuing its settle at step %ld of %ld", m->name, s->step,
                c->geo_settle_steps);
    ok = geostatic_settle(s, out, c->geo_settle_steps) == 0;
  } else {
    ok = m->run(s, out, r);
  }
  /* stopped inside (damped: unconverged; any method: in its settle),
   * checkpointed: no report */
  if (s->ctl.stop_requested && (s->settling || !ok)) return 0;
  geostatic_residual(s, &r->a_rms, &r->a_max);
  r->wall = MPI_Wtime() - t0;
  const double g = c->gravity > 0 ? c->gravity : 1.0;
  sph_message("geostatic %s done in %.2f s wall: the push starts with rms residual "
              "acceleration %.3g g, max %.3g g (explicit rates at rest)",
              m->name, r->wall, r->a_rms / g, r->a_max / g);
  if (c->geo_method != sph_geo_damped) { /* (damped: said and acted on in damped.c) */
    ok = r->a_rms / g < c->geo_force_tol;
    if (!ok) {
      char why[400];
      snprintf(why, sizeof why, "geostatic %s: the rms residual acceleration %.3g g is above "
               "[geostatic] force_tol = %.3g", m->name, r->a_rms / g, c->geo_force_tol);
      if (c->geo_on_not_converged == sph_geo_unconverged_stop)
        sph_fail_all(s->rank == 0 ? why : NULL); /* the report is the same on every rank */
      sph_warning("%s; the push starts from a state that is not at rest (more settle_steps, "
                  "or method damped, bring it down)", why);
    }
  }
  return ok;
}
