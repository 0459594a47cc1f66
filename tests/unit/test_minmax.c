/* hev__fmin and hev__fmax (lib/core/core.h) against the C library's fmin
 * and fmax, bit for bit, NaNs included: special values in every pair (the
 * signed zeros' ties among them) and random bit patterns, ties too. The
 * library is called through a volatile pointer, so that no compiler folds
 * or expands the call. The reference is the C library of the build machine:
 * the tie and the NaNs are glibc's (x86-64) choice, which the inline
 * functions keep everywhere. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "core/core.h"

static double (*volatile libm_fmin)(double, double) = fmin;
static double (*volatile libm_fmax)(double, double) = fmax;

static uint64_t bits(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

static double from_bits(uint64_t u) {
  double x;
  memcpy(&x, &u, sizeof x);
  return x;
}

static void check_pair(double x, double y) {
  if (bits(hev__fmin(x, y)) != bits(libm_fmin(x, y)) || bits(hev__fmax(x, y)) != bits(libm_fmax(x, y)))
    fail_msg("x = %a, y = %a: fmin %a / %a, fmax %a / %a", x, y, hev__fmin(x, y), libm_fmin(x, y), hev__fmax(x, y),
             libm_fmax(x, y));
}

static void special_values(void **state) {
  (void)state;
  const double v[] = {0.0,       -0.0,       1.0,       -1.0,      0x1p-1074, -0x1p-1074,
                      1e308,     -1e308,     INFINITY,  -INFINITY, NAN,       -NAN,
                      from_bits(0x7ff8000000000123u), from_bits(0xfff8000000000456u)};
  const size_t n = sizeof v / sizeof v[0];
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) check_pair(v[i], v[j]);
  /* the rules themselves: a NaN gives the other, a tie the second */
  assert_true(hev__fmin(NAN, 2.0) == 2.0 && hev__fmin(2.0, NAN) == 2.0);
  assert_true(hev__fmax(NAN, -2.0) == -2.0 && hev__fmax(-2.0, NAN) == -2.0);
  assert_true(bits(hev__fmin(0.0, -0.0)) == bits(-0.0) && bits(hev__fmax(-0.0, 0.0)) == bits(0.0));
}

static void random_doubles(void **state) {
  (void)state;
  uint64_t r = 0x9E3779B97F4A7C15u;
  for (int k = 0; k < 200000; k++) {
    uint64_t u[2];
    for (int h = 0; h < 2; h++) { /* xorshift64*: any bit pattern, NaNs and subnormals among them */
      r ^= r >> 12, r ^= r << 25, r ^= r >> 27;
      u[h] = r * 2685821657736338717u;
      if (isnan(from_bits(u[h]))) u[h] |= 0x0008000000000000u; /* quiet: signalling NaNs are not the case */
    }
    if (k % 4 == 0) u[1] = u[0];                         /* a tie */
    if (k % 4 == 1) u[1] = u[0] ^ 0x8000000000000000u;   /* the other sign */
    check_pair(from_bits(u[0]), from_bits(u[1]));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(special_values),
      cmocka_unit_test(random_doubles),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
