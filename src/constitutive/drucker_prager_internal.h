/* What the instances of the Drucker-Prager return share (drucker_prager.c,
 * the lane source drucker_prager_lanes.h, its variants
 * drucker_prager_<isa>.c). */
#ifndef SANDSPH_CONSTITUTIVE_DRUCKER_PRAGER_INTERNAL_H
#define SANDSPH_CONSTITUTIVE_DRUCKER_PRAGER_INTERNAL_H

#include "sandsph/constitutive/drucker_prager.h"
#include "sandsph/constitutive/model.h"
#include "sandsph/core/lanes.h"
#include "sandsph/core/simd.h"

/* DP_UPDATE8(sfx) defines dp_update8_<sfx>, the model's update8 of that
 * variant (model.h) over the instance dp_return_<sfx> at W = 8. */
#define DP_UPDATE8(SFX)                                                       \
  void dp_update8_##SFX(const struct constitutive_params *par, double sig[6][SPH_LANES], \
                        const double deps[6][SPH_LANES], const double eps_p[SPH_LANES], \
                        double dep[SPH_LANES], unsigned lanes) {              \
    (void)eps_p; /* no state: perfect plasticity */                           \
    const lmask8 live = lane8_mask_bits(lanes);                               \
    lane8 sg[6], de[6], dp;                                                   \
    for (int q = 0; q < 6; q++) {                                             \
      sg[q] = lane8_load(sig[q]);                                             \
      de[q] = lane8_load(deps[q]);                                            \
    }                                                                         \
    dp_return_##SFX((const struct dp_params *)par->v, sg, de, &dp, live);     \
    for (int q = 0; q < 6; q++) lane8_store_if(live, sig[q], sg[q]);          \
    lane8_store_if(live, dep, dp);                                            \
  }

void dp_update8_portable(const struct constitutive_params *par, double sig[6][SPH_LANES],
                         const double deps[6][SPH_LANES], const double eps_p[SPH_LANES],
                         double dep[SPH_LANES], unsigned lanes);
void dp_update8_avx2(const struct constitutive_params *par, double sig[6][SPH_LANES],
                     const double deps[6][SPH_LANES], const double eps_p[SPH_LANES],
                     double dep[SPH_LANES], unsigned lanes);
void dp_update8_avx512(const struct constitutive_params *par, double sig[6][SPH_LANES],
                       const double deps[6][SPH_LANES], const double eps_p[SPH_LANES],
                       double dep[SPH_LANES], unsigned lanes);

#endif
