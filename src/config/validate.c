/* The checks after parsing: required keys, and the consistency of the
 * scene (geometry inside the domain, materials that exist, limits that
 * can work), each reported as file:line before any work. */
#include "sandsph/config/config.h"
#include "sandsph/core/error.h"
#include "sandsph/core/polygon.h"
#include "internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* ---- consistency checks ----------------------------------------------- */

/* Given with a valid value. */
static int key_given(struct load_state *st, int sec, int inst, const char *key) {
  int k = cfg_key_index(sec, key);
  return *cfg_key_where(st->cfg, sec, inst, k) != 0 && !*cfg_key_bad(st, sec, inst, k);
}

/* Not given with an invalid value (a default counts as fine). */
static int key_fine(struct load_state *st, int sec, int inst, const char *key) {
  return !*cfg_key_bad(st, sec, inst, cfg_key_index(sec, key));
}

/* Required keys, and keys used iff another has a value (box iff
 * shape = box; one with a default is optional then). */
void cfg_load_check_required(struct load_state *st, int sec, int inst) {
  const struct config_section *s = &config_sections[sec];
  struct sph_config *cfg = st->cfg;
  const void *base = cfg_section_base(cfg, sec, inst);
  for (int k = 0; k < s->nkeys; k++) {
    const struct config_key *key = &s->keys[k];
    int given = *cfg_key_where(cfg, sec, inst, k) != 0;
    if (!key->when_key) {
      if (!key->def && !given)
        cfg_load_key_error(st, sec, inst, key->name, "missing required key");
      continue;
    }
    int ck = cfg_key_index(sec, key->when_key);
    if (ck < 0) sph_error("schema: %s depends on unknown %s", key->name, key->when_key);
    const struct config_key *cond = &s->keys[ck];
    if ((!cond->def && !*cfg_key_where(cfg, sec, inst, ck)) || *cfg_key_bad(st, sec, inst, ck))
      continue; /* already reported */
    int want;
    if (cfg_enum_value_of(cond, key->when_value, &want))
      sph_error("schema: %s: bad value %s", key->name, key->when_value);
    int have = *(const int *)((const char *)base + cond->offset);
    if (have == want && !given && !key->def)
      cfg_load_key_error(st, sec, inst, key->name,
                     "missing required key (needed when %s = %s)", cond->name,
                     key->when_value);
    else if (have != want && given)
      cfg_load_key_error(st, sec, inst, key->name,
                     "only used when %s = %s, but %s = %s", cond->name,
                     key->when_value, cond->name, cfg_enum_name_of(cond, have));
  }
}

/* Limits on what a scene may ask for (each message says which). */
#define SPH_MAX_LATTICE_POINTS 5e7 /* scene lattice: ~40 bytes each while it is built */
#define SPH_MAX_WALL_MACH 0.1      /* a wall face's normal speed / softest P-wave speed */
#define SPH_MAX_WALL_STEP 0.25     /* a wall's travel in one step / the spacing */
#define SPH_MAX_OUTPUTS 1e5        /* snapshots or checkpoints over a run */

/* 1 if two non-adjacent edges of the closed polygon cross (*edge: the
 * first vertex of the first such edge). */
static int polygon_self_intersects(const double *v, int n, int *edge) {
  for (int a = 0; a < n; a++) {
    const double *p0 = &v[2 * a], *p1 = &v[2 * ((a + 1) % n)];
    for (int b = a + 2; b < n; b++) {
      if (a == 0 && b == n - 1) continue; /* adjacent through vertex 0 */
      const double *q0 = &v[2 * b], *q1 = &v[2 * ((b + 1) % n)];
      double d1 = (p1[0] - p0[0]) * (q0[1] - p0[1]) - (p1[1] - p0[1]) * (q0[0] - p0[0]);
      double d2 = (p1[0] - p0[0]) * (q1[1] - p0[1]) - (p1[1] - p0[1]) * (q1[0] - p0[0]);
      double d3 = (q1[0] - q0[0]) * (p0[1] - q0[1]) - (q1[1] - q0[1]) * (p0[0] - q0[0]);
      double d4 = (q1[0] - q0[0]) * (p1[1] - q0[1]) - (q1[1] - q0[1]) * (p1[0] - q0[0]);
      if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
        *edge = a;
        return 1;
      }
    }
  }
  return 0;
}

struct box_check {
  const double *domain;
  double tol;
  int ok; /* the domain itself is valid */
};

static int point_inside(const struct box_check *b, double x, double y) {
  return x >= b->domain[0] - b->tol && x <= b->domain[1] + b->tol &&
         y >= b->domain[2] - b->tol && y <= b->domain[3] + b->tol;
}

/* A [xmin xmax ymin ymax] box: ordered and inside the domain. */
static void load_check_box(struct load_state *st, const struct box_check *b,
                           int sec, int inst, const char *key, const double *box) {
  if (!(box[0] < box[1]) || !(box[2] < box[3])) {
    cfg_load_key_error(st, sec, inst, key,
                   "must have xmin < xmax and ymin < ymax, got %g %g %g %g",
                   box[0], box[1], box[2], box[3]);
    return;
  }
  if (b->ok && !(point_inside(b, box[0], box[2]) && point_inside(b, box[1], box[3])))
    cfg_load_key_error(st, sec, inst, key,
                   "box %g %g %g %g is not inside the domain %g %g %g %g", box[0],
                   box[1], box[2], box[3], b->domain[0], b->domain[1],
                   b->domain[2], b->domain[3]);
}

/* A polygon (a region's or a wall's): vertices inside the domain, a
 * non-zero area, no edge crossing another. */
static void load_check_polygon(struct load_state *st, const struct box_check *b, int sec, int i,
                               const char *key, const double *vert, int n) {
  const double *d = st->cfg->domain;
  double area = 0;
  int outside = -1;
  for (int v = 0; v < n; v++) {
    const double *p = &vert[2 * v];
    const double *q = &vert[2 * ((v + 1) % n)];
    area += p[0] * q[1] - q[0] * p[1];
    if (outside < 0 && b->ok && !point_inside(b, p[0], p[1])) outside = v;
  }
  area *= 0.5;
  if (outside >= 0)
    cfg_load_key_error(st, sec, i, key,
                       "vertex %d (%g, %g) is not inside the domain %g %g %g %g", outside,
                       vert[2 * outside], vert[2 * outside + 1], d[0], d[1], d[2], d[3]);
  if (!(fabs(area) >= 1e-9 * st->cfg->spacing * st->cfg->spacing))
    cfg_load_key_error(st, sec, i, key, "polygon has zero area");
  else if (polygon_self_intersects(vert, n, &outside))
    cfg_load_key_error(st, sec, i, key,
                       "polygon crosses itself (edge from vertex %d meets a later edge); "
                       "list the vertices in order around the shape", outside);
}

/* ---- what a plug-in's check sees (config.h) ----------------------------- */

struct config_check {
  struct load_state *st;
  const struct box_check *b;
  int sec, inst;
};

const struct sph_config *config_check_config(const struct config_check *ck) { return ck->st->cfg; }
int config_check_key_given(struct config_check *ck, const char *key) {
  return key_given(ck->st, ck->sec, ck->inst, key);
}
int config_check_key_fine(struct config_check *ck, const char *key) {
  return key_fine(ck->st, ck->sec, ck->inst, key);
}
void config_check_error(struct config_check *ck, const char *key, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  cfg_load_key_error(ck->st, ck->sec, ck->inst, key, "%s", msg);
}
int config_check_global_key_fine(struct config_check *ck, const char *section, const char *key) {
  return key_fine(ck->st, cfg_section_index(section), 0, key);
}
int config_check_domain_ok(const struct config_check *ck) { return ck->b->ok; }
int config_check_inside(const struct config_check *ck, double x, double y) {
  return ck->b->ok && point_inside(ck->b, x, y);
}
void config_check_box(struct config_check *ck, const char *key, const double box[4]) {
  load_check_box(ck->st, ck->b, ck->sec, ck->inst, key, box);
}
void config_check_polygon(struct config_check *ck, const char *key, const double *v, int n) {
  load_check_polygon(ck->st, ck->b, ck->sec, ck->inst, key, v, n);
}

double cfg_wall_speed_max(const struct sph_config *cfg) {
  double v = 0.0; /* a wall with a velocity is a mobile one */
  for (int w = 0; w < cfg->nwalls; w++)
    v = fmax(v, hypot(cfg->walls[w].velocity[0], cfg->walls[w].velocity[1]));
  return v;
}

double config_wall_stop_time(const struct sph_wall_config *w) {
  double t = w->stop_time > 0 ? w->stop_time : INFINITY;
  const double V = hypot(w->velocity[0], w->velocity[1]), T = w->ramp_time, L = w->stop_travel;
  if (L > 0 && V > 0) /* invert the ramp: V t^2 / 2T while ramping, then V (t - T/2) */
    t = fmin(t, L <= 0.5 * V * T ? sqrt(2.0 * L * T / V) : L / V + 0.5 * T);
  return t;
}

/* How far wall w has translated at push time t (the ramp, held after its stop). */
static double wall_travel_at(const struct sph_wall_config *w, double t) {
  const double V = hypot(w->velocity[0], w->velocity[1]), T = w->ramp_time;
  t = fmin(t, config_wall_stop_time(w));
  if (!(t > 0)) return 0.0;
  return T > 0 && t < T ? 0.5 * V * t * t / T : V * (t - 0.5 * T);
}

void cfg_load_check_consistency(struct load_state *st) {
  struct sph_config *cfg = st->cfg;
  const int srun = cfg_section_index("run"), sdom = cfg_section_index("domain");
  const int spar = cfg_section_index("particles"), ssph = cfg_section_index("sph");
  const int sgeo = cfg_section_index("geostatic"), smat = cfg_section_index("material");
  const int sreg = cfg_section_index("region"), swal = cfg_section_index("wall");

  if (cfg->dimension == 3 && key_fine(st, srun, 0, "dimension"))
    cfg_load_key_error(st, srun, 0, "dimension", "3D is not implemented yet");

  const double *d = cfg->domain;
  struct box_check b = {d, 0, 1};
  int domain_given = key_given(st, sdom, 0, "xmin") && key_given(st, sdom, 0, "xmax") &&
                     key_given(st, sdom, 0, "ymin") && key_given(st, sdom, 0, "ymax");
  if (!domain_given) b.ok = 0;
  if (domain_given && !(d[0] < d[1])) {
    cfg_load_key_error(st, sdom, 0, "xmax", "must be greater than xmin (%g), got %g",
                   d[0], d[1]);
    b.ok = 0;
  }
  if (domain_given && !(d[2] < d[3])) {
    cfg_load_key_error(st, sdom, 0, "ymax", "must be greater than ymin (%g), got %g",
                   d[2], d[3]);
    b.ok = 0;
  }
  if (b.ok && !(isfinite(d[1] - d[0]) && isfinite(d[3] - d[2]) && d[1] - d[0] <= 1e4 &&
                 d[3] - d[2] <= 1e4)) {
    cfg_load_key_error(st, sdom, 0, NULL,
                       "the domain %g %g %g %g is larger than 10 km (a sandbox is metres)",
                       d[0], d[1], d[2], d[3]);
    b.ok = 0;
  }
  if (b.ok) {
    double w = d[1] - d[0], h = d[3] - d[2];
    b.tol = 1e-9 * (w > h ? w : h);
    if (key_given(st, spar, 0, "spacing") && (w < 4 * cfg->spacing || h < 4 * cfg->spacing))
      cfg_load_key_error(st, spar, 0, "spacing",
                     "the domain (%g x %g m) must be at least 4 spacings wide "
                     "and high, got spacing %g",
                     w, h, cfg->spacing);
    /* the scene's lattice is laid out in memory before any check of the
     * regions: refuse what cannot fit before allocating it */
    const double lattice = (w / cfg->spacing) * (h / cfg->spacing);
    if (key_fine(st, spar, 0, "spacing") && lattice > SPH_MAX_LATTICE_POINTS)
      cfg_load_key_error(st, spar, 0, "spacing",
                         "the domain (%g x %g m) holds %.3g lattice points at spacing %g m, "
                         "more than the %.0e this build lays out (a run of that size needs "
                         "a coarser spacing or a smaller domain)",
                         w, h, lattice, cfg->spacing, (double)SPH_MAX_LATTICE_POINTS);
  }

  if (key_fine(st, ssph, 0, "density_min") && key_fine(st, ssph, 0, "density_max") &&
      !(cfg->density_min < 1 && 1 < cfg->density_max))
    cfg_load_key_error(st, ssph, 0, "density_min",
                   "need density_min < 1 < density_max, got %g and %g",
                   cfg->density_min, cfg->density_max);
  if (key_fine(st, sgeo, 0, "min_steps") && key_fine(st, sgeo, 0, "max_steps") &&
      cfg->geo_min_steps > cfg->geo_max_steps)
    cfg_load_key_error(st, sgeo, 0, "min_steps",
                   "must not exceed max_steps (%ld), got %ld", cfg->geo_max_steps,
                   cfg->geo_min_steps);

  if (cfg->nmaterials == 0)
    cfg_load_error(st, 0, NULL, NULL, "no [material.NAME] section: define at least one material");
  for (int i = 0; i < cfg->nmaterials; i++) {
    const struct sph_material_config *m = &cfg->materials[i];
    if (key_fine(st, smat, i, "dilation") && key_fine(st, smat, i, "friction") &&
        m->dilation > m->friction)
      cfg_load_key_error(st, smat, i, "dilation",
                     "must not exceed friction (%g deg), got %g", m->friction,
                     m->dilation);
    /* the model's own checks of its keys (constitutive/<model>.c) */
    const struct constitutive_model *mod = key_fine(st, smat, i, "model")
                                               ? constitutive_model(m->model) : NULL;
    int own_fine = 1;
    for (int k = 0; mod && k < mod->nkeys; k++)
      own_fine &= key_given(st, smat, i, mod->keys[k].name);
    if (mod && mod->check && own_fine && key_fine(st, smat, i, "friction") &&
        key_fine(st, smat, i, "cohesion")) {
      struct constitutive_input in;
      char msg[512];
      config_constitutive_input(m, &in);
      const char *bad = mod->check(&in, msg, sizeof msg);
      if (bad) cfg_load_key_error(st, smat, i, bad, "%s", msg);
    }
  }

  if (cfg->nregions == 0)
    cfg_load_error(st, 0, NULL, NULL, "no [region.NAME] section: nothing to simulate");
  for (int i = 0; i < cfg->nregions; i++) {
    struct sph_region_config *r = &cfg->regions[i];
    r->material_id = -1;
    if (key_given(st, sreg, i, "material")) {
      r->material_id = config_find_material(cfg, r->material);
      if (r->material_id < 0) {
        const char *best = NULL;
        int bestd = 99;
        for (int m = 0; m < cfg->nmaterials; m++)
          cfg_suggest_consider(r->material, cfg->materials[m].name, &best, &bestd);
        if (best)
          cfg_load_key_error(st, sreg, i, "material",
                         "no [material.%s] section; did you mean '%s'?",
                         r->material, best);
        else
          cfg_load_key_error(st, sreg, i, "material", "no [material.%s] section",
                         r->material);
      }
    }
    if (r->shape == sph_shape_box && key_given(st, sreg, i, "box"))
      load_check_box(st, &b, sreg, i, "box", r->box);
    if (r->shape == sph_shape_polygon && key_given(st, sreg, i, "vertices") &&
        r->nvertices >= 3)
      load_check_polygon(st, &b, sreg, i, "vertices", r->vertices, r->nvertices);
  }

  /* [analysis] pusher names a wall (NAME or wall.NAME), or is auto */
  const int sana = cfg_section_index("analysis");
  if (key_fine(st, sana, 0, "pusher") && strcmp(cfg->analysis_pusher, "auto")) {
    const char *want = cfg->analysis_pusher;
    if (!strncmp(want, "wall.", 5)) want += 5;
    int found = 0;
    const char *best = NULL;
    int bestd = 99;
    for (int w = 0; w < cfg->nwalls; w++) {
      found |= !strcmp(cfg->walls[w].name, want);
      cfg_suggest_consider(want, cfg->walls[w].name, &best, &bestd);
    }
    if (!found && best)
      cfg_load_key_error(st, sana, 0, "pusher", "no [wall.%s] section; did you mean '%s'?",
                         want, best);
    else if (!found)
      cfg_load_key_error(st, sana, 0, "pusher", "no [wall.%s] section", want);
  }

  int nmobile = 0;
  for (int i = 0; i < cfg->nwalls; i++) {
    struct sph_wall_config *wl = &cfg->walls[i];
    wl->mobile = wl->velocity[0] != 0 || wl->velocity[1] != 0;
    nmobile += wl->mobile;
    if (wl->angular_velocity != 0.0 && key_fine(st, swal, i, "angular_velocity") &&
        !key_given(st, swal, i, "pivot"))
      cfg_load_key_error(st, swal, i, "angular_velocity",
                         "%g rad/s needs the centre of the rotation: pivot = x y",
                         wl->angular_velocity);
    if (wl->stop_travel > 0 && !wl->mobile && key_fine(st, swal, i, "velocity"))
      cfg_load_key_error(st, swal, i, "stop_travel",
                         "%g m of travel needs a velocity (the wall does not translate; "
                         "stop a rotation with stop_time)", wl->stop_travel);
    /* the shape's own checks (walls/shape_<name>.c) */
    const struct config_plugin *sh = key_given(st, swal, i, "shape")
                                         ? config_plugin_of("wall", wl->shape) : NULL;
    struct config_check ck = {st, &b, swal, i};
    if (sh && sh->check) sh->check(&ck, wl);
  }
  /* each process kind's own checks (process/process_<kind>.c) */
  const int sprc = cfg_section_index("process");
  for (int i = 0; i < cfg->nprocesses; i++) {
    const struct config_plugin *k = key_given(st, sprc, i, "kind")
                                        ? config_plugin_of("process", cfg->processes[i].kind)
                                        : NULL;
    struct config_check ck = {st, &b, sprc, i};
    if (k && k->check) k->check(&ck, &cfg->processes[i]);
  }

  /* What a fast wall breaks: a face driven into (or pulled off) the soil
   * near the sound speed sends a shock the step does not resolve, so the
   * speed of each face along its own normal must stay well below the
   * softest P-wave speed (a gate lifted along its own face moves away from
   * nothing: its tangential speed does not count); and any wall must not
   * jump past the soil between two steps, so its travel in the longest
   * step the run can take stays a fraction of the spacing. That step is
   * bounded here by the CFL step of the stiffest material, cfl h / c_p,max
   * (time/timestep.c: dt = cfl h / (c_p,max + |v|max) is never longer), or
   * by [time] dt when it is fixed. A rotation adds |omega| r of its
   * farthest point to both speeds (its motion there may be normal). */
  double cp_min = INFINITY, cp_max = 0.0;
  for (int i = 0; i < cfg->nmaterials; i++) {
    const struct sph_material_config *m = &cfg->materials[i];
    if (!key_fine(st, smat, i, "model") || !key_fine(st, smat, i, "young") ||
        !key_fine(st, smat, i, "poisson"))
      continue;
    /* the P-wave modulus K + 4G/3 through the model, as the run takes it */
    const struct constitutive_model *mod = constitutive_model(m->model);
    struct constitutive_input in;
    struct constitutive_params par;
    struct constitutive_moduli el;
    config_constitutive_input(m, &in);
    mod->init(&par, &in);
    mod->moduli(&par, &el);
    const double M = el.K + 4.0 * el.G / 3.0;
    if (m->density > 0 && M > 0) {
      cp_min = fmin(cp_min, sqrt(M / m->density));
      cp_max = fmax(cp_max, sqrt(M / m->density));
    }
  }
  const int stim = cfg_section_index("time");
  const double dt_max = cfg->dt_fixed > 0 ? cfg->dt_fixed
                                          : cfg->cfl * cfg->h_over_spacing * cfg->spacing / cp_max;
  const int dt_fine = key_fine(st, stim, 0, "dt") && key_fine(st, stim, 0, "cfl") &&
                      key_fine(st, spar, 0, "spacing") && isfinite(dt_max) && dt_max > 0;
  for (int i = 0; i < cfg->nwalls; i++) {
    const struct sph_wall_config *wl = &cfg->walls[i];
    if (!key_fine(st, swal, i, "velocity") || !key_fine(st, swal, i, "angular_velocity"))
      continue;
    const struct config_plugin *shp =
        key_given(st, swal, i, "shape") ? config_plugin_of("wall", wl->shape) : NULL;
    double speed = hypot(wl->velocity[0], wl->velocity[1]);
    double normal = shp && shp->normal_speed ? shp->normal_speed(wl, wl->velocity) : speed;
    const int turns = wl->angular_velocity != 0.0;
    if (turns && shp && shp->bounds) {
      double lo[2], hi[2]; /* the fastest point: the farthest corner of the extent */
      shp->bounds(wl, lo, hi);
      const double rx = fmax(fabs(lo[0] - wl->pivot[0]), fabs(hi[0] - wl->pivot[0]));
      const double ry = fmax(fabs(lo[1] - wl->pivot[1]), fabs(hi[1] - wl->pivot[1]));
      const double turn = fabs(wl->angular_velocity) * hypot(rx, ry);
      speed += turn;
      normal += turn;
    }
    const char *key = turns ? "angular_velocity" : "velocity";
    const char *how = turns ? " (its faces' normal speed plus |angular_velocity| times the "
                              "farthest point's distance from the pivot)" : "";
    if (isfinite(cp_min) && !(normal <= SPH_MAX_WALL_MACH * cp_min))
      cfg_load_key_error(st, swal, i, key,
                         "normal speed %g m/s%s is not well below the P-wave speed of the "
                         "softest material (c_p = %.3g m/s): a wall's face may move along "
                         "its normal at most %g c_p = %.3g m/s",
                         normal, how, cp_min, SPH_MAX_WALL_MACH, SPH_MAX_WALL_MACH * cp_min);
    else if (dt_fine && !(speed * dt_max <= SPH_MAX_WALL_STEP * cfg->spacing))
      cfg_load_key_error(st, swal, i, key,
                         "speed %g m/s moves the wall %.3g m in one step (dt up to %.3g s: %s), "
                         "more than %g spacing (%g m): at most %.3g m/s",
                         speed, speed * dt_max, dt_max,
                         cfg->dt_fixed > 0 ? "[time] dt" : "cfl h / c_p of the stiffest material",
                         SPH_MAX_WALL_STEP, cfg->spacing,
                         SPH_MAX_WALL_STEP * cfg->spacing / dt_max);
  }
  /* A shortening the walls stop short of never ends the run. */
  double reach = 0.0;
  for (int i = 0; i < cfg->nwalls; i++)
    if (cfg->walls[i].mobile) reach = fmax(reach, wall_travel_at(&cfg->walls[i], INFINITY));
  if (cfg->shortening > 0 && nmobile > 0 && key_fine(st, srun, 0, "shortening") &&
      !(reach >= cfg->shortening))
    cfg_load_key_error(st, srun, 0, "shortening",
                       "is %g m but every mobile wall stops before (stop_time / stop_travel: "
                       "the farthest travels %g m)", cfg->shortening, reach);
  /* Where the walls are at the end of the push, when the end is a
   * shortening: no wall may be driven out of the domain. */
  const double vmob = cfg_wall_speed_max(cfg);
  for (int i = 0; i < cfg->nwalls && b.ok && cfg->shortening > 0 && vmob > 0; i++) {
    const struct sph_wall_config *wl = &cfg->walls[i];
    if (!wl->mobile || !key_fine(st, swal, i, "velocity") || !key_fine(st, swal, i, "ramp_time"))
      continue;
    /* moved until the shortening, or until its stop */
    const double u = fmin(cfg->shortening / vmob,
                          wall_travel_at(wl, INFINITY) / hypot(wl->velocity[0], wl->velocity[1]));
    const double ux = wl->velocity[0] * u, uy = wl->velocity[1] * u;
    const struct config_plugin *sh = config_plugin_of("wall", wl->shape);
    double lo[2], hi[2];
    if (!sh || !sh->bounds || !key_given(st, swal, i, "shape")) continue;
    sh->bounds(wl, lo, hi);
    const double tol = cfg->spacing;
    if (lo[0] + ux < d[0] - tol || hi[0] + ux > d[1] + tol || lo[1] + uy < d[2] - tol ||
        hi[1] + uy > d[3] + tol)
      cfg_load_key_error(st, swal, i, "velocity",
                         "drives the wall out of the domain: after [run] shortening = %g m it "
                         "has moved by (%g, %g) m, to x %g..%g, y %g..%g (domain %g %g %g %g)",
                         cfg->shortening, ux, uy, lo[0] + ux, hi[0] + ux, lo[1] + uy, hi[1] + uy,
                         d[0], d[1], d[2], d[3]);
  }
  /* The artificial viscosity is what damps the scheme's sound waves. */
  if (key_fine(st, ssph, 0, "av_alpha") && key_fine(st, ssph, 0, "av_beta") &&
      cfg->av_alpha < 0.5)
    cfg_load_key_warning(st, ssph, 0, "av_alpha",
                         "%g (av_beta %g) is below the range checked stable, av_alpha >= 0.5 "
                         "(the default is 1); at 0.1 the damped geostatic stage of a layer "
                         "blew up after ~42 000 steps",
                         cfg->av_alpha, cfg->av_beta);

  /* Output cadences must advance and must not bury the disk. */
  struct cadence { int sec; const char *key; double interval, extent; const char *what; } cad[] = {
      {cfg_section_index("output"), "snapshot_shortening", cfg->snapshot_shortening,
       cfg->shortening, "[run] shortening"},
      {cfg_section_index("output"), "snapshot_time", cfg->snapshot_time, cfg->end_time,
       "[run] end_time"},
      {cfg_section_index("checkpoint"), "every_time", cfg->ckpt_time, cfg->end_time,
       "[run] end_time"}};
  for (size_t q = 0; q < sizeof cad / sizeof cad[0]; q++) {
    if (!(cad[q].interval > 0) || !key_fine(st, cad[q].sec, 0, cad[q].key)) continue;
    if (cad[q].interval < 1e-9)
      cfg_load_key_error(st, cad[q].sec, 0, cad[q].key,
                         "%g is below 1e-9: an output cadence that fine cannot advance the "
                         "time or shortening in double precision; use 0 for none",
                         cad[q].interval);
    else if (cad[q].extent > 0 && cad[q].extent / cad[q].interval > SPH_MAX_OUTPUTS)
      cfg_load_key_error(st, cad[q].sec, 0, cad[q].key,
                         "%g would write %.3g files over %s = %g (at most %.0e)",
                         cad[q].interval, cad[q].extent / cad[q].interval, cad[q].what,
                         cad[q].extent, (double)SPH_MAX_OUTPUTS);
  }

  int ends_fine = key_fine(st, srun, 0, "shortening") &&
                  key_fine(st, srun, 0, "end_time") && key_fine(st, srun, 0, "max_steps");
  if (ends_fine && !(cfg->shortening > 0) && !(cfg->end_time > 0) && cfg->max_steps <= 0)
    cfg_load_key_error(st, srun, 0, NULL,
                   "nothing ends the run: set shortening, end_time or max_steps > 0");
  if (cfg->shortening > 0 && nmobile == 0)
    cfg_load_key_error(st, srun, 0, "shortening",
                   "is %g m but no wall moves (give a [wall.NAME] a non-zero velocity)",
                   cfg->shortening);
}

/* ---- loading ---------------------------------------------------------- */

