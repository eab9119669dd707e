/* Lanes: the one source of the scalar and the vector loops. A loop body is
 * written once over a lane type L, which is either `double` (W = 1: the
 * scalar loop, the reference) or `lane8` (W = SPH_LANES = 8 doubles, one
 * particle per lane; GCC/Clang vector extensions). Arithmetic is the C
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
LANE_INLINE lmask8 lane8_mask_bits(unsigned bits) {
  lmask8 m;
  for (int l = 0; l < SPH_LANES; l++) m[l] = (bits >> l) & 1 ? -1 : 0;
  return m;
}
LANE_INLINE int lane8_mask_lane(lmask8 m, int l) { return m[l] != 0; }
/* bit l set where lane l is (the inverse of lane8_mask_bits) */
LANE_INLINE unsigned lane8_bits(lmask8 m) {
  unsigned bits = 0;
  for (int l = 0; l < SPH_LANES; l++) bits |= (unsigned)(m[l] != 0) << l;
  return bits;
}
#endif

LANE_INLINE double lane1_select(int m, double a, double b) { return m ? a : b; }
LANE_INLINE lane8 lane8_select(lmask8 m, lane8 a, lane8 b) {
#if defined(__AVX512F__) /* the compiler merges it into a masked op */
  return _mm512_mask_blend_pd(m, b, a);
#elif defined(__AVX2__)
  const __m256d lo = _mm256_blendv_pd(_mm256_set_pd(b[3], b[2], b[1], b[0]),
                                      _mm256_set_pd(a[3], a[2], a[1], a[0]),
                                      _mm256_castsi256_pd(_mm256_set_epi64x(m[3], m[2], m[1], m[0])));
  const __m256d hi = _mm256_blendv_pd(_mm256_set_pd(b[7], b[6], b[5], b[4]),
                                      _mm256_set_pd(a[7], a[6], a[5], a[4]),
                                      _mm256_castsi256_pd(_mm256_set_epi64x(m[7], m[6], m[5], m[4])));
  return (lane8){lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]};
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
  const __m256d lo = _mm256_sqrt_pd(_mm256_set_pd(x[3], x[2], x[1], x[0]));
  const __m256d hi = _mm256_sqrt_pd(_mm256_set_pd(x[7], x[6], x[5], x[4]));
  return (lane8){lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]};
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
  __m256i mlo, mhi;
  __builtin_memcpy(&mlo, &m, sizeof mlo);
  __builtin_memcpy(&mhi, (const char *)&m + sizeof mlo, sizeof mhi);
  const __m256d lo = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base,
                                              _mm_loadu_si128((const __m128i *)j),
                                              _mm256_castsi256_pd(mlo), 8);
  const __m256d hi = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base,
                                              _mm_loadu_si128((const __m128i *)(j + 4)),
                                              _mm256_castsi256_pd(mhi), 8);
  return (lane8){lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]};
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
#else
  for (int l = 0; l < SPH_LANES; l++)
    if (lane8_mask_lane(m, l)) p[l] = v[l];
#endif
}

/* Masks: what lane_lt, _gt, _ge, _le, _ne (a lane against a scalar) give; int
 * 0/1 at W = 1, lmask8 at W = 8 (a k mask with AVX-512, 0/-1 lanes
 * otherwise). Combine them with & into a variable of the mask type, and
 * with lane_andnot (a and not b); ! and ~ alone differ between the two. */
#define lane_lt(a, b) _Generic((a), double: lane1_lt, lane8: lane8_lt)(a, b)
#define lane_gt(a, b) _Generic((a), double: lane1_gt, lane8: lane8_gt)(a, b)
#define lane_ge(a, b) _Generic((a), double: lane1_ge, lane8: lane8_ge)(a, b)
/* lane_le also compares two lanes (b a lane of the type of a) */
#define lane_le(a, b) \
  _Generic((a), double: lane1_le, lane8: _Generic((b), lane8: lane8_le_lane, default: lane8_le))(a, b)
#define lane_ne(a, b) _Generic((a), double: lane1_ne, lane8: lane8_ne)(a, b)
#define lane_andnot(a, b) _Generic((a), int: lane1_andnot, lmask8: lane8_andnot)(a, b)
#define lane_andnot_ge(m, a, b) \
  _Generic((a), double: lane1_andnot_ge, lane8: lane8_andnot_ge)(m, a, b)
#define lane_any(m) _Generic((m), int: lane1_any, lmask8: lane8_any)(m)
/* a where m, else b */
#define lane_select(m, a, b) _Generic((a), double: lane1_select, lane8: lane8_select)(m, a, b)
/* a + x where m, else a (not a + 0: -0 + 0 is +0) */
#define lane_add_if(m, a, x) lane_select(m, (a) + (x), a)
#define lane_sub_if(m, a, x) lane_select(m, (a) - (x), a)
#define lane_sqrt(x) _Generic((x), double: sqrt, lane8: lane8_sqrt)(x)
#define lane_pow(x, y) _Generic((x), double: pow, lane8: lane8_pow)(x, y)
/* x (a double) as a lane of the type of a */
#define lane_splat_as(a, x) _Generic((a), double: (double)(x), lane8: lane8_splat(x))
#define lane_mask_lane(m, l) _Generic((m), int: lane1_mask_lane, lmask8: lane8_mask_lane)(m, l)
#define lane_store_if(m, p, v) _Generic((v), double: lane1_store_if, lane8: lane8_store_if)(m, p, v)
#define lane_gather(m, base, j) \
  _Generic((m), int: lane1_gather, lmask8: lane8_gather)(m, base, j)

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
#define lane_load_fields(rec, stride, j, nf, out)                                         \
  _Generic((out), double *: lane1_load_fields, lane8 *: lane8_load_fields)(rec, stride, j, \
                                                                           nf, out)

#endif
