/* The table of wall shapes (walls/shapes.h): one line per shape. The order
 * gives the ids ([wall.NAME] shape values): box and polygon first, as the
 * region shapes (enum sph_shape). */
#include <stddef.h>

#include "sandsph/core/error.h"
#include "sandsph/walls/shapes.h"

#define WALL_SHAPES(X) X(box) X(polygon) X(segment) X(circle)

#define DECLARE(name) extern const struct wall_shape wall_shape_##name;
WALL_SHAPES(DECLARE)
#undef DECLARE

static const struct wall_shape *const shapes[] = {
#define ENTRY(name) &wall_shape_##name,
    WALL_SHAPES(ENTRY)
#undef ENTRY
};
enum { nshapes = sizeof shapes / sizeof shapes[0] };

void walls_register_shapes(void) {
  for (int i = 0; i < nshapes; i++)
    if (config_register_plugin(&shapes[i]->config) != i)
      sph_error("wall shape %s registered out of order", shapes[i]->config.name);
}

const struct wall_shape *wall_shape_of(int id) {
  return id >= 0 && id < nshapes ? shapes[id] : NULL;
}
