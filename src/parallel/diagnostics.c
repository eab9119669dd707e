/* Global measures (paper eqs. 14-16). Sums are formed per cell column in
 * (cell, gid) order (up the column, across the ranks that share it),
 * gathered to rank 0 in global column order and added there in that
 * order: the same bits on any decomposition and thread count. */
#include <math.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/state/sim.h"

enum { tag_column = 160 };

void diagnostics_column_begin(const struct sph_sim *s, double *local, int nq) {
  const struct sph_grid *g = &s->grid;
  const int n = g->nxo * nq;
  if (g->row_lo > 0) /* the rank below owns the same columns: a slab's rows */
    MPI_Recv(local, n, MPI_DOUBLE, s->rank - 1, tag_column, s->comm, MPI_STATUS_IGNORE);
  else
    memset(local, 0, (size_t)n * sizeof(double));
}

void diagnostics_column_sum(const struct sph_sim *s, const double *local, int nq, double *tot) {
  const struct sph_grid *g = &s->grid;
  const struct sph_decomposition *d = &s->par.dec;
  const int top = g->row_hi == g->ncy;
  if (!top) MPI_Send(local, g->nxo * nq, MPI_DOUBLE, s->rank + 1, tag_column, s->comm);
  int *counts = NULL, *displs = NULL;
  double *all = NULL;
  for (int q = 0; q < nq; q++) tot[q] = 0.0;
  if (s->rank == 0) {
    counts = sph_malloc(s->nranks * sizeof(int));
    displs = sph_malloc(s->nranks * sizeof(int));
    for (int r = 0; r < s->nranks; r++) {
      const int ix = r / d->py, iy = r % d->py;
      counts[r] = iy == d->py - 1 ? (d->xb[ix + 1] - d->xb[ix]) * nq : 0;
      displs[r] = d->xb[ix] * nq;
    }
    all = sph_malloc(((size_t)g->ncx * nq + 1) * sizeof(double));
  }
  MPI_Gatherv(local, top ? g->nxo * nq : 0, MPI_DOUBLE, all, counts, displs, MPI_DOUBLE, 0,
              s->comm);
  if (s->rank == 0) {
    for (int c = 0; c < g->ncx; c++)
      for (int q = 0; q < nq; q++) tot[q] += all[(size_t)c * nq + q];
    free(all); free(counts); free(displs);
  }
  MPI_Bcast(tot, nq, MPI_DOUBLE, 0, s->comm);
}

enum { Q_KE, Q_WI, Q_WG, Q_V2, Q_AREA, Q_MASS, Q_A2, Q_NSOIL, Q_NWALL, Q_G2, Q_P, Q_EEL, Q_N };

void diagnostics_compute(struct sph_sim *s, struct sph_diagnostics *d) {
  const struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  const int ncol = g->nxo;
  double *local = sph_calloc((size_t)ncol * Q_N + 1, sizeof(double));
  diagnostics_column_begin(s, local, Q_N);
  double vmax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : vmax)
  for (int c = 0; c < ncol; c++) {
    double *q = local + (size_t)c * Q_N;
    const size_t b = grid_column_begin(g, c), e = grid_column_end(g, c);
    for (size_t i = b; i < e; i++) {
      if (p->kind[i] != sph_kind_soil) { q[Q_NWALL] += 1; continue; }
      double m = p->mass[i], V = m / p->rho[i];
      double v2 = p->v[0][i] * p->v[0][i] + p->v[1][i] * p->v[1][i];
      /* residual force per mass, without the damping of the geostatic stage */
      const double rx = p->a[0][i] + s->damping * p->v[0][i];
      const double ry = p->a[1][i] + s->damping * p->v[1][i];
      double a2 = rx * rx + ry * ry;
      double dxy = 0.5 * (p->l[1][i] + p->l[2][i]);
      double sd = p->sig[S_XX][i] * p->l[0][i] + p->sig[S_YY][i] * p->l[3][i] +
                  2.0 * p->sig[S_XY][i] * dxy;
      q[Q_KE] += 0.5 * m * v2;
      q[Q_WI] += 0.5 * V * sd;
      q[Q_WG] -= m * (s->g[0] * p->v[0][i] + s->g[1] * p->v[1][i]);
      q[Q_V2] += V * v2;
      q[Q_AREA] += V;
      q[Q_MASS] += m;
      q[Q_A2] += m * a2;
      q[Q_NSOIL] += 1;
      if (v2 > vmax) vmax = v2;
      /* the quasi-static measures: shear rate sqrt(2 e:e) of the deviatoric
       * rate (e_zz = -tr/3 in plane strain), pressure, elastic energy */
      const double tr3 = (p->l[0][i] + p->l[3][i]) / 3.0;
      const double exx = p->l[0][i] - tr3, eyy = p->l[3][i] - tr3;
      q[Q_G2] += V * 2.0 * (exx * exx + eyy * eyy + tr3 * tr3 + 2.0 * dxy * dxy);
      const double pr = -(p->sig[S_XX][i] + p->sig[S_YY][i] + p->sig[S_ZZ][i]) / 3.0;
      const double sxx = p->sig[S_XX][i] + pr, syy = p->sig[S_YY][i] + pr;
      const double szz = p->sig[S_ZZ][i] + pr, sxy = p->sig[S_XY][i];
      const struct sph_material *mt = &s->mat[p->material[i]];
      q[Q_P] += V * pr;
      q[Q_EEL] += V * ((sxx * sxx + syy * syy + szz * szz + 2.0 * sxy * sxy) / (4.0 * mt->G) +
                       pr * pr / (2.0 * mt->K));
    }
  }
  double tot[Q_N];
  diagnostics_column_sum(s, local, Q_N, tot);
  MPI_Allreduce(MPI_IN_PLACE, &vmax, 1, MPI_DOUBLE, MPI_MAX, s->comm);
  free(local);
  memset(d, 0, sizeof *d);
  d->step = s->total_steps;
  d->stage = s->stage;
  d->time = s->time;
  d->shortening = s->shortening;
  d->dt = s->dt;
  d->gravity[0] = s->g[0];
  d->gravity[1] = s->g[1];
  d->kinetic = tot[Q_KE];
  d->w_internal = tot[Q_WI];
  d->w_gravity = tot[Q_WG];
  d->area = tot[Q_AREA];
  d->mass = tot[Q_MASS];
  d->v_rms = tot[Q_AREA] > 0 ? sqrt(tot[Q_V2] / tot[Q_AREA]) : 0.0;
  d->a_rms = tot[Q_MASS] > 0 ? sqrt(tot[Q_A2] / tot[Q_MASS]) : 0.0;
  d->v_max = sqrt(vmax);
  d->n_soil = (long)tot[Q_NSOIL];
  d->elastic = tot[Q_EEL];
  d->kinetic_ratio = tot[Q_EEL] > 0 ? tot[Q_KE] / tot[Q_EEL] : 0.0;
  /* I = gamma_rms dx sqrt(rho / p): the spacing is the grain the continuum
   * resolves; rms rate and mean pressure of the soil (a band's own rate is
   * higher: the number is a scene's, compared with itself) */
  const double pm = tot[Q_AREA] > 0 ? tot[Q_P] / tot[Q_AREA] : 0.0;
  d->inertial = pm > 0 ? sqrt(tot[Q_G2] / tot[Q_AREA]) * s->spacing *
                             sqrt(tot[Q_MASS] / tot[Q_AREA] / pm)
                       : 0.0;
  d->n_wall = (long)tot[Q_NWALL];
  d->nwalls = s->nwalls; /* the forces: wall_forces_compute, at series cadence */
  d->ledger = s->cfg.nprocesses > 0;
  d->n_initial = (long)s->ledger.n_initial;
  d->n_added = (long)s->ledger.n_added;
  d->n_removed = (long)s->ledger.n_removed;
  d->mass_initial = s->ledger.m_initial;
  d->mass_added = s->ledger.m_added;
  d->mass_removed = s->ledger.m_removed;
  for (int w = 0; w < s->nwalls; w++) d->wall_force[w][0] = d->wall_force[w][1] =
                                          d->wall_force[w][2] = NAN;
}
