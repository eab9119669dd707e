/* The avx512 variant of the wall extrapolation's sums (extrapolate_lanes.h
 * at W = 8), for CPUs with AVX-512F (chosen at run time, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx512f")
#include "extrapolate_internal.h"

#define XW 1
#define XSFX scalar_avx512
#include "extrapolate_lanes.h"
#undef XW
#undef XSFX

#define XW SPH_LANES
#define XSFX avx512
#define XSCALAR_SFX scalar_avx512
#include "extrapolate_lanes.h"
#endif
