/* sandsph: command line. `sandsph run SCENE.ini [options]`. */
#include <mpi.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sandsph/config/config.h"
#include "sandsph/control/control.h"
#include "sandsph/core/error.h"
#include "sandsph/io/checkpoint.h"
#include "sandsph/io/output.h"
#include "sandsph/run/run.h"
#include "sandsph_config.h"
#include "version.h"

extern char **environ;

/* The result summary of a run directory (tools/summary.py: slopes, taper
 * against the critical taper, v_rms/V, thrusts; also into summary.json),
 * by Debian's python3 with numpy and h5py. Returns its exit status, or -1
 * with a note when it cannot start (the run's own result is unaffected). */
/* Where tools/summary.py is: $SANDSPH_TOOLS_DIR; else the installed tools
 * relative to this binary (<bindir>/../share/sandsph/tools); else, for a
 * binary running from its build directory only, the source tree. */
static void summary_script(char *script, size_t n) {
  if (getenv("SANDSPH_TOOLS_DIR")) {
    snprintf(script, n, "%s/summary.py", getenv("SANDSPH_TOOLS_DIR"));
    return;
  }
  char exe[SPH_PATH_MAX] = "", bin[SPH_PATH_MAX] = "";
  const ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (len > 0) {
    exe[len] = 0;
    char *slash = strrchr(exe, '/');
    if (slash) *slash = 0;
  }
  if (!realpath(SANDSPH_BUILD_BIN_DIR, bin)) bin[0] = 0;
  if (exe[0] && bin[0] && !strcmp(exe, bin))
    snprintf(script, n, "%s/summary.py", SANDSPH_TOOLS_DIR); /* an uninstalled build */
  else if (SANDSPH_SHARE_FROM_BIN[0] == '/')
    snprintf(script, n, "%s/tools/summary.py", SANDSPH_SHARE_FROM_BIN);
  else
    snprintf(script, n, "%s/%s/tools/summary.py", exe, SANDSPH_SHARE_FROM_BIN);
}

static int print_summary(const char *dir) {
  char script[3 * SPH_PATH_MAX];
  summary_script(script, sizeof script);
  const char *py = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  if (access(script, R_OK) != 0) {
    sph_report_error("no summary: %s not found (install sandsph, or set "
                     "SANDSPH_TOOLS_DIR to a tools/ folder)", script);
    return -1;
  }
  fflush(stdout);
  char *args[] = {(char *)py, script, (char *)dir, NULL};
  pid_t pid;
  if (posix_spawnp(&pid, py, NULL, NULL, args, environ) != 0) {
    sph_report_error("no summary: cannot start %s", py);
    return -1;
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0) {}
  return WIFEXITED(st) ? WEXITSTATUS(st) : 1;
}

static void usage(FILE *f) {
  fprintf(f,
          "sandsph %s: elasto-plastic SPH for sandbox tectonics\n\n"
          "usage:\n"
          "  sandsph run SCENE.ini [--output DIR] [--set section.key=value ...]\n"
          "                        [--max-steps N] [--quiet] [--force]\n"
          "                        [--restart DIR_OR_CHECKPOINT]\n"
          "  sandsph check SCENE.ini [--set ...]   validate the scene, write nothing\n"
          "  sandsph analyze RUN_DIR               the result summary of a run\n"
          "  sandsph config-reference               every config key (Markdown)\n"
          "  sandsph --help | --version\n\n"
          "options:\n"
          "  --output DIR        results directory (default [output] dir)\n"
          "  --set s.key=value   override a config key (repeatable; instance\n"
          "                      sections as material.sand.friction=30)\n"
          "  --max-steps N       stop the push after N steps\n"
          "  --quiet             no progress lines (and no summary)\n"
          "  --summary, --no-summary\n"
          "                      print the result summary at the end of a run with\n"
          "                      a mobile wall (default: when stdout is a terminal)\n"
          "  --force             write into DIR even if it holds a run\n"
          "  --restart PATH      continue from the newest checkpoint of a run\n"
          "                      directory (or from one checkpoint file); any\n"
          "                      rank/thread count continues bit for bit\n\n"
          "signals: SIGTERM, SIGINT, SIGHUP, SIGUSR1 and SIGUSR2 write a checkpoint\n"
          "at the next step and stop with exit code 0 (so does [run] max_wall_time).\n"
          "Through mpiexec send SIGUSR1 (Open MPI forwards it), or run under\n"
          "scripts/sandsph-mpiexec, which turns TERM, INT and HUP into USR1. A TERM\n"
          "or INT (Ctrl-C) to plain mpiexec reaches the ranks 1 s later and they are\n"
          "killed 1 s after that (odls_base_sigkill_timeout): the stop's checkpoint\n"
          "is written only if it fits in that second (else the previous one stays\n"
          "the newest), and mpiexec exits 1 (docs/cluster.md).\n\n"
          "exit codes: 0 success, 2 bad input, 1 failed run.\n"
          "parallel: mpiexec -n RANKS sandsph run ...; threads per rank from\n"
          "OMP_NUM_THREADS (use mpiexec --bind-to none for threads).\n",
          SANDSPH_GIT_VERSION);
}

static int bad_usage(const char *msg, const char *arg) {
  if (sph_rank() == 0)
    sph_report_error("%s%s%s\ntry 'sandsph --help'", msg, arg ? ": " : "", arg ? arg : "");
  MPI_Finalize();
  return sph_exit_bad_input;
}

int main(int argc, char **argv) {
  control_install_signal_handlers(); /* before anything else: no signal is lost */
  sandsph_register_plugins();        /* the wall shapes' keys, before any config */
  int provided;
  /* SERIALIZED: the halo messages are completed by the main thread inside
   * the step's parallel region (parallel/step.c). SANDSPH_NO_TASKS=1 asks
   * for FUNNELED, which runs each step as plain parallel loops (for
   * comparison). */
  MPI_Init_thread(&argc, &argv, getenv("SANDSPH_NO_TASKS") ? MPI_THREAD_FUNNELED : MPI_THREAD_SERIALIZED, &provided);
  if (argc < 2) return bad_usage("missing command", NULL);
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    if (sph_rank() == 0) usage(stdout);
    MPI_Finalize();
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    if (sph_rank() == 0) printf("sandsph %s\n", SANDSPH_GIT_VERSION);
    MPI_Finalize();
    return 0;
  }
  if (!strcmp(cmd, "config-reference")) {
    if (sph_rank() == 0) config_write_reference(stdout);
    MPI_Finalize();
    return 0;
  }
  if (!strcmp(cmd, "analyze")) {
    int rc = 0;
    if (argc != 3) {
      rc = bad_usage("analyze needs one run directory", NULL);
      return rc;
    }
    if (sph_rank() == 0) rc = print_summary(argv[2]);
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    return rc < 0 ? sph_exit_failed_run : rc;
  }
  int check_only = !strcmp(cmd, "check");
  if (strcmp(cmd, "run") && !check_only) return bad_usage("unknown command", cmd);
  const char *scene = NULL, *outdir = NULL, *restart = NULL;
  long max_steps = 0;
  int quiet = 0, force = 0, nset = 0, summary = -1; /* -1: if stdout is a terminal */
  char **sets = malloc(sizeof(char *) * (size_t)argc);
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      if (sph_rank() == 0) usage(stdout);
      MPI_Finalize();
      return 0;
    }
    if (!strcmp(a, "--output") || !strcmp(a, "-o")) {
      if (++i >= argc) return bad_usage("--output needs a directory", NULL);
      outdir = argv[i];
    } else if (!strcmp(a, "--set")) {
      if (++i >= argc) return bad_usage("--set needs section.key=value", NULL);
      sets[nset++] = argv[i];
    } else if (!strncmp(a, "--set=", 6)) {
      sets[nset++] = (char *)a + 6;
    } else if (!strcmp(a, "--max-steps")) {
      char *end;
      if (++i >= argc) return bad_usage("--max-steps needs a number", NULL);
      max_steps = strtol(argv[i], &end, 10);
      if (*end || max_steps < 0) return bad_usage("--max-steps needs a number >= 0", argv[i]);
    } else if (!strcmp(a, "--summary")) {
      summary = 1;
    } else if (!strcmp(a, "--no-summary")) {
      summary = 0;
    } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
      quiet = 1;
    } else if (!strcmp(a, "--force")) {
      force = 1;
    } else if (!strcmp(a, "--restart")) {
      if (++i >= argc) return bad_usage("--restart needs a run directory or checkpoint file", NULL);
      restart = argv[i];
    } else if (a[0] == '-') {
      return bad_usage("unknown option", a);
    } else if (!scene) {
      scene = a;
    } else {
      return bad_usage("more than one scene file", a);
    }
  }
  if (!scene) return bad_usage("missing SCENE.ini", NULL);
  sph_set_quiet(quiet);

  static struct sph_config cfg;
  if (config_load(&cfg, scene, nset, sets, sph_rank() == 0 ? stderr : NULL)) {
    MPI_Finalize();
    return sph_exit_bad_input;
  }
  if (outdir) snprintf(cfg.output_dir, sizeof cfg.output_dir, "%s", outdir);

  static struct sph_sim sim;
  int nerr = simulation_init(&sim, &cfg, MPI_COMM_WORLD, quiet);
  /* from here on the run's one config is sim.cfg (the loaded one was copied in) */
  if (nerr) {
    MPI_Finalize();
    return sph_exit_bad_input;
  }
  sph_message("sandsph %s: scene '%s' from %s: %lld soil + %lld wall particles, "
              "spacing %g m, h = %g m, %d rank(s) x %d thread(s), cells %d x %d",
              SANDSPH_GIT_VERSION, sim.cfg.name, scene, (long long)sim.n_soil_global,
              (long long)sim.n_wall_global, sim.cfg.spacing, sim.h, sim.nranks,
              omp_get_max_threads(), sim.grid.ncx, sim.grid.ncy);
  char qs_line[512];
  for (int l = 0, len; (len = config_quasi_static_describe(&sim.cfg, l, qs_line, sizeof qs_line)) >= 0;
       l++)
    if (len > 0) sph_message("%s", qs_line);
  if (check_only) {
    sph_message("scene is valid");
    simulation_free(&sim);
    MPI_Finalize();
    return 0;
  }
  /* refuse to mix two runs in one directory */
  int exists = 0;
  if (sph_rank() == 0) {
    char probe[SPH_PATH_MAX + 32];
    snprintf(probe, sizeof probe, "%s/config.ini", sim.cfg.output_dir);
    exists = access(probe, F_OK) == 0;
  }
  MPI_Bcast(&exists, 1, MPI_INT, 0, MPI_COMM_WORLD);
  char ckpt[SPH_PATH_MAX + 64] = "";
  char **cands = NULL; /* rank 0: the checkpoints to try, newest first */
  int ncand = 0;
  if (restart) {
    if (sph_rank() == 0) {
      ncand = checkpoint_candidates(restart, &cands);
      if (ncand) snprintf(ckpt, sizeof ckpt, "%s", cands[0]);
    }
    MPI_Bcast(&ncand, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!ncand) {
      simulation_free(&sim);
      MPI_Finalize();
      return sph_exit_bad_input;
    }
    MPI_Bcast(ckpt, sizeof ckpt, MPI_CHAR, 0, MPI_COMM_WORLD);
    if (!outdir) { /* continue in the run directory the checkpoint belongs to */
      char *slash = strrchr(ckpt, '/');
      if (slash && slash - ckpt >= 12 && !strncmp(slash - 12, "/checkpoints", 12))
        snprintf(sim.cfg.output_dir, sizeof sim.cfg.output_dir, "%.*s", (int)(slash - 12 - ckpt), ckpt);
      else if (slash && slash - ckpt == 11 && !strncmp(ckpt, "checkpoints", 11))
        snprintf(sim.cfg.output_dir, sizeof sim.cfg.output_dir, ".");
    }
  }
  if (exists && !force && !restart) {
    if (sph_rank() == 0)
      sph_report_error("%s already holds a run; use --force to overwrite or "
                       "--output for another directory", sim.cfg.output_dir);
    simulation_free(&sim);
    MPI_Finalize();
    return sph_exit_bad_input;
  }
  /* a restart is checked against its checkpoint before anything is
   * written: a refused one leaves the run directory as it was */
  char from_dir[SPH_PATH_MAX + 64] = ".";
  if (restart) {
    char *slash = strrchr(ckpt, '/');
    if (slash && slash - ckpt >= 12 && !strncmp(slash - 12, "/checkpoints", 12))
      snprintf(from_dir, sizeof from_dir, "%.*s", (int)(slash - 12 - ckpt), ckpt);
    /* the newest checkpoint that reads back whole; a damaged one is
     * named and skipped, a refused one (other physics) stops here */
    int rc = 2;
    for (int k = 0; k < ncand && rc == 2; k++) {
      if (sph_rank() == 0) snprintf(ckpt, sizeof ckpt, "%s", cands[k]);
      MPI_Bcast(ckpt, sizeof ckpt, MPI_CHAR, 0, MPI_COMM_WORLD);
      rc = checkpoint_read(&sim, ckpt);
      if (rc == 2 && k + 1 < ncand)
        sph_warning("--restart: skipping %s; trying the previous checkpoint", ckpt); /* rank 0 */
      else if (rc == 2 && sph_rank() == 0)
        sph_report_error("--restart: skipping %s; no older one is left", ckpt);
    }
    if (sph_rank() == 0) {
      for (int k = 0; k < ncand; k++) free(cands[k]);
      free(cands);
    }
    if (rc) {
      simulation_free(&sim);
      MPI_Finalize();
      return rc == 1 ? sph_exit_bad_input : sph_exit_failed_run;
    }
  }
  struct sph_output *out = output_open_mode(sim.cfg.output_dir, &sim.cfg, MPI_COMM_WORLD, restart != NULL);
  if (!out) {
    simulation_free(&sim);
    MPI_Finalize();
    return sph_exit_failed_run;
  }
  { /* provenance: rank 0's view, broadcast so every rank writes the same */
    char prov[4096] = "";
    if (sph_rank() == 0) {
      char host[256] = "?";
      gethostname(host, sizeof host - 1);
      time_t now = time(NULL);
      char when[64];
      strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", gmtime(&now));
      size_t u = snprintf(prov, sizeof prov, "sandsph %s; host %s; started %s; %d rank(s) x %d "
                          "thread(s); command:", SANDSPH_GIT_VERSION, host, when, sph_nranks(),
                          omp_get_max_threads());
      for (int i = 0; i < argc && u < sizeof prov - 2; i++)
        u += snprintf(prov + u, sizeof prov - u, " %s", argv[i]);
    }
    MPI_Bcast(prov, sizeof prov, MPI_CHAR, 0, MPI_COMM_WORLD);
    output_set_provenance(out, prov);
  }
  if (restart) {
    if (output_resume(out, from_dir, sim.cadence.snapshots_written, sim.total_steps, sim.cadence.series_rows)) {
      output_close(out);
      simulation_free(&sim);
      MPI_Finalize();
      return sph_exit_bad_input;
    }
  }
  control_install_signal_handlers(); /* again: MPI start-up may have set its own */
  if (simulation_run(&sim, out, max_steps) < 0) {
    sph_message("stopped at step %ld; continue with: sandsph run %s --restart %s", sim.total_steps,
                scene, sim.cfg.output_dir);
    output_close(out);
    simulation_free(&sim);
    free(sets);
    MPI_Finalize();
    return 0;
  }
  sph_message("results in %s (%d snapshots; open snapshots.xdmf in ParaView)",
              output_dir(out), output_snapshot_count(out));
  char done_dir[SPH_PATH_MAX + 64];
  snprintf(done_dir, sizeof done_dir, "%s", output_dir(out));
  int mobile = 0;
  for (int w = 0; w < sim.cfg.nwalls; w++) mobile |= sim.cfg.walls[w].mobile;
  if (summary < 0) summary = !quiet && isatty(STDOUT_FILENO);
  output_close(out);
  simulation_free(&sim);
  free(sets);
  const int rank = sph_rank();
  MPI_Finalize();
  /* after MPI: the summary is a plain child process of rank 0 */
  if (rank == 0 && summary && mobile) print_summary(done_dir);
  return 0;
}
