/* The steps the geostatic methods share: the residual acceleration of the
 * explicit scheme at rest, the return of every stress to the yield surface
 * (through the material's constitutive model), the short damped settle,
 * and the density of an elastic stress. */
#include <math.h>
#include <string.h>

#include "sandsph/control/stage.h"
#include "sandsph/core/error.h"
#include "sandsph/geostatic/geostatic.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/parallel/wall_forces.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/sph/rates.h"
#include "sandsph/walls/walls.h"

void geostatic_residual(struct sph_sim *s, double *a_rms, double *a_max) {
  struct sph_particles *p = &s->p;
  const double damping = s->damping;
  const int stage = s->stage;
  s->damping = 0.0;
  s->stage = sph_stage_geostatic; /* walls at rest */
  for (size_t i = 0; i < p->n; i++)
    if (p->kind[i] == sph_kind_soil) p->v[0][i] = p->v[1][i] = 0.0;
  const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
  halo_exchange(s, halo_state);
  const struct walls_extrapolate_in wx = walls_extrapolate_input(s);
  walls_extrapolate(&wx, b, e);
  halo_exchange(s, halo_walls);
  const struct sph_rates_in ri = sph_rates_input(s);
  sph_rates_prepare(&ri, 0, p->n);
  sph_rates_compute(&ri, b, e);
  double amax = 0.0;
  for (size_t i = b; i < e; i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    double a2 = p->a[0][i] * p->a[0][i] + p->a[1][i] * p->a[1][i];
    if (a2 > amax) amax = a2;
  }
  MPI_Allreduce(MPI_IN_PLACE, &amax, 1, MPI_DOUBLE, MPI_MAX, s->comm);
  struct sph_diagnostics d;
  diagnostics_compute(s, &d); /* deterministic mass-weighted rms of p->a */
  if (a_rms) *a_rms = d.a_rms;
  if (a_max) *a_max = sqrt(amax);
  s->damping = damping;
  s->stage = stage;
}

long geostatic_project(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  long moved = 0;
  for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    double sig[6], dep = 0.0;
    for (int q = 0; q < 6; q++) sig[q] = p->sig[q][i];
    const struct sph_material *m = &s->mat[p->material[i]];
    double st[SPH_MAX_STATE]; /* a copy: no strain, so the state must not move */
    sim_state_get(m, p, i, st);
    if (m->model->update(&m->par, sig, zero, st, &dep) != constitutive_elastic_state) {
      moved++;
      for (int q = 0; q < 6; q++) p->sig[q][i] = sig[q];
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, &moved, 1, MPI_LONG, MPI_SUM, s->comm);
  return moved;
}

double geostatic_density_from_stress(const struct sph_sim *s, int material,
                                     const double sig[6]) {
  /* plane strain: tr(eps) = eps_xx + eps_yy = tr(sigma) / (3 K) */
  const struct sph_material *m = &s->mat[material];
  return m->rho0 * (1.0 - (sig[S_XX] + sig[S_YY] + sig[S_ZZ]) / (3.0 * m->K));
}

static int settle_done(struct sph_sim *s, void *ctx) { return s->step >= *(long *)ctx; }

static double settle_fraction(const struct sph_sim *s, void *ctx) {
  return (double)s->step / (double)*(long *)ctx;
}

int geostatic_settle(struct sph_sim *s, struct sph_output *out, long steps) {
  const struct sph_config *c = &s->cfg;
  s->stage = sph_stage_geostatic;
  s->damping = c->geo_damping * s->c_max / s->h;
  if (!s->settling) { /* else a restart inside the settle continues it */
    s->step = 0;
    s->time = 0.0;
    s->settling = 1;
  }
  const double t0 = MPI_Wtime();
  const struct stage_ops stage = {.name = "settle", .ctx = &steps, .done = settle_done,
                                  .fraction = settle_fraction};
  if (stage_run(s, out, &stage) < 0) return -1; /* checkpointed inside the settle */
  s->settling = 0;
  struct sph_diagnostics d;
  diagnostics_compute(s, &d);
  wall_forces_compute(s, &d);
  if (out && steps > 0) output_series(out, &d);
  geostatic_come_to_rest(s);
  const double g = c->gravity > 0 ? c->gravity : 1.0;
  if (steps > 0)
    sph_message("geostatic settle: %ld damped steps (%.2f s wall): kinetic/(M g H) = %.3g, "
                "rms acceleration in the last step = %.3g g",
                steps, MPI_Wtime() - t0, d.kinetic / (d.mass * g * s->domain_height + 1e-300),
                d.a_rms / g);
  return 0;
}
