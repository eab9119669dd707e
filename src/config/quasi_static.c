/* [run] quasi_static = auto: the loading a scene needs, chosen from its own
 * scales (docs/performance.md#quasi-static-auto).
 *
 * An elastic-perfectly plastic sand pushed by a wall is quasi-static when
 * the stress state keeps up with the wall: the wall must move slowly
 * against the elastic waves that carry the stress, and the sand must be
 * stiff against its own weight. With H the soil's thickness, p = rho g H
 * the lithostatic stress at its base and Delta the spacing, three numbers
 * say how far a run is from that limit:
 *
 *   strain   eps = p / E                  elastic strain under the weight
 *   kinetic  K   = rho V^2 E / p^2        soil moving at V over its elastic
 *                                         energy at p (kinetic_ratio ~ K)
 *   inertial I   = (V / H) Delta sqrt(rho / p)
 *
 * The push costs N = shortening / (V dt) steps, dt = cfl h / c_p, so
 * N ~ shortening sqrt(E / rho) / (V cfl h): soften E to eps's target,
 * then raise V to the first of K's and I's targets. Every material's E and
 * every mobile wall's velocity are scaled by one factor each, so ratios
 * between them stay. The choice is idempotent (a resolved config with
 * quasi_static = auto reloads to the same bits), which a restart needs. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

static void soil_extent(const struct sph_config *cfg, double *ymin, double *ymax) {
  *ymin = INFINITY;
  *ymax = -INFINITY;
  for (int r = 0; r < cfg->nregions; r++) {
    const struct sph_region_config *rg = &cfg->regions[r];
    if (rg->shape == sph_shape_box) {
      *ymin = fmin(*ymin, fmin(rg->box[2], rg->box[3]));
      *ymax = fmax(*ymax, fmax(rg->box[2], rg->box[3]));
    } else {
      for (int v = 0; v < rg->nvertices; v++) {
        *ymin = fmin(*ymin, rg->vertices[2 * v + 1]);
        *ymax = fmax(*ymax, rg->vertices[2 * v + 1]);
      }
    }
  }
}

static int material_used(const struct sph_config *cfg, int m) {
  for (int r = 0; r < cfg->nregions; r++)
    if (!strcmp(cfg->regions[r].material, cfg->materials[m].name)) return 1;
  return 0;
}

void cfg_quasi_static_choose(struct load_state *st) {
  struct sph_config *cfg = st->cfg;
  struct sph_qs_choice *q = &cfg->qs_choice;
  memset(q, 0, sizeof *q);
  if (cfg->qs_mode != sph_qs_auto) return;
  const int srun = cfg_section_index("run");
  double ymin, ymax;
  soil_extent(cfg, &ymin, &ymax);
  double rho = 0.0, e_min = INFINITY, e_max = 0.0, nu = 0.0;
  for (int m = 0; m < cfg->nmaterials; m++) {
    if (!material_used(cfg, m)) continue;
    const struct sph_material_config *mc = &cfg->materials[m];
    rho = fmax(rho, mc->density);
    if (mc->young < e_min) e_min = mc->young;
    if (mc->young > e_max) { e_max = mc->young; nu = mc->poisson; }
  }
  const double H = ymax - ymin;
  if (!(H > 0) || !(rho > 0) || !isfinite(e_min)) {
    cfg_load_key_error(st, srun, 0, "quasi_static",
                       "auto needs soil regions with a material (found no soil thickness)");
    return;
  }
  if (!(cfg->gravity > 0)) {
    cfg_load_key_error(st, srun, 0, "quasi_static",
                       "auto scales the loading by the soil's weight: it needs gravity > 0");
    return;
  }
  q->applied = 1;
  q->thickness = H;
  q->density = rho;
  q->stress = rho * cfg->gravity * H;
  q->young_in = e_min;
  q->speed_in = cfg_wall_speed_max(cfg);

  /* E: softest used material at the strain target, never stiffer than given */
  const double e_target = q->stress / cfg->qs_strain;
  /* factors within 1e-12 of 1 are a reload of a chosen config: keep its bits */
  q->young_factor = fmin(1.0, e_target / e_min);
  if (fabs(q->young_factor - 1.0) < 1e-12) q->young_factor = 1.0;
  for (int m = 0; m < cfg->nmaterials && q->young_factor != 1.0; m++)
    if (material_used(cfg, m)) cfg->materials[m].young *= q->young_factor;
  q->young = e_min * q->young_factor;
  const double e_stiff = e_max * q->young_factor;

  /* V: the first of the kinetic and inertial targets, for the stiffest */
  const double v_kinetic = sqrt(cfg->qs_kinetic) * q->stress / sqrt(rho * e_stiff);
  const double v_inertial = cfg->qs_inertial * H * sqrt(q->stress / rho) / cfg->spacing;
  q->speed = fmin(v_kinetic, v_inertial);
  q->speed_bound = v_kinetic <= v_inertial ? "kinetic" : "inertial";
  if (q->speed_in > 0) {
    q->speed_factor = q->speed / q->speed_in;
    if (fabs(q->speed_factor - 1.0) < 1e-12) q->speed_factor = 1.0;
    for (int w = 0; w < cfg->nwalls && q->speed_factor != 1.0; w++) {
      cfg->walls[w].velocity[0] *= q->speed_factor;
      cfg->walls[w].velocity[1] *= q->speed_factor;
    }
  } else {
    q->speed_factor = 1.0;
    q->speed = 0.0;
  }
  q->strain = q->stress / q->young;
  q->kinetic = rho * q->speed * q->speed * e_stiff / (q->stress * q->stress);
  q->inertial = q->speed / H * cfg->spacing * sqrt(rho / q->stress);
  const double mod = e_stiff * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double cp = sqrt(mod / rho);
  const double dt = cfg->cfl * cfg->h_over_spacing * cfg->spacing / (cp + q->speed);
  q->steps = q->speed > 0 && cfg->shortening > 0 ? cfg->shortening / (q->speed * dt) : 0.0;
}

int config_quasi_static_describe(const struct sph_config *cfg, int line, char *buf, size_t n) {
  const struct sph_qs_choice *q = &cfg->qs_choice;
  if (!q->applied) return -1;
  switch (line) {
  case 0:
    return snprintf(buf, n,
                    "quasi_static = auto: soil thickness H = %.4g m, density %.4g kg/m^3, "
                    "base stress rho g H = %.4g Pa",
                    q->thickness, q->density, q->stress);
  case 1:
    return snprintf(buf, n,
                    "  E %.4g -> %.4g Pa (x %.4g): elastic strain rho g H / E = %.3g "
                    "(target %.3g)",
                    q->young_in, q->young, q->young_factor, q->strain, cfg->qs_strain);
  case 2:
    if (!(q->speed_in > 0))
      return snprintf(buf, n, "  no mobile wall: wall speeds unchanged");
    return snprintf(buf, n,
                    "  V %.4g -> %.4g m/s (x %.4g), set by the %s target: kinetic rho V^2 E / "
                    "(rho g H)^2 = %.3g (target %.3g), inertial (V/H) dx sqrt(rho/(rho g H)) = "
                    "%.3g (target %.3g)",
                    q->speed_in, q->speed, q->speed_factor, q->speed_bound, q->kinetic,
                    cfg->qs_kinetic, q->inertial, cfg->qs_inertial);
  case 3:
    if (!(q->steps > 0)) return 0;
    return snprintf(buf, n, "  about %.3g push steps for the shortening at cfl %g", q->steps,
                    cfg->cfl);
  default: return -1;
  }
}
