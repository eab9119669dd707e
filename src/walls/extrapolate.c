/* The Adami et al. (2012) extrapolation of soil stress, density and
 * velocity onto the wall particles, generalised to a stress tensor with
 * gravity and wall acceleration terms; the wall's condition
 * (walls/conditions.h) then sets the ghost velocity and may limit the
 * traction. A gather over the wall's soil
 * neighbours (the neighbour list, or the one neighbour walk when it is not
 * valid: the same pairs in the same order), instantiated per kernel. The
 * sums are written once over lanes (extrapolate_lanes.h, core/lanes.h):
 * this file's instance at W = 1 is the scalar loop, the reference; the
 * vector variants (portable here, extrapolate_avx2.c, extrapolate_avx512.c,
 * chosen at run time by core/simd.h) take the neighbour-list groups 8 walls
 * at a time, one per lane: the same bits. */
#include <math.h>

#include "extrapolate_internal.h"

/* The scalar loop, the reference, and the portable variant. */
#define XW 1
#define XSFX scalar
#include "extrapolate_lanes.h"
#undef XW
#undef XSFX
#define XW SPH_LANES
#define XSFX portable
#define XSCALAR_SFX scalar
#include "extrapolate_lanes.h"
#undef XW
#undef XSFX
#undef XSCALAR_SFX

void walls_extrapolate(const struct walls_extrapolate_in *in, size_t begin, size_t end) {
  const struct extrapolate_ctx c = {
      .p = in->p, .g = in->grid, .k = in->kern, .nl = in->nlist, .walls = in->walls.w,
      .supp2 = in->kern->support * in->kern->support, .t = in->t,
      .gx = in->g[0], .gy = in->g[1], .dt = in->dt, .spacing = in->spacing,
      .wall_rho = in->wall_rho, .push = in->push, .isotropic = in->isotropic};
  const enum sph_lanes_isa isa = sph_lanes_isa();
  if (c.nl && isa != SPH_LANES_SCALAR) {
    int done = 0;
    switch (isa) { /* the variant is chosen here, once per call */
#if SPH_HAVE_X86_LANES
    case SPH_LANES_AVX512: done = extrapolate_groups_avx512(&c, begin, end); break;
    case SPH_LANES_AVX2: done = extrapolate_groups_avx2(&c, begin, end); break;
#endif
    default: done = extrapolate_groups_portable(&c, begin, end); break;
    }
    if (done) return;
  }
  /* the kernel is chosen here, once per call */
#define KERNEL_DISPATCH_BODY(KT)                                              \
  SPH_PARALLEL_FOR("omp parallel for schedule(dynamic, 64)",                  \
                   for (size_t i = begin; i < end; i++) extrapolate_one_scalar(&c, i, KT);)
  KERNEL_DISPATCH(c.k->type)
#undef KERNEL_DISPATCH_BODY
}
