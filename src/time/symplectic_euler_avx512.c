/* The AVX-512 variant of the symplectic Euler update (advance_lanes.h at
 * W = 8; chosen at run time, core/simd.h). */
#include "sandsph/core/simd.h"
#if SPH_HAVE_X86_LANES
#pragma GCC target("avx512f")
#include "advance_internal.h"

#define ADV_W 1
#define ADV_SFX one
#include "advance_lanes.h"
#undef ADV_W
#undef ADV_SFX
#define ADV_W SPH_LANES
#define ADV_SFX avx512
#define ADV_ISA SPH_LANES_AVX512
#include "advance_lanes.h"
ADVANCE_BLOCKS(avx512)
#endif
