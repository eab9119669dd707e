/* The geostatic stage: the stress state the push starts from, by one of
 * three methods ([geostatic] method, docs/geostatic.md):
 *   damped    damped explicit relaxation under gravity (damped.c)
 *   k0        sigma_v = rho g depth, sigma_h = K0 sigma_v, projected onto
 *             the yield surface, then a short damped settle (k0.c)
 *   implicit  the discrete SPH elastic equilibrium solved with hypre, then
 *             the same projection and settle (implicit/)
 * dispatch.c holds the table of methods (one line per method).
 * Each ends with one evaluation of the explicit rates at rest, which is
 * reported as the residual acceleration the push starts with. */
#ifndef SANDSPH_GEOSTATIC_GEOSTATIC_H
#define SANDSPH_GEOSTATIC_GEOSTATIC_H

#include "sandsph/io/output.h"
#include "sandsph/state/sim.h"

/* (enum sph_geo_method, sph_geo_k0, sph_geo_solver: config/config.h) */

/* What the stage reached (filled by geostatic_start; identical on all ranks). */
struct sph_geostatic_report {
  int method;
  double wall;          /* s, the whole stage */
  double a_rms, a_max;  /* m/s^2: residual acceleration of the explicit scheme at rest */
  long settle_steps;
  long projected;       /* particles returned to the yield surface */
  /* implicit only */
  long unknowns, nnz;
  double t_assemble, t_setup, t_solve;
  int solves, iterations; /* linear solves and their Krylov iterations in all */
  double rel_residual;  /* final relative residual of the last solve */
};

/* Runs the configured method (the call site of the stage in
 * simulation_run) and reports. Returns non-zero when it converged
 * (damped) or reached [geostatic] force_tol (k0, implicit). */
int geostatic_start(struct sph_sim *s, struct sph_output *out);
/* The report of the last geostatic_start (for tests and tools). */
const struct sph_geostatic_report *geostatic_last_report(void);

/* The methods (dispatch.c lists them). Each returns non-zero when it
 * converged or reached its tolerance. */
int geostatic_damped_run(struct sph_sim *s, struct sph_output *out,
                         struct sph_geostatic_report *r);
int geostatic_k0_run(struct sph_sim *s, struct sph_output *out,
                     struct sph_geostatic_report *r);
int geostatic_implicit_run(struct sph_sim *s, struct sph_output *out,
                           struct sph_geostatic_report *r);
/* The damped relaxation itself; a restart continues it where it stopped. */
int geostatic_run(struct sph_sim *s, struct sph_output *out);
/* Zero the soil velocities and take the current positions as the reference
 * for displacements: the end of every geostatic method. */
void geostatic_come_to_rest(struct sph_sim *s);

/* Shared steps. geostatic_residual: one evaluation of the explicit rates
 * with the current state and v = 0 (halo, wall extrapolation, rates, no
 * damping): p->a of the owned soil is the residual; returns the mass
 * weighted rms (as diagnostics_compute' a_rms) and the max. */
void geostatic_residual(struct sph_sim *s, double *a_rms, double *a_max);
/* Drucker-Prager return of every owned soil stress (a zero strain
 * increment from the current state); returns how many moved (global). */
long geostatic_project(struct sph_sim *s);
/* `steps` damped explicit steps with the walls at rest, then v = 0 and the
 * displacement reference x0 = x, as at the end of the damped method. A
 * signal or the wall-time limit stops it after a checkpoint (returns -1,
 * s->settling stays set); a restart from that checkpoint continues the
 * settle (geostatic_start) and ends bit-identical. 0 when done. */
int geostatic_settle(struct sph_sim *s, struct sph_output *out, long steps);
/* rho = rho0 (1 - tr(eps)) from an elastic stress (plane strain, eps_zz = 0). */
double geostatic_density_from_stress(const struct sph_sim *s, int material,
                                     const double sig[6]);

#endif
