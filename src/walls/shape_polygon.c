/* Polygon walls: a rigid body filled with particles (an indenter). `layers`
 * rows follow each edge on the inside at the spacing along the edge, so a
 * face is as smooth as a segment wall's; the lattice fills the rest, so
 * sand that squeezes past a corner meets particles, not a hollow. A row
 * point outside the polygon or nearer than 0.45 spacings to another edge
 * (an acute corner), or one within 0.6 spacings of a point already placed
 * (where two edges' rows meet), is dropped. The soil inside, or within
 * half a spacing of the outline, makes room. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "sandsph/core/error.h"
#include "sandsph/core/polygon.h"
#include "sandsph/walls/shapes.h"

/* geom: x0 y0 x1 y1 ..., ngeom vertices */
#define VERT(w) ((w)->geom)

static int near_any(const double *xy, int n, double x, double y, double r) {
  for (int q = 0; q < n; q++) {
    const double ex = xy[2 * q] - x, ey = xy[2 * q + 1] - y;
    if (ex * ex + ey * ey < r * r) return 1;
  }
  return 0;
}

/* Every particle of the wall into buf (room for cap), rows first. */
static int polygon_points(const struct sph_wall_config *w, double dx, double *buf, int cap) {
  const int nv = w->ngeom;
  const double *v = VERT(w);
  const double sgn = polygon_area2(v, nv) > 0 ? 1.0 : -1.0; /* the inside is on the left if > 0 */
  int n = 0;
  for (int e = 0; e < nv; e++) {
    const double ax = v[2 * e], ay = v[2 * e + 1];
    const double bx = v[2 * ((e + 1) % nv)], by = v[2 * ((e + 1) % nv) + 1];
    const double len = hypot(bx - ax, by - ay);
    const double tx = (bx - ax) / len, ty = (by - ay) / len, nx = -sgn * ty, ny = sgn * tx;
    int ns = (int)lround(len / dx);
    if (ns < 1) ns = 1;
    const double ds = len / ns;
    for (int k = 0; k < w->layers; k++)
      for (int i = 0; i < ns; i++) {
        const double x = ax + (i + 0.5) * ds * tx + (k + 0.5) * dx * nx;
        const double y = ay + (i + 0.5) * ds * ty + (k + 0.5) * dx * ny;
        if (!polygon_contains(v, nv, x, y) || polygon_edge_distance(v, nv, x, y) < 0.45 * dx ||
            near_any(buf, n, x, y, 0.6 * dx))
          continue;
        if (n >= cap) sph_error("wall.%s: polygon point buffer full (%d)", w->name, cap);
        buf[2 * n] = x;
        buf[2 * n + 1] = y;
        n++;
      }
  }
  const int nrows = n;
  double lo[2], hi[2];
  polygon_bounds(v, nv, lo, hi);
  /* the lattice of points (i + 1/2) dx, behind the rows */
  for (long j = (long)floor(lo[1] / dx); (j + 0.5) * dx <= hi[1]; j++)
    for (long i = (long)floor(lo[0] / dx); (i + 0.5) * dx <= hi[0]; i++) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      if (!polygon_contains(v, nv, x, y)) continue;
      const double dist = polygon_edge_distance(v, nv, x, y);
      if (dist < w->layers * dx) continue;
      if (dist < (w->layers + 0.6) * dx && near_any(buf, nrows, x, y, 0.6 * dx)) continue;
      if (n >= cap) sph_error("wall.%s: polygon point buffer full (%d)", w->name, cap);
      buf[2 * n] = x;
      buf[2 * n + 1] = y;
      n++;
    }
  return n;
}

static int polygon_place(const struct sph_wall_config *w, double dx, double *xy) {
  const int nv = w->ngeom;
  const double *v = VERT(w);
  double lo[2], hi[2], perimeter = 0.0;
  polygon_bounds(v, nv, lo, hi);
  for (int q = 0; q < nv; q++)
    perimeter += hypot(v[2 * ((q + 1) % nv)] - v[2 * q], v[2 * ((q + 1) % nv) + 1] - v[2 * q + 1]);
  const double cells = ((hi[0] - lo[0]) / dx + 2) * ((hi[1] - lo[1]) / dx + 2);
  const int cap = (int)(cells + w->layers * (perimeter / dx + 2 * nv)) + 16;
  double *buf = sph_malloc(2 * (size_t)cap * sizeof(double));
  const int n = polygon_points(w, dx, buf, cap);
  if (xy)
    for (int q = 0; q < 2 * n; q++) xy[q] = buf[q];
  free(buf);
  return n;
}

static int polygon_occupies(const struct sph_wall_config *w, double dx, double x, double y) {
  return polygon_contains(VERT(w), w->ngeom, x, y) ||
         polygon_edge_distance(VERT(w), w->ngeom, x, y) < 0.5 * dx;
}

/* No single normal: a polygon wall is no-slip (polygon_check). */
static void polygon_setup(const struct sph_config *c, const struct sph_wall_config *wc,
                          struct sph_wall *rw) {
  (void)c;
  (void)wc;
  rw->normal[0] = rw->normal[1] = 0.0;
}

static const struct config_key polygon_keys[] = {
    {.name = "vertices", .type = config_type_list, .count = 0, .min_count = 6,
     .max_count = 2 * SPH_MAX_VERTICES, .group = 2,
     .count_offset = offsetof(struct sph_wall_config, ngeom), .unit = "m",
     .offset = offsetof(struct sph_wall_config, geom),
     .doc = "shape = polygon: x0 y0 x1 y1 ...: 3 to 32 vertices, inside the domain, "
            "non-zero area, not crossing itself"},
};

static void polygon_check(struct config_check *ck, const void *instance) {
  const struct sph_wall_config *w = instance;
  if (config_check_key_given(ck, "vertices") && w->ngeom >= 3)
    config_check_polygon(ck, "vertices", VERT(w), w->ngeom);
  if (w->slip != sph_slip_noslip && config_check_key_fine(ck, "slip"))
    config_check_error(ck, "slip", "a polygon wall is no-slip only: free slip and Coulomb "
                       "friction need one wall normal (use box or segment walls for them)");
}

static void polygon_bounds_of(const void *instance, double lo[2], double hi[2]) {
  const struct sph_wall_config *w = instance;
  polygon_bounds(VERT(w), w->ngeom, lo, hi);
}

const struct wall_shape wall_shape_polygon = {
    .config = {.section = "wall", .selector = "shape", .name = "polygon",
               .keys = polygon_keys, .nkeys = 1, .check = polygon_check,
               .bounds = polygon_bounds_of},
    .place = polygon_place, .occupies = polygon_occupies, .setup = polygon_setup};
