/* Vector loops, chosen at run time. A loop written once over lanes
 * (core/lanes.h) is compiled for each instruction set, the variants of
 * enum sph_lanes_isa; sph_lanes_isa() says which one runs: AVX-512 where
 * the CPU has it, else AVX2 where it has that, else the scalar loop (the
 * portable lanes were measured slower than it, src/core/simd.c), or the
 * scalar loop when the environment variable
 * SANDSPH_NO_SIMD (any value) is set, or the one SANDSPH_LANES names
 * (scalar, portable, avx2, avx512; where supported). Every lane does the operations of
 * the scalar loop in the same order (IEEE +, -, *, /, sqrt are exact per
 * lane; the build forbids contraction with -ffp-contract=off), so all
 * variants give the same bits, on any machine (tests compare them). The
 * build option -Dsimd=portable (SPH_SIMD_PORTABLE) builds the portable
 * variant only.
 *
 * Every vector loop is written over lanes since issue 25 (no AVX-512 twin
 * is left); SPH_AVX512 and sph_simd_available() remain for code outside
 * the tree that used them. */
#ifndef SANDSPH_CORE_SIMD_H
#define SANDSPH_CORE_SIMD_H

#ifndef SPH_SIMD_PORTABLE
#define SPH_SIMD_PORTABLE 0
#endif

#if defined(__x86_64__) && defined(__GNUC__) && !SPH_SIMD_PORTABLE
#include <immintrin.h>
#define SPH_HAVE_AVX512 1
#define SPH_HAVE_X86_LANES 1 /* the avx2 and avx512 lane variants are built */
#define SPH_AVX512 __attribute__((target("avx512f")))
#else
#define SPH_HAVE_AVX512 0
#define SPH_HAVE_X86_LANES 0
#define SPH_AVX512
#endif

/* The variants of a lane loop, slowest first. */
enum sph_lanes_isa { SPH_LANES_SCALAR, SPH_LANES_PORTABLE, SPH_LANES_AVX2, SPH_LANES_AVX512,
                     SPH_LANES_NISA };
extern const char *const sph_lanes_isa_names[SPH_LANES_NISA];

/* The variant the lane loops run. */
enum sph_lanes_isa sph_lanes_isa(void);
/* 1 if variant `isa` is built and this CPU can run it. */
int sph_lanes_supported(enum sph_lanes_isa isa);
/* For tests: run variant `isa` (it must be supported); SPH_LANES_NISA
 * returns to the default choice. */
void sph_lanes_force(enum sph_lanes_isa isa);

/* 1 when the AVX-512 twins run: the chosen variant is avx512. */
int sph_simd_available(void);
/* For tests: 0 turns the vector loops off (the scalar variant), 1 back to
 * the default choice. */
void sph_simd_allow(int on);

#endif
