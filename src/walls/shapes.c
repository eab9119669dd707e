/* The table of wall shapes (walls/shapes.h). */
#include <stddef.h>

#include "sandsph/walls/shapes.h"

static const struct wall_shape *const shapes[] = {&wall_shape_box, &wall_shape_segment,
                                                   &wall_shape_polygon, &wall_shape_circle};

const struct wall_shape *wall_shape_of(int id) {
  for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; i++)
    if (shapes[i]->id == id) return shapes[i];
  return NULL;
}
