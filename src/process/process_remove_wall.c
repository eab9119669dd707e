/* remove_wall: takes every particle of a [wall.NAME] out of the run, once
 * (a gate lifted out of the sand, a release experiment). From then on the
 * wall acts on nothing: no particles, no face (a box wall's face no longer
 * puts soil back, time/), its force row is 0. */
#include <stddef.h>
#include <string.h>

#include "sandsph/process/process.h"

#define PRC(f) offsetof(struct sph_process_config, f)

static int wall_index(const struct sph_config *c, const char *name) {
  for (int w = 0; w < c->nwalls; w++)
    if (!strcmp(c->walls[w].name, name)) return w;
  return -1;
}

static void remove_wall_resume(struct sph_sim *s, const struct sph_process_config *pc) {
  s->walls[wall_index(&s->cfg, pc->wall)].is_box = 0; /* the face went with the particles */
}

static void remove_wall_act(struct sph_sim *s, const struct sph_process_config *pc,
                            struct process_change *ch) {
  const struct sph_particles *p = &s->p;
  const int w = wall_index(&s->cfg, pc->wall);
  for (size_t i = 0; i < p->n; i++)
    ch->remove[i] = p->owned[i] && p->kind[i] == sph_kind_wall && p->wall[i] == w;
  remove_wall_resume(s, pc);
}

static void remove_wall_check(struct config_check *ck, const void *instance) {
  const struct sph_process_config *pc = instance;
  const struct sph_config *c = config_check_config(ck);
  if (config_check_key_given(ck, "wall") && wall_index(c, pc->wall) < 0)
    config_check_error(ck, "wall", "no [wall.%s] section", pc->wall);
  if (config_check_key_given(ck, "interval") && pc->interval > 0)
    config_check_error(ck, "interval", "a wall is removed once, at start: leave interval 0");
  /* the surface keys, when not at their default (the resolved config
   * lists every key) */
  const char *key = pc->surface != sph_surface_flat ? "surface"
                    : pc->level != 0.0              ? "level"
                    : pc->slope != 0.0              ? "slope"
                    : pc->point_x != 0.0            ? "point_x"
                    : pc->margin != 0.0             ? "margin"
                                                    : NULL;
  if (key) config_check_error(ck, key, "not used by kind = remove_wall");
}

static const struct config_key remove_wall_keys[] = {
    {.name = "wall", .type = config_type_string, .size = SPH_NAME_MAX, .unit = "", .def = NULL,
     .offset = PRC(wall), .doc = "remove_wall: the [wall.NAME] whose particles are removed"},
};

const struct sph_process_kind process_kind_remove_wall = {
    .config = {.section = "process", .selector = "kind", .name = "remove_wall",
               .keys = remove_wall_keys, .nkeys = 1, .check = remove_wall_check},
    .act = remove_wall_act, .resume = remove_wall_resume};
