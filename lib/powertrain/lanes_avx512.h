/* Lanes for the candidate search (docs/performance.md), AVX-512: eight
 * doubles in a register, masks one bit per lane. Each lane does exactly
 * the operations of the scalar code (IEEE add, multiply, divide, square
 * root; ordered comparisons, false for NaN as in C; selects; no fused
 * multiply-add: the library is built with -ffp-contract=off), so a lane's
 * result has the bits of the scalar evaluation, as with lanes_avx2.h. For
 * the unit built with -mavx512f -mavx512vl -mavx512dq (column_avx512.c).
 * Internal.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_POWERTRAIN_LANES_AVX512_H
#define HEV_POWERTRAIN_LANES_AVX512_H

#include <immintrin.h>
#include <stdint.h>

#if !defined(__AVX512F__) || !defined(__AVX512VL__) || !defined(__AVX512DQ__)
#error "lanes_avx512.h is for a translation unit built with AVX-512 F, VL and DQ"
#endif

#define HEV__LANES 8
#define HEV__LANE_FN static inline __attribute__((always_inline))
/* Eight doubles (arithmetic with the C operators; not __m512d, which may
 * alias anything: lanes_avx2.h), masks a bit per lane. */
typedef double hev__vd __attribute__((vector_size(64)));
typedef __mmask8 hev__vm;
typedef __m256i hev__vi; /* cell indices, eight int32 */

HEV__LANE_FN hev__vd hev__splat(double x) { return (hev__vd)_mm512_set1_pd(x); }
HEV__LANE_FN hev__vd hev__same(hev__vd x) { return x; }
HEV__LANE_FN hev__vd hev__load(const double *x) { return (hev__vd)_mm512_loadu_pd(x); }
/* masks from flags f[k] != 0 */
HEV__LANE_FN hev__vm hev__mask(const int32_t *f) {
  return _mm256_test_epi32_mask(_mm256_loadu_si256((const __m256i *)(const void *)f),
                                _mm256_set1_epi32(-1));
}
/* l, l + 1, ... (exact: small integers) */
HEV__LANE_FN hev__vd hev__iota(int32_t l) {
  return hev__splat((double)l) + (hev__vd)_mm512_set_pd(7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.0);
}
/* Flags 1 / 0 of a mask into f[0 .. 7]. */
HEV__LANE_FN void hev__store_flags(int32_t *f, hev__vm m) {
  _mm256_storeu_si256((__m256i *)(void *)f, _mm256_maskz_set1_epi32(m, 1));
}
HEV__LANE_FN void hev__store(double *x, hev__vd v) { _mm512_storeu_pd(x, (__m512d)v); }
/* f[k] = (a lane k) | (b lane k) << 1 */
HEV__LANE_FN void hev__store_flags2(int32_t *f, hev__vm a, hev__vm b) {
  __m256i v = _mm256_or_si256(_mm256_maskz_set1_epi32(a, 1), _mm256_maskz_set1_epi32(b, 2));
  _mm256_storeu_si256((__m256i *)(void *)f, v);
}
/* masks from bit `bit` of f[0 .. 7] */
HEV__LANE_FN hev__vm hev__mask_bit(const int32_t *f, int32_t bit) {
  return _mm256_test_epi32_mask(_mm256_loadu_si256((const __m256i *)(const void *)f), _mm256_set1_epi32(bit));
}
HEV__LANE_FN int hev__mask_bits(hev__vm m) { return (int)m; } /* bit k: lane k */
HEV__LANE_FN int hev__any(hev__vm m) { return m != 0; }
HEV__LANE_FN hev__vm hev__true(void) { return (hev__vm)0xFF; }
HEV__LANE_FN hev__vm hev__false(void) { return (hev__vm)0; }
HEV__LANE_FN hev__vm hev__lt(hev__vd a, hev__vd b) { return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_LT_OQ); }
HEV__LANE_FN hev__vm hev__le(hev__vd a, hev__vd b) { return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_LE_OQ); }
HEV__LANE_FN hev__vm hev__gt(hev__vd a, hev__vd b) { return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_GT_OQ); }
HEV__LANE_FN hev__vm hev__ge(hev__vd a, hev__vd b) { return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_GE_OQ); }
HEV__LANE_FN hev__vm hev__eq(hev__vd a, hev__vd b) { return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_EQ_OQ); }
HEV__LANE_FN hev__vm hev__ne(hev__vd a, hev__vd b) { return _mm512_cmp_pd_mask((__m512d)a, (__m512d)b, _CMP_NEQ_OQ); }
/* vmaxpd is a > b ? a : b and vminpd a < b ? a : b, the second operand
 * whenever the comparison is false (NaN too): the C expressions exactly */
HEV__LANE_FN hev__vd hev__max(hev__vd a, hev__vd b) { return (hev__vd)_mm512_max_pd((__m512d)a, (__m512d)b); }
HEV__LANE_FN hev__vd hev__min(hev__vd a, hev__vd b) { return (hev__vd)_mm512_min_pd((__m512d)a, (__m512d)b); }
HEV__LANE_FN hev__vm hev__and(hev__vm a, hev__vm b) { return (hev__vm)(a & b); }
HEV__LANE_FN hev__vm hev__andnot(hev__vm a, hev__vm b) { return (hev__vm)(a & (hev__vm)~b); } /* a and not b */
HEV__LANE_FN hev__vm hev__or(hev__vm a, hev__vm b) { return (hev__vm)(a | b); }
/* m ? a : b */
HEV__LANE_FN hev__vd hev__sel(hev__vm m, hev__vd a, hev__vd b) {
  return (hev__vd)_mm512_mask_blend_pd(m, (__m512d)b, (__m512d)a);
}
/* m ? a : b with a and b expressions, each evaluated only when some lane
 * takes it (a macro: a function would evaluate both) */
#define hev__pick_lanes(m, a, b)                                                                       \
  __extension__({                                                                                    \
    hev__vm pick_m_ = (m);                                                                           \
    pick_m_ == 0xFF ? (a) : pick_m_ == 0 ? (b) : hev__sel(pick_m_, (a), (b));                        \
  })
HEV__LANE_FN hev__vd hev__sqrt(hev__vd x) { return (hev__vd)_mm512_sqrt_pd((__m512d)x); }
HEV__LANE_FN hev__vd hev__abs(hev__vd x) { return (hev__vd)_mm512_abs_pd((__m512d)x); } /* fabs */
/* Cell j = min((int)y, j_max) of a coordinate y (>= 0, < 2^31) and the
 * weight y - j within it, as the scalar code computes them. */
HEV__LANE_FN hev__vi hev__cell(hev__vd y, int32_t j_max, hev__vd *b) {
  __m256i j = _mm256_min_epi32(_mm512_cvttpd_epi32((__m512d)y), _mm256_set1_epi32(j_max));
  *b = y - (hev__vd)_mm512_cvtepi32_pd(j);
  return j;
}
/* Bilinear on two map rows, in the cell first (weight b), then between the
 * rows (weight a): lane k reads x[j_k] and x[j_k + 1] of each row, gathered. */
HEV__LANE_FN __m512d hev__pairs(const double *x, int32_t a, int32_t b, int32_t c, int32_t d) {
  __m512d v = _mm512_castpd128_pd512(_mm_loadu_pd(x + a));
  v = _mm512_insertf64x2(v, _mm_loadu_pd(x + b), 1);
  v = _mm512_insertf64x2(v, _mm_loadu_pd(x + c), 2);
  return _mm512_insertf64x2(v, _mm_loadu_pd(x + d), 3);
}
HEV__LANE_FN hev__vd hev__bilinear(const double *lo, const double *hi, double a, hev__vi j, hev__vd b) {
  int32_t k[8];
  _mm256_storeu_si256((__m256i *)(void *)k, j);
  /* pairs (x[j], x[j + 1]) of lanes 0, 2, 4, 6 and of 1, 3, 5, 7; unpacked: x[j] and x[j + 1] per lane */
  __m512d lo_e = hev__pairs(lo, k[0], k[2], k[4], k[6]), lo_o = hev__pairs(lo, k[1], k[3], k[5], k[7]);
  __m512d hi_e = hev__pairs(hi, k[0], k[2], k[4], k[6]), hi_o = hev__pairs(hi, k[1], k[3], k[5], k[7]);
  hev__vd l0 = (hev__vd)_mm512_unpacklo_pd(lo_e, lo_o), l1 = (hev__vd)_mm512_unpackhi_pd(lo_e, lo_o);
  hev__vd h0 = (hev__vd)_mm512_unpacklo_pd(hi_e, hi_o), h1 = (hev__vd)_mm512_unpackhi_pd(hi_e, hi_o);
  hev__vd v0 = l0 + b * (l1 - l0), v1 = h0 + b * (h1 - h0);
  return v0 + hev__splat(a) * (v1 - v0);
}

#endif /* HEV_POWERTRAIN_LANES_AVX512_H */
