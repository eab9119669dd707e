/* The material-point operations of the SPH solver in 2-D and 3-D from one
 * source (material_point_dim.h, issue 28 item 1): the velocity gradient
 * and its Bonet-Lok correction, strain and spin, the Jaumann rotation, the
 * pair stress with Monaghan viscosity and Gray-Monaghan artificial
 * stress, the momentum term. The scalar instances, on doubles:
 * name_2d and name_3d (e.g. mp_bonet_lok_2d, mp_jaumann_3d). A loop over
 * lanes instantiates material_point_dim.h itself with MP_L = lane8. Used
 * by tests/unit/test_material_point.c only, not yet by the solver. */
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
