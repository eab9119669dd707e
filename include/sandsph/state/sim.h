/* The state of one run: the particles and everything the modules above
 * read or advance (materials, walls, halo ranges, time, cadence). Plain
 * data; the functions that work on it live in the modules (walls, sph,
 * time, parallel, io, control, geostatic, run). */
#ifndef SANDSPH_STATE_SIM_H
#define SANDSPH_STATE_SIM_H

#include <mpi.h>

#include "sandsph/config/config.h"
#include "sandsph/constitutive/model.h"
#include "sandsph/core/grid.h"
#include "sandsph/core/nlist.h"
#include "sandsph/core/particles.h"
#include "sandsph/kernel/kernel.h"

enum sph_stage { sph_stage_geostatic = 0, sph_stage_push = 1 };

/* Runtime data of a wall (its motion is analytic in time, so wall
 * positions never drift and are identical on every rank). */
struct wall_condition;

struct sph_wall {
  double velocity[2];   /* target velocity */
  double ramp_time;
  double normal[2];     /* unit normal pointing into the soil (free slip) */
  int slip;             /* enum sph_slip */
  const struct wall_condition *condition; /* of slip (walls/conditions.h) */
  double friction_mu, friction_cohesion;  /* slip = coulomb: tan(phi_b), c_b */
  double friction_vslip; /* slip = coulomb: faster is sliding (walls/setup.c) */
  int mobile;
  double disp[2], vnow[2]; /* current displacement and velocity (walls_update) */
  int is_box;           /* impenetrable (time/): 1 at least 3 layers thick, 2 thin on another box */
  double box[4];        /* xmin xmax ymin ymax at rest */
  double omega;         /* rad/s target angular velocity about pivot (ramped as velocity) */
  double pivot[2];      /* rotation centre at rest; moves with disp; torques about it */
  double t_stop;        /* push time after which the wall rests (INFINITY: never) */
};

/* The walls as walls/ and the integrator's box contact take them: n
 * walls at w (sim_walls gives the run's). */
struct sph_wall_set {
  int n;
  struct sph_wall *w;
};

/* Per-material constants used in the loops. */
struct sph_material {
  const struct constitutive_model *model;
  struct constitutive_params par;
  double K, G;          /* elastic moduli of the model */
  double rho0;
  double c_p;           /* P-wave speed sqrt((K + 4G/3)/rho0) */
  int state0;           /* its model's first state slot (p->state[state0 + k]) */
};

/* The model state of particle i of material m, for update (st: at least
 * m->model->nstate doubles), and back. */
static inline void sim_state_get(const struct sph_material *m, const struct sph_particles *p,
                                 size_t i, double *st) {
  for (int k = 0; k < m->model->nstate; k++) st[k] = p->state[m->state0 + k][i];
}
static inline void sim_state_put(const struct sph_material *m, struct sph_particles *p, size_t i,
                                 const double *st) {
  for (int k = 0; k < m->model->nstate; k++) p->state[m->state0 + k][i] = st[k];
}

/* One neighbour of the halo: a rank (this one too, for a periodic image)
 * and the wrap under which its cells appear in this rank's ring (x of its
 * particles + wrap * domain length). Both sides list the particles they
 * exchange in gid order, so a per-step message is a pack and an unpack by
 * index; the wall lists are the wall particles of those. */
struct sph_halo_link {
  int rank, wrap;
  size_t *send, *recv;           /* owned particles sent / ghosts received */
  size_t nsend, nrecv, cap_send, cap_recv;
  size_t *send_w, *recv_w;       /* their wall particles */
  size_t nsend_w, nrecv_w, cap_send_w, cap_recv_w;
  double *sendbuf, *recvbuf;
  size_t sendcap, recvcap;
};

/* Halo bookkeeping: the links of the rank's ring of ghost cells. */
struct sph_halo {
  int nlinks, cap_links;
  struct sph_halo_link *link;
  MPI_Request *req;     /* 2 per link */
  int nreq;
  double bytes_sent;    /* statistics */
};

/* Which rank owns which cells: px slabs of whole cell columns along x
 * (bounds xb), each cut into py runs of rows (bounds yb per slab), both at
 * equal cost (parallel/decomposition.c); rank = ix * py + iy. */
struct sph_decomposition {
  int px, py;
  int *xb;              /* px + 1 column bounds */
  int *yb;              /* px * (py + 1): slab ix's rows [yb[ix*(py+1)+iy], ...+1) */
};

struct sph_integrator;

/* The decisions between steps that depend on a clock or a signal, each
 * 0 or 1 and MAX-reduced over the ranks (a signal on any rank, the clocks
 * of rank 0), so that every rank decides the same (control/control.c).
 * Doubles only: they travel in the step's one MPI_DOUBLE reduction. */
struct sph_control_flags {
  double signal;        /* a stop signal arrived */
  double wall_limit;    /* [run] max_wall_time reached */
  double ckpt_wall_due; /* [checkpoint] every_wall elapsed */
  double snap_wall_due; /* [output] snapshot_wall elapsed */
};

/* What the pair loop reads of a neighbour j, computed once per step for
 * every local particle by sph_rates_prepare (sph/rates.c) with the very
 * operations the loop did per pair: x, the velocity the soil sees (v of
 * soil, vw of walls), V = m / rho, S = sigma / rho^2 (xx yy xy), then m,
 * rho, the P-wave speed of its material (soil) and 1 for a wall. One
 * record of SPH_PD_N doubles per particle, 64-byte aligned (two cache
 * lines; the loops load its SPH_PD_USED fields with lane_load_fields,
 * core/lanes.h: by rows where the CPU has AVX-512), and after the n local
 * particles a sentinel far from everything
 * (the padding of the vector neighbour lists). Sized at each rebuild. */
enum { PD_X, PD_Y, PD_VX, PD_VY, PD_V, PD_SXX, PD_SYY, PD_SXY, PD_M, PD_RHO, PD_CP,
       PD_WALL, SPH_PD_USED, SPH_PD_N = 16 };
struct sph_pair_data {
  size_t cap;        /* records */
  double *rec;       /* rec[SPH_PD_N * j + PD_...] */
};

/* The phases of a step's task graph, as timed per thread and traced. */
enum sph_phase { SPH_PHASE_PREPARE, SPH_PHASE_HALO, SPH_PHASE_RATES, SPH_PHASE_UPDATE,
                 SPH_PHASE_REDUCTION, /* the previous step's reduction completed in the graph */
                 SPH_PHASE_N };

/* One executed task of a traced step: its thread, phase, block, times. */
struct sph_task_event {
  double t0, t1; /* MPI_Wtime */
  long step;
  int thread, phase, block;
};

/* The step's task graph bookkeeping (parallel/step.c): blocks of owned
 * cells sized on measured cost, their dependency tokens and partial
 * results, per-thread busy time per phase, and an optional trace. */
struct sph_tasks {
  int cap;                  /* blocks allocated */
  int *cells;               /* nb + 1 bounds: block k owns local cells [cells[k], cells[k+1]) */
  char *tok;                /* 2 * cap + 3 dependency tokens: prepared, rates done, halos in,
                             * the previous reduction in */
  long *flags;              /* [parallel] engine = owned: 2 * cap + 2 pass flags (the step
                             * whose pass last finished) */
  long epoch;
  double (*maxima)[4];      /* per block: displacement^2 (walls before their move), v^2,
                             * a^2, displacement^2 (walls moved) */
  size_t *bad;              /* per block: first particle that blew up, or SIZE_MAX */
  double *block_s;          /* per block: measured seconds of its tasks this step */
  double *cell_cost;        /* per local cell: smoothed measured seconds */
  int cost_rect[4];         /* the owned rectangle the costs belong to (col_lo, col_hi,
                             * row_lo, row_hi; col_hi = 0: none yet) */
  int nthreads;             /* rows of busy */
  int no_tasks_env;         /* SANDSPH_NO_TASKS was set (the passes in sequence) */
  double (*busy)[8];        /* per thread: seconds per phase, [SPH_PHASE_N] = in the graph */
  struct sph_task_event *trace; /* [parallel] trace_steps: the events of those steps */
  size_t trace_n, trace_cap;
  /* The step's reduction in flight ([parallel] overlap_reduction): its
   * buffer (the doubles of parallel/step.c's struct step_reduction), its
   * request, the step it belongs to; completed by the next step (while its
   * pair data and rates go ahead) or by step_settle. */
  double red_buf[16];
  MPI_Request red_req;
  int red_pending;          /* a reduction is in flight */
  int overlap;              /* this stage may overlap it (the stage loop sets it) */
  long red_step;            /* total_steps after the step it belongs to */
  double t_new;             /* the time at the end of the step (once its dt is known) */
  int spec_abort;           /* the steps' rates went ahead on stale lists: redo */
  double red_wait_s;        /* this step's time in the reduction's completing task */
  long overlapped, redone;  /* steps that overlapped their predecessor's reduction; redone */
};

/* The parallel runtime of a rank beside the physics: its part of the
 * domain, the halos, the thread blocks of the step (parallel/). */
struct sph_runtime {
  struct sph_halo halo;
  struct sph_decomposition dec; /* who owns which cells */
  long migrated;        /* particles moved to another rank (this rank received) */
  long rebalances;      /* times the split was redone */
  double imbalance;     /* last measured max/mean cost - 1 */
  int balance_due;      /* a load-balance check waits for the next rebuild */
  int mpi_thread_level; /* MPI_Init_thread provided level */
  struct sph_tasks tasks; /* the step's task graph (parallel/step.c) */
};

/* Output and checkpoint cadence of the run (part of the checkpointed
 * state, but for the wall-clock marks and the due flags). */
struct sph_cadence {
  double next_snap_shortening, next_snap_time;
  int snapshots_written;
  double next_ckpt_time;
  long last_ckpt_step;
  long series_rows;     /* rows of series.csv at the last checkpoint (-1: unknown) */
  int ckpt_due, snap_wall_due;
  double wall_start, wall_last_ckpt, wall_last_snap; /* MPI_Wtime marks */
};

struct sph_sim;

/* Stop requests and the control flags between steps (control/). */
struct sph_control {
  volatile int stop_requested; /* signal or wall-time limit: checkpoint and stop */
  /* control flags (signal, wall-time limits) reduced with the step's
   * maxima, so a step costs one Allreduce; valid for `step` only.
   * `sample` (set by control/) fills this rank's part; NULL: none. */
  void (*sample)(const struct sph_sim *s, struct sph_control_flags *f);
  struct sph_control_flags flags;
  long step;
};

/* The quasi-static watch of the push (run/push.c). */
struct sph_qs_watch {
  int warned;           /* the warning was printed */
  double max_ratio, max_inertial; /* largest values of the push so far */
};

/* Timings of the push stage (s), for timings.json. */
struct sph_timings {
  double halo, rebuild, compute, output;
  double reduction;     /* the step's Allreduce, waiting for the slowest rank included */
  double snap, ckpt;    /* time in snapshots and checkpoints */
  long n_snap, n_ckpt;
};

/* The timed processes of the push (process/) and the particle ledger:
 * part of the checkpointed state. Counts are global (every rank alike). */
struct sph_process_state {
  double next_due;      /* shortening (m) or time (s) of the next action; INFINITY: done */
  long actions;         /* actions done */
  long added, removed;  /* particles */
};
struct sph_ledger {
  int64_t next_gid;     /* the global id of the next new particle */
  int64_t n_initial, n_added, n_removed; /* particles (soil and wall) */
  double m_initial, m_added, m_removed;  /* kg/m */
  struct sph_process_state proc[SPH_MAX_PROCESSES];
};

struct sph_sim {
  struct sph_config cfg;
  MPI_Comm comm;
  int rank, nranks;
  int quiet;

  /* physics state: particles, their cells, materials, walls, time */
  struct sph_particles p;
  struct sph_grid grid;
  struct sph_kernel kern;
  const struct sph_integrator *integrator;
  struct sph_nlist nlist;      /* neighbour lists of the last rebuild (core/nlist.h) */
  struct sph_pair_data pd;     /* per-step neighbour data (sph/rates.c) */

  int nmat;
  struct sph_material mat[SPH_MAX_MATERIALS];
  int nwalls;
  struct sph_wall walls[SPH_MAX_WALLS];

  double g[2];          /* gravity vector (tilted by the décollement dip) */
  double c_max;         /* largest P-wave speed */
  double h, spacing, wall_rho;
  double skin;          /* m: rebuild when 2 max displacement exceeds it */
  double domain_height; /* for the kinetic-energy tolerance */
  int64_t n_soil_global, n_wall_global;

  int stage;            /* enum sph_stage */
  long step;            /* steps of the current stage */
  long total_steps;
  double time;          /* push time (s) */
  double dt;
  double damping;       /* c_d, 1/s: nonzero only in the geostatic stage */
  double a_max, v_max;  /* last step, owned soil, reduced */
  double shortening;
  long rebuilds;
  long wall_contacts;   /* soil particles put back on a box wall face (this rank) */
  int resumed;          /* state came from a checkpoint */
  int settling;         /* in the settle of k0 / implicit (geostatic_settle; checkpointed) */
  char failure[640];    /* why this rank stops the run (parallel/step.c), "" if fine */

  struct sph_runtime par;     /* parallel runtime (parallel/) */
  struct sph_cadence cadence; /* output and checkpoint cadence (run/, control/, io/) */
  struct sph_control ctl;     /* stop requests, control flags (control/) */
  struct sph_qs_watch qs;     /* quasi-static watch (run/push.c) */
  struct sph_timings timers;  /* push-stage timings (io/timings.c) */
  struct sph_ledger ledger;   /* processes and the particle ledger (process/) */
};

/* Owned particle range (owned particles are contiguous after a rebuild). */
static inline size_t sim_owned_begin(const struct sph_sim *s) {
  return s->grid.cell_start[0];
}
static inline size_t sim_owned_end(const struct sph_sim *s) {
  return s->grid.cell_start[s->grid.ncells_owned];
}

/* The run's walls, and the push time they are at when the run is at t:
 * 0 before the push (the walls rest in the geostatic stage). */
static inline struct sph_wall_set sim_walls(struct sph_sim *s) {
  return (struct sph_wall_set){s->nwalls, s->walls};
}
static inline double sim_wall_time(const struct sph_sim *s, double t) {
  return s->stage == sph_stage_push ? t : 0.0;
}

/* Gravity at push time t: [gravity] tilt, turned by tilt_rate. */
void sim_set_gravity(struct sph_sim *s, double t);

#endif
