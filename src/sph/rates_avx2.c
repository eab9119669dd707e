/* The avx2 variant of the pair loop (rates_lanes.h at W = 4: one ymm
 * register per lane vector; at W = 8 the loop spilled), for CPUs with AVX2
 * (chosen at run time, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx2")
#include "rates_internal.h"

#define RATES_W 1
#define RATES_SFX scalar_avx2
#include "rates_lanes.h"
#undef RATES_W
#undef RATES_SFX

#define RATES_W SPH_LANES4
#define RATES_SFX avx2
#define RATES_SCALAR_SFX scalar_avx2
#include "rates_lanes.h"
#endif
