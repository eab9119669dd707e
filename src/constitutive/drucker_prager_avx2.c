/* The avx2 variant of Drucker-Prager's update8 (drucker_prager_lanes.h at
 * W = 8; the integrator's avx2 variant calls it, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx2")
#include "drucker_prager_internal.h"

#define DPL_W SPH_LANES
#define DPL_SFX avx2
#include "drucker_prager_lanes.h"
DP_UPDATE8(avx2)
#endif
