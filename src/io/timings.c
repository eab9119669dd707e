/* timings.json: the push stage's cost, for benchmarks. */
#include "sandsph/io/timings.h"

#include <omp.h>
#include <stdio.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/decomposition.h"

static const char *const phase_names[SPH_PHASE_N] = {"prepare", "halo", "rates", "update",
                                                           "reduction"};

/* tasks.rank<R>.csv: the tasks of the traced steps ([parallel]
 * trace_steps), times in s from the first traced task of any rank. */
static void trace_write(struct sph_sim *s, struct sph_output *out) {
  const struct sph_tasks *tk = &s->par.tasks;
  if (!s->cfg.trace_steps) return;
  const size_t n = tk->trace_n < tk->trace_cap ? tk->trace_n : tk->trace_cap;
  double t_first = 1e300;
  for (size_t i = 0; i < n; i++)
    if (tk->trace[i].t0 < t_first) t_first = tk->trace[i].t0;
  MPI_Allreduce(MPI_IN_PLACE, &t_first, 1, MPI_DOUBLE, MPI_MIN, s->comm);
  char path[SPH_PATH_MAX + 48];
  snprintf(path, sizeof path, "%s/tasks.rank%d.csv", output_dir(out), s->rank);
  FILE *f = fopen(path, "w");
  if (!f) {
    sph_message("warning: cannot write %s", path);
    return;
  }
  fprintf(f, "step,rank,thread,phase,block,t0_s,t1_s\n");
  for (size_t i = 0; i < n; i++) {
    const struct sph_task_event *e = &tk->trace[i];
    fprintf(f, "%ld,%d,%d,%s,%d,%.9f,%.9f\n", e->step, s->rank, e->thread, phase_names[e->phase],
            e->block, e->t0 - t_first, e->t1 - t_first);
  }
  if (tk->trace_n > tk->trace_cap)
    sph_message("warning: rank %d traced %zu of %zu tasks (the trace is full)", s->rank,
                tk->trace_cap, tk->trace_n);
  fclose(f);
}

/* Per rank and thread: seconds in each phase's tasks and idle (inside the
 * step's task graph but running none: waiting for a dependency or a halo),
 * gathered to rank 0 (ranks may run different thread counts). */
static double *gather_threads(struct sph_sim *s, int *nt_max) {
  const struct sph_tasks *tk = &s->par.tasks;
  int nt = tk->nthreads;
  MPI_Allreduce(&nt, nt_max, 1, MPI_INT, MPI_MAX, s->comm);
  const int per = *nt_max * (SPH_PHASE_N + 1);
  double *mine = sph_calloc((size_t)per, sizeof(double));
  for (int t = 0; t < nt; t++) {
    double busy = 0.0;
    for (int q = 0; q < SPH_PHASE_N; q++) {
      mine[t * (SPH_PHASE_N + 1) + q] = tk->busy[t][q];
      busy += tk->busy[t][q];
    }
    const double idle = tk->busy[t][SPH_PHASE_N] - busy;
    mine[t * (SPH_PHASE_N + 1) + SPH_PHASE_N] = idle > 0.0 ? idle : 0.0;
  }
  double *all = s->rank == 0 ? sph_calloc((size_t)per * s->nranks, sizeof(double)) : NULL;
  MPI_Gather(mine, per, MPI_DOUBLE, all, per, MPI_DOUBLE, 0, s->comm);
  free(mine);
  return all;
}

/* timings.json: the push stage's cost, for benchmarks. Times are the
 * maximum and mean over ranks; halo = time in the halo tasks (posting,
 * testing, unpacking; a blocking wait only where the poll gave up),
 * reduction = the step's Allreduce (waiting for the slowest rank
 * included; with [parallel] overlap_reduction what is left of it: its
 * start, its completing task, a settle's wait; steps_overlapped: the steps that went
 * ahead during the previous step's reduction, steps_redone: those done
 * again after it found the lists stale), compute = the rest of the step, rebuild = neighbour
 * rebuilds, migration and re-splits; per rank and thread, the seconds in
 * each phase's tasks and idle inside the task graph. */
void timings_write(struct sph_sim *s, struct sph_output *out, double wall, double pps,
                   long migrated) {
  double t[4] = {s->timers.halo, s->timers.compute, s->timers.rebuild, s->timers.reduction},
         tmax[4], tsum[4];
  MPI_Allreduce(t, tmax, 4, MPI_DOUBLE, MPI_MAX, s->comm);
  MPI_Allreduce(t, tsum, 4, MPI_DOUBLE, MPI_SUM, s->comm);
  double bytes = s->par.halo.bytes_sent, bytes_sum;
  MPI_Allreduce(&bytes, &bytes_sum, 1, MPI_DOUBLE, MPI_SUM, s->comm);
  double imb = s->nranks > 1 ? decomposition_imbalance(s) : 0.0;
  double rank_t[4] = {s->timers.halo, s->timers.compute, s->timers.rebuild, s->timers.reduction};
  double *ranks_t = s->rank == 0 ? sph_calloc(4 * (size_t)s->nranks, sizeof(double)) : NULL;
  MPI_Gather(rank_t, 4, MPI_DOUBLE, ranks_t, 4, MPI_DOUBLE, 0, s->comm);
  int nt_max;
  double *threads = gather_threads(s, &nt_max);
  trace_write(s, out);
  if (s->rank != 0) return;
  char path[SPH_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/timings.json", output_dir(out));
  FILE *f = fopen(path, "w");
  if (!f) {
    sph_message("warning: cannot write %s", path);
    free(ranks_t);
    free(threads);
    return;
  }
  fprintf(f, "{\n  \"ranks\": %d,\n  \"threads\": %d,\n  \"particles\": %lld,\n"
             "  \"steps\": %ld,\n  \"wall_s\": %.6g,\n  \"particle_steps_per_s\": %.6g,\n"
             "  \"halo_s_max\": %.6g,\n  \"halo_s_mean\": %.6g,\n"
             "  \"reduction_s_max\": %.6g,\n  \"reduction_s_mean\": %.6g,\n"
             "  \"compute_s_max\": %.6g,\n  \"compute_s_mean\": %.6g,\n"
             "  \"rebuild_s_max\": %.6g,\n  \"rebuilds\": %ld,\n  \"migrations\": %ld,\n"
             "  \"rebalances\": %ld,\n  \"imbalance\": %.6g,\n"
             "  \"halo_bytes_per_step\": %.6g,\n"
             "  \"snapshots\": %ld,\n  \"snapshot_s\": %.6g,\n"
             "  \"checkpoints\": %ld,\n  \"checkpoint_s\": %.6g,\n"
             "  \"steps_overlapped\": %ld,\n  \"steps_redone\": %ld,\n",
          s->nranks, omp_get_max_threads(), (long long)(s->n_soil_global + s->n_wall_global),
          s->step, wall, pps, tmax[0], tsum[0] / s->nranks, tmax[3], tsum[3] / s->nranks, tmax[1],
          tsum[1] / s->nranks, tmax[2], s->rebuilds, migrated, s->par.rebalances, imb,
          s->step > 0 ? bytes_sum / s->step : 0.0, (long)output_snapshot_count(out), s->timers.snap,
          s->timers.n_ckpt, s->timers.ckpt, s->par.tasks.overlapped, s->par.tasks.redone);
  fprintf(f, "  \"per_rank\": [");
  for (int r = 0; r < s->nranks; r++) {
    const double *rt = ranks_t + 4 * r;
    fprintf(f, "%s\n    {\"rank\": %d, \"halo_s\": %.6g, \"compute_s\": %.6g, "
               "\"rebuild_s\": %.6g, \"reduction_s\": %.6g, \"threads\": [",
            r ? "," : "", r, rt[0], rt[1], rt[2], rt[3]);
    for (int th = 0; th < nt_max; th++) {
      const double *q = threads + ((size_t)r * nt_max + th) * (SPH_PHASE_N + 1);
      fprintf(f, "%s\n      {", th ? "," : "");
      for (int k = 0; k < SPH_PHASE_N; k++) fprintf(f, "\"%s_s\": %.6g, ", phase_names[k], q[k]);
      fprintf(f, "\"idle_s\": %.6g}", q[SPH_PHASE_N]);
    }
    fprintf(f, "]}");
  }
  fprintf(f, "\n  ]\n}\n");
  fclose(f);
  free(ranks_t);
  free(threads);
}
