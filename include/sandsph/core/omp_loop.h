/* A particle loop that is an `omp parallel for` when called outside any
 * parallel region with more than one thread to use, and a plain loop on
 * the calling thread otherwise: inside a region (a task of the step's
 * graph, parallel/step.c) a nested region costs about 2 us per call even
 * when inactive (measured with libgomp 12), which a task per block paid
 * for each of its loops; and with one thread a region per loop is pure
 * cost. omp_get_level counts inactive regions too: the step's region of a
 * one-thread rank is inactive, so omp_in_parallel() is false there, and
 * every loop of every task opened a region whose end is a futex wake
 * (36 system calls per step of a 220-particle scene, ~0.1 ms of its
 * 0.2 ms; the per-rank floor of the simulated strong scaling,
 * docs/parallel.md). The same iterations and operations either way: the
 * same bits.
 *
 *   SPH_PARALLEL_FOR("omp parallel for schedule(static)",
 *                    for (size_t i = b; i < e; i++) body(i););  */
#ifndef SANDSPH_CORE_OMP_LOOP_H
#define SANDSPH_CORE_OMP_LOOP_H

#include <omp.h>

#define SPH_PARALLEL_FOR(PRAGMA, ...) \
  do {                                \
    if (omp_get_level() > 0 ||        \
        omp_get_max_threads() == 1) { \
      __VA_ARGS__                     \
    } else {                          \
      _Pragma(PRAGMA) __VA_ARGS__     \
    }                                 \
  } while (0)

#endif
