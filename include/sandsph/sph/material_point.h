/* The material-point operations of the SPH solver in 2-D and 3-D from one
 * source (material_point_dim.h, issue 28 item 1): the velocity gradient
 * and its Bonet-Lok correction, strain and spin, the Jaumann rotation, the
 * pair stress with Monaghan viscosity and Gray-Monaghan artificial
 * stress, the momentum term. The scalar instances, on doubles:
 * name_2d and name_3d (e.g. mp_bonet_lok_2d, mp_jaumann_3d); on lane8,
 * for a loop over lanes, material_point_lane8.h (mp_*_2d8, mp_*_3d8). The
 * 2-D solver's rates, artificial stress and update call the D = 2
 * instance (material_point_dim.h's top comment says where). */
#ifndef SANDSPH_SPH_MATERIAL_POINT_H
#define SANDSPH_SPH_MATERIAL_POINT_H

#define MP_D 2
#define MP_SFX 2d
#include "sandsph/sph/material_point_dim.h"
#undef MP_D
#undef MP_SFX

#define MP_D 3
#define MP_SFX 3d
#include "sandsph/sph/material_point_dim.h"
#undef MP_D
#undef MP_SFX

#endif
