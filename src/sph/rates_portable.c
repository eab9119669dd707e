/* The portable variant of the pair loop (rates_lanes.h at W = 4, lane4):
 * generic vectors, lowered to the baseline instruction set of the build
 * (SSE2 on x86-64: W = 4 ran the quick shortening scene 3 % faster than
 * W = 8, fewer spills). */
#include "sandsph/core/simd.h"
#if 1

#include "rates_internal.h"

#define RATES_W 1
#define RATES_SFX scalar_portable
#include "rates_lanes.h"
#undef RATES_W
#undef RATES_SFX

#define RATES_W SPH_LANES4
#define RATES_SFX portable
#define RATES_SCALAR_SFX scalar_portable
#include "rates_lanes.h"
#endif
