/* Box walls: the lattice points inside xmin xmax ymin ymax. A box at least
 * three layers thick is impenetrable (soil that crosses its soil-facing
 * side is put back, time/symplectic_euler.c). */
#include "sandsph/walls/shapes.h"

static int box_on_lattice(const struct sph_wall_config *w, double dx, double x, double y) {
  const double e = 1e-6 * dx;
  if (x > w->box[0] + e && x < w->box[1] - e && y > w->box[2] + e && y < w->box[3] - e) return 2;
  return x >= w->box[0] - e && x <= w->box[1] + e && y >= w->box[2] - e && y <= w->box[3] + e;
}

/* The normal points from the box towards the middle of the domain, across
 * the box's long side. */
static void box_setup(const struct sph_config *c, const struct sph_wall_config *wc,
                      struct sph_wall *rw) {
  const double cx = 0.5 * (c->domain[0] + c->domain[1]), cy = 0.5 * (c->domain[2] + c->domain[3]);
  const double dx = c->spacing;
  rw->is_box = wc->box[1] - wc->box[0] > 2.9 * dx && wc->box[3] - wc->box[2] > 2.9 * dx;
  for (int q = 0; q < 4; q++) rw->box[q] = wc->box[q];
  double bw = wc->box[1] - wc->box[0], bh = wc->box[3] - wc->box[2];
  if (bw >= bh) rw->normal[1] = cy > 0.5 * (wc->box[2] + wc->box[3]) ? 1.0 : -1.0;
  else rw->normal[0] = cx > 0.5 * (wc->box[0] + wc->box[1]) ? 1.0 : -1.0;
}

const struct wall_shape wall_shape_box = {
    .id = sph_shape_box, .on_lattice = box_on_lattice, .setup = box_setup};
