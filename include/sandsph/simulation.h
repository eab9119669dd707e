/* The state of one run and the stages that advance it. */
#ifndef SANDSPH_SIMULATION_H
#define SANDSPH_SIMULATION_H

#include <mpi.h>

#include "sandsph/config.h"
#include "sandsph/diagnostics.h"
#include "sandsph/drucker_prager.h"
#include "sandsph/grid.h"
#include "sandsph/kernel.h"
#include "sandsph/particles.h"

struct sph_output;

/* Runtime data of a wall (its motion is analytic in time, so wall
 * positions never drift and are identical on every rank). */
struct sph_wall {
  double velocity[2];   /* target velocity */
  double ramp_time;
  double normal[2];     /* unit normal pointing into the soil (free slip) */
  int slip;
  int mobile;
  double disp[2], vnow[2]; /* current displacement and velocity (walls_set_motion) */
  int is_box;           /* a box at least 3 layers thick: impenetrable (integrate.c) */
  double box[4];        /* xmin xmax ymin ymax at rest */
};

/* Per-material constants used in the loops. */
struct sph_material {
  struct dp_params dp;
  double rho0;
  double c_p;           /* P-wave speed sqrt((K + 4G/3)/rho0) */
};

/* Halo bookkeeping: one slot per side (0 = left, 1 = right). */
struct sph_halo {
  int nb_rank[2];       /* neighbour rank or -1 */
  double shift[2];      /* added to received x (periodic images) */
  size_t send_begin[2], send_end[2]; /* owned boundary column ranges */
  size_t recv_begin[2], recv_end[2]; /* halo column ranges */
  double *sendbuf[2], *recvbuf[2];
  size_t sendcap[2], recvcap[2];
  MPI_Request req[4];
  int nreq;
  double bytes_sent;    /* statistics */
};

struct sph_sim {
  struct sph_config cfg;
  MPI_Comm comm;
  int rank, nranks;
  int quiet;

  struct sph_particles p;
  struct sph_grid grid;
  struct sph_kernel kern;
  struct sph_halo halo;
  int *col_bounds;      /* nranks + 1: rank r owns columns [b[r], b[r+1]) */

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
  long migrated;
  long rebalances;      /* times the column split was redone */
  double imbalance;     /* last measured max/mean cost - 1 */
  int mpi_thread_level; /* MPI_Init_thread provided level */
  char *task_deps;      /* dependency tokens of the task blocks */
  double (*task_maxima)[3]; /* per task block: displacement^2, v^2, a^2 */        /* particles moved to another rank (this rank received) */

  /* output and checkpoint cadence (part of the checkpointed state) */
  double next_snap_shortening, next_snap_time;
  int snapshots_written;
  int resumed;          /* state came from a checkpoint */
  double next_ckpt_time;
  long last_ckpt_step;
  volatile int stop_requested; /* signal or wall-time limit: checkpoint and stop */
  int ckpt_due, snap_wall_due;
  /* control flags (signal, wall-time limits) reduced with the step's
   * maxima, so a step costs one Allreduce; valid for control_step only */
  double control[4];
  long control_step;
  double wall_start, wall_last_ckpt, wall_last_snap;

  /* timings (s) */
  double t_halo, t_rebuild, t_compute, t_output;
  double t_snap, t_ckpt; /* push stage: time in snapshots and checkpoints */
  long n_snap, n_ckpt;
};

/* Builds the particles of the scene and the decomposition. Input errors
 * are reported as file:line and make it return non-zero on every rank. */
/* Gravity at push time t: [gravity] tilt, turned by tilt_rate. */
void simulation_set_gravity(struct sph_sim *s, double t);
int simulation_init(struct sph_sim *s, const struct sph_config *cfg,
                    MPI_Comm comm, int quiet);
void simulation_free(struct sph_sim *s);

/* Geostatic stage then push; writes through `out` (may be NULL). Returns
 * the number of push steps taken, or -1 when it stopped early on a signal
 * or run.max_wall_time (after writing a checkpoint). max_steps > 0 limits
 * the push steps. */
long simulation_run(struct sph_sim *s, struct sph_output *out, long max_steps);

/* SIGTERM, SIGINT, SIGUSR1: checkpoint at the next step and stop. */
void simulation_install_signal_handlers(void);
/* Checkpoint cadence and stop requests, after every step of either stage. */
void simulation_after_step(struct sph_sim *s, struct sph_output *out);

/* One explicit step of the current stage (halo, passes, update). */
void simulation_step(struct sph_sim *s);
/* Global measures, reduced deterministically (identical on all ranks). */
void simulation_diagnostics(struct sph_sim *s, struct sph_diagnostics *d);

/* Modules (one file each) */
void scene_build(struct sph_sim *s, int *nerrors);
void walls_set_motion(struct sph_sim *s, double t, double *disp_out);
void walls_extrapolate(struct sph_sim *s, size_t begin, size_t end);
void sph_rates_compute(struct sph_sim *s, size_t begin, size_t end);
void artificial_stress_compute(struct sph_sim *s, size_t begin, size_t end);
void integrate_advance(struct sph_sim *s, size_t begin, size_t end);
double timestep_compute(const struct sph_sim *s);
int decomposition_balance(struct sph_sim *s, double trigger);
/* The partitioner: contiguous column ranges of equal cost, >= 1 column per
 * rank (bounds has nranks + 1 entries). */
void decomposition_split(const double *cost, int ncol, int nranks, int *bounds);
/* Re-bins, migrates and rebuilds ghosts. keep_reference = 1 bins by the
 * positions of the last rebuild (restart), else the current positions
 * become the new reference. */
void halo_rebuild_from(struct sph_sim *s, int keep_reference);
void halo_rebuild(struct sph_sim *s);
void halo_exchange(struct sph_sim *s, int fields);
void halo_post(struct sph_sim *s, int fields);
void halo_wait(struct sph_sim *s, int fields);
double decomposition_imbalance(struct sph_sim *s);
void halo_free(struct sph_halo *h);
int geostatic_run(struct sph_sim *s, struct sph_output *out);
/* Zero the soil velocities and take the current positions as the reference
 * for displacements: the end of every geostatic method. */
void geostatic_come_to_rest(struct sph_sim *s);

/* fields for halo_exchange */
enum { halo_state = 1, halo_walls = 2 };

/* Owned particle range (owned particles are contiguous after a rebuild). */
static inline size_t sim_owned_begin(const struct sph_sim *s) {
  return s->grid.cell_start[s->grid.ncy];
}
static inline size_t sim_owned_end(const struct sph_sim *s) {
  return s->grid.cell_start[s->grid.ncells - s->grid.ncy];
}

#endif
