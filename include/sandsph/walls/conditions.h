/* Wall conditions: what a wall particle shows the soil once the Adami
 * extrapolation has its Shepard averages (walls/extrapolate.c): the ghost
 * velocity of the momentum and strain-rate sums and, where the condition
 * limits the traction, its stress. A condition is one file,
 * src/walls/condition_<name>.c, defining `const struct wall_condition
 * wall_condition_<name>`, one line in the table of src/walls/conditions.c,
 * and its name in the config schema ([wall.NAME] slip). */
#ifndef SANDSPH_WALLS_CONDITIONS_H
#define SANDSPH_WALLS_CONDITIONS_H

#include "sandsph/state/sim.h"

/* What a condition sees of one wall particle: its own velocity v, the
 * soil's Shepard velocity vs and stress soil (xx yy zz xy), the
 * extrapolated density rho, and the step. */
struct wall_condition_in {
  double v[2], vs[2], soil[4], rho;
  double dt, spacing;
  int push; /* 0 in the geostatic stage */
};

struct wall_condition {
  int id; /* enum sph_slip */
  /* The ghost velocity vw and, in place, the extrapolated stress sig
   * (soil plus the equilibrium terms), which a condition that limits the
   * traction changes. */
  void (*apply)(const struct sph_wall *w, const struct wall_condition_in *in, double sig[4],
                double vw[2]);
};

/* The condition of an enum sph_slip (NULL if there is none). */
const struct wall_condition *wall_condition_of(int id);

extern const struct wall_condition wall_condition_noslip, wall_condition_freeslip,
    wall_condition_coulomb;

/* The two velocity rules the others are made of (exact arithmetic of the
 * Adami paper's no-slip and of the mirrored normal). */
static inline void wall_velocity_noslip(const double v[2], const double vs[2], double vw[2]) {
  vw[0] = 2.0 * v[0] - vs[0];
  vw[1] = 2.0 * v[1] - vs[1];
}
static inline void wall_velocity_freeslip(const struct sph_wall *w, const double v[2],
                                          const double vs[2], double vw[2]) {
  double dn = (v[0] - vs[0]) * w->normal[0] + (v[1] - vs[1]) * w->normal[1];
  vw[0] = vs[0] + 2.0 * dn * w->normal[0];
  vw[1] = vs[1] + 2.0 * dn * w->normal[1];
}

#endif
