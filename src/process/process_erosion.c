/* Erosion: removes the soil particles whose centre lies above the
 * process's surface: a flat level, or a slope through (point_x, level) --
 * the "critical-slope" erosion of analogue studies, where everything above
 * a line of a given dip from a reference point is scraped off (e.g.
 * Konstantinovskaia & Malavieille 2005). Wall particles stay. */
#include <stddef.h>

#include "sandsph/process/process.h"

static void erosion_act(struct sph_sim *s, const struct sph_process_config *pc,
                        struct process_change *ch) {
  const struct sph_particles *p = &s->p;
  for (size_t i = 0; i < p->n; i++)
    ch->remove[i] = p->owned[i] && p->kind[i] == sph_kind_soil &&
                    p->x[1][i] > process_level(pc, p->x[0][i], 0.0);
}

static void erosion_check(struct config_check *ck, const void *instance) {
  const struct sph_process_config *pc = instance;
  if (pc->surface == sph_surface_fill_lows && config_check_key_fine(ck, "surface"))
    config_check_error(ck, "surface", "fill_lows is for sedimentation; erosion cuts at a flat "
                       "level or a slope");
  /* keys of another surface: refused when not at their default (the
   * resolved config lists every key) */
  if (pc->margin != 0.0)
    config_check_error(ck, "margin", "only used by sedimentation with surface = fill_lows");
  if (pc->surface != sph_surface_slope && (pc->slope != 0.0 || pc->point_x != 0.0))
    config_check_error(ck, pc->slope != 0.0 ? "slope" : "point_x",
                       "only used with surface = slope");
}

const struct sph_process_kind process_kind_erosion = {
    .config = {.section = "process", .selector = "kind", .name = "erosion", .keys = NULL,
               .nkeys = 0, .check = erosion_check},
    .act = erosion_act};
