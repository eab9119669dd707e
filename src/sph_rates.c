/* The SPH interaction loop for soil particles: velocity gradient (with the
 * optional Bonet-Lok correction), continuity, and the momentum equation in
 * Bui's form with Monaghan viscosity and Gray-Monaghan artificial stress.
 * Gather form: each particle sums over its neighbours in (cell, gid) order
 * and writes only its own rates, so any thread/rank count gives the same
 * bits. One neighbour walk computes everything. */
#include <math.h>

#include "sandsph/simulation.h"

/* Gray-Monaghan R from the stress of the particles [begin, end): for a
 * block right after its wall stresses are extrapolated, for the ghosts
 * once the wall halo is in. */
void artificial_stress_compute(struct sph_sim *s, size_t begin, size_t end) {
  struct sph_particles *p = &s->p;
  const double eps = s->cfg.as_epsilon;
  if (!s->cfg.artificial_stress) return;
#pragma omp parallel for schedule(static)
  for (size_t i = begin; i < end; i++) {
    double sxx = p->sig[S_XX][i], syy = p->sig[S_YY][i], sxy = p->sig[S_XY][i];
    double c = 0.5 * (sxx + syy), d = 0.5 * (sxx - syy);
    double r = sqrt(d * d + sxy * sxy);
    double s1 = c + r, s2 = c - r;
    double th = 0.5 * atan2(2.0 * sxy, sxx - syy);
    double ct = cos(th), st = sin(th);
    double ir2 = 1.0 / (p->rho[i] * p->rho[i]);
    double R1 = s1 > 0 ? -eps * s1 * ir2 : 0.0, R2 = s2 > 0 ? -eps * s2 * ir2 : 0.0;
    p->as[0][i] = ct * ct * R1 + st * st * R2;
    p->as[1][i] = st * st * R1 + ct * ct * R2;
    p->as[2][i] = ct * st * (R1 - R2);
  }
}

void sph_rates_compute(struct sph_sim *s, size_t begin, size_t end) {
  struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  const struct sph_kernel *k = &s->kern;
  const double supp2 = k->support * k->support, h = k->h;
  const int ncy = g->ncy, ncxl = g->ncx_local;
  const double av_a = s->cfg.av_alpha, av_b = s->cfg.av_beta, eta2 = 0.01 * h * h;
  const int bonet_lok = s->cfg.bonet_lok, art = s->cfg.artificial_stress;
  const double as_n = s->cfg.as_n, w_dx = kernel_w(k, s->spacing);
  const double gx = s->g[0], gy = s->g[1], damp = s->damping;
  /* penalty against wall penetration, only below 0.75 spacing (on the
   * lattice soil and walls sit one spacing apart, so it is idle there) */
  const double rep_r0 = 0.75 * s->spacing, rep_r02 = rep_r0 * rep_r0;
  const double rep_k = s->cfg.wall_repulsion * s->c_max * s->c_max / s->spacing;

#pragma omp parallel for schedule(dynamic, 64)
  for (size_t i = begin; i < end; i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    const double xi = p->x[0][i], yi = p->x[1][i];
    const double vxi = p->v[0][i], vyi = p->v[1][i];
    const double rhoi = p->rho[i], ir2 = 1.0 / (rhoi * rhoi);
    const double Sxx = p->sig[S_XX][i] * ir2, Syy = p->sig[S_YY][i] * ir2,
                 Sxy = p->sig[S_XY][i] * ir2;
    const double ci = s->mat[p->material[i]].c_p;
    double Rxi = 0, Ryi = 0, Rxyi = 0;
    if (art) { Rxi = p->as[0][i]; Ryi = p->as[1][i]; Rxyi = p->as[2][i]; }
    double l00 = 0, l01 = 0, l10 = 0, l11 = 0; /* sum V (v_b - v_a) (x) gradW */
    double m00 = 0, m01 = 0, m10 = 0, m11 = 0; /* sum V x_ba (x) gradW */
    double ax = 0, ay = 0;
    const int c = p->cell[i], cx = c / ncy, cy = c % ncy;
    const int y0 = cy > 0 ? cy - 1 : 0, y1 = cy + 1 < ncy ? cy + 1 : ncy - 1;
    for (int col = cx - 1; col <= cx + 1; col++) {
      if (col < 0 || col >= ncxl) continue;
      const size_t jb = g->cell_start[col * ncy + y0], je = g->cell_start[col * ncy + y1 + 1];
      for (size_t j = jb; j < je; j++) {
        const double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
        const double r2 = dx * dx + dy * dy;
        if (r2 >= supp2 || j == i) continue;
        const double r = sqrt(r2);
        const double F = kernel_f(k, r);
        const double gwx = F * dx, gwy = F * dy;
        const double mj = p->mass[j], rhoj = p->rho[j], Vj = mj / rhoj;
        const int wall = p->kind[j] == sph_kind_wall;
        const double vxj = wall ? p->vw[0][j] : p->v[0][j];
        const double vyj = wall ? p->vw[1][j] : p->v[1][j];
        const double dvx = vxj - vxi, dvy = vyj - vyi;
        l00 += Vj * dvx * gwx; l01 += Vj * dvx * gwy;
        l10 += Vj * dvy * gwx; l11 += Vj * dvy * gwy;
        m00 -= Vj * dx * gwx; m01 -= Vj * dx * gwy;
        m10 -= Vj * dy * gwx; m11 -= Vj * dy * gwy;
        const double jr2 = 1.0 / (rhoj * rhoj);
        double Txx = Sxx + p->sig[S_XX][j] * jr2;
        double Tyy = Syy + p->sig[S_YY][j] * jr2;
        double Txy = Sxy + p->sig[S_XY][j] * jr2;
        const double vdotx = -(dvx * dx + dvy * dy); /* v_ab . x_ab */
        if (vdotx < 0.0) {
          const double mu = h * vdotx / (r2 + eta2);
          const double cj = wall ? ci : s->mat[p->material[j]].c_p;
          const double Pi = (-av_a * 0.5 * (ci + cj) * mu + av_b * mu * mu) / (0.5 * (rhoi + rhoj));
          Txx -= Pi;
          Tyy -= Pi;
        }
        if (art) {
          const double f = pow(kernel_w(k, r) / w_dx, as_n);
          Txx += (Rxi + p->as[0][j]) * f;
          Tyy += (Ryi + p->as[1][j]) * f;
          Txy += (Rxyi + p->as[2][j]) * f;
        }
        ax += mj * (Txx * gwx + Txy * gwy);
        ay += mj * (Txy * gwx + Tyy * gwy);
        if (wall && r2 < rep_r02 && rep_k > 0.0) {
          const double t = 1.0 - r / rep_r0, f = rep_k * t * t / r;
          ax += f * dx;
          ay += f * dy;
        }
      }
    }
    if (bonet_lok) { /* l <- l M^-1, skipped where M is near singular */
      const double det = m00 * m11 - m01 * m10;
      if (fabs(det) > 0.25) {
        const double i00 = m11 / det, i01 = -m01 / det, i10 = -m10 / det, i11 = m00 / det;
        const double n00 = l00 * i00 + l01 * i10, n01 = l00 * i01 + l01 * i11;
        const double n10 = l10 * i00 + l11 * i10, n11 = l10 * i01 + l11 * i11;
        l00 = n00; l01 = n01; l10 = n10; l11 = n11;
      }
    }
    p->l[0][i] = l00; p->l[1][i] = l01; p->l[2][i] = l10; p->l[3][i] = l11;
    p->drho[i] = -rhoi * (l00 + l11);
    p->a[0][i] = ax + gx - damp * vxi;
    p->a[1][i] = ay + gy - damp * vyi;
  }
}
