/* hev__fmin and hev__fmax (lib/core/core.h) against the C library's fmin
 * and fmax, bit for bit: NaN arguments, infinities, signed zeros (a tie
 * gives the first argument, which C leaves to the library: glibc's
 * choice) and random doubles over the whole range. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "core/core.h"

static uint64_t bits(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

/* the same bits, or both NaN */
static int same(double a, double b) { return (isnan(a) && isnan(b)) || bits(a) == bits(b); }

static void special_values(void **state) {
  (void)state;
  const double v[] = {0.0, -0.0, 1.0, -1.0, 0x1p-1074, -0x1p-1074, 1e308, -1e308, INFINITY, -INFINITY, NAN};
  const size_t n = sizeof v / sizeof v[0];
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double x = v[i], y = v[j];
      if (x == y) { /* a tie: the first argument */
        assert_true(bits(hev__fmin(x, y)) == bits(x));
        assert_true(bits(hev__fmax(x, y)) == bits(x));
        continue;
      }
      if (!same(hev__fmin(x, y), fmin(x, y)) || !same(hev__fmax(x, y), fmax(x, y)))
        fail_msg("x = %a, y = %a: fmin %a / %a, fmax %a / %a", x, y, hev__fmin(x, y), fmin(x, y), hev__fmax(x, y),
                 fmax(x, y));
    }
  /* NaN gives the other argument, in either place */
  assert_true(hev__fmin(NAN, 2.0) == 2.0 && hev__fmin(2.0, NAN) == 2.0);
  assert_true(hev__fmax(NAN, -2.0) == -2.0 && hev__fmax(-2.0, NAN) == -2.0);
  assert_true(isnan(hev__fmin(NAN, NAN)) && isnan(hev__fmax(NAN, NAN)));
}

static void random_doubles(void **state) {
  (void)state;
  uint64_t r = 0x9E3779B97F4A7C15u;
  for (int k = 0; k < 200000; k++) {
    double d[2];
    for (int h = 0; h < 2; h++) { /* xorshift64*: any bit pattern, NaNs and subnormals among them */
      r ^= r >> 12, r ^= r << 25, r ^= r >> 27;
      uint64_t u = r * 2685821657736338717u;
      memcpy(&d[h], &u, sizeof u);
      if (isnan(d[h]) && (u & 0x0008000000000000u) == 0) d[h] = NAN; /* signalling NaNs are not the library's case */
    }
    if (d[0] == d[1]) continue;
    if (!same(hev__fmin(d[0], d[1]), fmin(d[0], d[1])) || !same(hev__fmax(d[0], d[1]), fmax(d[0], d[1])))
      fail_msg("x = %a, y = %a", d[0], d[1]);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(special_values),
      cmocka_unit_test(random_doubles),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
