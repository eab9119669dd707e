/* The AVX2 variant of the symplectic Euler update (advance_lanes.h at
 * W = 8; chosen at run time, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx2")
#include "advance_internal.h"

#define ADV_W 1
#define ADV_SFX one
#include "advance_lanes.h"
#undef ADV_W
#undef ADV_SFX
#define ADV_W SPH_LANES
#define ADV_SFX avx2
#define ADV_ISA SPH_LANES_AVX2
#include "advance_lanes.h"
ADVANCE_BLOCKS(avx2)
#endif
