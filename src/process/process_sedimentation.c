/* Sedimentation: fills the surface up to the process's surface (flat,
 * slope, or fill_lows: the highest soil point - margin) with new soil of a
 * [material.NAME] and marker, on the scene's lattice (x_i, y_j) =
 * (xmin + (i + 1/2) dx, ymin + (j + 1/2) dx).
 *
 * In column i a lattice point is filled when soil lies within 0.9 dx of
 * x_i (never over empty floor), it is at least 0.75 dx above every soil and
 * wall particle within 0.9 dx (no overlap; no sediment under or in a wall)
 * and its cell's top, y_j + dx/2, is at or below the surface.
 *
 * The new particles are at rest in the geostatic state of the column they
 * form: sigma_yy = -rho |g_y| (T - y), T the top of the new column, and
 * sigma_xx = sigma_zz = K0 sigma_yy with the elastic K0 = nu / (1 - nu) of
 * their material (the uniaxial-strain state of a layer loaded by its own
 * weight, as [geostatic] k0 = elastic). The soil below is not given the new
 * overburden: the dynamics carry it down in a few transit times of the
 * P-wave (H / c_p, milliseconds in the quick scenes), far shorter than the
 * time between actions, and a stress added by hand would be right only for
 * a flat, elastic, infinite layer, not under a slope or at the yield
 * surface of a deforming wedge. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "sandsph/process/process.h"

#define PRC(f) offsetof(struct sph_process_config, f)

static void sedimentation_act(struct sph_sim *s, const struct sph_process_config *pc,
                              struct process_change *ch) {
  double *top, *wtop;
  const int nx = process_surface(s, &top, &wtop);
  const double *dom = s->cfg.domain, dx = s->spacing;
  const int ny = (int)floor((dom[3] - dom[2]) / dx + 1e-9);
  double ymax = -HUGE_VAL;
  for (int i = 0; i < nx; i++)
    if (top[i] > ymax) ymax = top[i];
  ymax += 0.5 * dx; /* the top of the highest particle's cell */
  const int m = config_find_material(&s->cfg, pc->material);
  struct constitutive_moduli el; /* nu through the model, as the k0 method takes it */
  s->mat[m].model->moduli(&s->mat[m].par, &el);
  const double nu = el.poisson, rho = s->mat[m].rho0, g = fabs(s->g[1]);
  ch->material = m;
  ch->marker = pc->marker;
  ch->k0 = nu / (1.0 - nu);
  for (int i = 0; i < nx; i++) {
    if (top[i] == -HUGE_VAL) continue;
    const double x = dom[0] + (i + 0.5) * dx, level = process_level(pc, x, ymax);
    const double floor_y = fmax(top[i], wtop[i]) + 0.75 * dx;
    int j0 = (int)ceil((floor_y - dom[2]) / dx - 0.5 - 1e-9), j1 = j0 - 1;
    if (j0 < 0) j0 = 0;
    for (int j = j0; j < ny && dom[2] + (j + 1.0) * dx <= level + 1e-9 * dx; j++) j1 = j;
    const double t = dom[2] + (j1 + 1.0) * dx; /* the new column's top */
    for (int j = j0; j <= j1; j++) {
      const double y = dom[2] + (j + 0.5) * dx;
      process_change_add(ch, x, y, -rho * g * (t - y));
    }
  }
  free(top);
  free(wtop);
}

static void sedimentation_check(struct config_check *ck, const void *instance) {
  const struct sph_process_config *pc = instance;
  const struct sph_config *c = config_check_config(ck);
  if (config_check_key_given(ck, "material") && config_find_material(c, pc->material) < 0)
    config_check_error(ck, "material", "no [material.%s] section", pc->material);
  /* keys of another surface: refused when set to anything but their
   * default (the resolved config, which lists every key, must load) */
  if (pc->surface != sph_surface_fill_lows && pc->margin != 0.0)
    config_check_error(ck, "margin", "only used with surface = fill_lows");
  if (pc->surface != sph_surface_slope && (pc->slope != 0.0 || pc->point_x != 0.0))
    config_check_error(ck, pc->slope != 0.0 ? "slope" : "point_x",
                       "only used with surface = slope");
}

static const struct config_key sedimentation_keys[] = {
    {.name = "material", .type = config_type_string, .size = SPH_NAME_MAX, .unit = "",
     .def = NULL, .offset = PRC(material),
     .doc = "sedimentation: the [material.NAME] of the new soil"},
    {.name = "marker", .type = config_type_int, .unit = "", .def = "0", .offset = PRC(marker),
     .doc = "sedimentation: the marker (colour layer) of the new particles, e.g. one per "
            "process, or above the scene's layers"},
};

const struct sph_process_kind process_kind_sedimentation = {
    .config = {.section = "process", .selector = "kind", .name = "sedimentation",
               .keys = sedimentation_keys, .nkeys = 2, .check = sedimentation_check},
    .act = sedimentation_act};
