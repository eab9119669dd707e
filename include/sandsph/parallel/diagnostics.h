/* Global measures of a run (paper eqs. 14-16), reduced across ranks in a
 * fixed order so they are identical on any decomposition. */
#ifndef SANDSPH_PARALLEL_DIAGNOSTICS_H
#define SANDSPH_PARALLEL_DIAGNOSTICS_H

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
};

/* Global measures, reduced deterministically (identical on all ranks). */
void diagnostics_compute(struct sph_sim *s, struct sph_diagnostics *d);

#endif
