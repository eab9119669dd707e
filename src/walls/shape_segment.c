/* Segment walls: `layers` rows of particles on one side of p0 -> p1, at
 * the spacing along the segment; the soil in the slab they occupy is
 * removed. */
#include <math.h>

#include <stddef.h>

#include "sandsph/walls/shapes.h"

/* geom: x0 y0 x1 y1 */
#define SEG(w) ((w)->geom)

/* Unit tangent, the unit normal towards the particles, and the length. */
static double segment_frame(const struct sph_wall_config *w, double t[2], double n[2]) {
  const double *s = SEG(w);
  double tx = s[2] - s[0], ty = s[3] - s[1];
  double len = sqrt(tx * tx + ty * ty);
  tx /= len;
  ty /= len;
  double nx = -ty, ny = tx; /* left of p0 -> p1 */
  if (w->side == sph_wall_side_right) { nx = -nx; ny = -ny; }
  t[0] = tx; t[1] = ty; n[0] = nx; n[1] = ny;
  return len;
}

static int segment_place(const struct sph_wall_config *w, double dx, double *xy) {
  const double *s = SEG(w);
  double t[2], nv[2];
  const double len = segment_frame(w, t, nv);
  int ns = (int)lround(len / dx);
  if (ns < 1) ns = 1;
  double ds = len / ns;
  int n = 0;
  for (int k = 0; k < w->layers; k++)
    for (int i = 0; i < ns; i++) {
      double a = (i + 0.5) * ds, b = (k + 0.5) * dx;
      if (xy) {
        xy[2 * n] = s[0] + a * t[0] + b * nv[0];
        xy[2 * n + 1] = s[1] + a * t[1] + b * nv[1];
      }
      n++;
    }
  return n;
}

static int segment_occupies(const struct sph_wall_config *w, double dx, double x, double y) {
  const double *s = SEG(w);
  double t[2], nv[2];
  const double len = segment_frame(w, t, nv);
  double a = (x - s[0]) * t[0] + (y - s[1]) * t[1];
  double b = (x - s[0]) * nv[0] + (y - s[1]) * nv[1];
  return a > -0.5 * dx && a < len + 0.5 * dx && b > -0.5 * dx && b < (w->layers + 0.5) * dx;
}

/* The soil is on the side opposite the particles. */
static void segment_setup(const struct sph_config *c, const struct sph_wall_config *wc,
                          struct sph_wall *rw) {
  (void)c;
  double tx = SEG(wc)[2] - SEG(wc)[0], ty = SEG(wc)[3] - SEG(wc)[1];
  double len = sqrt(tx * tx + ty * ty);
  double nx = -ty / len, ny = tx / len; /* left side; soil is opposite */
  if (wc->side == sph_wall_side_right) { nx = -nx; ny = -ny; }
  rw->normal[0] = -nx;
  rw->normal[1] = -ny;
}

static const struct config_key segment_keys[] = {
    {.name = "segment", .type = config_type_list, .count = 4, .unit = "m",
     .offset = offsetof(struct sph_wall_config, geom),
     .doc = "shape = segment: x0 y0 x1 y1, non-zero length, inside the domain"},
};

static void segment_check(struct config_check *ck, const void *instance) {
  const struct sph_wall_config *w = instance;
  if (!config_check_key_given(ck, "segment")) return;
  const double *g = SEG(w), *d = config_check_config(ck)->domain;
  if (hypot(g[2] - g[0], g[3] - g[1]) <= 0)
    config_check_error(ck, "segment", "must have non-zero length");
  else if (config_check_domain_ok(ck) &&
           !(config_check_inside(ck, g[0], g[1]) && config_check_inside(ck, g[2], g[3])))
    config_check_error(ck, "segment", "segment %g %g %g %g is not inside the domain %g %g %g %g",
                       g[0], g[1], g[2], g[3], d[0], d[1], d[2], d[3]);
}

static void segment_bounds(const void *instance, double lo[2], double hi[2]) {
  const double *g = SEG((const struct sph_wall_config *)instance);
  lo[0] = fmin(g[0], g[2]), hi[0] = fmax(g[0], g[2]);
  lo[1] = fmin(g[1], g[3]), hi[1] = fmax(g[1], g[3]);
}

/* Its faces are along the segment: only the motion across it counts. */
static double segment_normal_speed(const void *instance, const double v[2]) {
  double t[2], n[2];
  segment_frame(instance, t, n);
  return fabs(v[0] * n[0] + v[1] * n[1]);
}

const struct wall_shape wall_shape_segment = {
    .config = {.section = "wall", .selector = "shape", .name = "segment",
               .keys = segment_keys, .nkeys = 1, .check = segment_check,
               .bounds = segment_bounds, .normal_speed = segment_normal_speed},
    .place = segment_place, .occupies = segment_occupies, .setup = segment_setup};
