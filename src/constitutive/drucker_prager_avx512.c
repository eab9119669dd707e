/* The avx512 variant of Drucker-Prager's update8 (drucker_prager_lanes.h at
 * W = 8; the integrator's avx512 variant calls it, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx512f")
#include "drucker_prager_internal.h"

#define DPL_W SPH_LANES
#define DPL_SFX avx512
#include "drucker_prager_lanes.h"
DP_UPDATE8(avx512)
#endif
