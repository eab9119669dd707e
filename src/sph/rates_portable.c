/* The portable variant of the pair loop (rates_lanes.h at W = 8): generic
 * vectors, lowered to the baseline instruction set of the build. */
#include "sandsph/core/simd.h"
#if 1

#include "rates_internal.h"

#define RATES_W 1
#define RATES_SFX scalar_portable
#include "rates_lanes.h"
#undef RATES_W
#undef RATES_SFX

#define RATES_W SPH_LANES
#define RATES_SFX portable
#define RATES_SCALAR_SFX scalar_portable
#include "rates_lanes.h"
#endif
