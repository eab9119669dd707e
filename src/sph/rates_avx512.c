/* The avx512 variant of the pair loop (rates_lanes.h at W = 8), for CPUs
 * with AVX-512F (chosen at run time, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx512f")
#include "rates_internal.h"

#define RATES_W 1
#define RATES_SFX scalar_avx512
#include "rates_lanes.h"
#undef RATES_W
#undef RATES_SFX

#define RATES_W SPH_LANES
#define RATES_SFX avx512
#define RATES_SCALAR_SFX scalar_avx512
#include "rates_lanes.h"
#endif
