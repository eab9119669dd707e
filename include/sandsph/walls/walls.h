/* Walls: runtime data from the config, analytic motion, and the Adami
 * extrapolation of soil stress, density and velocity onto wall particles. */
#ifndef SANDSPH_WALLS_WALLS_H
#define SANDSPH_WALLS_WALLS_H

#include <stddef.h>

#include "sandsph/state/sim.h"

/* Fills s->walls from s->cfg (velocities, slip, normals, boxes). */
void walls_init(struct sph_sim *s);
/* Displacement, velocity and acceleration of a wall at push time t. */
void walls_motion(const struct sph_wall *w, double t, double d[2], double v[2], double acc[2]);
/* Moves the owned wall particles to push time t (stage push only) and
 * returns the largest displacement of a mobile wall (the shortening):
 * walls_update then walls_move on the owned range. */
void walls_set_motion(struct sph_sim *s, double t, double *shortening);
/* The walls' displacement and velocity at push time t (s->walls) and the
 * shortening; moves no particle. */
void walls_update(struct sph_sim *s, double t, double *shortening);
/* Moves the wall particles of [begin, end) to push time t (reads no
 * s->walls state but the constants: safe inside a task). */
void walls_move(struct sph_sim *s, double t, size_t begin, size_t end);
/* A wall's rigid motion at one push time: the translation d, v and, for a
 * rotating wall, the turn theta (cos c, sin sn) and rate omega about the
 * pivot (which moves with d). */
struct sph_wall_pose {
  double d[2], v[2];
  double c, sn, omega, theta, alpha; /* alpha: angular acceleration (the ramp) */
  double pivot[2];                   /* at rest */
  int rotates;
};
/* The pose of wall w at push time t (t <= 0: at rest). */
void walls_pose(const struct sph_wall *w, double t, struct sph_wall_pose *pose);
/* The pieces of walls_move, for a loop that does more per particle: the
 * pose of every wall at push time t, and the move of wall particle i. */
void walls_motion_all(const struct sph_sim *s, double t, struct sph_wall_pose pose[]);
/* Where the pose puts the rest position x0 (and its velocity): x = pivot
 * + d + R(theta) (x0 - pivot), v + omega ez x R(theta) (x0 - pivot). */
static inline void walls_pose_apply(const struct sph_wall_pose *o, double x0, double y0,
                                    double x[2], double v[2]) {
  if (!o->rotates) { /* the translation alone, its bits unchanged */
    x[0] = x0 + o->d[0];
    x[1] = y0 + o->d[1];
    v[0] = o->v[0];
    v[1] = o->v[1];
    return;
  }
  const double rx0 = x0 - o->pivot[0], ry0 = y0 - o->pivot[1];
  const double rx = o->c * rx0 - o->sn * ry0, ry = o->sn * rx0 + o->c * ry0;
  x[0] = o->pivot[0] + o->d[0] + rx;
  x[1] = o->pivot[1] + o->d[1] + ry;
  v[0] = o->v[0] - o->omega * ry;
  v[1] = o->v[1] + o->omega * rx;
}
static inline void walls_move_one(struct sph_particles *p, size_t i,
                                  const struct sph_wall_pose pose[]) {
  double x[2], v[2];
  walls_pose_apply(&pose[p->wall[i]], p->x0[0][i], p->x0[1][i], x, v);
  p->x[0][i] = x[0];
  p->x[1][i] = x[1];
  p->v[0][i] = v[0];
  p->v[1][i] = v[1];
}
/* Adami extrapolation for the wall particles of [begin, end). */
void walls_extrapolate(struct sph_sim *s, size_t begin, size_t end);

#endif
