/* Walls: analytic motion (prescribed velocity with a linear ramp) and the
 * Adami et al. (2012) extrapolation of soil stress and velocity onto the
 * wall particles, generalised to a stress tensor with gravity and wall
 * acceleration terms. */
#include <math.h>

#include "sandsph/simulation.h"

/* Displacement and velocity of a wall at push time t. */
static void wall_motion(const struct sph_wall *w, double t, double d[2], double v[2],
                        double acc[2]) {
  for (int k = 0; k < 2; k++) {
    double V = w->velocity[k];
    if (t <= 0.0) {
      d[k] = v[k] = acc[k] = 0.0;
    } else if (w->ramp_time > 0.0 && t < w->ramp_time) {
      d[k] = 0.5 * V * t * t / w->ramp_time;
      v[k] = V * t / w->ramp_time;
      acc[k] = V / w->ramp_time;
    } else {
      d[k] = V * (t - 0.5 * w->ramp_time);
      v[k] = V;
      acc[k] = 0.0;
    }
  }
}

/* Moves the owned wall particles to push time t (stage push only) and
 * returns the largest displacement of a mobile wall (the shortening). */
void walls_set_motion(struct sph_sim *s, double t, double *shortening) {
  struct sph_particles *p = &s->p;
  double d[SPH_MAX_WALLS][2], v[SPH_MAX_WALLS][2], acc[2];
  double sh = 0.0;
  for (int w = 0; w < s->nwalls; w++) {
    wall_motion(&s->walls[w], s->stage == sph_stage_push ? t : 0.0, d[w], v[w], acc);
    s->walls[w].disp[0] = d[w][0];
    s->walls[w].disp[1] = d[w][1];
    s->walls[w].vnow[0] = v[w][0];
    s->walls[w].vnow[1] = v[w][1];
    if (s->walls[w].mobile) {
      double m = sqrt(d[w][0] * d[w][0] + d[w][1] * d[w][1]);
      if (m > sh) sh = m;
    }
  }
  const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
  for (size_t i = b; i < e; i++) {
    if (p->kind[i] != sph_kind_wall) continue;
    int w = p->wall[i];
    p->x[0][i] = p->x0[0][i] + d[w][0];
    p->x[1][i] = p->x0[1][i] + d[w][1];
    p->v[0][i] = v[w][0];
    p->v[1][i] = v[w][1];
  }
  if (shortening) *shortening = sh;
}

void walls_extrapolate(struct sph_sim *s, size_t begin, size_t end) {
  struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  const struct sph_kernel *k = &s->kern;
  const double supp2 = k->support * k->support;
  const int ncy = g->ncy, ncxl = g->ncx_local;
  const int isotropic = s->cfg.wall_stress == sph_wall_stress_isotropic;
  const double t = s->stage == sph_stage_push ? s->time : 0.0;
#pragma omp parallel for schedule(dynamic, 64)
  for (size_t i = begin; i < end; i++) {
    if (p->kind[i] != sph_kind_wall) continue;
    const struct sph_wall *w = &s->walls[p->wall[i]];
    double dd[2], vv[2], acc[2];
    wall_motion(w, s->stage == sph_stage_push ? t : 0.0, dd, vv, acc);
    const double gax = s->g[0] - acc[0], gay = s->g[1] - acc[1];
    const double xi = p->x[0][i], yi = p->x[1][i];
    double sw = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, vx = 0, vy = 0, rho = 0;
    double rx = 0, ry = 0;
    const int c = p->cell[i], cx = c / ncy, cy = c % ncy;
    for (int ax = cx - 1; ax <= cx + 1; ax++) {
      if (ax < 0 || ax >= ncxl) continue;
      int y0 = cy > 0 ? cy - 1 : 0, y1 = cy + 1 < ncy ? cy + 1 : ncy - 1;
      size_t jb = g->cell_start[ax * ncy + y0], je = g->cell_start[ax * ncy + y1 + 1];
      for (size_t j = jb; j < je; j++) {
        if (p->kind[j] != sph_kind_soil) continue;
        double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
        double r2 = dx * dx + dy * dy;
        if (r2 >= supp2) continue;
        double W = kernel_w(k, sqrt(r2));
        sw += W;
        sxx += p->sig[S_XX][j] * W;
        syy += p->sig[S_YY][j] * W;
        szz += p->sig[S_ZZ][j] * W;
        sxy += p->sig[S_XY][j] * W;
        vx += p->v[0][j] * W;
        vy += p->v[1][j] * W;
        rho += p->rho[j] * W;
        rx += p->rho[j] * dx * W;
        ry += p->rho[j] * dy * W;
      }
    }
    if (sw <= 0.0) {
      for (int q = 0; q < S_N; q++) p->sig[q][i] = 0.0;
      p->rho[i] = s->wall_rho;
      p->vw[0][i] = p->v[0][i];
      p->vw[1][i] = p->v[1][i];
      continue;
    }
    const double inv = 1.0 / sw;
    /* equilibrium d sigma_ij/dx_j = -rho (g - a_w)_i carried across the wall */
    double tx = gax * rx * inv, ty = gay * ry * inv;
    if (isotropic) {
      double tt = tx + ty;
      p->sig[S_XX][i] = sxx * inv - tt;
      p->sig[S_YY][i] = syy * inv - tt;
      p->sig[S_ZZ][i] = szz * inv - tt;
    } else {
      p->sig[S_XX][i] = sxx * inv - tx;
      p->sig[S_YY][i] = syy * inv - ty;
      p->sig[S_ZZ][i] = szz * inv;
    }
    p->sig[S_XY][i] = sxy * inv;
    p->rho[i] = rho * inv;
    vx *= inv;
    vy *= inv;
    if (w->slip == sph_slip_noslip) {
      p->vw[0][i] = 2.0 * p->v[0][i] - vx;
      p->vw[1][i] = 2.0 * p->v[1][i] - vy;
    } else { /* mirror the normal part only */
      double dn = (p->v[0][i] - vx) * w->normal[0] + (p->v[1][i] - vy) * w->normal[1];
      p->vw[0][i] = vx + 2.0 * dn * w->normal[0];
      p->vw[1][i] = vy + 2.0 * dn * w->normal[1];
    }
  }
}
