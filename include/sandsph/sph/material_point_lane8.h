/* The material-point operations (material_point_dim.h) on lane8, one
 * particle per lane: mp_*_2d8 and mp_*_3d8, for a loop over lanes (the
 * W = 8 rates and update, sph/rates_lanes.h and time/advance_lanes.h).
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

#endif
