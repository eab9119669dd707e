#include "sandsph/core/error.h"

#include <mpi.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int quiet_flag = 0;

void sph_set_quiet(int quiet) { quiet_flag = quiet; }

int sph_rank(void) {
  int init = 0, r = 0;
  MPI_Initialized(&init);
  if (init) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int sph_nranks(void) {
  int init = 0, n = 1;
  MPI_Initialized(&init);
  if (init) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

void sph_error_at(const char *file, const char *func, int line,
                  const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  /* the message first, in words; where it was raised second, with the
   * path relative to the source tree (not to the build directory) */
  while (!strncmp(file, "../", 3)) file += 3;
  fprintf(stderr, "sandsph: error: ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n  (rank %d, %s:%d, %s())\n", sph_rank(), file, line, func);
  va_end(ap);
  fflush(stderr);
  fflush(stdout);
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (init && !fin) MPI_Abort(MPI_COMM_WORLD, sph_exit_failed_run);
  exit(sph_exit_failed_run);
}

void sph_fail_all(const char *message) {
  if (message) fprintf(stderr, "sandsph: error: %s\n", message);
  fflush(stderr);
  fflush(stdout);
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (init && !fin) MPI_Finalize();
  exit(sph_exit_failed_run);
}

void sph_message_at(int all_ranks, const char *fmt, ...) {
  if (quiet_flag) return;
  int r = sph_rank();
  if (!all_ranks && r != 0) return;
  va_list ap;
  va_start(ap, fmt);
  if (all_ranks) printf("[%d] ", r);
  vprintf(fmt, ap);
  putchar('\n');
  va_end(ap);
  fflush(stdout);
}

void sph_warning(const char *fmt, ...) {
  if (sph_rank() != 0) return;
  va_list ap;
  va_start(ap, fmt);
  fflush(stdout);
  fputs("sandsph: warning: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
  fflush(stderr);
}

void sph_report_error(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fflush(stdout);
  fputs("sandsph: error: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
  fflush(stderr);
}

void *sph_malloc_at(const char *file, const char *func, int line, size_t n) {
  void *p = malloc(n ? n : 1);
  if (!p) sph_error_at(file, func, line, "out of memory allocating %zu bytes", n);
  return p;
}

void *sph_calloc_at(const char *file, const char *func, int line, size_t n,
                    size_t s) {
  void *p = calloc(n ? n : 1, s ? s : 1);
  if (!p)
    sph_error_at(file, func, line, "out of memory allocating %zu x %zu bytes",
                 n, s);
  return p;
}

void *sph_realloc_at(const char *file, const char *func, int line, void *p,
                     size_t n) {
  void *q = realloc(p, n ? n : 1);
  if (!q) sph_error_at(file, func, line, "out of memory reallocating %zu bytes", n);
  return q;
}
