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
 * only (circle_check refuses slip = freeslip or coulomb), and not
 * impenetrable like a thick box (no projection): the boundary particles
 * and the wall repulsion keep the soil out.
 * Checks (circle_check): radius >= 2 spacings and >= h, so that no
 * wall particle reaches the soil across the disc (the kernel support is
 * 2 h, the soil on either side at least 2 r apart); the disc inside the
 * domain; the drive-out-of-domain check uses its box, centre +- radius. */
#include <math.h>

#include <stddef.h>

#include "sandsph/walls/shapes.h"

/* geom: centre x, centre y, radius */
#define CX(w) ((w)->geom[0])
#define CY(w) ((w)->geom[1])
#define RADIUS(w) ((w)->geom[2])

static int circle_place(const struct sph_wall_config *w, double dx, double *xy) {
  const double cx = CX(w), cy = CY(w), r = RADIUS(w);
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
  return hypot(x - CX(w), y - CY(w)) < RADIUS(w) + 0.5 * dx;
}

/* No single normal: a circle wall is no-slip (circle_check). */
static void circle_setup(const struct sph_config *c, const struct sph_wall_config *wc,
                         struct sph_wall *rw) {
  (void)c;
  (void)wc;
  rw->normal[0] = rw->normal[1] = 0.0;
}

static const struct config_key circle_keys[] = {
    {.name = "centre", .type = config_type_list, .count = 2, .unit = "m",
     .offset = offsetof(struct sph_wall_config, geom),
     .doc = "shape = circle: x y of the disc's centre; the disc must lie inside the domain"},
    {.name = "radius", .type = config_type_double, .unit = "m",
     .bounds = config_has_min | config_min_open, .min = 0,
     .offset = offsetof(struct sph_wall_config, geom) + 2 * sizeof(double),
     .doc = "shape = circle: of the disc: at least 2 spacings and the smoothing length h"},
};

static void circle_check(struct config_check *ck, const void *instance) {
  const struct sph_wall_config *w = instance;
  const struct sph_config *c = config_check_config(ck);
  if (w->slip != sph_slip_noslip && config_check_key_fine(ck, "slip"))
    config_check_error(ck, "slip", "a circle wall is no-slip only: free slip and Coulomb "
                       "friction need one wall normal (use box or segment walls for them)");
  if (!config_check_key_given(ck, "radius")) return;
  /* the rim's particles must not reach the soil across the disc (2 r >=
   * the support 2 h) */
  const double rmin = fmax(2.0 * c->spacing, c->h_over_spacing * c->spacing);
  const double *d = c->domain, r = RADIUS(w);
  if (config_check_global_key_fine(ck, "particles", "spacing") &&
      config_check_global_key_fine(ck, "kernel", "h_over_spacing") && !(r >= rmin * (1 - 1e-9)))
    config_check_error(ck, "radius", "must be at least %g m (2 spacings and the smoothing "
                       "length h = %g m: the rim's particles must not reach the soil across "
                       "the disc), got %g", rmin, c->h_over_spacing * c->spacing, r);
  else if (config_check_domain_ok(ck) && config_check_key_given(ck, "centre") &&
           !(config_check_inside(ck, CX(w) - r, CY(w) - r) &&
             config_check_inside(ck, CX(w) + r, CY(w) + r)))
    config_check_error(ck, "centre", "the disc of centre (%g, %g) and radius %g is not inside "
                       "the domain %g %g %g %g", CX(w), CY(w), r, d[0], d[1], d[2], d[3]);
}

static void circle_bounds(const void *instance, double lo[2], double hi[2]) {
  const struct sph_wall_config *w = instance;
  lo[0] = CX(w) - RADIUS(w), hi[0] = CX(w) + RADIUS(w);
  lo[1] = CY(w) - RADIUS(w), hi[1] = CY(w) + RADIUS(w);
}

const struct wall_shape wall_shape_circle = {
    .config = {.section = "wall", .selector = "shape", .name = "circle", .keys = circle_keys,
               .nkeys = 2, .check = circle_check, .bounds = circle_bounds},
    .place = circle_place, .occupies = circle_occupies, .setup = circle_setup};
