/* Symplectic Euler: v <- v + dt a, x <- x + dt v (new v); density and
 * stress by forward Euler from the rates of the same step. Stress: trial
 * increment through the material's constitutive model (trial and return),
 * then the Jaumann rotation. */
#include <math.h>

#include "sandsph/core/omp_loop.h"
#include "sandsph/core/error.h"
#include "advance_internal.h"

/* The scalar update (the reference) and the portable variant: the lane
 * source advance_lanes.h at W = 1 and 8; the avx2 and avx512 variants in
 * symplectic_euler_<isa>.c (core/simd.h chooses). */
#define ADV_W 1
#define ADV_SFX one
#include "advance_lanes.h"
#undef ADV_W
#undef ADV_SFX
#define ADV_W SPH_LANES
#define ADV_SFX portable
#define ADV_ISA SPH_LANES_PORTABLE
#include "advance_lanes.h"
#undef ADV_W
#undef ADV_SFX
ADVANCE_BLOCKS(portable)

static void symplectic_euler_advance(const struct sph_advance_in *in_, size_t begin,
                                     size_t end) {
  const struct sph_advance_in in = *in_;
  struct sph_particles *p = in.p;
  long contacts = 0;
  switch (sph_lanes_isa()) { /* the variant is chosen here, once per call */
#if SPH_HAVE_X86_LANES
  case SPH_LANES_AVX512: contacts = advance_blocks_avx512(&in, begin, end); break;
  case SPH_LANES_AVX2: contacts = advance_blocks_avx2(&in, begin, end); break;
#endif
  case SPH_LANES_PORTABLE: contacts = advance_blocks_portable(&in, begin, end); break;
  default: {
SPH_PARALLEL_FOR("omp parallel for schedule(static) reduction(+ : contacts)",
    for (size_t i = begin; i < end; i++)
      if (p->kind[i] == sph_kind_soil)
        contacts += advance_one(&in, i, 1, &in.mat[p->material[i]]););
  }
  }
#pragma omp atomic
  *in.wall_contacts += contacts;
}

const struct sph_integrator sph_integrator_symplectic_euler = {
    .name = "symplectic_euler", .advance = symplectic_euler_advance};
