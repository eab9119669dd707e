/* A particle loop that is an `omp parallel for` when called outside a
 * parallel region, and a plain loop on the calling thread inside one (a
 * task of the step's graph, parallel/step.c): a nested region costs about
 * 2 us per call even when inactive (measured with libgomp 12), which a
 * task per block paid for each of its loops. The same iterations and
 * operations either way: the same bits.
 *
 *   SPH_PARALLEL_FOR("omp parallel for schedule(static)",
 *                    for (size_t i = b; i < e; i++) body(i););  */
#ifndef SANDSPH_CORE_OMP_LOOP_H
#define SANDSPH_CORE_OMP_LOOP_H

#include <omp.h>

#define SPH_PARALLEL_FOR(PRAGMA, ...) \
  do {                                \
    if (omp_in_parallel()) {          \
      __VA_ARGS__                     \
    } else {                          \
      _Pragma(PRAGMA) __VA_ARGS__     \
    }                                 \
  } while (0)

#endif
