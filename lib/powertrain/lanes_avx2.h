/* Lanes for the candidate search (docs/performance.md), AVX2: four
 * doubles in a register, masks all ones (true) or all zeros per lane. Each
 * lane does exactly the operations of the scalar code (IEEE add, multiply,
 * divide, square root; ordered comparisons, false for NaN as in C;
 * selects; no fused multiply-add), so a lane's result has the bits of the
 * scalar evaluation. For the units built with -mavx2 (column_avx2.c,
 * optimiser_avx2.c). Internal.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_POWERTRAIN_LANES_AVX2_H
#define HEV_POWERTRAIN_LANES_AVX2_H

#include <immintrin.h>
#include <stdint.h>

#if !defined(__AVX2__)
#error "lanes_avx2.h is for a translation unit built with AVX2"
#endif

#define HEV__LANES 4
#define HEV__LANE_FN static inline __attribute__((always_inline))
/* Four doubles (arithmetic with the C operators), masks the same. Not
 * __m256d: that type may alias anything, so every store of a lane would
 * make the compiler reload and broadcast the column's constants again. */
typedef double hev__vd __attribute__((vector_size(32)));
typedef hev__vd hev__vm; /* comparison masks */
typedef __m128i hev__vi; /* cell indices, four int32 */

HEV__LANE_FN hev__vd hev__splat(double x) { return _mm256_set1_pd(x); }
HEV__LANE_FN hev__vd hev__same(hev__vd x) { return x; }
/* The lanes from x[0 .. 3]; masks from flags f[k] != 0. */
HEV__LANE_FN hev__vd hev__load(const double *x) { return _mm256_loadu_pd(x); }
HEV__LANE_FN hev__vm hev__mask(const int32_t *f) {
  __m128i zero = _mm_cmpeq_epi32(_mm_loadu_si128((const __m128i *)(const void *)f), _mm_setzero_si128());
  return _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_xor_si128(zero, _mm_set1_epi32(-1))));
}
/* l, l + 1, ... (exact: small integers) */
HEV__LANE_FN hev__vd hev__iota(int32_t l) { return _mm256_set1_pd((double)l) + _mm256_set_pd(3.0, 2.0, 1.0, 0.0); }
/* Flags 1 / 0 of a mask into f[0 .. 3]. */
HEV__LANE_FN void hev__store_flags(int32_t *f, hev__vm m) {
  _mm_storeu_si128((__m128i *)(void *)f, _mm256_cvtpd_epi32(_mm256_and_pd(m, _mm256_set1_pd(1.0))));
}
HEV__LANE_FN void hev__store(double *x, hev__vd v) { _mm256_storeu_pd(x, v); }
/* f[k] = (a lane k) | (b lane k) << 1 */
HEV__LANE_FN void hev__store_flags2(int32_t *f, hev__vm a, hev__vm b) {
  __m256d v = _mm256_add_pd(_mm256_and_pd(a, _mm256_set1_pd(1.0)), _mm256_and_pd(b, _mm256_set1_pd(2.0)));
  _mm_storeu_si128((__m128i *)(void *)f, _mm256_cvtpd_epi32(v));
}
/* masks from bit `bit` of f[0 .. 3] */
HEV__LANE_FN hev__vm hev__mask_bit(const int32_t *f, int32_t bit) {
  __m128i b = _mm_and_si128(_mm_loadu_si128((const __m128i *)(const void *)f), _mm_set1_epi32(bit));
  return _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpeq_epi32(b, _mm_set1_epi32(bit))));
}
HEV__LANE_FN int hev__mask_bits(hev__vm m) { return _mm256_movemask_pd(m); } /* bit k: lane k */
HEV__LANE_FN int hev__any(hev__vm m) { return _mm256_movemask_pd(m) != 0; }
HEV__LANE_FN hev__vm hev__true(void) { return _mm256_castsi256_pd(_mm256_set1_epi32(-1)); }
HEV__LANE_FN hev__vm hev__false(void) { return _mm256_setzero_pd(); }
HEV__LANE_FN hev__vm hev__lt(hev__vd a, hev__vd b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
HEV__LANE_FN hev__vm hev__le(hev__vd a, hev__vd b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
HEV__LANE_FN hev__vm hev__gt(hev__vd a, hev__vd b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
HEV__LANE_FN hev__vm hev__ge(hev__vd a, hev__vd b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
HEV__LANE_FN hev__vm hev__eq(hev__vd a, hev__vd b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
HEV__LANE_FN hev__vm hev__ne(hev__vd a, hev__vd b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_OQ); } /* ordered */
/* maxpd is a > b ? a : b and minpd a < b ? a : b, the second operand
 * whenever the comparison is false (NaN too): the C expressions exactly */
HEV__LANE_FN hev__vd hev__max(hev__vd a, hev__vd b) { return _mm256_max_pd(a, b); }
HEV__LANE_FN hev__vd hev__min(hev__vd a, hev__vd b) { return _mm256_min_pd(a, b); }
HEV__LANE_FN hev__vm hev__and(hev__vm a, hev__vm b) { return _mm256_and_pd(a, b); }
HEV__LANE_FN hev__vm hev__andnot(hev__vm a, hev__vm b) { return _mm256_andnot_pd(b, a); } /* a and not b */
HEV__LANE_FN hev__vm hev__or(hev__vm a, hev__vm b) { return _mm256_or_pd(a, b); }
/* m ? a : b */
HEV__LANE_FN hev__vd hev__sel(hev__vm m, hev__vd a, hev__vd b) { return _mm256_blendv_pd(b, a, m); }
/* m ? a : b with a and b expressions, each evaluated only when some lane
 * takes it (a macro: a function would evaluate both) */
#define hev__pick_lanes(m, a, b)                                                                       \
  __extension__({                                                                                    \
    hev__vm pick_m_ = (m);                                                                           \
    int pick_bits_ = _mm256_movemask_pd(pick_m_);                                                    \
    pick_bits_ == 0xF ? (a) : pick_bits_ == 0 ? (b) : hev__sel(pick_m_, (a), (b));                   \
  })
HEV__LANE_FN hev__vd hev__sqrt(hev__vd x) { return _mm256_sqrt_pd(x); }
HEV__LANE_FN hev__vd hev__abs(hev__vd x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); } /* fabs */
/* Cell j = min((int)y, j_max) of a coordinate y (>= 0, < 2^31) and the
 * weight y - j within it, as the scalar code computes them. */
HEV__LANE_FN hev__vi hev__cell(hev__vd y, int32_t j_max, hev__vd *b) {
  __m128i j = _mm_min_epi32(_mm256_cvttpd_epi32(y), _mm_set1_epi32(j_max));
  *b = y - _mm256_cvtepi32_pd(j);
  return j;
}
/* Bilinear on two map rows, in the cell first (weight b), then between the
 * rows (weight a): each lane reads lo[j], lo[j + 1] (and the same of hi) as
 * one pair. */
HEV__LANE_FN hev__vd hev__bilinear(const double *lo, const double *hi, double a, hev__vi j, hev__vd b) {
  int32_t j0 = _mm_cvtsi128_si32(j), j1 = _mm_extract_epi32(j, 1), j2 = _mm_extract_epi32(j, 2),
          j3 = _mm_extract_epi32(j, 3);
  /* [x[j0], x[j0 + 1], x[j2], x[j2 + 1]] and the same of j1, j3: unpacked,
   * the lanes' x[j] and x[j + 1] */
  __m256d lo02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lo + j0)), _mm_loadu_pd(lo + j2), 1);
  __m256d lo13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lo + j1)), _mm_loadu_pd(lo + j3), 1);
  __m256d hi02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(hi + j0)), _mm_loadu_pd(hi + j2), 1);
  __m256d hi13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(hi + j1)), _mm_loadu_pd(hi + j3), 1);
  __m256d l0 = _mm256_unpacklo_pd(lo02, lo13), l1 = _mm256_unpackhi_pd(lo02, lo13);
  __m256d h0 = _mm256_unpacklo_pd(hi02, hi13), h1 = _mm256_unpackhi_pd(hi02, hi13);
  __m256d v0 = l0 + b * (l1 - l0), v1 = h0 + b * (h1 - h0);
  return v0 + a * (v1 - v0);
}

#endif /* HEV_POWERTRAIN_LANES_AVX2_H */
