/* One explicit step of the current stage as a graph of OpenMP tasks over
 * blocks of cells (halo, wall extrapolation and pair data, rates, update,
 * each with its dependencies), then the blow-up check, the step's one
 * Allreduce (maxima and the control flags) and the neighbour rebuild. */
#include "sandsph/parallel/step.h"

#include <math.h>
#include <omp.h>
#include <sched.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/parallel/decomposition.h"
#include "sandsph/parallel/halo.h"
#include "sandsph/sph/rates.h"
#include "sandsph/time/integrator.h"
#include "sandsph/walls/walls.h"

/* The first push step traced by [parallel] trace_steps (after the first
 * steps' page faults and the first rebuilds). */
enum { trace_first_step = 10 };

void step_init(struct sph_sim *s) {
  /* The per-particle loops (rates, integrator, extrapolation) carry their
   * own `omp parallel for` for the callers outside the step; inside a task
   * each must run on the calling thread alone, as the block it was given
   * (a nested team would oversubscribe the cores, and per-thread scratch
   * indexed by omp_get_thread_num would collide). Nested parallelism is
   * off by default, but OMP_MAX_ACTIVE_LEVELS / OMP_NESTED can turn it on. */
  omp_set_max_active_levels(1);
  struct sph_tasks *tk = &s->par.tasks;
  /* a block is more than a cell column long, so a rank never has more
   * blocks than global columns */
  tk->cap = s->grid.ncx + 2;
  tk->cells = sph_calloc((size_t)tk->cap + 1, sizeof *tk->cells);
  tk->tok = sph_calloc(2 * (size_t)tk->cap + 3, 1);
  tk->flags = sph_calloc(2 * (size_t)tk->cap + 2, sizeof *tk->flags);
  tk->epoch = 0;
  tk->maxima = sph_calloc((size_t)tk->cap, sizeof *tk->maxima);
  tk->bad = sph_calloc((size_t)tk->cap, sizeof *tk->bad);
  tk->block_s = sph_calloc((size_t)tk->cap, sizeof *tk->block_s);
  /* any rectangle's owned cells, and the prefix sums beside them */
  const size_t ncell = (size_t)s->grid.ncx * (size_t)s->grid.ncy;
  tk->cell_cost = sph_calloc(2 * ncell + 2, sizeof *tk->cell_cost);
  tk->cost_rect[1] = 0; /* no measurement yet */
  tk->nthreads = omp_get_max_threads();
  tk->no_tasks_env = getenv("SANDSPH_NO_TASKS") != NULL; /* read once, not every step */
  tk->busy = sph_calloc((size_t)tk->nthreads, sizeof *tk->busy);
  tk->trace_cap = (size_t)s->cfg.trace_steps * (3 * (size_t)tk->cap + 8);
  tk->trace = tk->trace_cap ? sph_calloc(tk->trace_cap, sizeof *tk->trace) : NULL;
  tk->trace_n = 0;
}

void step_reset_timers(struct sph_sim *s) {
  struct sph_tasks *tk = &s->par.tasks;
  memset(tk->busy, 0, (size_t)tk->nthreads * sizeof *tk->busy);
  tk->trace_n = 0;
}

void step_free(struct sph_sim *s) {
  struct sph_tasks *tk = &s->par.tasks;
  free(tk->cells);
  free(tk->tok);
  free(tk->flags);
  free(tk->maxima);
  free(tk->bad);
  free(tk->block_s);
  free(tk->cell_cost);
  free(tk->busy);
  free(tk->trace);
  memset(tk, 0, sizeof *tk);
  nlist_free(&s->nlist);
  sph_rates_free(&s->pd);
}

/* A NaN, an Inf or a soil particle outside the domain, or a wall driven
 * out of it (by more than a spacing), stops every rank with the step, the
 * particle and the reason: the first such particle of [b, e) (SIZE_MAX if
 * none), checked by the block's thread; the report, made after the pass for
 * the first block that found one (the particle a check in index order
 * would name), goes into s->failure, whose flag travels with the step's
 * Allreduce, so every rank stops at the same point (exit 1, no MPI_Abort). */
static int wall_outside(const struct sph_sim *s, size_t i) {
  const struct sph_particles *p = &s->p;
  const double *dom = s->cfg.domain, tol = s->spacing;
  return p->x[1][i] < dom[2] - tol || p->x[1][i] > dom[3] + tol ||
         (!s->cfg.periodic_x && (p->x[0][i] < dom[0] - tol || p->x[0][i] > dom[1] + tol));
}

static const char *blow_up(const struct sph_sim *s, size_t i) {
  const struct sph_particles *p = &s->p;
  const double *dom = s->cfg.domain;
  if (p->kind[i] != sph_kind_soil) return wall_outside(s, i) ? "a wall left the domain" : NULL;
  double sum = p->x[0][i] + p->x[1][i] + p->v[0][i] + p->v[1][i] + p->rho[i] +
               p->sig[S_XX][i] + p->sig[S_YY][i] + p->sig[S_ZZ][i] + p->sig[S_XY][i];
  if (!isfinite(sum)) return "a NaN or Inf in its position, velocity, density or stress";
  if (p->x[1][i] < dom[2] || p->x[1][i] > dom[3] ||
      (!s->cfg.periodic_x && (p->x[0][i] < dom[0] || p->x[0][i] > dom[1])))
    return "it left the domain";
  return NULL;
}

static size_t first_blow_up(const struct sph_sim *s, size_t b, size_t e) {
  for (size_t i = b; i < e; i++)
    if (blow_up(s, i)) return i;
  return SIZE_MAX;
}

static void report_blow_up(struct sph_sim *s, size_t i, double t_new) {
  const struct sph_particles *p = &s->p;
  const double *dom = s->cfg.domain;
  if (s->failure[0]) return; /* the first one */
  if (p->kind[i] != sph_kind_soil)
    snprintf(s->failure, sizeof s->failure,
             "wall '%s' left the domain at step %ld (t = %g s): its particle %lld is at "
             "(%g, %g), outside [domain] %g %g %g %g. Its velocity drives it out: change "
             "[wall.%s] velocity or enlarge the domain.",
             s->cfg.walls[p->wall[i]].name, s->total_steps, t_new, (long long)p->gid[i],
             p->x[0][i], p->x[1][i], dom[0], dom[1], dom[2], dom[3],
             s->cfg.walls[p->wall[i]].name);
  else
    snprintf(s->failure, sizeof s->failure,
             "numerical blow-up at step %ld (t = %g s, dt = %g s): particle %lld at "
             "(%g, %g) with velocity (%g, %g) m/s: %s. Reduce [time] cfl or check "
             "the scene.", s->total_steps, t_new, s->dt, (long long)p->gid[i],
             p->x[0][i], p->x[1][i], p->v[0][i], p->v[1][i], blow_up(s, i));
}

/* The end of a block's update, in its task, in one pass: its maxima
 * (block_maxima), its blow-up check (the first bad particle, as
 * first_blow_up finds it), its wall particles moved to the time t_new of
 * the end of the step (as walls_move; nobody reads them any more in this
 * step: the pair loops read the walls' pair data), and the displacement
 * bound of the neighbour lists with the walls moved. */
static void block_finish(struct sph_sim *s, size_t b, size_t e, double t_new, double mx[4],
                         size_t *bad) {
  struct sph_particles *p = &s->p;
  const double *dom = s->cfg.domain;
  const int periodic = s->cfg.periodic_x;
  struct sph_wall_pose pose[SPH_MAX_WALLS];
  walls_motion_all(sim_walls(s), sim_wall_time(s, t_new), pose);
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
  int suspect = 0;
  for (size_t i = b; i < e; i++) {
    double dx = p->x[0][i] - p->xr[0][i], dy = p->x[1][i] - p->xr[1][i];
    double d2 = dx * dx + dy * dy;
    if (d2 > m0) m0 = d2;
    if (p->kind[i] != sph_kind_soil) {
      walls_move_one(p, i, pose);
      suspect |= wall_outside(s, i);
      dx = p->x[0][i] - p->xr[0][i];
      dy = p->x[1][i] - p->xr[1][i];
      d2 = dx * dx + dy * dy;
      if (d2 > m3) m3 = d2;
      continue;
    }
    double v2 = p->v[0][i] * p->v[0][i] + p->v[1][i] * p->v[1][i];
    double a2 = p->a[0][i] * p->a[0][i] + p->a[1][i] * p->a[1][i];
    if (v2 > m1) m1 = v2;
    if (a2 > m2) m2 = a2;
    const double sum = p->x[0][i] + p->x[1][i] + p->v[0][i] + p->v[1][i] + p->rho[i] +
                       p->sig[S_XX][i] + p->sig[S_YY][i] + p->sig[S_ZZ][i] + p->sig[S_XY][i];
    suspect |= !isfinite(sum) | (p->x[1][i] < dom[2]) | (p->x[1][i] > dom[3]) |
               ((periodic == 0) & ((p->x[0][i] < dom[0]) | (p->x[0][i] > dom[1])));
  }
  mx[0] = m0;
  mx[1] = m1;
  mx[2] = m2;
  mx[3] = m3 > m0 ? m3 : m0;
  *bad = suspect ? first_blow_up(s, b, e) : SIZE_MAX;
}

/* Blocks are runs of owned cells in the grid's (column, row) order, each
 * more than an owned column (nyo + 1 cells) long: the neighbour walk
 * reaches a cell's 8 neighbours, at most nyo + 1 owned cells either way,
 * so a block touches only the blocks just before and after it (and the
 * ring's ghosts), whatever its bounds.
 * The bounds cut the owned cells into runs of about equal cost, the cost
 * of a cell measured (its particles times the measured seconds per
 * particle of the block it was in, smoothed over steps; the particle
 * count until the first measurement): a wedge piles up near the mobile
 * wall and costs 2-3x per particle what the flat sand does. The bounds
 * change no result: every particle is computed the same way in whichever
 * block it is, and the blocks' partial results are reduced in block
 * order, by value (maxima) or by index (the first blow-up). */
static int block_count(const struct sph_sim *s) {
  const struct sph_grid *g = &s->grid;
  const int most = g->ncells_owned / (g->nyo + 1);
  int nb = s->cfg.task_blocks > 0 ? s->cfg.task_blocks : 4 * omp_get_max_threads();
  if (nb > most) nb = most;
  if (nb > s->par.tasks.cap) nb = s->par.tasks.cap;
  return nb < 1 ? 1 : nb;
}

static int cost_matches_grid(const struct sph_sim *s) {
  const int *r = s->par.tasks.cost_rect;
  const struct sph_grid *g = &s->grid;
  return r[0] == g->col_lo && r[1] == g->col_hi && r[2] == g->row_lo && r[3] == g->row_hi;
}

/* Block k reads ghosts: it has cells in the first or last owned column (the
 * ring's columns beside them), or the rank has ring rows below or above
 * (every block has cells in the bottom and top owned rows). */
static int block_reads_ghosts(const struct sph_sim *s, int k) {
  const struct sph_grid *g = &s->grid;
  const int *c = s->par.tasks.cells;
  return g->row_lo > 0 || g->row_hi < g->ncy || c[k] < g->nyo ||
         c[k + 1] > g->ncells_owned - g->nyo;
}

static void block_bounds(struct sph_sim *s, int nb) {
  const struct sph_grid *g = &s->grid;
  struct sph_tasks *tk = &s->par.tasks;
  const int lo = 0, hi = g->ncells_owned, len = g->nyo + 1;
  const int measured = cost_matches_grid(s);
  double *cum = tk->cell_cost + hi; /* cum[c - lo]: cost of [lo, c) */
  cum[0] = 0.0;
  for (int c = lo; c < hi; c++)
    cum[c - lo + 1] = cum[c - lo] + (measured ? tk->cell_cost[c]
                                              : (double)(g->cell_start[c + 1] - g->cell_start[c]));
  const double total = cum[hi - lo];
  int *b = tk->cells;
  b[0] = lo;
  b[nb] = hi;
  for (int k = 1; k < nb; k++) {
    const double want = total * k / nb;
    int a = b[k - 1] + len, z = hi - (nb - k) * len;
    while (a < z) { /* the first cell boundary at or past `want` */
      const int mid = a + (z - a) / 2;
      if (cum[mid - lo] >= want)
        z = mid;
      else
        a = mid + 1;
    }
    b[k] = a;
  }
}

static void block_range(const struct sph_sim *s, int k, size_t *b, size_t *e) {
  *b = s->grid.cell_start[s->par.tasks.cells[k]];
  *e = s->grid.cell_start[s->par.tasks.cells[k + 1]];
}

/* The cost of each cell from this step's block times (seconds per
 * particle of its block), blended half and half with the steps before. */
static void measure_cell_cost(struct sph_sim *s, int nb) {
  const struct sph_grid *g = &s->grid;
  struct sph_tasks *tk = &s->par.tasks;
  const int blend = cost_matches_grid(s);
  for (int k = 0; k < nb; k++) {
    size_t b, e;
    block_range(s, k, &b, &e);
    const double per = e > b ? tk->block_s[k] / (double)(e - b) : 0.0;
    for (int c = tk->cells[k]; c < tk->cells[k + 1]; c++) {
      const double now = per * (double)(g->cell_start[c + 1] - g->cell_start[c]);
      tk->cell_cost[c] = blend ? 0.5 * (tk->cell_cost[c] + now) : now;
    }
  }
  tk->cost_rect[0] = g->col_lo;
  tk->cost_rect[1] = g->col_hi;
  tk->cost_rect[2] = g->row_lo;
  tk->cost_rect[3] = g->row_hi;
}

/* The time of one task: its thread's busy time in its phase, its block's
 * cost, and an event of the trace in a traced step. */
struct task_clock {
  double t0;
};

static struct task_clock task_start(void) { return (struct task_clock){MPI_Wtime()}; }

static void task_stop(struct sph_sim *s, struct task_clock c, int phase, int block,
                      int traced) {
  struct sph_tasks *tk = &s->par.tasks;
  const double t1 = MPI_Wtime();
  const int th = omp_get_thread_num();
  if (th < tk->nthreads) tk->busy[th][phase] += t1 - c.t0;
  if (block >= 0) tk->block_s[block] += t1 - c.t0; /* a block's tasks run in sequence */
  if (traced && tk->trace && s->stage == sph_stage_push && s->step >= trace_first_step &&
      s->step < trace_first_step + s->cfg.trace_steps) {
    size_t at;
#pragma omp atomic capture
    at = tk->trace_n++;
    if (at < tk->trace_cap)
      tk->trace[at] = (struct sph_task_event){.t0 = c.t0, .t1 = t1, .step = s->step,
                                              .thread = th, .phase = phase, .block = block};
  }
}

/* The pair data of a block: its wall particles' stresses extrapolated
 * from the soil, the artificial stress, and the records the pair loop
 * reads (sph/rates.c). */
static void prepare_block(struct sph_sim *s, int k) {
  struct task_clock c = task_start();
  size_t b, e;
  block_range(s, k, &b, &e);
  const struct walls_extrapolate_in wx = walls_extrapolate_input(s);
  walls_extrapolate(&wx, b, e);
  const struct sph_rates_in ri = sph_rates_input(s);
  artificial_stress_compute(&ri, b, e);
  sph_rates_prepare(&ri, b, e);
  task_stop(s, c, SPH_PHASE_PREPARE, k, 1);
}

/* The ghosts' pair data, once the wall halo has brought their walls'
 * extrapolated stresses. */
static void prepare_ghosts(struct sph_sim *s) {
  const struct sph_rates_in ri = sph_rates_input(s);
  artificial_stress_compute(&ri, sim_owned_end(s), s->p.n);
  sph_rates_prepare(&ri, sim_owned_end(s), s->p.n);
}

/* A halo in flight is progressed by a task that tests it (MPI_Testall)
 * and, while it is not complete, queues a new test behind the tasks that
 * are ready, so no thread blocks while there is work; the tasks that
 * need the halo depend on a detached task whose event this one fulfils.
 * After `polls` tests it waits (a bound on the chain when the runtime
 * runs a task at once, as OpenMP may when many are queued). MPI calls
 * never overlap: the state halo's chain ends before the wall halo is
 * posted (the edge blocks' pair data are between them). */
static void poll_halo(struct sph_sim *s, int fields, omp_event_handle_t ev, int polls) {
  struct task_clock c = task_start();
  int done;
  if (polls > 0) {
    done = halo_test(s, fields);
  } else {
    halo_wait(s, fields);
    done = 1;
  }
  if (done && fields == halo_walls) prepare_ghosts(s);
  task_stop(s, c, SPH_PHASE_HALO, -1, done); /* a poll that found nothing is not traced */
  if (done) {
    omp_fulfill_event(ev);
    return;
  }
#pragma omp task firstprivate(s, fields, ev, polls)
  poll_halo(s, fields, ev, polls - 1);
}

enum { halo_polls = 1000 };

static void post_walls(struct sph_sim *s, omp_event_handle_t ev) {
  struct task_clock c = task_start();
  halo_post(s, halo_walls);
  task_stop(s, c, SPH_PHASE_HALO, -1, 1);
#pragma omp task firstprivate(s, ev)
  poll_halo(s, halo_walls, ev, halo_polls);
}

static void rates_block(struct sph_sim *s, int k) {
  struct task_clock c = task_start();
  size_t b, e;
  block_range(s, k, &b, &e);
  const struct sph_rates_in ri = sph_rates_input(s);
  sph_rates_compute(&ri, b, e);
  task_stop(s, c, SPH_PHASE_RATES, k, 1);
}

/* The update of block k to the time at the end of the step (known once
 * the previous step's reduction is: tasks.t_new); none when the step's
 * rates went ahead on lists the reduction found stale (it is redone). */
static void update_block(struct sph_sim *s, int k) {
  if (s->par.tasks.spec_abort) return;
  struct task_clock c = task_start();
  size_t b, e;
  block_range(s, k, &b, &e);
  const struct sph_advance_in in = integrator_input(s);
  s->integrator->advance(&in, b, e);
  block_finish(s, b, e, s->par.tasks.t_new, s->par.tasks.maxima[k], &s->par.tasks.bad[k]);
  task_stop(s, c, SPH_PHASE_UPDATE, k, 1);
}

/* The step's one reduction (MAX over the ranks): doubles only. */
struct step_reduction {
  double disp2, v2, a2;           /* maxima of the step (walls before their move) */
  struct sph_control_flags flags; /* control/: signals, wall-clock limits */
  double disp2_moved;             /* displacement^2 with the walls moved */
  double failed;                  /* a rank found a blow-up (s->failure) */
};
_Static_assert(sizeof(struct step_reduction) % sizeof(double) == 0, "the reduction is doubles only");
_Static_assert(sizeof(struct step_reduction) <= sizeof(((struct sph_tasks *)0)->red_buf),
               "the reduction fits the buffer in flight");
enum { red_count = (int)(sizeof(struct step_reduction) / sizeof(double)) };

/* What the reduced values decide, without MPI: the flags, the maxima that
 * set the next time step and whether the neighbour lists still cover
 * every pair. 1 when the step after must not use the present lists (a
 * rebuild is due, or a wall moved past the skin), or a rank failed. */
static int reduction_consume(struct sph_sim *s, const struct step_reduction *red, long step) {
  s->ctl.flags = red->flags;
  s->ctl.step = step;
  /* the neighbour lists stay valid while every particle, the walls at
   * their new positions included, is within skin/2 of xr (else the pair
   * loops walk the cells until the rebuild: a step that went ahead on the
   * lists is stale, one that walked the cells is not) */
  const int lists = s->nlist.valid;
  if (!(2.0 * sqrt(red->disp2_moved) < s->skin)) s->nlist.valid = 0;
  s->v_max = sqrt(red->v2);
  s->a_max = sqrt(red->a2);
  return red->failed > 0 || 2.0 * sqrt(red->disp2) >= s->skin || (lists && !s->nlist.valid);
}

/* What the reduced values do, with MPI (the main thread, outside the
 * graph): a blow-up on any rank stops all; the rebuild. The neighbour
 * order is fixed at rebuilds, so the rebuild steps must not depend on the
 * decomposition or on [parallel] settings: they follow the motion alone
 * (the reduced displacement). A load-balance check falls due every
 * balance_interval steps and runs at the next such rebuild, where a new
 * split costs nothing extra and changes no result. */
static void reduction_finish(struct sph_sim *s, const struct step_reduction *red) {
  if (red->failed > 0) sph_fail_all(s->failure[0] ? s->failure : NULL);
  const double t0 = MPI_Wtime();
  const int rebuild = 2.0 * sqrt(red->disp2) >= s->skin;
  if (rebuild && s->par.balance_due) {
    if (decomposition_balance(s, s->cfg.balance_trigger)) s->par.rebalances++;
    s->par.balance_due = 0;
  }
  if (rebuild) halo_rebuild(s);
  s->timers.rebuild += MPI_Wtime() - t0;
}

void step_settle(struct sph_sim *s) {
  struct sph_tasks *tk = &s->par.tasks;
  if (!tk->red_pending) return;
  const double t0 = MPI_Wtime();
  MPI_Wait(&tk->red_req, MPI_STATUS_IGNORE);
  tk->red_pending = 0;
  s->timers.reduction += MPI_Wtime() - t0;
  const struct step_reduction *red = (const struct step_reduction *)tk->red_buf;
  reduction_consume(s, red, tk->red_step);
  reduction_finish(s, red);
}

/* The time step once the maxima it needs are reduced, and the time at the
 * end of the step (push time runs in the push stage only). */
static void step_clock(struct sph_sim *s, int time_runs) {
  s->dt = timestep_compute(&s->cfg, s->h, s->c_max, s->v_max, s->a_max);
  s->par.tasks.t_new = time_runs ? s->time + s->dt : s->time;
}

/* The previous step's reduction, once every block's rates are done (the
 * wall halo's chain has ended by then: MPI calls never overlap): it
 * completes (its wait is what the pair data and rates did not hide) and
 * decides the time step, or a redo (spec_abort) if the lists are stale.
 * One wait, not a chain of tests: with the rates done the updates, which
 * need its time step, are all there is left to run. */
static void complete_reduction(struct sph_sim *s, int time_runs) {
  struct sph_tasks *tk = &s->par.tasks;
  struct task_clock c = task_start();
  MPI_Wait(&tk->red_req, MPI_STATUS_IGNORE);
  tk->red_pending = 0;
  tk->spec_abort = reduction_consume(s, (const struct step_reduction *)tk->red_buf, tk->red_step);
  if (!tk->spec_abort) step_clock(s, time_runs);
  task_stop(s, c, SPH_PHASE_REDUCTION, -1, 1);
  tk->red_wait_s += MPI_Wtime() - c.t0; /* the step's timers: reduction, not compute */
}

/* The step's task graph. Block k's pair data (P[k]) need the state of the
 * particles it reaches, so the blocks beside the ring (the two edge
 * blocks; all of them where the rank has ring rows below or above) wait
 * for the state halo; its rates (R[k]) read the pair data of k-1, k and
 * k+1, and those blocks' rates also the ghosts' (the wall halo, posted
 * once their wall stresses are extrapolated); its update overwrites what
 * the rates of k-1 and k+1 read, so it waits for them. The interior blocks
 * compute while both halos are in flight. Each particle is computed by one
 * task with the same operations in the same order: results do not depend
 * on which thread ran which task, nor on the number of threads. */
static void step_graph(struct sph_sim *s, int nb, int has_halo, int pending, int time_runs) {
  char *P = s->par.tasks.tok, *R = P + nb;
  char *halos = s->par.tasks.tok + 2 * s->par.tasks.cap;
  char *state_in = &halos[0], *walls_in = &halos[1]; /* the halos have arrived */
  char *red_in = &halos[2]; /* the previous step's reduction has (pending) */
  (void)R, (void)state_in, (void)walls_in, (void)red_in; /* in depend clauses only (GCC warns) */
  const int rows = s->grid.row_lo > 0 || s->grid.row_hi < s->grid.ncy; /* ring rows */
  omp_event_handle_t ev_state, ev_walls;
  if (has_halo) {
#pragma omp task detach(ev_state) depend(out : state_in[0])
    {}
#pragma omp task firstprivate(ev_state)
    poll_halo(s, halo_state, ev_state, halo_polls);
  }
  for (int k = 0; k < nb; k++) {
    if (has_halo && block_reads_ghosts(s, k)) {
#pragma omp task depend(in : state_in[0]) depend(out : P[k])
      prepare_block(s, k);
    } else {
#pragma omp task depend(out : P[k])
      prepare_block(s, k);
    }
  }
  if (has_halo) {
#pragma omp task detach(ev_walls) depend(out : walls_in[0])
    {}
    if (rows) {
#pragma omp task depend(iterator(j = 0 : nb), in : P[j]) firstprivate(ev_walls)
      post_walls(s, ev_walls);
    } else {
#pragma omp task depend(in : P[0], P[nb - 1]) firstprivate(ev_walls)
      post_walls(s, ev_walls);
    }
  } else {
#pragma omp task depend(in : P[0], P[nb - 1]) depend(out : walls_in[0])
    prepare_ghosts(s); /* none: no links */
  }
  for (int k = 0; k < nb; k++) {
    const int km = k > 0 ? k - 1 : k, kp = k + 1 < nb ? k + 1 : k;
    if (block_reads_ghosts(s, k)) {
#pragma omp task depend(in : P[km], P[k], P[kp], walls_in[0]) depend(out : R[k])
      rates_block(s, k);
    } else {
#pragma omp task depend(in : P[km], P[k], P[kp]) depend(out : R[k])
      rates_block(s, k);
    }
  }
  if (pending) { /* the updates need its time step; the pair data and rates went ahead */
#pragma omp task depend(iterator(j = 0 : nb), in : R[j]) depend(in : walls_in[0]) \
    depend(out : red_in[0])
    complete_reduction(s, time_runs);
    for (int k = 0; k < nb; k++) {
      const int km = k > 0 ? k - 1 : k, kp = k + 1 < nb ? k + 1 : k;
#pragma omp task depend(in : R[km], R[kp], red_in[0]) depend(inout : R[k])
      update_block(s, k);
    }
    return;
  }
  for (int k = 0; k < nb; k++) {
    const int km = k > 0 ? k - 1 : k, kp = k + 1 < nb ? k + 1 : k;
#pragma omp task depend(in : R[km], R[kp]) depend(inout : R[k])
    update_block(s, k);
  }
}

/* [parallel] engine = owned: the same blocks and passes, but block k
 * always runs on thread k * T / nb (its data stays in that core's cache),
 * the passes ordered by flags holding the step whose pass last finished, a
 * block waiting only for its neighbours (spin with pause, then
 * sched_yield, so an oversubscribed core lets the owner run); thread 0
 * makes the MPI calls. 1.4x the task graph at 2 threads on an idle machine
 * (docs/performance.md), but a thread that another process slows holds up
 * every step. */
static void flag_set(long *f, long ep) { __atomic_store_n(f, ep, __ATOMIC_RELEASE); }

static void flag_wait(const long *f, long ep) {
  for (int spins = 0; __atomic_load_n(f, __ATOMIC_ACQUIRE) < ep;) {
    if (spins > 2000) {
      sched_yield();
      continue;
    }
    spins++;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

static void halo_wait_timed(struct sph_sim *s, int fields) {
  struct task_clock c = task_start();
  halo_wait(s, fields);
  task_stop(s, c, SPH_PHASE_HALO, -1, 1);
}

static void step_owned(struct sph_sim *s, int nb, int has_halo) {
  struct sph_tasks *tk = &s->par.tasks;
  const long ep = ++tk->epoch;
  long *f_p = tk->flags, *f_r = f_p + nb, *f_state = f_r + nb, *f_walls = f_state + 1;
#pragma omp parallel
  {
    const double r0 = MPI_Wtime();
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    const int k0 = (int)((long)t * nb / nt), k1 = (int)((long)(t + 1) * nb / nt);
    for (int pass = 0; pass < 2; pass++) { /* interior blocks while the state halo flies */
      if (t == 0 && pass == 1) {
        if (has_halo) halo_wait_timed(s, halo_state);
        flag_set(f_state, ep);
      }
      for (int k = k0; k < k1; k++) {
        const int edge = block_reads_ghosts(s, k);
        if (edge != (pass == 1)) continue;
        if (edge) flag_wait(f_state, ep);
        prepare_block(s, k);
        flag_set(&f_p[k], ep);
      }
    }
    if (t == 0 && has_halo) {
      for (int k = 0; k < nb; k++)
        if (block_reads_ghosts(s, k)) flag_wait(&f_p[k], ep);
      struct task_clock c = task_start();
      halo_post(s, halo_walls);
      task_stop(s, c, SPH_PHASE_HALO, -1, 1);
    }
    for (int pass = 0; pass < 2; pass++) { /* only the edge blocks wait for the wall halo */
      if (t == 0 && pass == 1) {
        if (has_halo) halo_wait_timed(s, halo_walls);
        prepare_ghosts(s);
        flag_set(f_walls, ep);
      }
      for (int k = k0; k < k1; k++) {
        const int edge = block_reads_ghosts(s, k);
        if (edge != (pass == 1)) continue;
        if (edge) flag_wait(f_walls, ep);
        if (k > 0) flag_wait(&f_p[k - 1], ep);
        if (k + 1 < nb) flag_wait(&f_p[k + 1], ep);
        rates_block(s, k);
        flag_set(&f_r[k], ep);
      }
    }
    for (int k = k0; k < k1; k++) { /* the update once the neighbours have read */
      if (k > 0) flag_wait(&f_r[k - 1], ep);
      if (k + 1 < nb) flag_wait(&f_r[k + 1], ep);
      update_block(s, k);
    }
    if (t < tk->nthreads) tk->busy[t][SPH_PHASE_N] += MPI_Wtime() - r0;
  }
}

static int tasks_allowed(const struct sph_sim *s) {
  return s->par.mpi_thread_level >= MPI_THREAD_SERIALIZED ||
         (omp_get_max_threads() == 1 && !s->par.tasks.no_tasks_env);
}

int step_uses_team(const struct sph_sim *s) {
  return tasks_allowed(s) && omp_get_max_threads() > 1 && s->cfg.engine == sph_engine_tasks;
}

/* Whether this step's reduction may complete during the next step: in a
 * stage that allows it, on more than one rank, with the task graph (the
 * poll is a task) and [parallel] overlap_reduction. */
static int may_overlap(const struct sph_sim *s, int tasks) {
  return s->par.tasks.overlap && s->nranks > 1 && s->cfg.overlap_reduction && tasks &&
         s->cfg.engine == sph_engine_tasks && s->par.halo.nlinks > 0;
}

/* One step. With MPI below SERIALIZED (SANDSPH_NO_TASKS=1 asks for
 * FUNNELED, app/main.c) and more than one thread, a task's MPI call could
 * come from a thread other than the main one: the passes then run in
 * sequence, each a parallel loop.
 * With the previous step's reduction in flight (may_overlap), the pair
 * data and rates go ahead on the present lists while a task completes it;
 * the updates wait for it (they need its time step). On the rare step it
 * finds the lists stale (a rebuild is due: every ~300 steps) or a rank
 * failed, the updates are skipped, the reduction's consequences follow
 * (the stop, the rebuild) and the step is done again from the start on
 * the new lists: the same operations on the same state as without the
 * overlap, so the same bits. */
double step_advance(struct sph_sim *s, int time_runs) {
  struct sph_particles *p = &s->p;
  struct sph_tasks *tk = &s->par.tasks;
  const int tasks = tasks_allowed(s);
  const int pending = tk->red_pending && may_overlap(s, tasks);
  if (tk->red_pending && !pending) step_settle(s);
  const int nb = block_count(s);
  double (*mx)[4] = tk->maxima;
  size_t *bad = tk->bad;
  double t_halo = 0.0;
  double t0 = MPI_Wtime();
  tk->spec_abort = 0;
  tk->red_wait_s = 0.0;
  if (!pending) step_clock(s, time_runs);
  if (!tasks) {
    const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
    halo_exchange(s, halo_state);
    double t1 = MPI_Wtime();
    const struct walls_extrapolate_in wx = walls_extrapolate_input(s);
    walls_extrapolate(&wx, b, e);
    double t2 = MPI_Wtime();
    halo_exchange(s, halo_walls);
    t_halo = (t1 - t0) + (MPI_Wtime() - t2);
    const struct sph_rates_in ri = sph_rates_input(s);
    artificial_stress_compute(&ri, 0, p->n);
    sph_rates_prepare(&ri, 0, p->n);
    sph_rates_compute(&ri, b, e);
    const struct sph_advance_in in = integrator_input(s);
    s->integrator->advance(&in, b, e);
    block_finish(s, b, e, tk->t_new, mx[0], &bad[0]);
    for (int k = 1; k < nb; k++) {
      mx[k][0] = mx[k][1] = mx[k][2] = mx[k][3] = 0.0;
      bad[k] = SIZE_MAX;
    }
  } else {
    const int has_halo = s->par.halo.nlinks > 0;
    if (has_halo) halo_post(s, halo_state);
    t_halo += MPI_Wtime() - t0;
    block_bounds(s, nb);
    for (int k = 0; k < nb; k++) tk->block_s[k] = 0.0;
    double halo_busy0 = 0.0;
    for (int t = 0; t < tk->nthreads; t++) halo_busy0 += tk->busy[t][SPH_PHASE_HALO];
    const double r0 = MPI_Wtime();
    if (s->cfg.engine == sph_engine_owned && !omp_in_parallel()) {
      step_owned(s, nb, has_halo); /* adds each thread's time in it itself */
    } else {
      if (omp_in_parallel()) { /* the stage's team (control/stage.c): this is its main thread */
#pragma omp taskgroup
        step_graph(s, nb, has_halo, pending, time_runs);
      } else {
#pragma omp parallel
#pragma omp single nowait
        step_graph(s, nb, has_halo, pending, time_runs);
      }
      /* every thread was in the graph (running its tasks or idle) meanwhile */
      const double in_graph = MPI_Wtime() - r0;
      for (int t = 0; t < tk->nthreads; t++) tk->busy[t][SPH_PHASE_N] += in_graph;
    }
    double halo_busy1 = 0.0;
    for (int t = 0; t < tk->nthreads; t++) halo_busy1 += tk->busy[t][SPH_PHASE_HALO];
    t_halo += halo_busy1 - halo_busy0;
    measure_cell_cost(s, nb);
  }
  if (pending) {
    s->timers.reduction += tk->red_wait_s;
    if (tk->spec_abort) { /* stale lists or a failure: its consequences, then the step again */
      s->timers.halo += t_halo;
      s->timers.compute += (MPI_Wtime() - t0) - t_halo - tk->red_wait_s;
      reduction_finish(s, (const struct step_reduction *)tk->red_buf);
      tk->redone++;
      return step_advance(s, time_runs); /* nothing in flight now: the plain step */
    }
    tk->overlapped++;
  }
  double m[4] = {0, 0, 0, 0};
  for (int k = 0; k < nb; k++)
    for (int q = 0; q < 4; q++)
      if (mx[k][q] > m[q]) m[q] = mx[k][q];
  for (int k = 0; k < nb; k++)
    if (bad[k] != SIZE_MAX) report_blow_up(s, bad[k], tk->t_new);
  double t4 = MPI_Wtime();
  struct step_reduction *red = (struct step_reduction *)tk->red_buf;
  *red = (struct step_reduction){.disp2 = m[0], .v2 = m[1], .a2 = m[2], .disp2_moved = m[3],
                                 .failed = s->failure[0] != 0};
  if (s->ctl.sample) s->ctl.sample(s, &red->flags);
  s->step++;
  s->total_steps++;
  if (s->cfg.balance_interval > 0 && s->total_steps % s->cfg.balance_interval == 0)
    s->par.balance_due = 1;
  tk->red_step = s->total_steps;
  if (may_overlap(s, tasks)) { /* completed by the next step, or by step_settle */
    MPI_Iallreduce(MPI_IN_PLACE, tk->red_buf, red_count, MPI_DOUBLE, MPI_MAX, s->comm,
                   &tk->red_req);
    tk->red_pending = 1;
    double t5 = MPI_Wtime();
    s->timers.halo += t_halo;
    s->timers.reduction += t5 - t4;
    s->timers.compute += (t4 - t0) - t_halo - tk->red_wait_s;
    return tk->t_new;
  }
  MPI_Allreduce(MPI_IN_PLACE, tk->red_buf, red_count, MPI_DOUBLE, MPI_MAX, s->comm);
  double t5 = MPI_Wtime();
  reduction_consume(s, red, tk->red_step);
  s->timers.halo += t_halo;
  s->timers.reduction += t5 - t4;
  s->timers.compute += (t4 - t0) - t_halo - tk->red_wait_s;
  reduction_finish(s, red);
  return tk->t_new;
}
