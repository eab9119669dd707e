/* The material-point operations (material_point_dim.h) on lane8, one
 * particle per lane: mp_*_2d8 and mp_*_3d8, for a loop over lanes (the
 * W = 8 rates and update, sph/rates_lanes.h and time/advance_lanes.h), and
 * on lane4, mp_*_2d4 (the W = 4 rates of the avx2 variant).
 * Included after a translation unit's `#pragma GCC target`, so the
 * instance is compiled for that variant's instruction set. */
#ifndef SANDSPH_SPH_MATERIAL_POINT_LANE8_H
#define SANDSPH_SPH_MATERIAL_POINT_LANE8_H

#define MP_L lane8
#define MP_M lmask8
#define MP_D 2
#define MP_SFX 2d8
#include "sandsph/sph/material_point_dim.h"
#undef MP_D
#undef MP_SFX
#define MP_D 3
#define MP_SFX 3d8
#include "sandsph/sph/material_point_dim.h"
#undef MP_D
#undef MP_SFX
#undef MP_L
#undef MP_M

/* lane4 (mp_*_2d4): the avx2 variant's pair loop, 4 lanes */
#define MP_L lane4
#define MP_M lmask4
#define MP_D 2
#define MP_SFX 2d4
#include "sandsph/sph/material_point_dim.h"
#undef MP_D
#undef MP_SFX
#undef MP_L
#undef MP_M

#endif
