/* Unit test of the walls module: which box walls are impenetrable
 * (walls/setup.c: thick boxes, and thin boxes lying on another box, the
 * S-point's film) and the Coulomb condition (walls/condition_coulomb.c):
 * below its limit it is the no-slip ghost and leaves the stress; past it
 * the mean of soil and ghost shear is +-tau_c = c_b + tan(phi_b) N with N
 * unchanged, the free-slip ghost velocity, and the sign of the slip once
 * the soil slides faster than v_slip. And the filled polygon wall
 * (walls/shape_polygon.c): its particles inside, none closer than 0.6
 * spacings, no hole a particle fits in, either vertex order alike, and the
 * soil it pushes out. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/config/config.h"
#include "sandsph/run/run.h"
#include "sandsph/core/error.h"
#include "sandsph/core/polygon.h"
#include "sandsph/walls/conditions.h"
#include "sandsph/walls/shapes.h"
#include "sandsph/walls/walls.h"

static int failures = 0;
static void check(int ok, const char *what) {
  printf("%s: %s\n", ok ? "PASS" : "FAIL", what);
  if (!ok) failures++;
}

static const char scene[] =
    "[run]\nname = walls\nshortening = 0.05\n"
    "[domain]\nxmin = 0\nxmax = 0.5\nymin = 0\nymax = 0.2\n"
    "[particles]\nspacing = 0.005\n"
    "[material.sand]\n"
    "[region.layer]\nmaterial = sand\nshape = box\nbox = 0.02 0.48 0.025 0.05\n"
    "[wall.base]\nshape = box\nbox = 0 0.4 0 0.015\nslip = coulomb\nfriction_angle = 25\n"
    "friction_cohesion = 10\n"
    "[wall.film]\nshape = box\nbox = 0.25 0.38 0.015 0.025\nvelocity = -0.001 0\n"
    "[wall.overhang]\nshape = box\nbox = 0.35 0.45 0.015 0.025\n"
    "[wall.plate]\nshape = box\nbox = 0.1 0.2 0.1 0.11\n"
    "[wall.pusher]\nshape = box\nbox = 0.485 0.5 0.025 0.2\nvelocity = -0.001 0\n";

/* An indenter with a 30 deg tip (type II at 30 deg, spacing dx). */
static void polygon_checks(void) {
  const double dx = 0.0025;
  struct sph_wall_config w;
  memset(&w, 0, sizeof w);
  snprintf(w.name, sizeof w.name, "indenter");
  w.shape = sph_shape_polygon;
  w.layers = 3;
  const double v[] = {0.648122, 0.0075, 0.7875, 0.0075, 0.7875, 0.0425, 0.5875, 0.0425};
  w.ngeom = 4; /* the polygon's vertices, in the wall's geom block */
  memcpy(w.geom, v, sizeof v);
  const struct wall_shape *sh = wall_shape_of(sph_shape_polygon);
  const int n = sh->place(&w, dx, NULL);
  double *xy = sph_malloc(2 * (size_t)n * sizeof(double));
  check(sh->place(&w, dx, xy) == n && n > 0, "polygon: counting and placing agree");
  int outside = 0;
  double dmin = INFINITY;
  for (int i = 0; i < n; i++) {
    outside += !polygon_contains(v, 4, xy[2 * i], xy[2 * i + 1]);
    for (int j = 0; j < i; j++)
      dmin = fmin(dmin, hypot(xy[2 * i] - xy[2 * j], xy[2 * i + 1] - xy[2 * j + 1]));
  }
  /* the largest empty circle: probe points half a spacing inside the outline */
  double hole = 0.0;
  for (double y = 0.0075; y < 0.0425; y += 0.1 * dx)
    for (double x = 0.5875; x < 0.7875; x += 0.1 * dx) {
      if (!polygon_contains(v, 4, x, y) || polygon_edge_distance(v, 4, x, y) < 0.5 * dx) continue;
      double near = INFINITY;
      for (int i = 0; i < n; i++) near = fmin(near, hypot(x - xy[2 * i], y - xy[2 * i + 1]));
      hole = fmax(hole, near);
    }
  printf("polygon: %d particles, closest pair %.3f dx, largest empty radius %.3f dx\n", n,
         dmin / dx, hole / dx);
  check(outside == 0, "polygon: every particle inside the outline");
  check(dmin >= 0.6 * dx, "polygon: no pair closer than 0.6 spacings (corners not crushed)");
  check(hole < 0.9 * dx, "polygon: no hole a particle fits in (empty radius < 0.9 spacings)");
  /* the same outline clockwise */
  struct sph_wall_config cw = w;
  for (int q = 0; q < 4; q++) {
    cw.geom[2 * q] = v[2 * (3 - q)];
    cw.geom[2 * q + 1] = v[2 * (3 - q) + 1];
  }
  const int ncw = sh->place(&cw, dx, NULL);
  check(ncw > n - n / 50 && ncw < n + n / 50, "polygon: clockwise vertices give the same body (+-2 %)");
  check(sh->occupies(&w, dx, 0.7, 0.02) && sh->occupies(&w, dx, 0.7, 0.0425 + 0.4 * dx) &&
            !sh->occupies(&w, dx, 0.7, 0.0425 + 0.6 * dx),
        "polygon: soil inside or within half a spacing of the outline makes room");
  free(xy);
}

int main(void) {
  sandsph_register_plugins(); /* the wall shapes' keys */
  polygon_checks();
  static struct sph_sim s;
  memset(&s, 0, sizeof s);
  if (config_load_text(&s.cfg, scene, "test_walls", stderr) != 0) {
    printf("FAIL: the test scene does not load\n");
    return 1;
  }
  s.nwalls = walls_init(&s.cfg, s.walls);
  int base = -1, film = -1, over = -1, plate = -1;
  for (int w = 0; w < s.nwalls; w++) {
    const char *n = s.cfg.walls[w].name;
    if (!strcmp(n, "base")) base = w;
    if (!strcmp(n, "film")) film = w;
    if (!strcmp(n, "overhang")) over = w;
    if (!strcmp(n, "plate")) plate = w;
  }
  check(base >= 0 && s.walls[base].is_box == 1, "the 3-layer base is impenetrable");
  check(film >= 0 && s.walls[film].is_box == 2,
        "a 2-layer film lying on the base is impenetrable (backed)");
  check(over >= 0 && s.walls[over].is_box == 0, "a thin box reaching beyond the base is not");
  check(plate >= 0 && s.walls[plate].is_box == 0, "a thin plate in the air is not");

  /* the Coulomb base: n = (0, 1), t = (-1, 0): tau = t . sigma . n = -sxy */
  const struct sph_wall *w = &s.walls[base];
  const double mu = tan(25.0 * M_PI / 180.0);
  check(w->condition == wall_condition_of(sph_slip_coulomb) && fabs(w->friction_mu - mu) < 1e-15 &&
            w->friction_cohesion == 10.0 && w->friction_vslip > 0.0,
        "slip = coulomb sets its condition, tan(phi_b), c_b and v_slip");
  struct wall_condition_in in = {.v = {0.0, 0.0}, .vs = {0.0, 0.0}, .rho = 1560.0, .dt = 1e-5,
                                 .spacing = 0.005, .push = 1};
  const double N = 500.0, tau_c = 10.0 + mu * N;
  double sig[4], vw[2];
  /* below the limit: stick, stress untouched */
  double soil0[4] = {-400.0, -N, -450.0, -0.5 * tau_c};
  memcpy(in.soil, soil0, sizeof soil0);
  memcpy(sig, soil0, sizeof sig);
  in.vs[0] = 1e-9;
  w->condition->apply(w, &in, sig, vw);
  check(!memcmp(sig, soil0, sizeof sig) && vw[0] == -in.vs[0] && vw[1] == 0.0,
        "below tau_c: stress as extrapolated, no-slip ghost velocity");
  /* past it at rest: the mean shear is tau_c with the sign of tau, N kept */
  double soil1[4] = {-400.0, -N, -450.0, 2.0 * tau_c};
  memcpy(in.soil, soil1, sizeof soil1);
  memcpy(sig, soil1, sizeof sig);
  w->condition->apply(w, &in, sig, vw);
  const double mean = 0.5 * (soil1[3] + sig[3]);
  check(fabs(mean - tau_c) < 1e-12 * tau_c && sig[0] == soil1[0] && sig[1] == soil1[1] &&
            sig[2] == soil1[2] && vw[0] == in.vs[0],
        "past tau_c (onset): mean shear = tau_c, normal stresses kept, free-slip ghost");
  /* sliding in +x faster than v_slip (and than one step of tau_c gives): kinetic friction against the slip,
   * whatever the stress (sigma_xy = +tau_c resists soil moving +x) */
  memcpy(in.soil, soil0, sizeof soil0);
  memcpy(sig, soil0, sizeof sig);
  in.vs[0] = 10.0 * fmax(w->friction_vslip, 2.0 * tau_c * in.dt / (in.rho * in.spacing));
  w->condition->apply(w, &in, sig, vw);
  check(fabs(0.5 * (soil0[3] + sig[3]) - tau_c) < 1e-12 * tau_c && vw[0] == in.vs[0],
        "sliding: kinetic friction tau_c against the slip, free-slip ghost");
  /* in tension the wall holds nothing (c_b aside) */
  double soil2[4] = {100.0, 100.0, 100.0, 50.0};
  memcpy(in.soil, soil2, sizeof soil2);
  memcpy(sig, soil2, sizeof sig);
  in.vs[0] = 0.0;
  w->condition->apply(w, &in, sig, vw);
  check(fabs(0.5 * (soil2[3] + sig[3])) < 1e-12, "tension beyond c_b / mu: no shear carried");
  /* the geostatic stage: always stuck */
  memcpy(sig, soil1, sizeof sig);
  memcpy(in.soil, soil1, sizeof soil1);
  in.push = 0;
  w->condition->apply(w, &in, sig, vw);
  check(!memcmp(sig, soil1, sizeof sig), "geostatic stage: sticks");
  printf("%d failure(s)\n", failures);
  return failures != 0;
}
