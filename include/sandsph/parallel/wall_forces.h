/* The force and torque of the soil on every wall, at series cadence. */
#ifndef SANDSPH_PARALLEL_WALL_FORCES_H
#define SANDSPH_PARALLEL_WALL_FORCES_H

struct sph_sim;
struct sph_diagnostics;

/* d->wall_force[w] = {Fx, Fy, M} (N/m, N m/m: plane strain, per metre of
 * width) of the soil on wall w in the present state: the wall terms of the
 * momentum equation (the pair term of a soil particle and a wall particle
 * with the wall's extrapolated stress, the artificial viscosity, the
 * artificial stress and the wall repulsion, as sph/rates.c sums them),
 * reversed; M about the wall's pivot moved with it, counter-clockwise > 0.
 * Collective. The wall values it extrapolates for this are put back, so
 * the run's bits do not change. The same bits on any ranks x threads. */
void wall_forces_compute(struct sph_sim *s, struct sph_diagnostics *d);

#endif
