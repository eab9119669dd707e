/* A run: set-up, the explicit step, and the push stage with its output
 * cadence. The geostatic stage is in geostatic.c. */
#include "sandsph/simulation.h"

#include <math.h>
#include <omp.h>
#include <signal.h>
#include <string.h>

#include "sandsph/checkpoint.h"
#include "sandsph/error.h"
#include "sandsph/geostatic.h"
#include "sandsph/output.h"
#include "sandsph/progress.h"

static void walls_init(struct sph_sim *s) {
  const struct sph_config *c = &s->cfg;
  const double cx = 0.5 * (c->domain[0] + c->domain[1]), cy = 0.5 * (c->domain[2] + c->domain[3]);
  s->nwalls = c->nwalls;
  for (int w = 0; w < c->nwalls; w++) {
    const struct sph_wall_config *wc = &c->walls[w];
    struct sph_wall *rw = &s->walls[w];
    memset(rw, 0, sizeof *rw);
    rw->velocity[0] = wc->velocity[0];
    rw->velocity[1] = wc->velocity[1];
    rw->ramp_time = wc->ramp_time;
    rw->slip = wc->slip;
    rw->mobile = wc->velocity[0] != 0.0 || wc->velocity[1] != 0.0;
    if (wc->shape == sph_shape_box) {
      const double dx = c->spacing;
      rw->is_box = wc->box[1] - wc->box[0] > 2.9 * dx && wc->box[3] - wc->box[2] > 2.9 * dx;
      for (int q = 0; q < 4; q++) rw->box[q] = wc->box[q];
      double bw = wc->box[1] - wc->box[0], bh = wc->box[3] - wc->box[2];
      if (bw >= bh) rw->normal[1] = cy > 0.5 * (wc->box[2] + wc->box[3]) ? 1.0 : -1.0;
      else rw->normal[0] = cx > 0.5 * (wc->box[0] + wc->box[1]) ? 1.0 : -1.0;
    } else {
      double tx = wc->segment[2] - wc->segment[0], ty = wc->segment[3] - wc->segment[1];
      double len = sqrt(tx * tx + ty * ty);
      double nx = -ty / len, ny = tx / len; /* left side; soil is opposite */
      if (wc->side == sph_wall_side_right) { nx = -nx; ny = -ny; }
      rw->normal[0] = -nx;
      rw->normal[1] = -ny;
    }
  }
}

/* Tilting-table runs turn gravity during the push stage; push time t. */
void simulation_set_gravity(struct sph_sim *s, double t) {
  const struct sph_config *c = &s->cfg;
  double deg = c->gravity_tilt + c->gravity_tilt_rate * t;
  if (c->gravity_tilt_rate != 0.0 && fabs(deg) > c->gravity_tilt_max)
    deg = copysign(c->gravity_tilt_max, deg);
  const double tilt = deg * M_PI / 180.0;
  s->g[0] = c->gravity * sin(tilt);
  s->g[1] = -c->gravity * cos(tilt);
}

int simulation_init(struct sph_sim *s, const struct sph_config *cfg, MPI_Comm comm, int quiet) {
  memset(s, 0, sizeof *s);
  s->cfg = *cfg;
  s->comm = comm;
  s->quiet = quiet;
  MPI_Comm_rank(comm, &s->rank);
  MPI_Comm_size(comm, &s->nranks);
  particles_init(&s->p);
  s->nmat = cfg->nmaterials;
  s->c_max = 0.0;
  for (int m = 0; m < cfg->nmaterials; m++) {
    const struct sph_material_config *mc = &cfg->materials[m];
    struct sph_material *mat = &s->mat[m];
    dp_params_from_mohr_coulomb(&mat->dp, mc->young, mc->poisson, mc->friction, mc->dilation,
                                mc->cohesion, mc->dp_match);
    mat->rho0 = mc->density;
    mat->c_p = sqrt((mat->dp.K + 4.0 * mat->dp.G / 3.0) / mc->density);
    if (mat->c_p > s->c_max) s->c_max = mat->c_p;
  }
  s->spacing = cfg->spacing;
  s->h = cfg->h_over_spacing * cfg->spacing;
  kernel_init(&s->kern, cfg->kernel, 2, s->h);
  simulation_set_gravity(s, 0.0);
  s->wall_rho = cfg->materials[0].density;
  s->skin = s->kern.support * cfg->neighbour_skin;
  grid_init(&s->grid, cfg->domain, s->kern.support + s->skin, cfg->periodic_x);
  walls_init(s);
  int nerr = 0;
  scene_build(s, &nerr);
  if (nerr) return nerr;
  halo_rebuild(s);
  double ylo = 1e300, yhi = -1e300;
  for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++)
    if (s->p.kind[i] == sph_kind_soil) {
      if (s->p.x[1][i] < ylo) ylo = s->p.x[1][i];
      if (s->p.x[1][i] > yhi) yhi = s->p.x[1][i];
    }
  yhi = -yhi;
  MPI_Allreduce(MPI_IN_PLACE, &ylo, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(MPI_IN_PLACE, &yhi, 1, MPI_DOUBLE, MPI_MIN, comm);
  s->domain_height = -yhi - ylo + s->spacing;
  MPI_Query_thread(&s->mpi_thread_level);
  s->task_deps = sph_calloc(3 * ((size_t)s->grid.ncx + 2), 1);
  s->task_maxima = sph_calloc((size_t)s->grid.ncx + 1, sizeof *s->task_maxima);
  s->stage = cfg->geostatic_enabled ? sph_stage_geostatic : sph_stage_push;
  walls_set_motion(s, 0.0, &s->shortening);
  return 0;
}

void simulation_free(struct sph_sim *s) {
  particles_free(&s->p);
  grid_free(&s->grid);
  halo_free(&s->halo);
  free(s->col_bounds);
  free(s->task_deps);
  free(s->task_maxima);
  s->col_bounds = NULL;
}

/* A NaN, an Inf or a particle outside the domain stops every rank with the
 * step, the particle and the reason. */
static void check_state(struct sph_sim *s) {
  const struct sph_particles *p = &s->p;
  const double *dom = s->cfg.domain;
  for (size_t i = sim_owned_begin(s); i < sim_owned_end(s); i++) {
    if (p->kind[i] != sph_kind_soil) continue;
    const char *why = NULL;
    double sum = p->x[0][i] + p->x[1][i] + p->v[0][i] + p->v[1][i] + p->rho[i] +
                 p->sig[S_XX][i] + p->sig[S_YY][i] + p->sig[S_ZZ][i] + p->sig[S_XY][i];
    if (!isfinite(sum)) why = "a NaN or Inf in its position, velocity, density or stress";
    else if (p->x[1][i] < dom[2] || p->x[1][i] > dom[3] ||
             (!s->cfg.periodic_x && (p->x[0][i] < dom[0] || p->x[0][i] > dom[1])))
      why = "it left the domain";
    if (why)
      sph_error("numerical blow-up at step %ld (t = %g s, dt = %g s): particle %lld at "
                "(%g, %g) with velocity (%g, %g) m/s: %s. Reduce [time] cfl or check "
                "the scene.", s->total_steps, s->time, s->dt, (long long)p->gid[i],
                p->x[0][i], p->x[1][i], p->v[0][i], p->v[1][i], why);
  }
}

/* Particle range of task block k (blocks of owned cell columns). */
static void block_range(const struct sph_sim *s, int k, int nb, size_t *b, size_t *e) {
  const struct sph_grid *g = &s->grid;
  const int ncol = g->col_hi - g->col_lo;
  const int c0 = (int)((long)k * ncol / nb), c1 = (int)((long)(k + 1) * ncol / nb);
  *b = g->cell_start[(c0 + 1) * g->ncy];
  *e = g->cell_start[(c1 + 1) * g->ncy];
}

static int task_block_count(const struct sph_sim *s) {
  const int ncol = s->grid.col_hi - s->grid.col_lo;
  int nb = s->cfg.task_blocks > 0 ? s->cfg.task_blocks : 4 * omp_get_max_threads();
  if (nb > ncol) nb = ncol;
  return nb < 1 ? 1 : nb;
}

/* Largest squared displacement since the rebuild, speed and acceleration
 * of the owned particles of [b, e). */
static void block_maxima(const struct sph_particles *p, size_t b, size_t e, double mx[3]) {
  mx[0] = mx[1] = mx[2] = 0.0;
  for (size_t i = b; i < e; i++) {
    double dx = p->x[0][i] - p->xr[0][i], dy = p->x[1][i] - p->xr[1][i];
    double d2 = dx * dx + dy * dy;
    if (d2 > mx[0]) mx[0] = d2;
    if (p->kind[i] != sph_kind_soil) continue;
    double v2 = p->v[0][i] * p->v[0][i] + p->v[1][i] * p->v[1][i];
    double a2 = p->a[0][i] * p->a[0][i] + p->a[1][i] * p->a[1][i];
    if (v2 > mx[1]) mx[1] = v2;
    if (a2 > mx[2]) mx[2] = a2;
  }
}

static volatile sig_atomic_t signal_received = 0;

/* This rank's part of the control flags (MAX-reduced): a signal on any
 * rank; the wall-clock limits on rank 0's clock. */
static void control_local(const struct sph_sim *s, double f[4]) {
  const struct sph_config *c = &s->cfg;
  double now = MPI_Wtime();
  f[0] = signal_received != 0;
  f[1] = f[2] = f[3] = 0.0;
  if (s->rank == 0) {
    f[1] = c->max_wall_time > 0 && now - s->wall_start >= c->max_wall_time;
    f[2] = c->ckpt_wall > 0 && now - s->wall_last_ckpt >= c->ckpt_wall;
    f[3] = c->snapshot_wall > 0 && now - s->wall_last_snap >= c->snapshot_wall;
  }
}

/* One step as OpenMP tasks over blocks of cell columns. The halo of the
 * state is posted first; interior blocks extrapolate wall stresses while
 * it is in flight; the two edge blocks wait for it. Dependencies follow
 * the stencil (a block reads its two neighbour blocks), so the update of a
 * block waits until its neighbours have finished reading it. Each particle
 * is computed by one task with the same operations in the same order:
 * results do not depend on the number of threads. */
void simulation_step(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  const int nb = task_block_count(s);
  const int mpi_in_tasks = s->mpi_thread_level >= MPI_THREAD_SERIALIZED;
  char *dep_ext = s->task_deps, *dep_rates = s->task_deps + (nb + 2),
       *dep_int = s->task_deps + 2 * (nb + 2);
  (void)dep_ext; (void)dep_rates;
  char tok_state = 0, tok_walls = 0, tok_mpi = 0;
  double (*mx)[3] = s->task_maxima;
  double t_halo = 0.0;
  double t0 = MPI_Wtime();
  s->dt = timestep_compute(s);
  if (!mpi_in_tasks) { /* MPI only from the main thread: stages in sequence */
    const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
    halo_exchange(s, halo_state);
    double t1 = MPI_Wtime();
    walls_extrapolate(s, b, e);
    double t2 = MPI_Wtime();
    halo_exchange(s, halo_walls);
    t_halo = (t1 - t0) + (MPI_Wtime() - t2);
    artificial_stress_compute(s, 0, p->n);
    sph_rates_compute(s, b, e);
    integrate_advance(s, b, e);
    block_maxima(p, b, e, mx[0]);
    for (int k = 1; k < nb; k++) mx[k][0] = mx[k][1] = mx[k][2] = 0.0;
  } else {
  halo_post(s, halo_state);
  t_halo += MPI_Wtime() - t0;
  (void)tok_state; (void)tok_walls; (void)tok_mpi; (void)dep_int;
#pragma omp parallel
#pragma omp single
  {
#pragma omp task depend(out : tok_state) depend(inout : tok_mpi) shared(t_halo) priority(10)
    {
      double tw = MPI_Wtime();
      halo_wait(s, halo_state);
      t_halo += MPI_Wtime() - tw;
    }
    for (int k = 0; k < nb; k++) {
      const int edge = k == 0 || k == nb - 1;
      if (edge) {
#pragma omp task depend(in : tok_state) depend(out : dep_ext[k + 1]) priority(5)
        {
          size_t b, e;
          block_range(s, k, nb, &b, &e);
          walls_extrapolate(s, b, e);
          artificial_stress_compute(s, b, e);
        }
      } else {
#pragma omp task depend(out : dep_ext[k + 1])
        {
          size_t b, e;
          block_range(s, k, nb, &b, &e);
          walls_extrapolate(s, b, e);
          artificial_stress_compute(s, b, e);
        }
      }
    }
#pragma omp task depend(in : dep_ext[1], dep_ext[nb]) depend(out : tok_walls) \
    depend(inout : tok_mpi) shared(t_halo) priority(10)
    {
      double tw = MPI_Wtime();
      halo_exchange(s, halo_walls);
      t_halo += MPI_Wtime() - tw;
      const struct sph_halo *h = &s->halo;
      artificial_stress_compute(s, h->recv_begin[0], h->recv_end[0]);
      artificial_stress_compute(s, h->recv_begin[1], h->recv_end[1]);
    }
    /* every block waits for the wall halo: letting interior blocks run
     * first delays this rank's wall messages and the neighbour waits
     * (measured: 2 ranks 6.1 -> 4.8 x 10^6 particle-steps/s) */
    for (int k = 0; k < nb; k++) {
#pragma omp task depend(in : dep_ext[k], dep_ext[k + 1], dep_ext[k + 2], tok_walls) \
    depend(out : dep_rates[k + 1])
      {
        size_t b, e;
        block_range(s, k, nb, &b, &e);
        sph_rates_compute(s, b, e);
      }
    }
    for (int k = 0; k < nb; k++) {
#pragma omp task depend(in : dep_rates[k], dep_rates[k + 1], dep_rates[k + 2]) \
    depend(out : dep_int[k + 1])
      {
        size_t b, e;
        block_range(s, k, nb, &b, &e);
        integrate_advance(s, b, e);
        block_maxima(p, b, e, mx[k]);
      }
    }
  }
  }
  if (s->stage == sph_stage_push) s->time += s->dt;
  if (s->cfg.gravity_tilt_rate != 0.0) simulation_set_gravity(s, s->time);
  walls_set_motion(s, s->time, &s->shortening);
  double m[3] = {0, 0, 0};
  for (int k = 0; k < nb; k++)
    for (int q = 0; q < 3; q++)
      if (mx[k][q] > m[q]) m[q] = mx[k][q];
  check_state(s);
  double t4 = MPI_Wtime();
  double red[7] = {m[0], m[1], m[2]};
  control_local(s, red + 3);
  MPI_Allreduce(MPI_IN_PLACE, red, 7, MPI_DOUBLE, MPI_MAX, s->comm);
  for (int q = 0; q < 3; q++) m[q] = red[q];
  for (int q = 0; q < 4; q++) s->control[q] = red[3 + q];
  s->control_step = s->total_steps + 1;
  s->v_max = sqrt(m[1]);
  s->a_max = sqrt(m[2]);
  s->step++;
  s->total_steps++;
  double t5 = MPI_Wtime();
  int rebuild = 2.0 * sqrt(m[0]) >= s->skin;
  /* The neighbour order is fixed at rebuilds, so every decomposition must
   * rebuild at the same steps: a balance check always rebuilds, on any
   * rank count, whether or not the split changes. */
  if (s->cfg.balance_interval > 0 && s->total_steps % s->cfg.balance_interval == 0) {
    if (decomposition_balance(s, s->cfg.balance_trigger)) s->rebalances++;
    rebuild = 1;
  }
  if (rebuild) halo_rebuild(s);
  double t6 = MPI_Wtime();
  s->t_halo += t_halo + (t5 - t4);
  s->t_compute += (t4 - t0) - t_halo;
  s->t_rebuild += t6 - t5;
}

/* timings.json: the push stage's cost, for benchmarks. Times are the
 * maximum and mean over ranks; halo = time inside halo messages (waiting
 * for the neighbour included), compute = the passes, rebuild = neighbour
 * rebuilds, migration and re-splits. */
static void write_timings(struct sph_sim *s, struct sph_output *out, double wall, double pps,
                          long migrated) {
  double t[3] = {s->t_halo, s->t_compute, s->t_rebuild}, tmax[3], tsum[3];
  MPI_Allreduce(t, tmax, 3, MPI_DOUBLE, MPI_MAX, s->comm);
  MPI_Allreduce(t, tsum, 3, MPI_DOUBLE, MPI_SUM, s->comm);
  double bytes = s->halo.bytes_sent, bytes_sum;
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
          tmax[2], s->rebuilds, migrated, s->rebalances, imb,
          s->step > 0 ? bytes_sum / s->step : 0.0, s->n_snap, s->t_snap, s->n_ckpt, s->t_ckpt);
  fclose(f);
}

static int push_done(const struct sph_sim *s, long max_steps) {
  const struct sph_config *c = &s->cfg;
  if (max_steps > 0 && s->step >= max_steps) return 1;
  if (c->max_steps > 0 && s->step >= c->max_steps) return 1;
  if (c->shortening > 0 && s->shortening >= c->shortening) return 1;
  if (c->end_time > 0 && s->time >= c->end_time) return 1;
  return 0;
}

static double push_fraction(const struct sph_sim *s, long max_steps) {
  const struct sph_config *c = &s->cfg;
  double f = -1;
  if (c->shortening > 0) f = s->shortening / c->shortening;
  if (c->end_time > 0 && s->time / c->end_time > f) f = s->time / c->end_time;
  long ms = max_steps > 0 ? max_steps : c->max_steps;
  if (ms > 0 && (double)s->step / ms > f) f = (double)s->step / ms;
  return f;
}

static void on_signal(int sig) { signal_received = sig; }

void simulation_install_signal_handlers(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGUSR1, &sa, NULL);
}

/* Cadence decisions that depend on a clock or a signal, agreed by all
 * ranks (rank 0's clock, any rank's signal) at every step. */
static void control_flags(struct sph_sim *s) {
  double f[4];
  if (s->control_step == s->total_steps && s->total_steps > 0) {
    for (int q = 0; q < 4; q++) f[q] = s->control[q]; /* reduced with the step */
  } else {
    control_local(s, f);
    MPI_Allreduce(MPI_IN_PLACE, f, 4, MPI_DOUBLE, MPI_MAX, s->comm);
  }
  if (f[0] > 0 || f[1] > 0) {
    if (!s->stop_requested)
      sph_message("%s: writing a checkpoint and stopping at step %ld",
                  f[0] > 0 ? "signal received" : "run.max_wall_time reached", s->total_steps);
    s->stop_requested = 1;
  }
  s->ckpt_due = f[2] > 0;
  s->snap_wall_due = f[3] > 0;
}

/* After every step of either stage: checkpoints by steps, push time and
 * wall clock, and the stop request. */
void simulation_after_step(struct sph_sim *s, struct sph_output *out) {
  const struct sph_config *c = &s->cfg;
  control_flags(s);
  if (!out) return;
  int due = s->stop_requested || s->ckpt_due ||
            (c->ckpt_steps > 0 && s->total_steps - s->last_ckpt_step >= c->ckpt_steps) ||
            (c->ckpt_time > 0 && s->stage == sph_stage_push && s->time >= s->next_ckpt_time);
  if (!due) return;
  if (c->ckpt_time > 0)
    while (s->next_ckpt_time <= s->time) s->next_ckpt_time += c->ckpt_time;
  double t0 = MPI_Wtime();
  if (checkpoint_write(s, output_dir(out), output_config_text(out)))
    sph_error("stopping at step %ld: the checkpoint could not be written (disk full?); "
              "the previous checkpoint in %s/checkpoints is intact", s->total_steps,
              output_dir(out));
  s->t_output += MPI_Wtime() - t0;
  s->t_ckpt += MPI_Wtime() - t0;
  s->n_ckpt++;
  s->wall_last_ckpt = MPI_Wtime();
}

/* The push starts from rest at time 0, displacements measured from here. */
static void push_start(struct sph_sim *s, struct sph_output *out) {
  const struct sph_config *c = &s->cfg;
  struct sph_diagnostics d;
  s->stage = sph_stage_push;
  s->step = 0;
  s->time = 0.0;
  s->damping = 0.0;
  s->next_snap_shortening = c->snapshot_shortening > 0 ? c->snapshot_shortening : INFINITY;
  s->next_snap_time = c->snapshot_time > 0 ? c->snapshot_time : INFINITY;
  s->next_ckpt_time = c->ckpt_time > 0 ? c->ckpt_time : INFINITY;
  simulation_diagnostics(s, &d);
  if (out) {
    output_series(out, &d);
    if (c->snapshot_geostatic) {
      output_snapshot(out, &s->p, &d);
      s->snapshots_written++;
    }
  }
}

long simulation_run(struct sph_sim *s, struct sph_output *out, long max_steps) {
  const struct sph_config *c = &s->cfg;
  struct sph_diagnostics d;
  s->wall_start = s->wall_last_ckpt = s->wall_last_snap = MPI_Wtime();
  s->stop_requested = 0;
  if (s->stage == sph_stage_geostatic) {
    if (s->resumed) geostatic_run(s, out); /* a damped stage continues */
    else geostatic_start(s, out);          /* by [geostatic] method */
    if (s->stop_requested) return -1;
    push_start(s, out);
  } else if (!s->resumed) {
    push_start(s, out);
  }
  simulation_set_gravity(s, s->time); /* a restart continues a tilt ramp */
  s->t_halo = s->t_compute = s->t_rebuild = s->t_output = 0.0; /* push stage only */
  s->t_snap = s->t_ckpt = 0.0;
  s->n_snap = s->n_ckpt = 0;
  s->halo.bytes_sent = 0.0;
  struct sph_progress pr;
  progress_start(&pr, s->quiet ? 0 : c->progress_interval,
                 (double)(s->n_soil_global + s->n_wall_global), s->total_steps);
  double vwall = 0.0;
  for (int w = 0; w < s->nwalls; w++)
    vwall = fmax(vwall, hypot(s->walls[w].velocity[0], s->walls[w].velocity[1]));
  const double v_limit = 10.0 * (vwall + sqrt(2.0 * c->gravity * s->domain_height) + 1e-3);
  const double dt_floor = 1e-4 * c->cfl * s->h / s->c_max;
  double t_start = MPI_Wtime();
  long steps_start = s->step;
  int wrote_last = 1;
  while (!push_done(s, max_steps)) {
    simulation_step(s);
    if (s->v_max > v_limit)
      sph_error("numerical blow-up at step %ld (t = %g s): the fastest particle moves at %g m/s, "
                "more than 10x free fall from the domain height plus the wall speed (%g m/s): "
                "kinetic energy grows without load. Reduce [time] cfl.",
                s->total_steps, s->time, s->v_max, v_limit / 10);
    if (c->dt_fixed <= 0 && s->dt < dt_floor)
      sph_error("numerical blow-up at step %ld (t = %g s): the time step collapsed to %g s "
                "(< 1e-4 of the elastic CFL step); max |a| = %g m/s^2",
                s->total_steps, s->time, s->dt, s->a_max);
    wrote_last = 0;
    int snap = s->snap_wall_due;
    if (s->shortening >= s->next_snap_shortening - 1e-12) {
      snap = 1;
      while (s->next_snap_shortening <= s->shortening + 1e-12)
        s->next_snap_shortening += c->snapshot_shortening;
    }
    if (s->time >= s->next_snap_time) {
      snap = 1;
      while (s->next_snap_time <= s->time) s->next_snap_time += c->snapshot_time;
    }
    if (out && (snap || s->step % c->series_interval == 0)) {
      simulation_diagnostics(s, &d);
      output_series(out, &d);
      if (snap) {
        double t0 = MPI_Wtime();
        output_snapshot(out, &s->p, &d);
        s->snapshots_written++;
        s->t_output += MPI_Wtime() - t0;
        s->t_snap += MPI_Wtime() - t0;
        s->n_snap++;
        s->wall_last_snap = MPI_Wtime();
        wrote_last = 1;
      }
    }
    simulation_after_step(s, out);
    if (s->stop_requested) return -1;
    progress_report(&pr, "push", s->total_steps, s->time, s->shortening, s->dt,
                    push_fraction(s, max_steps), 0);
  }
  double wall = MPI_Wtime() - t_start;
  if (out && !wrote_last) {
    simulation_diagnostics(s, &d);
    if (s->step % c->series_interval != 0) output_series(out, &d); /* else just written */
    output_snapshot(out, &s->p, &d);
    s->snapshots_written++;
  }
  long migrated = s->migrated, contacts = s->wall_contacts;
  MPI_Allreduce(MPI_IN_PLACE, &migrated, 1, MPI_LONG, MPI_SUM, s->comm);
  MPI_Allreduce(MPI_IN_PLACE, &contacts, 1, MPI_LONG, MPI_SUM, s->comm);
  sph_message("walls: %ld times a soil particle was put back on a box wall face", contacts);
  sph_message("decomposition: %ld rebalances, last imbalance %.3f (max/mean cost - 1)",
              s->rebalances, s->imbalance);
  long steps = s->step - steps_start;
  double pps = steps * (double)(s->n_soil_global + s->n_wall_global) / (wall + 1e-12);
  sph_message("push done: %ld steps, t = %.5g s, shortening = %.4g cm, %.1f s wall, "
              "%.3g particle-steps/s (%d ranks), %ld rebuilds, %ld migrations, halo %.1f%%",
              s->step, s->time, 100 * s->shortening, wall, pps, s->nranks, s->rebuilds, migrated,
              100.0 * s->t_halo / (s->t_halo + s->t_compute + s->t_rebuild + 1e-12));
  if (out) write_timings(s, out, wall, pps, migrated);
  return s->step;
}
