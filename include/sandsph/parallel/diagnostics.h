/* Global measures of a run (paper eqs. 14-16), reduced across ranks in a
 * fixed order so they are identical on any decomposition. */
#ifndef SANDSPH_PARALLEL_DIAGNOSTICS_H
#define SANDSPH_PARALLEL_DIAGNOSTICS_H

#include "sandsph/state/sim.h" /* SPH_MAX_WALLS */

struct sph_sim;

struct sph_diagnostics {
  long step;
  int stage;            /* enum sph_stage */
  double time;          /* s since the start of pushing (0 in the geostatic stage) */
  double shortening;    /* m, displacement of the mobile wall(s) */
  double dt;            /* s */
  double gravity[2];    /* m/s^2, the gravity vector now (tilt, tilting table) */
  double kinetic;       /* J/m (plane strain, per unit thickness) */
  double w_internal;    /* W/m, 1/2 int sigma:d dA (eq. 14) */
  double w_gravity;     /* W/m, -int rho g_y v dA (eq. 15) */
  double v_rms;         /* m/s (eq. 16) */
  double v_max;         /* m/s */
  double a_rms;         /* m/s^2: rms residual acceleration of soil */
  double mass;          /* kg/m of soil */
  double area;          /* m^2 of soil */
  long n_soil, n_wall;
  double elastic;       /* J/m: elastic energy of the soil, s:s/4G + p^2/2K */
  double kinetic_ratio; /* kinetic / elastic energy: << 1 when quasi-static */
  double inertial;      /* inertial number gamma_rms dx sqrt(rho / p) */
  /* Fx, Fy (N/m) and torque M (N m/m, about the wall's pivot) of the soil
   * on each wall: NaN until wall_forces_compute (parallel/wall_forces.h) */
  int nwalls;
  double wall_force[SPH_MAX_WALLS][3];
  /* the particle ledger (struct sph_ledger), in series.csv with [process]
   * sections only: initial + added - removed = n_soil + n_wall */
  int ledger;
  long n_initial, n_added, n_removed;
  double mass_initial, mass_added, mass_removed; /* kg/m of soil */
};

/* Sums per cell column, the same bits on any decomposition: each column's
 * running sums go up the column in (cell, gid) order. column_begin fills
 * local[lc * nq + q] (the owned columns lc, in order) with the running sums
 * of the rows below the rank's (from the rank below; 0 at the bottom of the
 * domain); the caller adds its owned particles column by column; then
 * column_sum passes them to the rank above, or, at the top of the domain,
 * sets tot[0..nq) to their sum over every column, added on rank 0 in
 * global column order and broadcast. Both collective. */
void diagnostics_column_begin(const struct sph_sim *s, double *local, int nq);
void diagnostics_column_sum(const struct sph_sim *s, const double *local, int nq, double *tot);
/* Global measures, reduced deterministically (identical on all ranks). */
void diagnostics_compute(struct sph_sim *s, struct sph_diagnostics *d);

#endif
