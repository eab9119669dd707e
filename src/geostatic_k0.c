/* The geostatic stage by method ([geostatic] method, docs/geostatic.md):
 * the dispatch, the K0 initial state, and the steps the k0 and implicit
 * methods share (Drucker-Prager projection, short damped settle, the
 * residual acceleration of the explicit scheme at rest). */
#include <math.h>
#include <string.h>

#include "sandsph/drucker_prager.h"
#include "sandsph/error.h"
#include "sandsph/geostatic.h"
#include "sandsph/output.h"
#include "sandsph/simulation.h"

static struct sph_geostatic_report last_report;

const struct sph_geostatic_report *geostatic_last_report(void) { return &last_report; }

static const char *method_name(int m) {
  return m == sph_geo_k0 ? "k0" : m == sph_geo_implicit ? "implicit" : "damped";
}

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
  walls_extrapolate(s, b, e);
  halo_exchange(s, halo_walls);
  sph_rates_compute(s, b, e);
  double amax = 0.0;
  for (size_t i = b; i < e; i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    double a2 = p->a[0][i] * p->a[0][i] + p->a[1][i] * p->a[1][i];
    if (a2 > amax) amax = a2;
  }
  MPI_Allreduce(MPI_IN_PLACE, &amax, 1, MPI_DOUBLE, MPI_MAX, s->comm);
  struct sph_diagnostics d;
  simulation_diagnostics(s, &d); /* deterministic mass-weighted rms of p->a */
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
    if (dp_update(&s->mat[p->material[i]].dp, sig, zero, &dep) != dp_elastic) {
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
  return m->rho0 * (1.0 - (sig[S_XX] + sig[S_YY] + sig[S_ZZ]) / (3.0 * m->dp.K));
}

void geostatic_settle(struct sph_sim *s, struct sph_output *out, long steps) {
  const struct sph_config *c = &s->cfg;
  s->stage = sph_stage_geostatic;
  s->damping = c->geo_damping * s->c_max / s->h;
  s->step = 0;
  s->time = 0.0;
  const double t0 = MPI_Wtime();
  for (long k = 0; k < steps; k++) simulation_step(s);
  struct sph_diagnostics d;
  simulation_diagnostics(s, &d);
  if (out && steps > 0) output_series(out, &d);
  geostatic_come_to_rest(s);
  const double g = c->gravity > 0 ? c->gravity : 1.0;
  if (steps > 0)
    sph_message("geostatic settle: %ld damped steps (%.2f s wall): kinetic/(M g H) = %.3g, "
                "rms acceleration in the last step = %.3g g",
                steps, MPI_Wtime() - t0, d.kinetic / (d.mass * g * s->domain_height + 1e-300),
                d.a_rms / g);
}

/* Highest soil point per strip of width spacing across gravity, reduced
 * over the ranks with MPI_MAX (exact, so the same on any decomposition).
 * up = -g/|g| is "vertical", t the direction across it. */
struct surface {
  double up[2], t[2];
  double xi0, dx;
  int nb;
  double *top; /* -inf where a strip holds no soil */
};

static void surface_build(struct sph_sim *s, struct surface *sf) {
  const struct sph_particles *p = &s->p;
  const double *dom = s->cfg.domain;
  const double gn = sqrt(s->g[0] * s->g[0] + s->g[1] * s->g[1]);
  sf->up[0] = gn > 0 ? -s->g[0] / gn : 0.0;
  sf->up[1] = gn > 0 ? -s->g[1] / gn : 1.0;
  sf->t[0] = sf->up[1];
  sf->t[1] = -sf->up[0];
  double lo = INFINITY, hi = -INFINITY;
  for (int cx = 0; cx < 2; cx++)
    for (int cy = 0; cy < 2; cy++) {
      double xi = dom[cx] * sf->t[0] + dom[2 + cy] * sf->t[1];
      if (xi < lo) lo = xi;
      if (xi > hi) hi = xi;
    }
  sf->dx = s->spacing;
  sf->xi0 = lo;
  sf->nb = (int)ceil((hi - lo) / sf->dx) + 1;
  sf->top = sph_malloc((size_t)sf->nb * sizeof(double));
  for (int b = 0; b < sf->nb; b++) sf->top[b] = -INFINITY;
  for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    const double x = p->x[0][i], y = p->x[1][i];
    int b = (int)floor((x * sf->t[0] + y * sf->t[1] - sf->xi0) / sf->dx);
    if (b < 0) b = 0;
    if (b >= sf->nb) b = sf->nb - 1;
    const double eta = x * sf->up[0] + y * sf->up[1];
    if (eta > sf->top[b]) sf->top[b] = eta;
  }
  MPI_Allreduce(MPI_IN_PLACE, sf->top, sf->nb, MPI_DOUBLE, MPI_MAX, s->comm);
}

/* Depth below the free surface along gravity: the top particle of the
 * strip sits half a spacing below the surface. */
static double surface_depth(const struct surface *sf, double x, double y) {
  int b = (int)floor((x * sf->t[0] + y * sf->t[1] - sf->xi0) / sf->dx);
  if (b < 0) b = 0;
  if (b >= sf->nb) b = sf->nb - 1;
  const double d = sf->top[b] + 0.5 * sf->dx - (x * sf->up[0] + y * sf->up[1]);
  return d > 0 ? d : 0.0;
}

int geostatic_k0_run(struct sph_sim *s, struct sph_output *out,
                     struct sph_geostatic_report *r) {
  const struct sph_config *c = &s->cfg;
  struct sph_particles *p = &s->p;
  const double t0 = MPI_Wtime();
  s->stage = sph_stage_geostatic;
  struct surface sf;
  surface_build(s, &sf);
  const double gn = sqrt(s->g[0] * s->g[0] + s->g[1] * s->g[1]);
  double k0m[SPH_MAX_MATERIALS];
  for (int m = 0; m < s->nmat; m++) {
    const struct sph_material_config *mc = &c->materials[m];
    k0m[m] = c->geo_k0 == sph_geo_k0_jaky ? 1.0 - sin(mc->friction * M_PI / 180.0)
                                          : mc->poisson / (1.0 - mc->poisson);
  }
  for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    const int m = p->material[i];
    const double sv = -s->mat[m].rho0 * gn * surface_depth(&sf, p->x[0][i], p->x[1][i]);
    const double sh = k0m[m] * sv;
    double sig[6] = {0, 0, 0, 0, 0, 0};
    sig[S_XX] = sv * sf.up[0] * sf.up[0] + sh * sf.t[0] * sf.t[0];
    sig[S_YY] = sv * sf.up[1] * sf.up[1] + sh * sf.t[1] * sf.t[1];
    sig[S_XY] = sv * sf.up[0] * sf.up[1] + sh * sf.t[0] * sf.t[1];
    sig[S_ZZ] = sh;
    for (int q = 0; q < 6; q++) p->sig[q][i] = sig[q];
    p->rho[i] = geostatic_density_from_stress(s, m, sig);
    p->v[0][i] = p->v[1][i] = 0.0;
  }
  free(sf.top);
  double a0 = 0.0, a0max = 0.0;
  geostatic_residual(s, &a0, &a0max);
  r->projected = geostatic_project(s);
  const double g = c->gravity > 0 ? c->gravity : 1.0;
  sph_message("geostatic k0 (K0 %s): sigma_v = rho g depth set in %.3f s; rms residual "
              "acceleration %.3g g (max %.3g g) before the return to the yield surface, "
              "which moved %ld particles", c->geo_k0 == sph_geo_k0_jaky ? "= 1 - sin phi" :
              "= nu/(1-nu)", MPI_Wtime() - t0, a0 / g, a0max / g, r->projected);
  geostatic_settle(s, out, c->geo_settle_steps);
  r->settle_steps = c->geo_settle_steps;
  return 0;
}

int geostatic_start(struct sph_sim *s, struct sph_output *out) {
  const struct sph_config *c = &s->cfg;
  struct sph_geostatic_report *r = &last_report;
  memset(r, 0, sizeof *r);
  r->method = c->geo_method;
  const double t0 = MPI_Wtime();
  int ok = 0;
  switch (c->geo_method) {
  case sph_geo_damped: ok = geostatic_run(s, out); break;
  case sph_geo_k0: geostatic_k0_run(s, out, r); break;
  case sph_geo_implicit: geostatic_implicit_run(s, out, r); break;
  default:
    sph_error("[geostatic] method = implicit is not available: sandsph was built "
              "without hypre (install libhypre-dev and reconfigure)");
  }
  geostatic_residual(s, &r->a_rms, &r->a_max);
  r->wall = MPI_Wtime() - t0;
  const double g = c->gravity > 0 ? c->gravity : 1.0;
  if (c->geo_method != sph_geo_damped) ok = r->a_rms / g < c->geo_force_tol;
  sph_message("geostatic %s done in %.2f s wall: the push starts with rms residual "
              "acceleration %.3g g, max %.3g g (explicit rates at rest)",
              method_name(c->geo_method), r->wall, r->a_rms / g, r->a_max / g);
  return ok;
}
