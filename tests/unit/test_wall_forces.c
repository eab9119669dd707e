/* Unit test: the soil's force on the walls (parallel/wall_forces.c, which
 * repeats the wall terms of the rates' pair loop, sph/rates_lanes.h, with
 * the same operations) against the rates themselves. On a small scene
 * (sand in a box, the mobile wall pushing, 30 steps; the bottom soil row
 * moved 0.35 spacing down, into the wall repulsion), the force on wall w
 * is computed two ways:
 *   - wall_forces_compute (the series' Fx, Fy);
 *   - -sum over the soil of m_i (a_i - a_i without w), the accelerations of
 *     sph_rates_compute with and without wall w's particles (their pair
 *     records moved out of every support), from the state the first way
 *     prepared (extrapolation, artificial stress, pair records).
 * Both sum the same pair terms in different orders, so they agree to
 * round-off: the tolerance 1e-10 of sum_i m_i |a_i - a_i without w| is
 * about 1e6 times the double epsilon (measured: at most 7.8e-16). A change
 * to the rates' wall term that wall_forces.c does not follow differs by
 * that change (measured: the walls' sound speed in the rates' viscosity
 * 1 % higher, 6.5e-4; wall_forces' repulsion 0.1 % lower, 1.1e-6). With
 * and without artificial stress (the rates' scalar loop and their lane
 * loop). Guards the copy in wall_forces.c: a shared scalar helper cannot
 * serve the rates' lane loop, which does the term 8 pairs at a time. */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sandsph/config/config.h"
#include "sandsph/core/error.h"
#include "sandsph/parallel/diagnostics.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/parallel/stage_step.h"
#include "sandsph/parallel/step.h"
#include "sandsph/parallel/wall_forces.h"
#include "sandsph/scene/setup.h"
#include "sandsph/sph/rates.h"
#include "sandsph/walls/walls.h"

static const char *scene =
    "[run]\nname = wall_forces\nshortening = 0.01\n"
    "[domain]\nxmin = 0\nxmax = 0.1\nymin = 0\nymax = 0.06\n"
    "[particles]\nspacing = 0.0025\n"
    "[material.sand]\nyoung = 200000\n"
    "[region.sand]\nmaterial = sand\nshape = box\nbox = 0.0075 0.0925 0.0075 0.03\n"
    "[wall.base]\nshape = box\nbox = 0 0.1 0 0.0075\n"
    "[wall.left]\nshape = box\nbox = 0 0.0075 0.0075 0.05\n"
    "[wall.mobile]\nshape = box\nbox = 0.0925 0.1 0 0.05\nvelocity = -0.05 0\n"
    "ramp_time = 0.001\n";

static int failures;

/* The force on each wall both ways; the worst difference relative to its scale. */
static void check_scene(const char *path, int art) {
  char set[64];
  snprintf(set, sizeof set, "sph.artificial_stress=%s", art ? "true" : "false");
  char *sets[1] = {set};
  static struct sph_config cfg;
  if (config_load(&cfg, path, 1, sets, stderr)) exit(2);
  cfg.geostatic_enabled = 0;
  static struct sph_sim sim;
  struct sph_sim *s = &sim;
  memset(s, 0, sizeof *s);
  if (scene_setup(s, &cfg, MPI_COMM_WORLD, 1)) exit(2);
  struct sph_particles *p = &s->p;
  double ylow = INFINITY; /* the bottom soil row, into the wall repulsion */
  for (size_t i = 0; i < p->n; i++)
    if (p->kind[i] == sph_kind_soil) ylow = fmin(ylow, p->x[1][i]);
  for (size_t i = 0; i < p->n; i++)
    if (p->kind[i] == sph_kind_soil && p->x[1][i] < ylow + 0.5 * s->spacing)
      p->x[1][i] -= 0.35 * s->spacing;
  for (int k = 0; k < 30; k++) stage_step(s);

  struct sph_diagnostics d;
  memset(&d, 0, sizeof d);
  wall_forces_compute(s, &d);
  /* the state wall_forces_compute prepared (it puts the walls' values back) */
  const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
  halo_exchange(s, halo_state);
  const struct walls_extrapolate_in wx = walls_extrapolate_input(s);
  walls_extrapolate(&wx, b, e);
  halo_exchange(s, halo_walls);
  artificial_stress_compute(SPH_RATES_IN(s), 0, p->n);
  sph_rates_prepare(SPH_RATES_IN(s), 0, p->n);
  const size_t n = p->n;
  double *a0 = malloc(2 * n * sizeof(double)), *a1 = malloc(2 * n * sizeof(double));
  sph_rates_compute(SPH_RATES_IN(s), b, e);
  memcpy(a0, p->a[0], n * sizeof(double));
  memcpy(a0 + n, p->a[1], n * sizeof(double));
  /* terms the scene must have: soil-wall pairs within the repulsion
   * distance, and approaching ones within the support (viscosity) */
  long rep = 0, visc = 0;
  const double supp = s->kern.support;
  for (size_t i = b; i < e; i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    for (size_t j = 0; j < n; j++) {
      if (p->kind[j] != sph_kind_wall) continue;
      const double dx = p->x[0][i] - p->x[0][j], dy = p->x[1][i] - p->x[1][j];
      const double r = hypot(dx, dy);
      rep += r < 0.75 * s->spacing;
      visc += r < supp && (p->vw[0][j] - p->v[0][i]) * dx + (p->vw[1][j] - p->v[1][i]) * dy > 0;
    }
  }
  double worst = 0.0, smallest = INFINITY;
  for (int w = 0; w < s->nwalls; w++) {
    double *rec = s->pd.rec;
    static double keep[2 * 20000];
    size_t nk = 0;
    for (size_t j = 0; j < n; j++) /* wall w's particles out of every support */
      if (p->kind[j] == sph_kind_wall && p->wall[j] == w && nk < 20000) {
        keep[2 * nk] = rec[SPH_PD_N * j + PD_X];
        keep[2 * nk + 1] = rec[SPH_PD_N * j + PD_Y];
        rec[SPH_PD_N * j + PD_X] = rec[SPH_PD_N * j + PD_Y] = 1e300;
        nk++;
      }
    sph_rates_compute(SPH_RATES_IN(s), b, e);
    memcpy(a1, p->a[0], n * sizeof(double));
    memcpy(a1 + n, p->a[1], n * sizeof(double));
    nk = 0;
    for (size_t j = 0; j < n; j++)
      if (p->kind[j] == sph_kind_wall && p->wall[j] == w && nk < 20000) {
        rec[SPH_PD_N * j + PD_X] = keep[2 * nk];
        rec[SPH_PD_N * j + PD_Y] = keep[2 * nk + 1];
        nk++;
      }
    double f[2] = {0, 0}, scale = 0;
    for (size_t i = b; i < e; i++) {
      if (p->kind[i] != sph_kind_soil) continue;
      for (int q = 0; q < 2; q++) {
        const double da = a0[q * n + i] - a1[q * n + i];
        f[q] -= p->mass[i] * da;
        scale += p->mass[i] * fabs(da);
      }
    }
    const double err = fmax(fabs(f[0] - d.wall_force[w][0]), fabs(f[1] - d.wall_force[w][1]));
    const double rel = scale > 0 ? err / scale : INFINITY;
    printf("    wall %d: wall_forces (%.9e, %.9e) N/m, from the rates (%.9e, %.9e): %.1e of "
           "%.3e\n", w, d.wall_force[w][0], d.wall_force[w][1], f[0], f[1], rel, scale);
    worst = fmax(worst, rel);
    smallest = fmin(smallest, scale);
  }
  const int ok = worst <= 1e-10 && smallest > 0 && rep > 0 && visc > 0;
  printf("  [%s] artificial stress %s: the force on each of %d walls = minus the rates' soil "
         "accelerations from its particles, to %.1e (tol 1e-10; %ld soil-wall pairs in the "
         "repulsion, %ld approaching)\n", ok ? "ok" : "FAIL", art ? "on" : "off", s->nwalls,
         worst, rep, visc);
  failures += !ok;
  free(a0);
  free(a1);
  scene_free(s);
}

int main(int argc, char **argv) {
  sandsph_register_plugins();
  int provided;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  char path[] = "/tmp/test_wall_forces_XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0 || write(fd, scene, strlen(scene)) != (ssize_t)strlen(scene)) return 2;
  close(fd);
  sph_set_quiet(1);
  check_scene(path, 0);
  check_scene(path, 1);
  unlink(path);
  printf("test_wall_forces: %s\n", failures ? "FAILED" : "all checks passed");
  MPI_Finalize();
  return failures ? 1 : 0;
}
