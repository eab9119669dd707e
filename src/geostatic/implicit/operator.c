/* The unknowns and the one-ring operators of the implicit method (see
 * stage.c): E, Gall, X, D assembled as IJ matrices, A = D X Gall E. */
#include <math.h>
#include <string.h>

#include "implicit.h"
#include "sandsph/parallel/halo.h"


/* ---- ghost copies of per-particle values -------------------------------- */
/* The ghosts' entries of val (width w per particle) from their owners. */
void implicit_ghost_values(struct sph_sim *s, double *val, int w) {
  halo_exchange_values(s, val, w);
}

void implicit_number_unknowns(struct sph_sim *s, struct implicit_system *sys) {
  struct sph_particles *p = &s->p;
  sys->ob = sim_owned_begin(s);
  sys->oe = sim_owned_end(s);
  long long cnt[2] = {0, 0}, off[2] = {0, 0};
  for (size_t i = sys->ob; i < sys->oe; i++) {
    cnt[1]++;
    if (p->kind[i] == sph_kind_soil) cnt[0]++;
  }
  MPI_Exscan(cnt, off, 2, MPI_LONG_LONG, MPI_SUM, s->comm);
  if (s->rank == 0) off[0] = off[1] = 0;
  long long tot[2];
  MPI_Allreduce(cnt, tot, 2, MPI_LONG_LONG, MPI_SUM, s->comm);
  if (3 * tot[1] > 2147483647LL)
    sph_error("%lld particles: too many for hypre built with 32-bit indices", tot[1]);
  sys->soil0 = (HYPRE_BigInt)off[0];
  sys->all0 = (HYPRE_BigInt)off[1];
  sys->nsoil = (HYPRE_BigInt)cnt[0];
  sys->nall = (HYPRE_BigInt)cnt[1];
  sys->id = sph_malloc((2 * p->n + 1) * sizeof(double));
  sys->soil_local = sph_malloc(((size_t)cnt[0] + 1) * sizeof(size_t));
  for (size_t i = 0; i < p->n; i++) sys->id[2 * i] = sys->id[2 * i + 1] = -1.0;
  long long ks = 0, ka = 0;
  for (size_t i = sys->ob; i < sys->oe; i++) {
    if (p->kind[i] == sph_kind_soil) {
      sys->soil_local[ks] = i;
      sys->id[2 * i] = (double)(off[0] + ks++);
    }
    sys->id[2 * i + 1] = (double)(off[1] + ka++);
  }
  implicit_ghost_values(s, sys->id, 2);
  for (size_t i = 0; i < p->n; i++)
    if ((p->kind[i] == sph_kind_soil) != (sys->id[2 * i] >= 0) || sys->id[2 * i + 1] < 0)
      sph_error("internal: particle %lld has no global index after the ghost exchange",
                (long long)p->gid[i]);
}

/* Neighbours (any kind, j != i, r < support) of particle i, in the order
 * of the explicit loops. Returns their number; nb must hold max_nb. */
static int neighbours(const struct sph_sim *s, size_t i, size_t *nb, int max_nb) {
  const struct sph_particles *p = &s->p;
  const struct sph_grid *g = &s->grid;
  const double supp2 = s->kern.support * s->kern.support;
  struct grid_neighbour_ranges nr;
  grid_neighbour_ranges(g, p->cell[i], &nr);
  int n = 0;
  for (int rg = 0; rg < nr.n; rg++) {
    for (size_t j = nr.begin[rg]; j < nr.end[rg]; j++) {
      const double dx = p->x[0][i] - p->x[0][j], dy = p->x[1][i] - p->x[1][j];
      if (j == i || dx * dx + dy * dy >= supp2) continue;
      if (n == max_nb) sph_error("particle %lld has more than %d neighbours", (long long)p->gid[i], max_nb);
      nb[n++] = j;
    }
  }
  return n;
}

#define MAX_NB 1024

/* Assembles the one-ring operators Gall, E, X, D (and S) of the owned
 * particles as IJ matrices. */
void implicit_assemble(struct sph_sim *s, struct implicit_system *sys) {
  const struct sph_particles *p = &s->p;
  const struct sph_kernel *k = &s->kern;
  const double beta = s->cfg.geo_stabilisation;
  const int bonet_lok = s->cfg.bonet_lok;
  struct rows G = {0}, E = {0}, X = {0}, D = {0}, S = {0};
  size_t nb[MAX_NB];
  double cb[MAX_NB][2];
  for (size_t i = sys->ob; i < sys->oe; i++) {
    const double xi = p->x[0][i], yi = p->x[1][i];
    const int n = neighbours(s, i, nb, MAX_NB);
    const HYPRE_BigInt ia = (HYPRE_BigInt)sys->id[2 * i + 1];
    if (p->kind[i] == sph_kind_wall) {
      /* X: sigma_w = sum_k W_wk sigma_k / sum_k W_wk over soil k */
      double sw = 0.0;
      for (int q = 0; q < n; q++) {
        size_t j = nb[q];
        if (p->kind[j] != sph_kind_soil) continue;
        double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
        sw += kernel_w(k, sqrt(dx * dx + dy * dy));
      }
      /* E: the wall displacement seen by the soil, as the wall velocity in
       * walls/ (condition_*.c) with the wall at rest: no-slip u_w = -u~, free slip
       * u_w = u~ - 2 (u~ . n) n, u~ the Shepard average of the soil u */
      const struct sph_wall *wl = &s->walls[p->wall[i]];
      double P[2][2] = {{-1.0, 0.0}, {0.0, -1.0}};
      if (wl->slip == sph_slip_freeslip) { /* coulomb sticks at rest */
        const double nx = wl->normal[0], ny = wl->normal[1];
        P[0][0] = 1.0 - 2.0 * nx * nx; P[0][1] = -2.0 * nx * ny;
        P[1][0] = -2.0 * ny * nx;      P[1][1] = 1.0 - 2.0 * ny * ny;
      }
      for (int d = 0; d < 2; d++) {
        implicit_rows_begin(&E, 2 * ia + d);
        if (sw > 0.0)
          for (int q = 0; q < n; q++) {
            size_t j = nb[q];
            if (p->kind[j] != sph_kind_soil) continue;
            double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
            double w = kernel_w(k, sqrt(dx * dx + dy * dy)) / sw;
            HYPRE_BigInt cj = 2 * (HYPRE_BigInt)sys->id[2 * j];
            if (P[d][0] != 0.0) implicit_rows_add(&E, cj, w * P[d][0]);
            if (P[d][1] != 0.0) implicit_rows_add(&E, cj + 1, w * P[d][1]);
          }
        implicit_rows_end(&E);
      }
      for (int c = 0; c < 3; c++) {
        implicit_rows_begin(&X, 3 * ia + c);
        if (sw > 0.0)
          for (int q = 0; q < n; q++) {
            size_t j = nb[q];
            if (p->kind[j] != sph_kind_soil) continue;
            double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
            implicit_rows_add(&X, 3 * (HYPRE_BigInt)sys->id[2 * j] + c,
                     kernel_w(k, sqrt(dx * dx + dy * dy)) / sw);
          }
        implicit_rows_end(&X);
      }
      continue;
    }
    const HYPRE_BigInt is = (HYPRE_BigInt)sys->id[2 * i];
    for (int d = 0; d < 2; d++) { /* E: identity on soil */
      implicit_rows_begin(&E, 2 * ia + d);
      implicit_rows_add(&E, 2 * is + d, 1.0);
      implicit_rows_end(&E);
    }
    for (int c = 0; c < 3; c++) { /* X: identity on soil */
      implicit_rows_begin(&X, 3 * ia + c);
      implicit_rows_add(&X, 3 * is + c, 1.0);
      implicit_rows_end(&X);
    }
    const struct sph_material *mat = &s->mat[p->material[i]];
    const double Gm = mat->G, lam = mat->K - 2.0 * mat->G / 3.0, M = lam + 2.0 * Gm;
    const double rhoi = p->rho[i], ir2 = 1.0 / (rhoi * rhoi);
    /* Bonet-Lok matrix M = sum_b V_b x_ba (x) gradW, as in sph/rates.c */
    double m00 = 0, m01 = 0, m10 = 0, m11 = 0;
    for (int q = 0; q < n; q++) {
      size_t j = nb[q];
      double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
      double F = kernel_f(k, sqrt(dx * dx + dy * dy)), V = p->mass[j] / p->rho[j];
      m00 -= V * dx * F * dx; m01 -= V * dx * F * dy;
      m10 -= V * dy * F * dx; m11 -= V * dy * F * dy;
    }
    double i00 = 1, i01 = 0, i10 = 0, i11 = 1;
    const double det = m00 * m11 - m01 * m10;
    if (bonet_lok && fabs(det) > 0.25) {
      i00 = m11 / det; i01 = -m01 / det; i10 = -m10 / det; i11 = m00 / det;
    }
    /* corrected gradient weights c_b = V_b gradW^T M^-1: grad(u)_ij = sum_b (u_b - u_a)_i c_b,j */
    double C0 = 0, C1 = 0;
    for (int q = 0; q < n; q++) {
      size_t j = nb[q];
      double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
      double F = kernel_f(k, sqrt(dx * dx + dy * dy)), V = p->mass[j] / p->rho[j];
      double gx = V * F * dx, gy = V * F * dy;
      cb[q][0] = gx * i00 + gy * i10;
      cb[q][1] = gx * i01 + gy * i11;
      C0 += cb[q][0];
      C1 += cb[q][1];
    }
    /* Gall: sigma = C e, elastic: sigma_xx = M e_xx + lam e_yy, sigma_yy =
     * lam e_xx + M e_yy, sigma_xy = 2 G e_xy; e = sym(grad u), u of all
     * particles (E gives the walls' u) */
    const double C[9] = {M, lam, 0, lam, M, 0, 0, 0, 2.0 * Gm}; /* (e_xx e_yy e_xy) -> sigma */
    for (int c = 0; c < 3; c++) {
      implicit_rows_begin(&G, 3 * is + c);
      /* e_xx = w0 u_x, e_yy = w1 u_y, e_xy = (w1 u_x + w0 u_y) / 2 */
#define G_ADD(col, w0, w1)                                                       \
  do {                                                                           \
    implicit_rows_add(&G, (col), C[3 * c] * (w0) + 0.5 * C[3 * c + 2] * (w1));            \
    implicit_rows_add(&G, (col) + 1, C[3 * c + 1] * (w1) + 0.5 * C[3 * c + 2] * (w0));    \
  } while (0)
      G_ADD(2 * ia, -C0, -C1);
      for (int q = 0; q < n; q++) {
        size_t j = nb[q];
        G_ADD(2 * (HYPRE_BigInt)sys->id[2 * j + 1], cb[q][0], cb[q][1]);
      }
#undef G_ADD
      implicit_rows_end(&G);
    }
    /* D (negated): -a_x = -sum_b m_b [(s_xx,a/ra^2 + s_xx,b/rb^2) gx + (s_xy ...) gy]
     * and S: beta G/rho_a sum_b 2 V_b |F| (u_a - u_b) */
    for (int d = 0; d < 2; d++) {
      implicit_rows_begin(&D, 2 * is + d);
      double sa0 = 0, sa1 = 0;
      for (int q = 0; q < n; q++) {
        size_t j = nb[q];
        double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
        double F = kernel_f(k, sqrt(dx * dx + dy * dy));
        double mj = p->mass[j], jr2 = 1.0 / (p->rho[j] * p->rho[j]);
        double gx = F * dx, gy = F * dy;
        HYPRE_BigInt jb = 3 * (HYPRE_BigInt)sys->id[2 * j + 1];
        if (d == 0) {
          implicit_rows_add(&D, jb + 0, -mj * jr2 * gx);
          implicit_rows_add(&D, jb + 2, -mj * jr2 * gy);
          sa0 += mj * gx; sa1 += mj * gy;
        } else {
          implicit_rows_add(&D, jb + 2, -mj * jr2 * gx);
          implicit_rows_add(&D, jb + 1, -mj * jr2 * gy);
          sa0 += mj * gx; sa1 += mj * gy;
        }
      }
      if (d == 0) {
        implicit_rows_add(&D, 3 * ia + 0, -sa0 * ir2);
        implicit_rows_add(&D, 3 * ia + 2, -sa1 * ir2);
      } else {
        implicit_rows_add(&D, 3 * ia + 2, -sa0 * ir2);
        implicit_rows_add(&D, 3 * ia + 1, -sa1 * ir2);
      }
      implicit_rows_end(&D);
    }
    for (int d = 0; d < 2 && beta > 0.0; d++) {
      implicit_rows_begin(&S, 2 * is + d);
      double diag = 0.0;
      for (int q = 0; q < n; q++) {
        size_t j = nb[q];
        double dx = xi - p->x[0][j], dy = yi - p->x[1][j];
        double kap = beta * Gm / rhoi * 2.0 * p->mass[j] / p->rho[j] *
                     fabs(kernel_f(k, sqrt(dx * dx + dy * dy)));
        diag += kap;
        if (p->kind[j] == sph_kind_soil) implicit_rows_add(&S, 2 * (HYPRE_BigInt)sys->id[2 * j] + d, -kap);
      }
      implicit_rows_add(&S, 2 * is + d, diag);
      implicit_rows_end(&S);
    }
  }
  const HYPRE_BigInt s0 = sys->soil0, ns = sys->nsoil, a0 = sys->all0, na = sys->nall;
  sys->Gall = implicit_rows_matrix(&G, s->comm, 3 * s0, 3 * (s0 + ns) - 1, 2 * a0, 2 * (a0 + na) - 1);
  sys->E = implicit_rows_matrix(&E, s->comm, 2 * a0, 2 * (a0 + na) - 1, 2 * s0, 2 * (s0 + ns) - 1);
  sys->X = implicit_rows_matrix(&X, s->comm, 3 * a0, 3 * (a0 + na) - 1, 3 * s0, 3 * (s0 + ns) - 1);
  sys->D = implicit_rows_matrix(&D, s->comm, 2 * s0, 2 * (s0 + ns) - 1, 3 * a0, 3 * (a0 + na) - 1);
  if (beta > 0.0)
    sys->S = implicit_rows_matrix(&S, s->comm, 2 * s0, 2 * (s0 + ns) - 1, 2 * s0, 2 * (s0 + ns) - 1);
  implicit_rows_free(&G); implicit_rows_free(&E); implicit_rows_free(&X); implicit_rows_free(&D); implicit_rows_free(&S);
}

static hypre_ParCSRMatrix *matmat(hypre_ParCSRMatrix *a, hypre_ParCSRMatrix *b) {
  hypre_ParCSRMatrix *c = hypre_ParCSRMatMat(a, b);
  if (!c) sph_error("hypre_ParCSRMatMat failed");
  return c;
}

/* G = Gall E, A = D X G (K = A + S for BoomerAMG). */
void implicit_build_operator(struct sph_sim *s, struct implicit_system *sys) {
  sys->G = matmat(implicit_ij_parcsr(sys->Gall), implicit_ij_parcsr(sys->E));
  hypre_ParCSRMatrix *XG = matmat(implicit_ij_parcsr(sys->X), sys->G);
  hypre_ParCSRMatrix *A = matmat(implicit_ij_parcsr(sys->D), XG);
  hypre_ParCSRMatrixDestroy(XG);
  hypre_ParCSRMatrix *K = A;
  if (s->cfg.geo_stabilisation > 0.0)
    HYPRE_CHECK(hypre_ParCSRMatrixAdd(1.0, A, 1.0, implicit_ij_parcsr(sys->S), &K));
  hypre_ParCSRMatrixSetNumNonzeros(A);
  sys->A = A;
  sys->K = K;
  sys->nnz_A = hypre_ParCSRMatrixNumNonzeros(A);
}
