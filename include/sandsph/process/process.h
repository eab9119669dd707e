/* Timed processes of the push stage that add or remove particles between
 * steps ([process.NAME]: sedimentation, erosion, remove_wall), and the
 * particle ledger. One plug-in per kind (src/process/process_<kind>.c, a
 * line in PROCESS_KINDS of processes.c), owning its keys like the wall
 * shapes. The particle arrays change only here, followed at once by a
 * neighbour rebuild (parallel/halo.c), and every decision is made from
 * global values, so the result does not depend on ranks or threads. */
#ifndef SANDSPH_PROCESS_PROCESS_H
#define SANDSPH_PROCESS_PROCESS_H

#include "sandsph/state/sim.h"

/* The changes one action asks for: new particles (a global list, the same
 * on every rank, in x-then-y order: they get ids in that order) and a flag
 * per local particle to remove (owned particles only). */
struct process_change {
  size_t nadd, cap;
  double *xy;          /* x y per new particle */
  double *syy;         /* its sigma_yy (Pa); sigma_xx = sigma_zz = k0 sigma_yy */
  double k0;
  int material, marker;
  unsigned char *remove; /* p->n flags */
};

struct sph_process_kind {
  struct config_plugin config; /* name, its keys, its check (config/config.h) */
  /* One action: fill ch (collective; identical decisions on every rank). */
  void (*act)(struct sph_sim *s, const struct sph_process_config *pc, struct process_change *ch);
  /* After a restart, for a process that has acted (remove_wall: the wall
   * stays gone). NULL: nothing. */
  void (*resume)(struct sph_sim *s, const struct sph_process_config *pc);
};

/* Adds every kind's keys to the schema ([process] kind), before any config. */
void processes_register(void);
const struct sph_process_kind *process_kind_of(int id);

/* The ledger and the schedules of a fresh run (after the scene is built). */
void processes_setup(struct sph_sim *s);
/* After a restart: what the processes that acted leave behind. */
void processes_resume(struct sph_sim *s);
/* After a push step: the actions that fell due, then one neighbour rebuild
 * if a particle came or went. Returns the number of actions. Collective. */
int processes_after_step(struct sph_sim *s);

/* Helpers for the kinds (processes.c). The surface: per lattice column i
 * (x_i = xmin + (i + 1/2) dx, nx of them), the highest soil (top[i]) and
 * wall (wall_top[i]) particle centre within dx of x_i, -HUGE_VAL where none;
 * global (MAX over the ranks). Caller frees both. */
int process_surface(const struct sph_sim *s, double **top, double **wall_top);
/* The process's surface height at x (flat, slope; fill_lows: ymax - margin). */
double process_level(const struct sph_process_config *pc, double x, double ymax);
/* Appends one new particle to ch. */
void process_change_add(struct process_change *ch, double x, double y, double syy);

#endif
