/* The table of wall conditions (walls/conditions.h). */
#include <stddef.h>

#include "sandsph/walls/conditions.h"

static const struct wall_condition *const conditions[] = {
    &wall_condition_noslip, &wall_condition_freeslip, &wall_condition_coulomb};

const struct wall_condition *wall_condition_of(int id) {
  for (size_t i = 0; i < sizeof conditions / sizeof conditions[0]; i++)
    if (conditions[i]->id == id) return conditions[i];
  return NULL;
}
