/* The soil's force on the walls: the state of a series row prepared as a
 * step prepares it (the halo of the state, the walls' Adami extrapolation
 * and its halo, the artificial stress, the pair data), then, for every
 * owned soil particle, the wall terms of sph/rates.c's momentum sum with
 * the same operations, reversed (Newton's third law: the pair term is
 * m_i m_j (sigma_i / rho_i^2 + sigma_j / rho_j^2 - Pi + R f) grad W, equal
 * and opposite). The next step prepares the same state again (the ghosts
 * get the same values); the wall particles' extrapolated values and the
 * artificial stress are put back as the last step left them (snapshots
 * and checkpoints hold them), so the run's bits do not change.
 * Sums per cell column in (cell, gid) order, gathered to rank 0 in global
 * column order (as parallel/diagnostics.c): the same bits on any ranks x
 * threads. Run only at series cadence: a row with its forces costs about half
 * a step (config/shortening_quick.ini, 1 thread: 3000 steps in 2.37 s with
 * a row every 500 steps, 3.5 s with one every step). */
#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/parallel/wall_forces.h"
#include "sandsph/sph/rates.h"
#include "sandsph/walls/walls.h"

/* The wall particles' values the extrapolation overwrites, and the
 * artificial stress, kept to be put back. */
struct kept {
  size_t n, nw;
  double *w; /* per wall particle: sig[S_N], rho, vw[2] */
  double *as; /* 3 per particle, with artificial stress */
};
enum { KEPT_W = S_N + 3 };

static void keep(const struct sph_sim *s, struct kept *k) {
  const struct sph_particles *p = &s->p;
  k->n = p->n;
  k->nw = 0;
  for (size_t i = 0; i < p->n; i++) k->nw += p->kind[i] == sph_kind_wall;
  k->w = sph_malloc((k->nw * KEPT_W + 1) * sizeof(double));
  double *q = k->w;
  for (size_t i = 0; i < p->n; i++) {
    if (p->kind[i] != sph_kind_wall) continue;
    for (int c = 0; c < S_N; c++) *q++ = p->sig[c][i];
    *q++ = p->rho[i];
    *q++ = p->vw[0][i];
    *q++ = p->vw[1][i];
  }
  k->as = NULL;
  if (s->cfg.artificial_stress) {
    k->as = sph_malloc((3 * k->n + 1) * sizeof(double));
    for (int c = 0; c < 3; c++) memcpy(k->as + c * k->n, p->as[c], k->n * sizeof(double));
  }
}

static void put_back(struct sph_sim *s, struct kept *k) {
  struct sph_particles *p = &s->p;
  const double *q = k->w;
  for (size_t i = 0; i < p->n; i++) {
    if (p->kind[i] != sph_kind_wall) continue;
    for (int c = 0; c < S_N; c++) p->sig[c][i] = *q++;
    p->rho[i] = *q++;
    p->vw[0][i] = *q++;
    p->vw[1][i] = *q++;
  }
  if (k->as)
    for (int c = 0; c < 3; c++) memcpy(p->as[c], k->as + c * k->n, k->n * sizeof(double));
  free(k->w);
  free(k->as);
}

/* The constants of rates.c's sph_rates_compute that the wall terms use. */
struct wf_ctx {
  const struct sph_sim *s;
  const struct sph_particles *p;
  const struct sph_kernel *k;
  const double *pd;
  double supp2, h, av_a, av_b, eta2, as_n, w_dx, rep_r0, rep_r02, rep_k;
  int art;
  double point[SPH_MAX_WALLS][2]; /* the torques' centres now */
};

/* Adds the force and torque on wall particle j's wall of its pair with
 * soil particle i: rates_pair's wall term (the same operations), times
 * -m_i. */
static void wall_pair(const struct wf_ctx *c, size_t i, size_t j, double ci, double *acc) {
  const struct sph_particles *p = c->p;
  const double *q = c->pd + SPH_PD_N * j;
  if (q[PD_WALL] == 0.0) return;
  const double xi = p->x[0][i], yi = p->x[1][i];
  const double dx = xi - q[PD_X], dy = yi - q[PD_Y];
  const double r2 = dx * dx + dy * dy;
  if (r2 >= c->supp2) return;
  const double r = sqrt(r2);
  const double F = kernel_f_of(c->k->type, c->k, r);
  const double gwx = F * dx, gwy = F * dy;
  const double mj = q[PD_M], rhoj = q[PD_RHO];
  const double rhoi = p->rho[i], ir2 = 1.0 / (rhoi * rhoi);
  const double dvx = q[PD_VX] - p->v[0][i], dvy = q[PD_VY] - p->v[1][i];
  double Txx = p->sig[S_XX][i] * ir2 + q[PD_SXX];
  double Tyy = p->sig[S_YY][i] * ir2 + q[PD_SYY];
  double Txy = p->sig[S_XY][i] * ir2 + q[PD_SXY];
  const double vdotx = -(dvx * dx + dvy * dy);
  if (vdotx < 0.0) {
    const double mu = c->h * vdotx / (r2 + c->eta2);
    const double cj = ci; /* a wall has the soil's sound speed */
    const double Pi = (-c->av_a * 0.5 * (ci + cj) * mu + c->av_b * mu * mu) / (0.5 * (rhoi + rhoj));
    Txx -= Pi;
    Tyy -= Pi;
  }
  if (c->art) {
    const double f = pow(kernel_w_of(c->k->type, c->k, r) / c->w_dx, c->as_n);
    Txx += (p->as[0][i] + p->as[0][j]) * f;
    Tyy += (p->as[1][i] + p->as[1][j]) * f;
    Txy += (p->as[2][i] + p->as[2][j]) * f;
  }
  double ax = mj * (Txx * gwx + Txy * gwy), ay = mj * (Txy * gwx + Tyy * gwy);
  if (r2 < c->rep_r02 && c->rep_k > 0.0) {
    const double t = 1.0 - r / c->rep_r0, f = c->rep_k * t * t / r;
    ax += f * dx;
    ay += f * dy;
  }
  const double mi = p->mass[i];
  const double fx = -mi * ax, fy = -mi * ay; /* on the wall */
  const int w = p->wall[j];
  double *o = acc + 3 * w;
  o[0] += fx;
  o[1] += fy;
  o[2] += (q[PD_X] - c->point[w][0]) * fy - (q[PD_Y] - c->point[w][1]) * fx;
}

static void prepare(struct sph_sim *s) {
  const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
  halo_exchange(s, halo_state);
  const struct walls_extrapolate_in wx = walls_extrapolate_input(s);
  walls_extrapolate(&wx, b, e);
  halo_exchange(s, halo_walls);
  const struct sph_rates_in ri = sph_rates_input(s);
  artificial_stress_compute(&ri, 0, s->p.n);
  sph_rates_prepare(&ri, 0, s->p.n);
}

void wall_forces_compute(struct sph_sim *s, struct sph_diagnostics *d) {
  const int nw = s->nwalls, nq = 3 * nw;
  d->nwalls = nw;
  if (nw == 0) return;
  struct kept kp;
  keep(s, &kp);
  prepare(s);
  const struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  const struct sph_kernel *k = &s->kern;
  const double h = k->h, rep_r0 = 0.75 * s->spacing;
  struct wf_ctx c = {
      .s = s, .p = p, .k = k, .pd = s->pd.rec, .supp2 = k->support * k->support, .h = h,
      .av_a = s->cfg.av_alpha, .av_b = s->cfg.av_beta, .eta2 = 0.01 * h * h,
      .as_n = s->cfg.as_n, .w_dx = kernel_w(k, s->spacing), .rep_r0 = rep_r0,
      .rep_r02 = rep_r0 * rep_r0,
      .rep_k = s->cfg.wall_repulsion * s->c_max * s->c_max / s->spacing,
      .art = s->cfg.artificial_stress};
  const double t = s->stage == sph_stage_push ? s->time : 0.0;
  for (int w = 0; w < nw; w++) {
    struct sph_wall_pose o;
    walls_pose(&s->walls[w], t, &o);
    c.point[w][0] = o.pivot[0] + o.d[0];
    c.point[w][1] = o.pivot[1] + o.d[1];
  }
  const struct sph_nlist *nl = s->nlist.valid ? &s->nlist : NULL;
  const int ncol = g->nxo;
  double *local = sph_calloc((size_t)ncol * nq + 1, sizeof(double));
  diagnostics_column_begin(s, local, nq);
#pragma omp parallel for schedule(dynamic, 4)
  for (int col = 0; col < ncol; col++) {
    double *acc = local + (size_t)col * nq;
    const size_t b = grid_column_begin(g, col), e = grid_column_end(g, col);
    for (size_t i = b; i < e; i++) {
      if (p->kind[i] != sph_kind_soil) continue;
      const double ci = s->mat[p->material[i]].c_p;
      if (nl) {
        for (size_t q = nl->start[i]; q < nl->start[i + 1]; q++)
          wall_pair(&c, i, nl->j[q], ci, acc);
      } else {
        struct grid_neighbour_ranges nr;
        grid_neighbour_ranges(g, p->cell[i], &nr);
        for (int rg = 0; rg < nr.n; rg++)
          for (size_t j = nr.begin[rg]; j < nr.end[rg]; j++)
            if (j != i) wall_pair(&c, i, j, ci, acc);
      }
    }
  }
  put_back(s, &kp);
  double tot[3 * SPH_MAX_WALLS];
  diagnostics_column_sum(s, local, nq, tot);
  free(local);
  for (int w = 0; w < nw; w++)
    for (int q = 0; q < 3; q++) d->wall_force[w][q] = tot[3 * w + q];
}
