/* Box walls: the lattice points inside xmin xmax ymin ymax. A box at least
 * three layers thick is impenetrable (soil that crosses its soil-facing
 * side is put back, time/symplectic_euler.c). */
#include <math.h>
#include <stddef.h>

#include "sandsph/walls/shapes.h"

/* geom: xmin xmax ymin ymax */
#define BOX(w) ((w)->geom)

static int box_on_lattice(const struct sph_wall_config *w, double dx, double x, double y) {
  const double e = 1e-6 * dx;
  if (x > BOX(w)[0] + e && x < BOX(w)[1] - e && y > BOX(w)[2] + e && y < BOX(w)[3] - e) return 2;
  return x >= BOX(w)[0] - e && x <= BOX(w)[1] + e && y >= BOX(w)[2] - e && y <= BOX(w)[3] + e;
}

/* The normal points from the box towards the middle of the domain, across
 * the box's long side. */
static void box_setup(const struct sph_config *c, const struct sph_wall_config *wc,
                      struct sph_wall *rw) {
  const double cx = 0.5 * (c->domain[0] + c->domain[1]), cy = 0.5 * (c->domain[2] + c->domain[3]);
  const double dx = c->spacing;
  rw->is_box = BOX(wc)[1] - BOX(wc)[0] > 2.9 * dx && BOX(wc)[3] - BOX(wc)[2] > 2.9 * dx;
  for (int q = 0; q < 4; q++) rw->box[q] = BOX(wc)[q];
  double bw = BOX(wc)[1] - BOX(wc)[0], bh = BOX(wc)[3] - BOX(wc)[2];
  if (bw >= bh) rw->normal[1] = cy > 0.5 * (BOX(wc)[2] + BOX(wc)[3]) ? 1.0 : -1.0;
  else rw->normal[0] = cx > 0.5 * (BOX(wc)[0] + BOX(wc)[1]) ? 1.0 : -1.0;
}

static const struct config_key box_keys[] = {
    {.name = "box", .type = config_type_list, .count = 4, .unit = "m",
     .offset = offsetof(struct sph_wall_config, geom),
     .doc = "shape = box: xmin xmax ymin ymax, inside the domain"},
};

static void box_check(struct config_check *ck, const void *instance) {
  const struct sph_wall_config *w = instance;
  if (config_check_key_given(ck, "box")) config_check_box(ck, "box", BOX(w));
}

static void box_bounds(const void *instance, double lo[2], double hi[2]) {
  const struct sph_wall_config *w = instance;
  lo[0] = BOX(w)[0], hi[0] = BOX(w)[1], lo[1] = BOX(w)[2], hi[1] = BOX(w)[3];
}

/* A plate (its long side at least 4 times its short one: a gate, a base,
 * a sheet) has its faces across the long side only: its ends are a few
 * particles wide. A block meets the soil with both pairs of faces. */
static double box_normal_speed(const void *instance, const double v[2]) {
  const struct sph_wall_config *w = instance;
  const double bw = BOX(w)[1] - BOX(w)[0], bh = BOX(w)[3] - BOX(w)[2];
  if (bw >= 4.0 * bh) return fabs(v[1]);
  if (bh >= 4.0 * bw) return fabs(v[0]);
  return fmax(fabs(v[0]), fabs(v[1]));
}

const struct wall_shape wall_shape_box = {
    .config = {.section = "wall", .selector = "shape", .name = "box", .keys = box_keys,
               .nkeys = 1, .check = box_check, .bounds = box_bounds,
               .normal_speed = box_normal_speed},
    .on_lattice = box_on_lattice, .setup = box_setup};
