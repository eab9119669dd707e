/* timings.json: the push stage's cost, for benchmarks. */
#include "sandsph/io/timings.h"

#include <omp.h>
#include <stdio.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/decomposition.h"

/* timings.json: the push stage's cost, for benchmarks. Times are the
 * maximum and mean over ranks; halo = time inside halo messages (waiting
 * for the neighbour included), compute = the passes, rebuild = neighbour
 * rebuilds, migration and re-splits. */
void timings_write(struct sph_sim *s, struct sph_output *out, double wall, double pps,
                   long migrated) {
  double t[3] = {s->timers.halo, s->timers.compute, s->timers.rebuild}, tmax[3], tsum[3];
  MPI_Allreduce(t, tmax, 3, MPI_DOUBLE, MPI_MAX, s->comm);
  MPI_Allreduce(t, tsum, 3, MPI_DOUBLE, MPI_SUM, s->comm);
  double bytes = s->par.halo.bytes_sent, bytes_sum;
  MPI_Allreduce(&bytes, &bytes_sum, 1, MPI_DOUBLE, MPI_SUM, s->comm);
  double imb = s->nranks > 1 ? decomposition_imbalance(s) : 0.0;
  if (s->rank != 0) return;
  char path[SPH_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/timings.json", output_dir(out));
  FILE *f = fopen(path, "w");
  if (!f) {
    sph_message("warning: cannot write %s", path);
    return;
  }
  fprintf(f, "{\n  \"ranks\": %d,\n  \"threads\": %d,\n  \"particles\": %lld,\n"
             "  \"steps\": %ld,\n  \"wall_s\": %.6g,\n  \"particle_steps_per_s\": %.6g,\n"
             "  \"halo_s_max\": %.6g,\n  \"halo_s_mean\": %.6g,\n"
             "  \"compute_s_max\": %.6g,\n  \"compute_s_mean\": %.6g,\n"
             "  \"rebuild_s_max\": %.6g,\n  \"rebuilds\": %ld,\n  \"migrations\": %ld,\n"
             "  \"rebalances\": %ld,\n  \"imbalance\": %.6g,\n"
             "  \"halo_bytes_per_step\": %.6g,\n"
             "  \"snapshots\": %ld,\n  \"snapshot_s\": %.6g,\n"
             "  \"checkpoints\": %ld,\n  \"checkpoint_s\": %.6g\n}\n",
          s->nranks, omp_get_max_threads(), (long long)(s->n_soil_global + s->n_wall_global),
          s->step, wall, pps, tmax[0], tsum[0] / s->nranks, tmax[1], tsum[1] / s->nranks,
          tmax[2], s->rebuilds, migrated, s->par.rebalances, imb,
          s->step > 0 ? bytes_sum / s->step : 0.0, (long)output_snapshot_count(out), s->timers.snap,
          s->timers.n_ckpt, s->timers.ckpt);
  fclose(f);
}

