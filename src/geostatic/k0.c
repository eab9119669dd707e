/* The K0 initial state: sigma_v = rho g depth under the free surface,
 * sigma_h = K0 sigma_v, then the projection and the settle (common.c). */
#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/geostatic/geostatic.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/parallel/step.h"
#include "sandsph/sph/rates.h"
#include "sandsph/walls/walls.h"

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
    struct constitutive_moduli el; /* nu through the model, as the step takes it */
    s->mat[m].model->moduli(&s->mat[m].par, &el);
    k0m[m] = c->geo_k0 == sph_geo_k0_jaky ? 1.0 - sin(c->materials[m].friction * M_PI / 180.0)
                                          : el.poisson / (1.0 - el.poisson);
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

