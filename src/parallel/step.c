/* One explicit step of the current stage over thread-owned blocks of
 * cell columns, the blow-up check, the step's one Allreduce (maxima and
 * the control flags) and the neighbour rebuild. */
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

void step_init(struct sph_sim *s) {
  /* The per-particle loops (rates, integrator, extrapolation) carry their
   * own `omp parallel for` for the callers outside the step; inside the
   * step's parallel region each must run on the calling thread alone, as
   * the block it was given (a nested team would re-split a block that
   * another thread's flags already order, and per-thread scratch indexed
   * by omp_get_thread_num would collide). Nested parallelism is off by
   * default, but OMP_MAX_ACTIVE_LEVELS / OMP_NESTED can turn it on. */
  omp_set_max_active_levels(1);
  s->par.task_flags = sph_calloc(2 * ((size_t)s->grid.ncx + 2), sizeof *s->par.task_flags);
  s->par.task_epoch = 0;
  s->par.task_cols = sph_calloc((size_t)s->grid.ncx + 2, sizeof *s->par.task_cols);
  s->par.task_maxima = sph_calloc((size_t)s->grid.ncx + 1, sizeof *s->par.task_maxima);
  s->par.task_bad = sph_calloc((size_t)s->grid.ncx + 1, sizeof *s->par.task_bad);
}

void step_free(struct sph_sim *s) {
  free(s->par.task_flags);
  free(s->par.task_cols);
  s->par.task_cols = NULL;
  free(s->par.task_maxima);
  free(s->par.task_bad);
  s->par.task_flags = NULL;
  s->par.task_maxima = NULL;
  s->par.task_bad = NULL;
  nlist_free(&s->nlist);
  sph_rates_free(s);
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

static void report_blow_up(struct sph_sim *s, size_t i) {
  const struct sph_particles *p = &s->p;
  const double *dom = s->cfg.domain;
  if (s->failure[0]) return; /* the first one */
  if (p->kind[i] != sph_kind_soil)
    snprintf(s->failure, sizeof s->failure,
             "wall '%s' left the domain at step %ld (t = %g s): its particle %lld is at "
             "(%g, %g), outside [domain] %g %g %g %g. Its velocity drives it out: change "
             "[wall.%s] velocity or enlarge the domain.",
             s->cfg.walls[p->wall[i]].name, s->total_steps, s->time, (long long)p->gid[i],
             p->x[0][i], p->x[1][i], dom[0], dom[1], dom[2], dom[3],
             s->cfg.walls[p->wall[i]].name);
  else
    snprintf(s->failure, sizeof s->failure,
             "numerical blow-up at step %ld (t = %g s, dt = %g s): particle %lld at "
             "(%g, %g) with velocity (%g, %g) m/s: %s. Reduce [time] cfl or check "
             "the scene.", s->total_steps, s->time, s->dt, (long long)p->gid[i],
             p->x[0][i], p->x[1][i], p->v[0][i], p->v[1][i], blow_up(s, i));
}

/* Blocks are owned by threads (contiguous ranges, the same in every pass,
 * so a block's data stays in its core's cache) and ordered by flags that
 * hold the epoch (step) of the pass last finished: point-to-point waits
 * on the neighbour blocks instead of a barrier per pass. */
static void flag_set(long *f, long ep) { __atomic_store_n(f, ep, __ATOMIC_RELEASE); }

static void flag_wait(const long *f, long ep) {
  for (int spins = 0; __atomic_load_n(f, __ATOMIC_ACQUIRE) < ep;) {
    if (spins > 2000) {
      sched_yield(); /* an oversubscribed core: let the owner run */
      continue;
    }
    spins++;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

/* Column bounds of the blocks: about equal particle counts (a wedge piles
 * up near the mobile wall and the columns behind it empty), at least one
 * column each, so that a block touches only its two neighbours. The
 * bounds change no result: every particle is computed the same way in
 * whichever block it is. */
static void block_bounds(struct sph_sim *s, int nb) {
  const struct sph_grid *g = &s->grid;
  const int ncol = g->col_hi - g->col_lo;
  const size_t base = g->cell_start[g->ncy];
  const size_t total = g->cell_start[(size_t)(ncol + 1) * g->ncy] - base;
  int *c = s->par.task_cols;
  c[0] = 0;
  c[nb] = ncol;
  for (int k = 1; k < nb; k++) {
    const size_t want = base + total * (size_t)k / (size_t)nb;
    int lo = c[k - 1] + 1, hi = ncol - (nb - k);
    while (lo < hi) { /* the first column boundary at or past `want` */
      const int mid = lo + (hi - lo) / 2;
      if (g->cell_start[(size_t)(mid + 1) * g->ncy] >= want)
        hi = mid;
      else
        lo = mid + 1;
    }
    c[k] = lo;
  }
}

/* Particle range of block k (owned cell columns task_cols[k] .. [k+1]). */
static void block_range(const struct sph_sim *s, int k, size_t *b, size_t *e) {
  const struct sph_grid *g = &s->grid;
  *b = g->cell_start[(size_t)(s->par.task_cols[k] + 1) * g->ncy];
  *e = g->cell_start[(size_t)(s->par.task_cols[k + 1] + 1) * g->ncy];
}

static int task_block_count(const struct sph_sim *s) {
  const int ncol = s->grid.col_hi - s->grid.col_lo;
  int nb = s->cfg.task_blocks > 0 ? s->cfg.task_blocks : 4 * omp_get_max_threads();
  if (nb > ncol) nb = ncol;
  return nb < 1 ? 1 : nb;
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
  double d[SPH_MAX_WALLS][2], v[SPH_MAX_WALLS][2];
  walls_motion_all(s, t_new, d, v);
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
  int suspect = 0;
  for (size_t i = b; i < e; i++) {
    double dx = p->x[0][i] - p->xr[0][i], dy = p->x[1][i] - p->xr[1][i];
    double d2 = dx * dx + dy * dy;
    if (d2 > m0) m0 = d2;
    if (p->kind[i] != sph_kind_soil) {
      walls_move_one(p, i, (const double(*)[2])d, (const double(*)[2])v);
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

/* One step over blocks of cell columns, each block owned by one thread for
 * every pass. The halo of the state is posted first; the interior blocks
 * extrapolate wall stresses while it is in flight, then the two edge
 * blocks, which need it. The wall halo is posted once the edge blocks are
 * done, and the interior blocks' rates run while it is in flight; only the
 * edge blocks' rates wait for it. A block's rates wait for its neighbours'
 * pair data, and its update until its neighbours have finished reading
 * it. Measured against OpenMP tasks with the same dependencies (any
 * thread took any block): 2 threads 1.47x
 * faster, as the tasks moved every block between the cores' caches at
 * every pass. Each particle is computed by one thread with the same
 * operations in the same order: results do not depend on the number of
 * threads. */
void step_advance(struct sph_sim *s) {
  struct sph_particles *p = &s->p;
  const int nb = task_block_count(s);
  /* SANDSPH_NO_TASKS=1 starts MPI FUNNELED (app/main.c): the passes in sequence */
  const int owned_blocks = s->par.mpi_thread_level >= MPI_THREAD_SERIALIZED;
  double (*mx)[4] = s->par.task_maxima;
  size_t *bad = s->par.task_bad;
  double t_halo = 0.0;
  double t0 = MPI_Wtime();
  s->dt = timestep_compute(s);
  /* the time at the end of the step, as the update below makes it */
  const double t_new = s->stage == sph_stage_push ? s->time + s->dt : s->time;
  if (!owned_blocks) { /* the passes in sequence, each a parallel loop */
    const size_t b = sim_owned_begin(s), e = sim_owned_end(s);
    halo_exchange(s, halo_state);
    double t1 = MPI_Wtime();
    walls_extrapolate(s, b, e);
    double t2 = MPI_Wtime();
    halo_exchange(s, halo_walls);
    t_halo = (t1 - t0) + (MPI_Wtime() - t2);
    artificial_stress_compute(s, 0, p->n);
    sph_rates_prepare(s, 0, p->n);
    sph_rates_compute(s, b, e);
    s->integrator->advance(s, b, e);
    block_finish(s, b, e, t_new, mx[0], &bad[0]);
    for (int k = 1; k < nb; k++) {
      mx[k][0] = mx[k][1] = mx[k][2] = mx[k][3] = 0.0;
      bad[k] = SIZE_MAX;
    }
  } else {
  halo_post(s, halo_state);
  t_halo += MPI_Wtime() - t0;
  block_bounds(s, nb);
  const long ep = ++s->par.task_epoch;
  const int has_halo = s->par.halo.nb_rank[0] >= 0 || s->par.halo.nb_rank[1] >= 0;
  long *f_ext = s->par.task_flags, *f_rates = f_ext + nb, *f_state = f_rates + nb,
       *f_walls = f_state + 1;
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    const int k0 = (int)((long)t * nb / nt), k1 = (int)((long)(t + 1) * nb / nt);
    size_t b, e;
    /* the interior blocks first, while the state halo is in flight; the
     * edge blocks need it (MPI from the main thread only) */
    for (int pass = 0; pass < 2; pass++) {
      if (t == 0 && pass == 1) {
        double tw = MPI_Wtime();
        halo_wait(s, halo_state);
        t_halo += MPI_Wtime() - tw;
        flag_set(f_state, ep);
      }
      for (int k = k0; k < k1; k++) {
        const int edge = k == 0 || k == nb - 1;
        if (edge != (pass == 1)) continue;
        if (edge) flag_wait(f_state, ep);
        block_range(s, k, &b, &e);
        walls_extrapolate(s, b, e);
        artificial_stress_compute(s, b, e);
        sph_rates_prepare(s, b, e);
        flag_set(&f_ext[k], ep);
      }
    }
    if (t == 0 && has_halo) { /* the wall halo is in flight while the interior rates run */
      flag_wait(&f_ext[0], ep);
      flag_wait(&f_ext[nb - 1], ep);
      double tw = MPI_Wtime();
      halo_post(s, halo_walls);
      t_halo += MPI_Wtime() - tw;
    }
    /* A block's rates read its neighbours' pair data; only the edge blocks
     * see the halo, so only they wait for the wall halo. */
    for (int pass = 0; pass < 2; pass++) {
      if (t == 0 && pass == 1) {
        double tw = MPI_Wtime();
        if (has_halo) halo_wait(s, halo_walls);
        t_halo += MPI_Wtime() - tw;
        const struct sph_halo *h = &s->par.halo;
        artificial_stress_compute(s, h->recv_begin[0], h->recv_end[0]);
        artificial_stress_compute(s, h->recv_begin[1], h->recv_end[1]);
        sph_rates_prepare(s, h->recv_begin[0], h->recv_end[0]);
        sph_rates_prepare(s, h->recv_begin[1], h->recv_end[1]);
        flag_set(f_walls, ep);
      }
      for (int k = k0; k < k1; k++) {
        const int edge = k == 0 || k == nb - 1;
        if (edge != (pass == 1)) continue;
        if (edge) flag_wait(f_walls, ep);
        if (k > 0) flag_wait(&f_ext[k - 1], ep);
        if (k + 1 < nb) flag_wait(&f_ext[k + 1], ep);
        block_range(s, k, &b, &e);
        sph_rates_compute(s, b, e);
        flag_set(&f_rates[k], ep);
      }
    }
    for (int k = k0; k < k1; k++) { /* the update waits until the neighbours have read */
      if (k > 0) flag_wait(&f_rates[k - 1], ep);
      if (k + 1 < nb) flag_wait(&f_rates[k + 1], ep);
      block_range(s, k, &b, &e);
      s->integrator->advance(s, b, e);
      block_finish(s, b, e, t_new, mx[k], &bad[k]);
    }
  }
  }
  if (s->stage == sph_stage_push) s->time += s->dt;
  if (s->cfg.gravity_tilt_rate != 0.0) sim_set_gravity(s, s->time);
  walls_update(s, s->time, &s->shortening); /* the wall particles moved in the blocks */
  double m[4] = {0, 0, 0, 0};
  for (int k = 0; k < nb; k++)
    for (int q = 0; q < 4; q++)
      if (mx[k][q] > m[q]) m[q] = mx[k][q];
  for (int k = 0; k < nb; k++)
    if (bad[k] != SIZE_MAX) report_blow_up(s, bad[k]);
  double t4 = MPI_Wtime();
  /* the step's one reduction (MAX over the ranks) */
  struct {
    double disp2, v2, a2;           /* maxima of the step (walls before their move) */
    struct sph_control_flags flags; /* control/: signals, wall-clock limits */
    double disp2_moved;             /* displacement^2 with the walls moved */
    double failed;                  /* a rank found a blow-up (s->failure) */
  } red = {.disp2 = m[0], .v2 = m[1], .a2 = m[2], .disp2_moved = m[3],
           .failed = s->failure[0] != 0};
  _Static_assert(sizeof red % sizeof(double) == 0, "the reduction is doubles only");
  if (s->ctl.sample) s->ctl.sample(s, &red.flags);
  MPI_Allreduce(MPI_IN_PLACE, &red, (int)(sizeof red / sizeof(double)), MPI_DOUBLE, MPI_MAX,
                s->comm);
  if (red.failed > 0) sph_fail_all(s->failure[0] ? s->failure : NULL);
  m[0] = red.disp2, m[1] = red.v2, m[2] = red.a2;
  s->ctl.flags = red.flags;
  /* the neighbour lists stay valid while every particle, the walls at
   * their new positions included, is within skin/2 of xr */
  if (!(2.0 * sqrt(red.disp2_moved) < s->skin)) s->nlist.valid = 0;
  s->ctl.step = s->total_steps + 1;
  s->v_max = sqrt(m[1]);
  s->a_max = sqrt(m[2]);
  s->step++;
  s->total_steps++;
  double t5 = MPI_Wtime();
  int rebuild = 2.0 * sqrt(m[0]) >= s->skin;
  /* The neighbour order is fixed at rebuilds, so the rebuild steps must not
   * depend on the decomposition or on [parallel] settings: they follow the
   * motion alone (the reduced displacement). A load-balance check falls due
   * every balance_interval steps and runs at the next such rebuild, where
   * a new split costs nothing extra and changes no result. */
  if (s->cfg.balance_interval > 0 && s->total_steps % s->cfg.balance_interval == 0)
    s->par.balance_due = 1;
  if (rebuild && s->par.balance_due) {
    if (decomposition_balance(s, s->cfg.balance_trigger)) s->par.rebalances++;
    s->par.balance_due = 0;
  }
  if (rebuild) halo_rebuild(s);
  double t6 = MPI_Wtime();
  s->timers.halo += t_halo + (t5 - t4);
  s->timers.compute += (t4 - t0) - t_halo;
  s->timers.rebuild += t6 - t5;
}

