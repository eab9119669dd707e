/* Wall shapes: which particles a [wall.NAME] section makes and what the
 * rest of the code needs of its geometry. A shape is one file,
 * src/walls/shape_<name>.c, defining `const struct wall_shape
 * wall_shape_<name>`, one line in the table of src/walls/shapes.c, its
 * extern below, and in the config its enum value and fields (config.h),
 * its name and geometry keys (schema.c) and its checks (validate.c); the
 * list: docs/architecture.md, "Where a variant plugs in". */
#ifndef SANDSPH_WALLS_SHAPES_H
#define SANDSPH_WALLS_SHAPES_H

#include "sandsph/state/sim.h"

struct wall_shape {
  int id; /* enum sph_shape */
  /* Lattice shapes: 2 if the lattice point (x, y) is inside the wall, 1
   * if it lies on the wall's boundary (within a millionth of the spacing
   * dx: a lattice point computed as (i + 1/2) dx rounds to either side of
   * a face it lies on), 0 if outside. The wall takes the point before any
   * soil region; only an inside point in a soil region is an overlap. */
  int (*on_lattice)(const struct sph_wall_config *w, double dx, double x, double y);
  /* Placed shapes: the wall's particle positions (x0 y0 x1 y1 ...) into xy
   * (NULL: count only); returns their number. NULL: none. */
  int (*place)(const struct sph_wall_config *w, double dx, double *xy);
  /* Placed shapes: 1 if soil at (x, y) must make room for the wall. */
  int (*occupies)(const struct sph_wall_config *w, double dx, double x, double y);
  /* The runtime data of the geometry: the unit normal into the soil (free
   * slip) and, for a box at least 3 layers thick, the impenetrable box. */
  void (*setup)(const struct sph_config *c, const struct sph_wall_config *w, struct sph_wall *rw);
};

/* The shape of an enum sph_shape (NULL if it is not a wall shape). */
const struct wall_shape *wall_shape_of(int id);

extern const struct wall_shape wall_shape_box, wall_shape_segment, wall_shape_polygon,
    wall_shape_circle;

#endif
