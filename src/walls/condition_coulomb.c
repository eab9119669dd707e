/* Coulomb friction: the wall sticks (no slip) while the shear traction it
 * transmits, tau = t . sigma . n, stays at most tau_c = c_b + tan(phi_b) N,
 * N = -n . sigma . n the compressive normal traction; beyond it the wall
 * slides (free slip) and transmits tau_c. Once the soil slides faster
 * than v_slip along the wall it keeps sliding (kinetic friction tau_c
 * against the slip) whatever its stress: a wall that stuck again on every
 * dip of the traction would stop the soil's first row with the no-slip
 * ghost and move the slip into the soil (tests/physics/check_coulomb_base.py
 * shows it: at phi_b = 25.3 deg the layer then fails inside at 26.9 deg).
 * v_slip is at least twice the speed one step of tau_c gives the soil's
 * first row (tau_c dt / (rho dx)), so the kinetic friction cannot flip the
 * slip from +v_slip to -v_slip in one step and chatter; and in the
 * geostatic stage the wall sticks (the soil is poured at rest on it, and
 * the damped settling is no sliding).
 *
 * What the wall transmits is the mean of the soil's stress and the wall
 * particle's: the momentum sum (sigma_i / rho_i^2 + sigma_j / rho_j^2)
 * grad W over soil i and wall j carries the mean of the two across the
 * wall (the sum of grad W over a half space is half the interface). So the
 * test is on the mean of the soil's Shepard stress and the extrapolated
 * one (the interface's N, between the soil's and the deeper ghost's), and
 * a sliding wall particle shows the shear 2 tau_c - tau_soil. At the onset
 * both rules give tau_c: the switch is continuous.
 * Test: tests/physics/check_coulomb_base.py. */
#include <math.h>

#include "sandsph/walls/conditions.h"

static void coulomb_apply(const struct sph_wall *w, const struct wall_condition_in *in,
                          double sig[4], double vw[2]) {
  if (!in->push) {
    wall_velocity_noslip(in->v, in->vs, vw);
    return;
  }
  const double nx = w->normal[0], ny = w->normal[1], tx = -ny, ty = nx;
  const double *soil = in->soil;
  const double mxx = 0.5 * (soil[0] + sig[0]), myy = 0.5 * (soil[1] + sig[1]);
  const double mxy = 0.5 * (soil[3] + sig[3]);
  const double tn0 = mxx * nx + mxy * ny, tn1 = mxy * nx + myy * ny; /* mean sigma . n */
  const double sn = tn0 * nx + tn1 * ny, tau = tn0 * tx + tn1 * ty;
  double tau_c = w->friction_cohesion - w->friction_mu * sn;
  if (tau_c < 0.0) tau_c = 0.0; /* in tension the wall holds nothing */
  const double slip = (in->vs[0] - in->v[0]) * tx + (in->vs[1] - in->v[1]) * ty;
  const double vslip = fmax(w->friction_vslip, 2.0 * tau_c * in->dt / (in->rho * in->spacing));
  double target;
  if (fabs(slip) > vslip) target = copysign(tau_c, slip); /* kinetic */
  else if (fabs(tau) > tau_c) target = copysign(tau_c, tau); /* onset */
  else {
    wall_velocity_noslip(in->v, in->vs, vw);
    return;
  }
  /* sigma += d (n t + t n) changes t . sigma . n by d and leaves n . sigma . n;
   * the mean moves by d / 2, so this d puts its shear at target */
  const double d = 2.0 * (target - tau);
  sig[0] += 2.0 * d * nx * tx;
  sig[1] += 2.0 * d * ny * ty;
  sig[3] += d * (nx * ty + tx * ny);
  wall_velocity_freeslip(w, in->v, in->vs, vw);
}

const struct wall_condition wall_condition_coulomb = {.id = sph_slip_coulomb,
                                                      .apply = coulomb_apply};
