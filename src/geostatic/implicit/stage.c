/* Implicit geostatic initialisation: the small-strain elastic equilibrium
 * div(sigma) + rho g = 0 of the soil, discretised with the SPH operators
 * of the explicit scheme, solved with hypre (docs/geostatic.md).
 *
 * Unknowns: the displacement u of every soil particle, two per particle,
 * node-interleaved, numbered by a prefix sum of the owned soil particles
 * over the ranks (rows live on the rank that owns the particle; ghosts get
 * their owner's numbers through the halo). The operator is a product of
 * one-ring operators, each an IJ/ParCSR matrix, multiplied by hypre:
 *   E: soil u -> u of all particles (identity on soil; on walls the wall
 *      velocity rule of walls/condition_*.c at rest: no-slip -u~, free slip mirrors
 *      the normal part of u~, u~ the Shepard average of the soil)
 *   Gall: all u -> soil sigma (the Bonet-Lok corrected gradient of
 *      sph/rates.c, symmetrised, times the plane-strain C)
 *   X: soil sigma -> sigma of all particles (identity on soil, the linear
 *      part of the Adami-Shepard extrapolation on walls, walls/extrapolate.c)
 *   D: sigma -> -acceleration (Bui's momentum sum of sph/rates.c)
 * A = D X Gall E. Each solve A du = a takes the residual acceleration a of
 * the *explicit* scheme (sph_rates_compute on the current state), so the
 * iterations converge to the discrete equilibrium of the explicit scheme
 * itself, including what A linearises (the gravity term of the wall
 * extrapolation, the density update) and, with the return to the yield
 * surface after each solve, to an elasto-plastic state. The zero-energy
 * (checkerboard) modes of the SPH gradient are handled in the
 * preconditioner: BoomerAMG with one function per displacement component
 * and lattice parity (solver_setup). */
#include <math.h>
#include <string.h>

#include "implicit.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/sph/rates.h"
#include "sandsph/walls/walls.h"


/* state += the solved increment du: trial sigma += C eps(du) (eps_zz = 0),
 * rho (1 - tr eps(du)) as the continuity equation, optionally x += du.
 * The caller returns the trial stress to the yield surface. Returns
 * max |du| (global). */
static double apply_increment(struct sph_sim *s, const struct implicit_system *sys,
                              const double *du, const double *dsig) {
  struct sph_particles *p = &s->p;
  const struct sph_config *c = &s->cfg;
  double nu[SPH_MAX_MATERIALS]; /* through the model, as the operator takes its moduli */
  for (int m = 0; m < s->nmat; m++) {
    struct constitutive_moduli el;
    s->mat[m].model->moduli(&s->mat[m].par, &el);
    nu[m] = el.poisson;
  }
  double umax = 0.0;
  for (HYPRE_BigInt q = 0; q < sys->nsoil; q++) {
    const size_t i = sys->soil_local[q];
    const double ux = du[2 * q], uy = du[2 * q + 1];
    if (!isfinite(ux) || !isfinite(uy) || !isfinite(dsig[3 * q] + dsig[3 * q + 1] + dsig[3 * q + 2]))
      sph_error("the implicit geostatic solve produced a NaN or Inf (particle %lld)",
                (long long)p->gid[i]);
    if (c->geo_apply_displacement) {
      s->nlist.valid = 0; /* moved outside the step: the cell walk until the next rebuild */
      p->x[0][i] += ux;
      p->x[1][i] += uy;
    }
    if (fabs(ux) > umax) umax = fabs(ux);
    if (fabs(uy) > umax) umax = fabs(uy);
    const struct sph_material *mat = &s->mat[p->material[i]];
    const double dsum = dsig[3 * q] + dsig[3 * q + 1]; /* = 2 (lam + G) tr(deps) */
    p->sig[S_XX][i] += dsig[3 * q];
    p->sig[S_YY][i] += dsig[3 * q + 1];
    p->sig[S_XY][i] += dsig[3 * q + 2];
    p->sig[S_ZZ][i] += nu[p->material[i]] * dsum; /* lam tr(deps) */
    p->rho[i] *= 1.0 - dsum / (2.0 * (mat->K + mat->G / 3.0)); /* continuity */
  }
  MPI_Allreduce(MPI_IN_PLACE, &umax, 1, MPI_DOUBLE, MPI_MAX, s->comm);
  return umax;
}

/* Owned soil sigma, rho and x, to undo a correction. */
static void save_state(const struct sph_sim *s, const struct implicit_system *sys, double *buf) {
  const struct sph_particles *p = &s->p;
  for (HYPRE_BigInt q = 0; q < sys->nsoil; q++) {
    const size_t i = sys->soil_local[q];
    double *b = buf + 9 * q;
    for (int k = 0; k < 6; k++) b[k] = p->sig[k][i];
    b[6] = p->rho[i];
    b[7] = p->x[0][i];
    b[8] = p->x[1][i];
  }
}

static void restore_state(struct sph_sim *s, const struct implicit_system *sys, const double *buf) {
  struct sph_particles *p = &s->p;
  for (HYPRE_BigInt q = 0; q < sys->nsoil; q++) {
    const size_t i = sys->soil_local[q];
    const double *b = buf + 9 * q;
    for (int k = 0; k < 6; k++) p->sig[k][i] = b[k];
    p->rho[i] = b[6];
    if (p->x[0][i] != b[7] || p->x[1][i] != b[8]) s->nlist.valid = 0;
    p->x[0][i] = b[7];
    p->x[1][i] = b[8];
  }
}

int geostatic_implicit_run(struct sph_sim *s, struct sph_output *out,
                           struct sph_geostatic_report *r) {
  const struct sph_config *c = &s->cfg;
  struct sph_particles *p = &s->p;
  const double g = c->gravity > 0 ? c->gravity : 1.0;
  s->stage = sph_stage_geostatic;
  HYPRE_CHECK(HYPRE_Init());
  const double t0 = MPI_Wtime();
  double a_rms, a_max;
  geostatic_residual(s, &a_rms, &a_max); /* also brings ghosts and wall densities up to date */
  const double a_rms0 = a_rms;
  struct implicit_system sys;
  memset(&sys, 0, sizeof sys);
  implicit_number_unknowns(s, &sys);
  implicit_assemble(s, &sys);
  implicit_build_operator(s, &sys);
  const double t1 = MPI_Wtime();
  const HYPRE_BigInt s0 = sys.soil0, ns = sys.nsoil;
  HYPRE_BigInt *ix = sph_malloc((3 * (size_t)ns + 1) * sizeof *ix);
  double *val = sph_calloc(3 * (size_t)ns + 1, sizeof *val);
  double *dsig = sph_calloc(3 * (size_t)ns + 1, sizeof *dsig);
  double *saved = sph_malloc((9 * (size_t)ns + 1) * sizeof *saved);
  HYPRE_IJVector bij = implicit_vector_create(s->comm, 2 * s0, 2 * ns);
  HYPRE_IJVector xij = implicit_vector_create(s->comm, 2 * s0, 2 * ns);
  HYPRE_IJVector yij = implicit_vector_create(s->comm, 3 * s0, 3 * ns);
  implicit_vector_set(bij, 2 * s0, 2 * ns, val, ix);
  implicit_vector_set(xij, 2 * s0, 2 * ns, val, ix);
  implicit_vector_set(yij, 3 * s0, 3 * ns, val, ix);
  HYPRE_CHECK(HYPRE_IJVectorAssemble(bij));
  HYPRE_CHECK(HYPRE_IJVectorAssemble(xij));
  HYPRE_CHECK(HYPRE_IJVectorAssemble(yij));
  HYPRE_ParVector b = implicit_vector_par(bij), x = implicit_vector_par(xij), y = implicit_vector_par(yij);
  struct implicit_solver sv;
  implicit_solver_setup(s, &sys, &sv, b, x);
  const double t2 = MPI_Wtime();
  long long nu = 2 * (long long)ns;
  MPI_Allreduce(MPI_IN_PLACE, &nu, 1, MPI_LONG_LONG, MPI_SUM, s->comm);
  r->unknowns = (long)nu;
  r->nnz = (long)sys.nnz_A;
  r->t_assemble = t1 - t0;
  r->t_setup = t2 - t1;
  sph_message("geostatic implicit: %lld unknowns, %ld nonzeros in A = D X G E (%.1f per "
              "row); assembly and products %.2f s, BoomerAMG setup %.2f s; %s; initial rms "
              "residual acceleration %.3g g", nu, r->nnz, (double)r->nnz / (nu > 0 ? nu : 1),
              r->t_assemble, r->t_setup, sv.bicgstab ? "BiCGSTAB" : "GMRES(100)", a_rms / g);
  /* Inexact Newton: each solve only needs to reduce the residual to a
   * tenth of the target (force_tol), never below [geostatic] tol. Where the
   * soil yields, the return to the yield surface after each solve makes
   * this an initial-stiffness iteration for the elasto-plastic state. */
  const double target = c->geo_force_tol * g;
  for (long k = 0; k < c->geo_corrections && a_rms >= target; k++) {
    const double ts = MPI_Wtime();
    double tol = 0.1 * target / (a_rms > 0 ? a_rms : 1.0);
    /* after a return to the yield surface the corrections converge linearly
     * (initial stiffness), so a rough solve is enough */
    if (r->projected > 0 && tol < 0.05) tol = 0.05;
    if (tol < c->geo_tol) tol = c->geo_tol;
    if (tol > 0.1) tol = 0.1;
    for (HYPRE_BigInt q = 0; q < ns; q++) {
      const size_t i = sys.soil_local[q];
      val[2 * q] = p->a[0][i];
      val[2 * q + 1] = p->a[1][i];
    }
    implicit_vector_set(bij, 2 * s0, 2 * ns, val, ix);
    HYPRE_ParVectorSetConstantValues(x, 0.0);
    save_state(s, &sys, saved);
    const double a_before = a_rms;
    int it;
    double rr;
    implicit_solver_solve(&sys, &sv, tol, b, x, &it, &rr);
    implicit_vector_get(xij, 2 * s0, 2 * ns, val, ix);
    HYPRE_CHECK(HYPRE_ParCSRMatrixMatvec(1.0, sys.G, x, 0.0, y));
    implicit_vector_get(yij, 3 * s0, 3 * ns, dsig, ix);
    const double umax = apply_increment(s, &sys, val, dsig);
    r->projected = geostatic_project(s);
    const double ts1 = MPI_Wtime();
    geostatic_residual(s, &a_rms, &a_max);
    r->t_solve += ts1 - ts;
    r->solves++;
    r->iterations += it;
    r->rel_residual = rr;
    if (a_rms > a_before) { /* a correction that does not help is undone */
      sph_message("geostatic implicit: solve %ld raised the rms residual acceleration to "
                  "%.3g g (max %.3g g): undone, no more corrections", k + 1, a_rms / g,
                  a_max / g);
      restore_state(s, &sys, saved);
      r->projected = geostatic_project(s);
      geostatic_residual(s, &a_rms, &a_max);
      break;
    }
    sph_message("geostatic implicit: solve %ld: %d iterations to relative residual %.3g "
                "(asked %.2g), %.2f s; max |du| = %.3g spacing; %ld particles returned "
                "to the yield surface; explicit residual acceleration now rms %.3g g, max "
                "%.3g g", k + 1, it, rr, tol, ts1 - ts, umax / s->spacing, r->projected,
                a_rms / g, a_max / g);
  }
  implicit_solver_free(&sv);
  HYPRE_IJVectorDestroy(bij);
  HYPRE_IJVectorDestroy(xij);
  HYPRE_IJVectorDestroy(yij);
  if (sys.K != sys.A) hypre_ParCSRMatrixDestroy(sys.K);
  hypre_ParCSRMatrixDestroy(sys.A);
  hypre_ParCSRMatrixDestroy(sys.G);
  HYPRE_IJMatrixDestroy(sys.Gall);
  HYPRE_IJMatrixDestroy(sys.E);
  HYPRE_IJMatrixDestroy(sys.X);
  HYPRE_IJMatrixDestroy(sys.D);
  if (sys.S) HYPRE_IJMatrixDestroy(sys.S);
  free(sys.id);
  free(sys.soil_local);
  free(ix);
  free(val);
  free(dsig);
  free(saved);
  HYPRE_Finalize();
  const int reached = a_rms < target;
  sph_message("geostatic implicit: %d solves (%d iterations, %.2f s) took the rms residual "
              "acceleration from %.3g g to %.3g g: %s force_tol %.3g; %.2f s in all; %ld "
              "particles on the yield surface", r->solves, r->iterations, r->t_solve,
              a_rms0 / g, a_rms / g, reached ? "below" : "NOT below", c->geo_force_tol,
              MPI_Wtime() - t0, r->projected);
  geostatic_settle(s, out, c->geo_settle_steps);
  r->settle_steps = c->geo_settle_steps;
  return reached;
}


