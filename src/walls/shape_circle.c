/* Circle walls: a rigid disc (an indenter or an obstacle), fixed or moving
 * with the wall's velocity like every wall.
 *
 * Particles: concentric rings at the spacing dx, ring k at radius
 * r_k = r - (k + 1/2) dx with n_k = round(2 pi r_k / dx) particles evenly
 * spaced (every other ring turned by half a step), from the rim down to
 * the last ring with r_k >= dx/2, and one particle at the centre when that
 * ring is at least 3/4 dx out. The rim is then as a box wall's face: the
 * outer ring half a spacing inside it, at the spacing along it (the gap
 * between neighbours dx / (r - dx/2) radians), so the Adami extrapolation
 * sees a wall of full depth below every rim point, and sand meets
 * particles, not a hollow, wherever it gets in. Every ring down to the
 * centre is a layer, so `layers` is not used.
 * Soil: any soil point inside the disc or within half a spacing of the rim
 * makes room (as for polygons), so the nearest soil is a full spacing from
 * the outer ring.
 * Normal: a circle has none of its own, so like a polygon it is no-slip
 * only (config/validate.c refuses slip = freeslip or coulomb), and not
 * impenetrable like a thick box (no projection): the boundary particles
 * and the wall repulsion keep the soil out.
 * Checks (config/validate.c): radius >= 2 spacings and >= h, so that no
 * wall particle reaches the soil across the disc (the kernel support is
 * 2 h, the soil on either side at least 2 r apart); the disc inside the
 * domain; the drive-out-of-domain check uses its box, centre +- radius. */
#include <math.h>

#include "sandsph/walls/shapes.h"

static int circle_place(const struct sph_wall_config *w, double dx, double *xy) {
  const double cx = w->centre[0], cy = w->centre[1], r = w->radius;
  int n = 0, k = 0;
  double rk = r - 0.5 * dx;
  for (; rk >= (0.5 - 1e-6) * dx; k++, rk = r - (k + 0.5) * dx) {
    int nk = (int)lround(2.0 * M_PI * rk / dx);
    if (nk < 1) nk = 1;
    const double step = 2.0 * M_PI / nk, phase = 0.5 * (k % 2);
    for (int i = 0; i < nk; i++, n++)
      if (xy) {
        xy[2 * n] = cx + rk * cos((i + phase) * step);
        xy[2 * n + 1] = cy + rk * sin((i + phase) * step);
      }
  }
  if (k > 0 && r - (k - 0.5) * dx >= (0.75 - 1e-6) * dx) { /* the innermost ring's radius */
    if (xy) {
      xy[2 * n] = cx;
      xy[2 * n + 1] = cy;
    }
    n++;
  }
  return n;
}

static int circle_occupies(const struct sph_wall_config *w, double dx, double x, double y) {
  return hypot(x - w->centre[0], y - w->centre[1]) < w->radius + 0.5 * dx;
}

/* No single normal: a circle wall is no-slip (config/validate.c). */
static void circle_setup(const struct sph_config *c, const struct sph_wall_config *wc,
                         struct sph_wall *rw) {
  (void)c;
  (void)wc;
  rw->normal[0] = rw->normal[1] = 0.0;
}

const struct wall_shape wall_shape_circle = {
    .id = sph_shape_circle, .place = circle_place, .occupies = circle_occupies,
    .setup = circle_setup};
