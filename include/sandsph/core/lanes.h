/* Lanes: the one source of the scalar and the vector loops. A loop body is
 * written once over a lane type L, which is either `double` (W = 1: the
 * scalar loop, the reference), `lane8` (W = SPH_LANES = 8 doubles, one
 * particle per lane; GCC/Clang vector extensions) or `lane4` (W = 4: the
 * avx2 variant's pair loop, one ymm register, see below). Arithmetic is the C
 * operators (+, -, *, /; scalar operands broadcast),
 * so each lane does the scalar loop's IEEE operations in its order: the
 * same bits (the build has -ffp-contract=off: no fused a*b+c). What the
 * operators do not give is below, type-generic (C11 _Generic): the
 * comparisons and masks (lane_lt .. lane_any), lane_select, lane_add_if,
 * lane_sqrt, lane_pow, lane_gather, and the pair record loads
 * lane_load_fields.
 *
 * The vector code is compiled once per instruction set: a translation unit
 * that starts with `#pragma GCC target("avx512f")` (or "avx2", or none:
 * the portable variant, which the compiler lowers to the baseline SSE2)
 * and includes the loop source; core/simd.h picks the variant at run time.
 * Here only the few operations with no operator use intrinsics, where the
 * variant's ISA has them (__AVX512F__, __AVX2__ defined by the pragma). */
#ifndef SANDSPH_CORE_LANES_H
#define SANDSPH_CORE_LANES_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

/* lane8 goes by value between inline functions only (here, the kernel headers, the
 * lane sources): there is no ABI to keep, so no warning about it */
#pragma GCC diagnostic ignored "-Wpsabi"

#define SPH_LANES 8
typedef double lane8 __attribute__((vector_size(8 * SPH_LANES)));
#if defined(__AVX512F__)
typedef __mmask8 lmask8; /* a k register: compares and masked ops take it as is */
#else
typedef int64_t lmask8 __attribute__((vector_size(8 * SPH_LANES))); /* 0 / -1 per lane */
#endif

#define LANE_INLINE static inline __attribute__((always_inline))

/* lane4: 4 doubles, one ymm register (see below) */
#define SPH_LANES4 4
typedef double lane4 __attribute__((vector_size(8 * SPH_LANES4)));
typedef int64_t lmask4 __attribute__((vector_size(8 * SPH_LANES4)));

#if defined(__AVX2__) && !defined(__AVX512F__)
/* a lane8 (or lmask8) as its two ymm halves, and back */
#if defined(__clang__) || __GNUC__ >= 12 /* register moves */
#define LANE8_LO(v) __builtin_shufflevector(v, v, 0, 1, 2, 3)
#define LANE8_HI(v) __builtin_shufflevector(v, v, 4, 5, 6, 7)
#define LANE8_JOIN(lo, hi) __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7)
#else /* older GCC (no __builtin_shufflevector): through memory */
#define LANE8_HALF_(T, H, name, o)                                            \
  LANE_INLINE H name(T v) {                                                   \
    H r;                                                                      \
    __builtin_memcpy(&r, (const char *)&v + (o), sizeof r);                   \
    return r;                                                                 \
  }
LANE8_HALF_(lane8, lane4, lane8_lo_, 0)
LANE8_HALF_(lane8, lane4, lane8_hi_, 32)
LANE8_HALF_(lmask8, lmask4, lmask8_lo_, 0)
LANE8_HALF_(lmask8, lmask4, lmask8_hi_, 32)
#undef LANE8_HALF_
LANE_INLINE lane8 lane8_join_(lane4 lo, lane4 hi) {
  lane8 r;
  __builtin_memcpy(&r, &lo, sizeof lo);
  __builtin_memcpy((char *)&r + sizeof lo, &hi, sizeof hi);
  return r;
}
#define LANE8_LO(v) _Generic((v), lane8: lane8_lo_, lmask8: lmask8_lo_)(v)
#define LANE8_HI(v) _Generic((v), lane8: lane8_hi_, lmask8: lmask8_hi_)(v)
#define LANE8_JOIN(lo, hi) lane8_join_(lo, hi)
#endif
#endif

/* comparisons of a lane with a scalar */
LANE_INLINE int lane1_lt(double a, double b) { return a < b; }
LANE_INLINE int lane1_gt(double a, double b) { return a > b; }
LANE_INLINE int lane1_ge(double a, double b) { return a >= b; }
LANE_INLINE int lane1_le(double a, double b) { return a <= b; }
LANE_INLINE int lane1_ne(double a, double b) { return a != b; }
#if defined(__AVX512F__)
LANE_INLINE lmask8 lane8_lt(lane8 a, double b) { return _mm512_cmp_pd_mask(a, _mm512_set1_pd(b), _CMP_LT_OQ); }
LANE_INLINE lmask8 lane8_gt(lane8 a, double b) { return _mm512_cmp_pd_mask(a, _mm512_set1_pd(b), _CMP_GT_OQ); }
LANE_INLINE lmask8 lane8_ge(lane8 a, double b) { return _mm512_cmp_pd_mask(a, _mm512_set1_pd(b), _CMP_GE_OQ); }
LANE_INLINE lmask8 lane8_le(lane8 a, double b) { return _mm512_cmp_pd_mask(a, _mm512_set1_pd(b), _CMP_LE_OQ); }
LANE_INLINE lmask8 lane8_le_lane(lane8 a, lane8 b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
LANE_INLINE lmask8 lane8_ne(lane8 a, double b) { return _mm512_cmp_pd_mask(a, _mm512_set1_pd(b), _CMP_NEQ_UQ); }
LANE_INLINE lmask8 lane8_mask_bits(unsigned bits) { return (lmask8)bits; }
LANE_INLINE unsigned lane8_bits(lmask8 m) { return m; }
LANE_INLINE int lane8_mask_lane(lmask8 m, int l) { return (m >> l) & 1; }
#else /* the C operators: the same predicates (!= is unordered-or-not-equal) */
LANE_INLINE lmask8 lane8_lt(lane8 a, double b) { return a < b; }
LANE_INLINE lmask8 lane8_gt(lane8 a, double b) { return a > b; }
LANE_INLINE lmask8 lane8_ge(lane8 a, double b) { return a >= b; }
LANE_INLINE lmask8 lane8_le(lane8 a, double b) { return a <= b; }
LANE_INLINE lmask8 lane8_le_lane(lane8 a, lane8 b) { return a <= b; }
LANE_INLINE lmask8 lane8_ne(lane8 a, double b) { return a != b; }
LANE_INLINE lmask8 lane8_mask_bits(unsigned bits) { /* lane l: bit l */
#if defined(__AVX2__)
  return ((lmask8){1, 2, 4, 8, 16, 32, 64, 128} & (int64_t)bits) != 0;
#else
  lmask8 m;
  for (int l = 0; l < SPH_LANES; l++) m[l] = (bits >> l) & 1 ? -1 : 0;
  return m;
#endif
}
LANE_INLINE int lane8_mask_lane(lmask8 m, int l) { return m[l] != 0; }
/* bit l set where lane l is (the inverse of lane8_mask_bits) */
LANE_INLINE unsigned lane8_bits(lmask8 m) {
#if defined(__AVX2__)
  return (unsigned)_mm256_movemask_pd((__m256d)LANE8_LO(m)) |
         (unsigned)_mm256_movemask_pd((__m256d)LANE8_HI(m)) << 4;
#else
  unsigned bits = 0;
  for (int l = 0; l < SPH_LANES; l++) bits |= (unsigned)(m[l] != 0) << l;
  return bits;
#endif
}
#endif

LANE_INLINE double lane1_select(int m, double a, double b) { return m ? a : b; }
LANE_INLINE lane8 lane8_select(lmask8 m, lane8 a, lane8 b) {
#if defined(__AVX512F__) /* the compiler merges it into a masked op */
  return _mm512_mask_blend_pd(m, b, a);
#elif defined(__AVX2__)
  const __m256d lo = _mm256_blendv_pd(LANE8_LO(b), LANE8_LO(a), (__m256d)LANE8_LO(m));
  const __m256d hi = _mm256_blendv_pd(LANE8_HI(b), LANE8_HI(a), (__m256d)LANE8_HI(m));
  return LANE8_JOIN(lo, hi);
#else
  return (lane8)((m & (lmask8)a) | (~m & (lmask8)b));
#endif
}
LANE_INLINE int lane1_andnot(int a, int b) { return a & !b; }
LANE_INLINE lmask8 lane8_andnot(lmask8 a, lmask8 b) { return (lmask8)(a & ~b); }
/* lane_andnot(m, lane_ge(a, b)) in one masked compare (with AVX-512 the
 * mask then feeds the gathers without a trip through a general register) */
LANE_INLINE int lane1_andnot_ge(int m, double a, double b) { return m & !(a >= b); }
LANE_INLINE lmask8 lane8_andnot_ge(lmask8 m, lane8 a, double b) {
#if defined(__AVX512F__)
  return _mm512_mask_cmp_pd_mask(m, a, _mm512_set1_pd(b), _CMP_NGE_UQ);
#else
  return lane8_andnot(m, lane8_ge(a, b));
#endif
}
LANE_INLINE int lane1_any(int m) { return m != 0; }
LANE_INLINE int lane8_any(lmask8 m) {
#if defined(__AVX512F__)
  return m != 0;
#elif defined(__AVX2__)
  const __m256i o = (__m256i)(LANE8_LO(m) | LANE8_HI(m));
  return !_mm256_testz_si256(o, o);
#else
  int64_t r = 0;
  for (int l = 0; l < SPH_LANES; l++) r |= m[l];
  return r != 0;
#endif
}
LANE_INLINE lane8 lane8_sqrt(lane8 x) {
#if defined(__AVX512F__)
  return _mm512_sqrt_pd(x);
#elif defined(__AVX2__)
  return LANE8_JOIN(_mm256_sqrt_pd(LANE8_LO(x)), _mm256_sqrt_pd(LANE8_HI(x)));
#else
  lane8 r;
  for (int l = 0; l < SPH_LANES; l++) r[l] = __builtin_sqrt(x[l]);
  return r;
#endif
}
LANE_INLINE lane8 lane8_pow(lane8 x, double y) {
  lane8 r;
  for (int l = 0; l < SPH_LANES; l++) r[l] = pow(x[l], y);
  return r;
}
/* base[j[l]] where m, else 0 (j of an empty lane may be out of range) */
LANE_INLINE double lane1_gather(int m, const double *base, const uint32_t *j) {
  return m ? base[*j] : 0.0;
}
LANE_INLINE lane8 lane8_gather(lmask8 m, const double *base, const uint32_t *j) {
  /* the hardware gathers read only the lanes in m (indices < 2^31) */
#if defined(__AVX512F__)
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, _mm256_loadu_si256((const __m256i *)j),
                                  base, 8);
#elif defined(__AVX2__)
  const __m256d lo = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base,
                                              _mm_loadu_si128((const __m128i *)j),
                                              (__m256d)LANE8_LO(m), 8);
  const __m256d hi = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base,
                                              _mm_loadu_si128((const __m128i *)(j + 4)),
                                              (__m256d)LANE8_HI(m), 8);
  return LANE8_JOIN(lo, hi);
#else
  lane8 r;
  for (int l = 0; l < SPH_LANES; l++) r[l] = lane8_mask_lane(m, l) ? base[j[l]] : 0.0;
  return r;
#endif
}

/* The lanes l with j[l] != pad (a neighbour-list row's real entries). */
LANE_INLINE lmask8 lane8_index_ne(const uint32_t *j, uint32_t pad) {
#if defined(__AVX512F__)
  const __m512i v = _mm512_castsi256_si512(_mm256_loadu_si256((const __m256i *)j));
  return (lmask8)_mm512_mask_cmpneq_epi32_mask(0xff, v, _mm512_set1_epi32((int)pad));
#else
  unsigned bits = 0;
  for (int l = 0; l < SPH_LANES; l++) bits |= (unsigned)(j[l] != pad) << l;
  return lane8_mask_bits(bits);
#endif
}

/* x in every lane */
LANE_INLINE lane8 lane8_splat(double x) { return (lane8){x, x, x, x, x, x, x, x}; }
LANE_INLINE int lane1_mask_lane(int m, int l) { (void)l; return m != 0; }
/* W consecutive doubles at p (lane1_load, lane8_load), and their store where m */
LANE_INLINE double lane1_load(const double *p) { return *p; }
LANE_INLINE lane8 lane8_load(const double *p) {
  lane8 r;
  __builtin_memcpy(&r, p, sizeof r);
  return r;
}
LANE_INLINE void lane1_store_if(int m, double *p, double v) {
  if (m) *p = v;
}
LANE_INLINE void lane8_store_if(lmask8 m, double *p, lane8 v) {
#if defined(__AVX512F__)
  _mm512_mask_storeu_pd(p, m, v);
#elif defined(__AVX2__)
  _mm256_maskstore_pd(p, (__m256i)LANE8_LO(m), LANE8_LO(v));
  _mm256_maskstore_pd(p + 4, (__m256i)LANE8_HI(m), LANE8_HI(v));
#else
  for (int l = 0; l < SPH_LANES; l++)
    if (lane8_mask_lane(m, l)) p[l] = v[l];
#endif
}

/* lane4: 4 doubles (one ymm register), the lanes of the avx2 variant of
 * the pair loop. With AVX2 a lane8 is two ymm registers and the loop's
 * live values no longer fit the 16 ymm registers (it spilled, and ran
 * slower than the scalar loop); at W = 4 a neighbour-list group of
 * NLIST_LANES = 8 is processed as two halves of 4 lanes. Masks are 0 / -1
 * int64 lanes (what the C comparisons give, blendv's and the gathers'
 * mask). Without AVX2 (the portable variant, also at W = 4) the generic
 * forms below. */
#if defined(__AVX2__)
#define LANE4_PD(m) ((__m256d)(m)) /* a mask as blendv's and the gathers' operand */
#endif

LANE_INLINE lmask4 lane4_lt(lane4 a, double b) { return a < b; }
LANE_INLINE lmask4 lane4_gt(lane4 a, double b) { return a > b; }
LANE_INLINE lmask4 lane4_ge(lane4 a, double b) { return a >= b; }
LANE_INLINE lmask4 lane4_le(lane4 a, double b) { return a <= b; }
LANE_INLINE lmask4 lane4_le_lane(lane4 a, lane4 b) { return a <= b; }
LANE_INLINE lmask4 lane4_ne(lane4 a, double b) { return a != b; }
/* lane l on where bit l is set, and back */
LANE_INLINE lmask4 lane4_mask_bits(unsigned bits) {
#if defined(__AVX2__)
  return ((lmask4){1, 2, 4, 8} & (int64_t)bits) != 0;
#else /* SSE2 has no 64-bit compare: by lane (measured faster) */
  lmask4 m;
  for (int l = 0; l < SPH_LANES4; l++) m[l] = (bits >> l) & 1 ? -1 : 0;
  return m;
#endif
}
LANE_INLINE unsigned lane4_bits(lmask4 m) {
#if defined(__AVX2__)
  return (unsigned)_mm256_movemask_pd(LANE4_PD(m));
#else
  unsigned bits = 0;
  for (int l = 0; l < SPH_LANES4; l++) bits |= (unsigned)(m[l] != 0) << l;
  return bits;
#endif
}
LANE_INLINE int lane4_mask_lane(lmask4 m, int l) { return m[l] != 0; }
LANE_INLINE lane4 lane4_select(lmask4 m, lane4 a, lane4 b) {
#if defined(__AVX2__)
  return _mm256_blendv_pd(b, a, LANE4_PD(m));
#else
  return (lane4)((m & (lmask4)a) | (~m & (lmask4)b));
#endif
}
LANE_INLINE lmask4 lane4_andnot(lmask4 a, lmask4 b) { return a & ~b; }
LANE_INLINE lmask4 lane4_andnot_ge(lmask4 m, lane4 a, double b) { return m & ~(a >= b); }
LANE_INLINE int lane4_any(lmask4 m) {
#if defined(__AVX2__)
  return !_mm256_testz_si256((__m256i)m, (__m256i)m);
#else
  return (m[0] | m[1] | m[2] | m[3]) != 0;
#endif
}
LANE_INLINE lane4 lane4_sqrt(lane4 x) {
#if defined(__AVX2__)
  return _mm256_sqrt_pd(x);
#else
  lane4 r;
  for (int l = 0; l < SPH_LANES4; l++) r[l] = __builtin_sqrt(x[l]);
  return r;
#endif
}
LANE_INLINE lane4 lane4_pow(lane4 x, double y) {
  lane4 r;
  for (int l = 0; l < SPH_LANES4; l++) r[l] = pow(x[l], y);
  return r;
}
/* base[j[l]] where m, else 0 (the hardware gather reads only the lanes in m) */
LANE_INLINE lane4 lane4_gather(lmask4 m, const double *base, const uint32_t *j) {
#if defined(__AVX2__)
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, _mm_loadu_si128((const __m128i *)j),
                                  LANE4_PD(m), 8);
#else
  lane4 r;
  for (int l = 0; l < SPH_LANES4; l++) r[l] = m[l] ? base[j[l]] : 0.0;
  return r;
#endif
}
/* The lanes l with j[l] != pad. */
LANE_INLINE lmask4 lane4_index_ne(const uint32_t *j, uint32_t pad) {
#if defined(__AVX2__)
  const __m128i eq = _mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)j), _mm_set1_epi32((int)pad));
  return (lmask4)_mm256_cvtepi32_epi64(_mm_xor_si128(eq, _mm_set1_epi32(-1)));
#else
  return (lmask4){-(int64_t)(j[0] != pad), -(int64_t)(j[1] != pad), -(int64_t)(j[2] != pad),
                  -(int64_t)(j[3] != pad)};
#endif
}
LANE_INLINE lane4 lane4_splat(double x) { return (lane4){x, x, x, x}; }
LANE_INLINE lane4 lane4_load(const double *p) {
  lane4 r;
  __builtin_memcpy(&r, p, sizeof r);
  return r;
}
LANE_INLINE void lane4_store_if(lmask4 m, double *p, lane4 v) {
#if defined(__AVX2__)
  _mm256_maskstore_pd(p, (__m256i)m, v);
#else
  for (int l = 0; l < SPH_LANES4; l++)
    if (m[l]) p[l] = v[l];
#endif
}

/* Masks: what lane_lt, _gt, _ge, _le, _ne (a lane against a scalar) give; int
 * 0/1 at W = 1, lmask8 at W = 8 (a k mask with AVX-512, 0/-1 lanes
 * otherwise), lmask4 at W = 4 (0/-1 lanes). Combine them with & into a
 * variable of the mask type, and with lane_andnot (a and not b); ! and ~
 * alone differ between them. */
#define lane_lt(a, b) _Generic((a), double: lane1_lt, lane8: lane8_lt, lane4: lane4_lt)(a, b)
#define lane_gt(a, b) _Generic((a), double: lane1_gt, lane8: lane8_gt, lane4: lane4_gt)(a, b)
#define lane_ge(a, b) _Generic((a), double: lane1_ge, lane8: lane8_ge, lane4: lane4_ge)(a, b)
/* lane_le also compares two lanes (b a lane of the type of a) */
#define lane_le(a, b)                                                                    \
  _Generic((a), double: lane1_le,                                                        \
           lane8: _Generic((b), lane8: lane8_le_lane, default: lane8_le),                \
           lane4: _Generic((b), lane4: lane4_le_lane, default: lane4_le))(a, b)
#define lane_ne(a, b) _Generic((a), double: lane1_ne, lane8: lane8_ne, lane4: lane4_ne)(a, b)
#define lane_andnot(a, b) \
  _Generic((a), int: lane1_andnot, lmask8: lane8_andnot, lmask4: lane4_andnot)(a, b)
#define lane_andnot_ge(m, a, b) \
  _Generic((a), double: lane1_andnot_ge, lane8: lane8_andnot_ge, lane4: lane4_andnot_ge)(m, a, b)
#define lane_any(m) _Generic((m), int: lane1_any, lmask8: lane8_any, lmask4: lane4_any)(m)
/* a where m, else b */
#define lane_select(m, a, b) \
  _Generic((a), double: lane1_select, lane8: lane8_select, lane4: lane4_select)(m, a, b)
/* a + x where m, else a (not a + 0: -0 + 0 is +0) */
#define lane_add_if(m, a, x) lane_select(m, (a) + (x), a)
#define lane_sub_if(m, a, x) lane_select(m, (a) - (x), a)
#define lane_sqrt(x) _Generic((x), double: sqrt, lane8: lane8_sqrt, lane4: lane4_sqrt)(x)
#define lane_pow(x, y) _Generic((x), double: pow, lane8: lane8_pow, lane4: lane4_pow)(x, y)
/* x (a double) as a lane of the type of a */
#define lane_splat_as(a, x) \
  _Generic((a), double: (double)(x), lane8: lane8_splat(x), lane4: lane4_splat(x))
#define lane_mask_lane(m, l) \
  _Generic((m), int: lane1_mask_lane, lmask8: lane8_mask_lane, lmask4: lane4_mask_lane)(m, l)
#define lane_store_if(m, p, v) \
  _Generic((v), double: lane1_store_if, lane8: lane8_store_if, lane4: lane4_store_if)(m, p, v)
#define lane_gather(m, base, j) \
  _Generic((m), int: lane1_gather, lmask8: lane8_gather, lmask4: lane4_gather)(m, base, j)

/* Fields [0, nf) of W records of `stride` doubles, rec + stride * j[l]
 * for lane l: out[f] lane l = rec[stride * j[l] + f]. With AVX-512 the
 * fields go by blocks of 8 (8 row loads and an 8 x 8 transposition) and 4,
 * cheaper than a gather per field. The records must be 64-byte aligned
 * (rec aligned, stride a multiple of 8). */
LANE_INLINE void lane1_load_fields(const double *rec, size_t stride, const uint32_t *j, int nf,
                                   double *out) {
  const double *q = rec + stride * *j;
#pragma GCC unroll 16
  for (int f = 0; f < nf; f++) out[f] = q[f];
}

/* the record at byte offset o (one address for all its loads) */
#define LANE_REC(rec, o) ((const double *)((const char *)(rec) + (o)))
#if defined(__AVX512F__)
/* fields f0 .. f0 + 7 of the records at byte offsets o[l] (64-byte aligned) */
LANE_INLINE void lane8_transpose8(const double *rec, const size_t *o, int f0, lane8 *out) {
  __m512d r[8];
  for (int l = 0; l < 8; l++) r[l] = _mm512_load_pd(LANE_REC(rec, o[l]) + f0);
  __m512d t[8];
  for (int l = 0; l < 4; l++) {
    t[2 * l] = _mm512_unpacklo_pd(r[2 * l], r[2 * l + 1]);     /* a0 b0 a2 b2 a4 b4 a6 b6 */
    t[2 * l + 1] = _mm512_unpackhi_pd(r[2 * l], r[2 * l + 1]); /* a1 b1 a3 b3 ... */
  }
  const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  __m512d u[8];
  /* u0: lanes 0-3 of fields 0 and 4; u1: fields 2, 6; u2: 1, 5; u3: 3, 7;
   * u4..u7 the same for lanes 4-7 */
  for (int g = 0; g < 2; g++) {
    const __m512d e0 = t[4 * g], o0 = t[4 * g + 1], e1 = t[4 * g + 2], o1 = t[4 * g + 3];
    u[4 * g + 0] = _mm512_permutex2var_pd(e0, lo, e1);
    u[4 * g + 1] = _mm512_permutex2var_pd(e0, hi, e1);
    u[4 * g + 2] = _mm512_permutex2var_pd(o0, lo, o1);
    u[4 * g + 3] = _mm512_permutex2var_pd(o0, hi, o1);
  }
  out[f0 + 0] = _mm512_shuffle_f64x2(u[0], u[4], 0x44);
  out[f0 + 4] = _mm512_shuffle_f64x2(u[0], u[4], 0xEE);
  out[f0 + 2] = _mm512_shuffle_f64x2(u[1], u[5], 0x44);
  out[f0 + 6] = _mm512_shuffle_f64x2(u[1], u[5], 0xEE);
  out[f0 + 1] = _mm512_shuffle_f64x2(u[2], u[6], 0x44);
  out[f0 + 5] = _mm512_shuffle_f64x2(u[2], u[6], 0xEE);
  out[f0 + 3] = _mm512_shuffle_f64x2(u[3], u[7], 0x44);
  out[f0 + 7] = _mm512_shuffle_f64x2(u[3], u[7], 0xEE);
}
/* fields f0 .. f0 + 3 (32-byte aligned): lanes l and l + 4 in one
 * register, then as above */
LANE_INLINE void lane8_transpose4(const double *rec, const size_t *o, int f0, lane8 *out) {
  __m512d z[4];
  for (int l = 0; l < 4; l++)
    z[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(LANE_REC(rec, o[l]) + f0)),
                              _mm256_load_pd(LANE_REC(rec, o[l + 4]) + f0), 1);
  const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  const __m512d a01 = _mm512_unpacklo_pd(z[0], z[1]); /* f0 of 0 1, f2 of 0 1, ... lanes 4 5 */
  const __m512d b01 = _mm512_unpackhi_pd(z[0], z[1]);
  const __m512d a23 = _mm512_unpacklo_pd(z[2], z[3]);
  const __m512d b23 = _mm512_unpackhi_pd(z[2], z[3]);
  out[f0 + 0] = _mm512_permutex2var_pd(a01, lo, a23);
  out[f0 + 1] = _mm512_permutex2var_pd(b01, lo, b23);
  out[f0 + 2] = _mm512_permutex2var_pd(a01, hi, a23);
  out[f0 + 3] = _mm512_permutex2var_pd(b01, hi, b23);
}
#endif

LANE_INLINE void lane8_load_fields(const double *rec, size_t stride, const uint32_t *j, int nf,
                                   lane8 *out) {
  /* nf is a constant where inlined: constant field indices, so `out`
   * stays in registers */
  size_t o[SPH_LANES]; /* the records' byte offsets, once */
  for (int l = 0; l < SPH_LANES; l++) o[l] = stride * sizeof(double) * j[l];
  int f = 0;
#if defined(__AVX512F__)
  if (nf >= 8) lane8_transpose8(rec, o, 0, out), f = 8;
  if (nf >= 16) lane8_transpose8(rec, o, 8, out), f = 16;
  else if (nf >= 12) lane8_transpose4(rec, o, 8, out), f = 12;
#endif
#pragma GCC unroll 16
  for (; f < nf; f++)
#pragma GCC unroll 8
    for (int l = 0; l < SPH_LANES; l++) out[f][l] = LANE_REC(rec, o[l])[f];
}

/* The same for 4 records (lane4): the fields by blocks of 4, with AVX2 4
 * row loads of 32 bytes (aligned: f0 a multiple of 4) and a 4 x 4
 * transposition, the rest lane by lane. */
LANE_INLINE void lane4_load_fields(const double *rec, size_t stride, const uint32_t *j, int nf,
                                   lane4 *out) {
  size_t o[SPH_LANES4];
  for (int l = 0; l < SPH_LANES4; l++) o[l] = stride * sizeof(double) * j[l];
  int f = 0;
#if defined(__AVX2__)
#pragma GCC unroll 4
  for (; f + 4 <= nf; f += 4) {
    const __m256d a = _mm256_load_pd(LANE_REC(rec, o[0]) + f); /* a0 a1 a2 a3 */
    const __m256d b = _mm256_load_pd(LANE_REC(rec, o[1]) + f);
    const __m256d c = _mm256_load_pd(LANE_REC(rec, o[2]) + f);
    const __m256d d = _mm256_load_pd(LANE_REC(rec, o[3]) + f);
    const __m256d ab0 = _mm256_unpacklo_pd(a, b); /* a0 b0 a2 b2 */
    const __m256d ab1 = _mm256_unpackhi_pd(a, b); /* a1 b1 a3 b3 */
    const __m256d cd0 = _mm256_unpacklo_pd(c, d);
    const __m256d cd1 = _mm256_unpackhi_pd(c, d);
    out[f + 0] = _mm256_permute2f128_pd(ab0, cd0, 0x20); /* a0 b0 c0 d0 */
    out[f + 1] = _mm256_permute2f128_pd(ab1, cd1, 0x20);
    out[f + 2] = _mm256_permute2f128_pd(ab0, cd0, 0x31); /* a2 b2 c2 d2 */
    out[f + 3] = _mm256_permute2f128_pd(ab1, cd1, 0x31);
  }
#endif
#pragma GCC unroll 16
  for (; f < nf; f++)
#pragma GCC unroll 4
    for (int l = 0; l < SPH_LANES4; l++) out[f][l] = LANE_REC(rec, o[l])[f];
}
#define lane_load_fields(rec, stride, j, nf, out)                                          \
  _Generic((out), double *: lane1_load_fields, lane8 *: lane8_load_fields,                 \
           lane4 *: lane4_load_fields)(rec, stride, j, nf, out)

#endif
