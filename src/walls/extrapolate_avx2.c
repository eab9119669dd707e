/* The avx2 variant of the wall extrapolation's sums (extrapolate_lanes.h
 * at W = 8), for CPUs with AVX2 (chosen at run time, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx2")
#include "extrapolate_internal.h"

#define XW 1
#define XSFX scalar_avx2
#include "extrapolate_lanes.h"
#undef XW
#undef XSFX

#define XW SPH_LANES
#define XSFX avx2
#define XSCALAR_SFX scalar_avx2
#include "extrapolate_lanes.h"
#endif
