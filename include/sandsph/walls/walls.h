/* Walls: runtime data from the config, analytic motion, and the Adami
 * extrapolation of soil stress, density and velocity onto wall particles.
 * The functions take the walls (struct sph_wall_set, state/sim.h) and what
 * else they read, not the whole run; walls_extrapolate_input builds the
 * extrapolation's from a struct sph_sim for the callers that hold one. A
 * push time t here is the walls' (sim_wall_time: 0 before the push). */
#ifndef SANDSPH_WALLS_WALLS_H
#define SANDSPH_WALLS_WALLS_H

#include <stddef.h>

#include "sandsph/state/sim.h"

/* Fills walls from the config (velocities, slip, normals, boxes);
 * returns their number. */
int walls_init(const struct sph_config *c, struct sph_wall walls[SPH_MAX_WALLS]);
/* Displacement, velocity and acceleration of a wall at push time t. */
void walls_motion(const struct sph_wall *w, double t, double d[2], double v[2], double acc[2]);
/* The walls' displacement and velocity at push time t (their disp and
 * vnow) and the shortening (the largest displacement of a mobile wall;
 * NULL: not wanted); moves no particle. */
void walls_update(struct sph_wall_set ws, double t, double *shortening);
/* Moves the wall particles of [begin, end) of p to push time t (reads no
 * wall state but the constants: safe inside a task). */
void walls_move(struct sph_wall_set ws, struct sph_particles *p, double t, size_t begin,
                size_t end);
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
void walls_motion_all(struct sph_wall_set ws, double t, struct sph_wall_pose pose[]);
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
/* What the Adami extrapolation reads: the particles (it writes the wall
 * particles' sig, rho and vw), their cells and neighbour list, the kernel,
 * the walls and the step's constants. */
struct walls_extrapolate_in {
  struct sph_particles *p;
  const struct sph_grid *grid;
  const struct sph_nlist *nlist; /* NULL: the cell walk */
  const struct sph_kernel *kern;
  struct sph_wall_set walls;
  double t;                      /* the walls' push time (0 before the push) */
  int push;                      /* the push stage (the conditions' in.push) */
  double g[2];                   /* gravity */
  double dt, spacing;
  double wall_rho;               /* the density of a wall with no soil near */
  int isotropic;                 /* [sph] wall_stress = isotropic */
};
/* Adami extrapolation for the wall particles of [begin, end). */
void walls_extrapolate(const struct walls_extrapolate_in *in, size_t begin, size_t end);
/* The extrapolation's input from the run's state, at its time and step. */
static inline struct walls_extrapolate_in walls_extrapolate_input(struct sph_sim *s) {
  return (struct walls_extrapolate_in){
      .p = &s->p, .grid = &s->grid, .nlist = s->nlist.valid ? &s->nlist : NULL,
      .kern = &s->kern, .walls = sim_walls(s), .t = sim_wall_time(s, s->time),
      .push = s->stage == sph_stage_push, .g = {s->g[0], s->g[1]}, .dt = s->dt,
      .spacing = s->spacing, .wall_rho = s->wall_rho,
      .isotropic = s->cfg.wall_stress == sph_wall_stress_isotropic};
}

#endif
