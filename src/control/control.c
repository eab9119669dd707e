/* Control between steps: signals, wall-clock limits and the checkpoint
 * cadence. The flags are sampled on every rank and MAX-reduced (a signal
 * on any rank, rank 0's clock), so every rank decides the same. */
#include "sandsph/control/control.h"

#include <math.h>
#include <signal.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/io/checkpoint.h"
#include "sandsph/parallel/step.h"

static volatile sig_atomic_t signal_received = 0;

/* This rank's part of the control flags (MAX-reduced): a signal on any
 * rank; the wall-clock limits on rank 0's clock. */
static void control_local(const struct sph_sim *s, struct sph_control_flags *f) {
  const struct sph_config *c = &s->cfg;
  double now = MPI_Wtime();
  *f = (struct sph_control_flags){.signal = signal_received != 0};
  if (s->rank == 0) {
    f->wall_limit = c->max_wall_time > 0 && now - s->cadence.wall_start >= c->max_wall_time;
    f->ckpt_wall_due = c->ckpt_wall > 0 && now - s->cadence.wall_last_ckpt >= c->ckpt_wall;
    f->snap_wall_due = c->snapshot_wall > 0 && now - s->cadence.wall_last_snap >= c->snapshot_wall;
  }
}

void control_attach(struct sph_sim *s) { s->ctl.sample = control_local; }

static void on_signal(int sig) { signal_received = sig; }

void control_install_signal_handlers(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  /* TERM: kill, scancel, a time limit; INT: Ctrl-C; HUP: a closed
   * terminal; USR1/USR2: what mpiexec forwards to the ranks at once
   * (docs/cluster.md) */
  const int sigs[] = {SIGTERM, SIGINT, SIGHUP, SIGUSR1, SIGUSR2};
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) sigaction(sigs[i], &sa, NULL);
}

/* Cadence decisions that depend on a clock or a signal, agreed by all
 * ranks (rank 0's clock, any rank's signal) at every step. */
static void control_flags(struct sph_sim *s) {
  struct sph_control_flags f;
  /* reduced with the step, or with the one before while the step's own
   * reduction is in flight (parallel/step.c: a stop acts one step later) */
  const long lag = s->par.tasks.red_pending ? 1 : 0;
  if (s->ctl.step == s->total_steps - lag && s->total_steps > lag) {
    f = s->ctl.flags;
  } else {
    control_local(s, &f);
    MPI_Allreduce(MPI_IN_PLACE, &f, (int)(sizeof f / sizeof(double)), MPI_DOUBLE, MPI_MAX,
                  s->comm);
  }
  if (f.signal > 0 || f.wall_limit > 0) {
    if (!s->ctl.stop_requested)
      sph_message("%s: writing a checkpoint and stopping at step %ld",
                  f.signal > 0 ? "signal received" : "run.max_wall_time reached", s->total_steps);
    s->ctl.stop_requested = 1;
  }
  s->cadence.ckpt_due = f.ckpt_wall_due > 0;
  s->cadence.snap_wall_due = f.snap_wall_due > 0;
}

void control_cadence_advance(double *next, double x, double slack, double interval) {
  for (int k = 0; k < 1000 && *next <= x + slack; k++) *next += interval;
  if (*next <= x + slack) *next = nextafter(x + slack, INFINITY);
}

/* After every step of either stage: checkpoints by steps, push time and
 * wall clock, and the stop request. */
void control_after_step(struct sph_sim *s, struct sph_output *out) {
  const struct sph_config *c = &s->cfg;
  control_flags(s);
  if (!out) return;
  int due = s->ctl.stop_requested || s->cadence.ckpt_due ||
            (c->ckpt_steps > 0 && s->total_steps - s->cadence.last_ckpt_step >= c->ckpt_steps) ||
            (c->ckpt_time > 0 && s->stage == sph_stage_push && s->time >= s->cadence.next_ckpt_time);
  if (!due) return;
  step_settle(s); /* the checkpoint holds the step's reduced results and rebuilt lists */
  if (c->ckpt_time > 0) control_cadence_advance(&s->cadence.next_ckpt_time, s->time, 0.0, c->ckpt_time);
  double t0 = MPI_Wtime();
  s->cadence.series_rows = output_series_rows(out);
  if (checkpoint_write(s, output_dir(out), output_config_text(out))) { /* every rank knows */
    char why[SPH_PATH_MAX + 160];
    snprintf(why, sizeof why, "stopping at step %ld: the checkpoint could not be written; the "
             "previous checkpoint in %s/checkpoints is intact", s->total_steps, output_dir(out));
    sph_fail_all(s->rank == 0 ? why : NULL);
  }
  s->timers.output += MPI_Wtime() - t0;
  s->timers.ckpt += MPI_Wtime() - t0;
  s->timers.n_ckpt++;
  s->cadence.wall_last_ckpt = MPI_Wtime();
}

