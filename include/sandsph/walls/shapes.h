/* Wall shapes: which particles a [wall.NAME] section makes and what the
 * rest of the code needs of its geometry. A shape is a plug-in: one file,
 * src/walls/shape_<name>.c, defining `const struct wall_shape
 * wall_shape_<name>` with its config part (its name, its keys into the
 * wall's geom block, its checks and its extent: struct config_plugin) and
 * its geometry below, and one line in the table of src/walls/shapes.c
 * (and the file in src/meson.build). Nothing else names it: the schema,
 * the checks and docs/config.md take it from the registration. */
#ifndef SANDSPH_WALLS_SHAPES_H
#define SANDSPH_WALLS_SHAPES_H

#include "sandsph/state/sim.h"

struct wall_shape {
  struct config_plugin config; /* name, keys, checks, extent (config/config.h) */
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

/* Registers every shape with the config schema (before any config is
 * loaded; again is a no-op). Their ids are their places in the table. */
void walls_register_shapes(void);
/* The shape of a [wall.NAME] shape value (NULL if none). */
const struct wall_shape *wall_shape_of(int id);


#endif
