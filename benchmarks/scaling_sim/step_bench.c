/* step_bench: the time of the real step (parallel/step.c, unchanged) on a
 * fresh scene, per rank, without I/O: links only the modules below io, so
 * that the same source builds against Open MPI and against SimGrid's SMPI
 * (meson -Dsmpi=true, CC=smpicc; benchmarks/scaling_sim/README.md).
 *
 *   step_bench SCENE.ini [--set s.key=value ...] [--warmup N] [--steps M] [--flush-mb F]
 *              [--csv FILE]
 *
 * Builds the scene as `sandsph run` does (scene/setup.c) in its push stage
 * (gravity on, the mobile walls moving from t = 0; no geostatic stage: the
 * scene's own [geostatic] is ignored), takes N steps (default 3), zeroes
 * the step timers, then times M steps (default 10) between two barriers.
 * Rank 0 writes one CSV row per rank (stdout, or FILE):
 *   rank,ranks,threads,particles,s_per_step,compute,halo,rebuild,steps,rebuilds,cpu_s_per_step,
 *   setup_s,columns,rebuild_call_s,ranks_y,reduction
 * particles: the rank's owned ones after the timed steps; s_per_step: the
 * rank's MPI_Wtime between the barriers / M; compute, halo, rebuild: the
 * step's phase timers (s->timers) per step; cpu_s_per_step: the process's
 * CPU time per step (a real run on a loaded machine: what SMPI, which
 * times its bursts in CPU time, compares with). Under SMPI MPI_Wtime and
 * clock_gettime are the simulated clock. setup_s: the rank's time in
 * scene_setup (every rank builds the global scene and keeps its columns);
 * columns: the cell columns of the domain; ranks_y: the ranks along y of
 * the decomposition ([parallel] ranks_y, or its automatic choice);
 * reduction: the step's Allreduce per step (the wait for the slowest
 * rank included);
 * rebuild_call_s: one neighbour rebuild (halo_rebuild: migration, sort,
 * lists) called after the timed steps, between barriers, as the step calls
 * it when the particles have moved half the skin (every ~300 steps in a
 * push, docs/performance.md; a fresh scene's first steps have none). Exit 2 on bad input (file:line
 * from config_load). */
#include <mpi.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sandsph/config/config.h"
#include "sandsph/core/error.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/parallel/stage_step.h"
#include "sandsph/parallel/step.h"
#include "sandsph/scene/setup.h"

enum { NCOL = 11 }; /* particles, s_per_step, compute, halo, rebuild, steps, rebuilds, cpu, setup,
                     * rebuild call, reduction */

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int usage(const char *msg) {
  if (sph_rank() == 0)
    fprintf(stderr, "step_bench: %s\nusage: step_bench SCENE.ini [--set s.key=value ...] "
                    "[--warmup N] [--steps M] [--flush-mb F] [--csv FILE]\n", msg);
  MPI_Finalize();
  return sph_exit_bad_input;
}

static int count_arg(const char *a, long *v) {
  char *end;
  *v = strtol(a, &end, 10);
  return *end == 0 && *v >= 0;
}

int main(int argc, char **argv) {
  sandsph_register_plugins();
  int provided;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  const char *scene = NULL, *csv = NULL;
  char **sets = malloc((size_t)argc * sizeof *sets);
  int nset = 0;
  long warmup = 3, steps = 10, flush_mb = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--set") && i + 1 < argc)
      sets[nset++] = argv[++i];
    else if (!strcmp(a, "--warmup") && i + 1 < argc) {
      if (!count_arg(argv[++i], &warmup)) return usage("--warmup needs a count >= 0");
    } else if (!strcmp(a, "--steps") && i + 1 < argc) {
      if (!count_arg(argv[++i], &steps) || steps < 1) return usage("--steps needs a count >= 1");
    } else if (!strcmp(a, "--flush-mb") && i + 1 < argc) {
      if (!count_arg(argv[++i], &flush_mb)) return usage("--flush-mb needs a size in MB >= 0");
    } else if (!strcmp(a, "--csv") && i + 1 < argc)
      csv = argv[++i];
    else if (a[0] == '-' || scene)
      return usage("unknown or repeated argument");
    else
      scene = a;
  }
  if (!scene) return usage("missing SCENE.ini");
  /* SMPI provides MPI_THREAD_SINGLE: with one OpenMP thread per rank every
   * MPI call is made by that thread, so the step's serialised path is safe
   * and is the one timed (the same path as a real run). More threads need
   * the level the step asks for. */
  const int nthreads = omp_get_max_threads();
  if (provided < MPI_THREAD_SERIALIZED && nthreads > 1)
    return usage("the MPI library provides less than MPI_THREAD_SERIALIZED: "
                 "run with OMP_NUM_THREADS=1");
  sph_set_quiet(1);
  static struct sph_config cfg;
  if (config_load(&cfg, scene, nset, sets, sph_rank() == 0 ? stderr : NULL)) {
    MPI_Finalize();
    return sph_exit_bad_input;
  }
  cfg.geostatic_enabled = 0; /* a fresh scene's push steps */
  static struct sph_sim sim;
  struct sph_sim *s = &sim;
  const double ts0 = MPI_Wtime();
  if (scene_setup(s, &cfg, MPI_COMM_WORLD, 1)) {
    MPI_Finalize();
    return sph_exit_bad_input;
  }
  const double setup_s = MPI_Wtime() - ts0;
  if (s->par.mpi_thread_level < MPI_THREAD_SERIALIZED) s->par.mpi_thread_level = MPI_THREAD_SERIALIZED;
  s->par.tasks.overlap = 1; /* as the push stage runs: [parallel] overlap_reduction decides */
  for (long k = 0; k < warmup; k++) stage_step(s);
  memset(&s->timers, 0, sizeof s->timers);
  const long rebuilds0 = s->rebuilds;
  MPI_Barrier(s->comm);
  const double c0 = cpu_now(), t0 = MPI_Wtime();
  /* --flush-mb F: F MB written between steps (outside the step's timers),
   * so every step starts with its data out of the caches, as a simulated
   * rank's does under SMPI when the other ranks ran in between. */
  const size_t flush_n = (size_t)flush_mb << 17; /* doubles */
  double *flush = flush_n ? calloc(flush_n, sizeof *flush) : NULL;
  for (long k = 0; k < steps; k++) {
    for (size_t q = 0; q < flush_n; q++) flush[q] += 1.0;
    stage_step(s);
  }
  step_settle(s); /* the last step's reduction is part of the timed steps */
  const double t1 = MPI_Wtime(), c1 = cpu_now();
  free(flush);
  MPI_Barrier(s->comm);
  const long rebuilds1 = s->rebuilds;
  const double tr0 = MPI_Wtime();
  halo_rebuild(s);
  const double rebuild_call_s = MPI_Wtime() - tr0;
  MPI_Barrier(s->comm);

  const double row[NCOL] = {(double)(sim_owned_end(s) - sim_owned_begin(s)),
                            (t1 - t0) / steps,
                            s->timers.compute / steps,
                            s->timers.halo / steps,
                            s->timers.rebuild / steps,
                            (double)steps,
                            (double)(rebuilds1 - rebuilds0),
                            (c1 - c0) / steps,
                            setup_s,
                            rebuild_call_s,
                            s->timers.reduction / steps};
  double *all = s->rank == 0 ? malloc((size_t)s->nranks * NCOL * sizeof *all) : NULL;
  MPI_Gather(row, NCOL, MPI_DOUBLE, all, NCOL, MPI_DOUBLE, 0, s->comm);
  int rc = 0;
  if (s->rank == 0) {
    FILE *f = csv ? fopen(csv, "w") : stdout;
    if (!f) {
      fprintf(stderr, "step_bench: cannot write %s\n", csv);
      rc = 1;
    } else {
      fprintf(f, "rank,ranks,threads,particles,s_per_step,compute,halo,rebuild,steps,rebuilds,"
                 "cpu_s_per_step,setup_s,columns,rebuild_call_s,ranks_y,reduction\n");
      for (int r = 0; r < s->nranks; r++) {
        const double *v = all + (size_t)r * NCOL;
        fprintf(f, "%d,%d,%d,%.0f,%.9e,%.9e,%.9e,%.9e,%.0f,%.0f,%.9e,%.6e,%d,%.6e,%d,%.9e\n", r,
                s->nranks, nthreads, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8],
                s->grid.ncx, v[9], s->par.dec.py, v[10]);
      }
      if (f != stdout) fclose(f);
    }
    free(all);
  }
  scene_free(s);
  free(sets);
  MPI_Finalize();
  return rc;
}
