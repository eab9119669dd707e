#include "sandsph/core/simd.h"

#include <stdlib.h>
#include <string.h>

const char *const sph_lanes_isa_names[SPH_LANES_NISA] = {"scalar", "portable", "avx2", "avx512"};

static int chosen = -1;

int sph_lanes_supported(enum sph_lanes_isa isa) {
  switch (isa) {
  case SPH_LANES_SCALAR:
  case SPH_LANES_PORTABLE: return 1;
#if SPH_HAVE_X86_LANES
  case SPH_LANES_AVX2: __builtin_cpu_init(); return __builtin_cpu_supports("avx2");
  case SPH_LANES_AVX512: __builtin_cpu_init(); return __builtin_cpu_supports("avx512f");
#endif
  default: return 0;
  }
}

enum sph_lanes_isa sph_lanes_isa(void) {
  if (chosen < 0) {
    chosen = SPH_LANES_SCALAR;
    const char *want = getenv("SANDSPH_LANES"); /* a variant by name, where supported */
    if (want)
      for (int v = 0; v < SPH_LANES_NISA; v++)
        if (strcmp(want, sph_lanes_isa_names[v]) == 0 && sph_lanes_supported((enum sph_lanes_isa)v))
          return (enum sph_lanes_isa)(chosen = v);
    /* by default the AVX-512 lanes where the CPU has them, else the AVX2
     * lanes, else the scalar loops: on this project's CPU the quick
     * shortening scene (1 thread, CPU time, medians of 3) took 1.16 s with
     * the AVX2 lanes (the pair loop at W = 4), 1.98 s scalar, 0.77 s
     * AVX-512; the portable lanes (2.4 s) are slower than the scalar loops.
     * SANDSPH_LANES still picks any of them (same bits) */
    if (getenv("SANDSPH_NO_SIMD") == NULL) {
      if (sph_lanes_supported(SPH_LANES_AVX512)) chosen = SPH_LANES_AVX512;
      else if (sph_lanes_supported(SPH_LANES_AVX2)) chosen = SPH_LANES_AVX2;
    }
  }
  return (enum sph_lanes_isa)chosen;
}

void sph_lanes_force(enum sph_lanes_isa isa) {
  chosen = isa == SPH_LANES_NISA ? -1 : (int)isa;
}

int sph_simd_available(void) { return sph_lanes_isa() == SPH_LANES_AVX512; }

void sph_simd_allow(int on) { sph_lanes_force(on ? SPH_LANES_NISA : SPH_LANES_SCALAR); }
