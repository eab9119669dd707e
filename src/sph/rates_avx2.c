/* The avx2 variant of the pair loop (rates_lanes.h at W = 8), for CPUs
 * with AVX2 (chosen at run time, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx2")
#include "rates_internal.h"

#define RATES_W 1
#define RATES_SFX scalar_avx2
#include "rates_lanes.h"
#undef RATES_W
#undef RATES_SFX

#define RATES_W SPH_LANES
#define RATES_SFX avx2
#define RATES_SCALAR_SFX scalar_avx2
#include "rates_lanes.h"
#endif
