/* Wall motion: a prescribed velocity and angular velocity (about a pivot)
 * reached by a linear ramp, analytic in push time, so wall positions never
 * drift and agree on every rank; after its stop time (stop_time or
 * stop_travel) a wall rests where the motion put it then. */
#include <math.h>

#include "sandsph/walls/walls.h"

/* A prescribed rate V reached by a linear ramp over T: what it has moved,
 * its rate and its acceleration at push time t. */
static void ramp(double V, double T, double t, double *d, double *v, double *acc) {
  if (t <= 0.0) {
    *d = *v = *acc = 0.0;
  } else if (T > 0.0 && t < T) {
    *d = 0.5 * V * t * t / T;
    *v = V * t / T;
    *acc = V / T;
  } else {
    *d = V * (t - 0.5 * T);
    *v = V;
    *acc = 0.0;
  }
}

/* The ramp, held at rest from the stop time on (a wall that never stops
 * has t_stop = INFINITY: the ramp alone, its bits unchanged). */
static void ramp_stopped(double V, double T, double t_stop, double t, double *d, double *v,
                         double *acc) {
  if (t < t_stop) {
    ramp(V, T, t, d, v, acc);
    return;
  }
  ramp(V, T, t_stop, d, v, acc);
  *v = *acc = 0.0;
}

/* Displacement and velocity of a wall at push time t. */
void walls_motion(const struct sph_wall *w, double t, double d[2], double v[2], double acc[2]) {
  for (int k = 0; k < 2; k++)
    ramp_stopped(w->velocity[k], w->ramp_time, w->t_stop, t, &d[k], &v[k], &acc[k]);
}

void walls_pose(const struct sph_wall *w, double t, struct sph_wall_pose *o) {
  double acc[2];
  walls_motion(w, t, o->d, o->v, acc);
  o->rotates = w->omega != 0.0;
  o->pivot[0] = w->pivot[0];
  o->pivot[1] = w->pivot[1];
  ramp_stopped(w->omega, w->ramp_time, w->t_stop, t, &o->theta, &o->omega, &o->alpha);
  o->c = cos(o->theta);
  o->sn = sin(o->theta);
}

void walls_update(struct sph_wall_set ws, double t, double *shortening) {
  double d[2], v[2], acc[2];
  double sh = 0.0;
  for (int w = 0; w < ws.n; w++) {
    struct sph_wall *rw = &ws.w[w];
    walls_motion(rw, t, d, v, acc);
    rw->disp[0] = d[0];
    rw->disp[1] = d[1];
    rw->vnow[0] = v[0];
    rw->vnow[1] = v[1];
    if (rw->mobile) {
      double m = sqrt(d[0] * d[0] + d[1] * d[1]);
      if (m > sh) sh = m;
    }
  }
  if (shortening) *shortening = sh;
}

void walls_motion_all(struct sph_wall_set ws, double t, struct sph_wall_pose pose[]) {
  for (int w = 0; w < ws.n; w++) walls_pose(&ws.w[w], t, &pose[w]);
}

void walls_move(struct sph_wall_set ws, struct sph_particles *p, double t, size_t b, size_t e) {
  struct sph_wall_pose pose[SPH_MAX_WALLS];
  walls_motion_all(ws, t, pose);
  for (size_t i = b; i < e; i++)
    if (p->kind[i] == sph_kind_wall) walls_move_one(p, i, pose);
}
