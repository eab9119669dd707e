/* The one error policy. Every error message is "sandsph: error: ..." on
 * stderr: sph_error for a fatal error one rank finds (aborts every rank),
 * sph_fail_all for one every rank knows of (a collective stop), and
 * sph_report_error for the reason of a failure the caller returns (a
 * refused restart, a failed write); warnings are sph_warning. Input errors
 * of a config are "file:line: message" (config/messages.c). Exit codes are
 * chosen here and in app/main.c only. */
#ifndef SANDSPH_ERROR_H
#define SANDSPH_ERROR_H

#include <stddef.h>
#include <stdlib.h>

/* Exit codes of the program (README.md, sandsph --help). */
enum sph_exit {
  sph_exit_ok = 0,
  sph_exit_failed_run = 1, /* numerical blow-up, I/O failure, internal error */
  sph_exit_bad_input = 2   /* config or command line rejected before any work */
};

/* Internal or run-time failure known on one rank only: prints
 * "sandsph: error: msg" and where (rank, file:line, function), then aborts
 * every rank (MPI_Abort) so no rank waits for one that died. */
#define sph_error(...) sph_error_at(__FILE__, __func__, __LINE__, __VA_ARGS__)
/* Informational line on stdout, rank 0 only unless sph_message_all. */
#define sph_message(...) sph_message_at(0, __VA_ARGS__)
#define sph_message_all(...) sph_message_at(1, __VA_ARGS__)
/* "sandsph: warning: ..." on stderr, rank 0 only, also when quiet: a
 * result the user must know of that does not stop the run. */
void sph_warning(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* "sandsph: error: ..." on stderr from the calling rank, without stopping:
 * the reason of a failure that the caller then returns, and that the ranks
 * agree on before they stop together (sph_fail_all) or refuse an input.
 * The one prefix of every error message. */
void sph_report_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

_Noreturn void sph_error_at(const char *file, const char *func, int line,
                            const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* A failure every rank knows of at the same point (after a reduction):
 * each rank that has a message prints it ("sandsph: error: ..."), then all
 * finalize MPI and exit with status 1, without an MPI_Abort. Collective. */
_Noreturn void sph_fail_all(const char *message);
void sph_message_at(int all_ranks, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Set by the program: when quiet, sph_message prints nothing. */
void sph_set_quiet(int quiet);
int sph_rank(void);
int sph_nranks(void);

/* Checked allocation: never returns NULL. */
#define sph_malloc(n) sph_malloc_at(__FILE__, __func__, __LINE__, (n))
#define sph_calloc(n, s) sph_calloc_at(__FILE__, __func__, __LINE__, (n), (s))
#define sph_realloc(p, n) sph_realloc_at(__FILE__, __func__, __LINE__, (p), (n))
void *sph_malloc_at(const char *file, const char *func, int line, size_t n);
void *sph_calloc_at(const char *file, const char *func, int line, size_t n,
                    size_t s);
void *sph_realloc_at(const char *file, const char *func, int line, void *p,
                     size_t n);

#endif
