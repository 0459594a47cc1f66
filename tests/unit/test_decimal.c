/* The reader of decimal numbers (core/decimal.h) against its rule: every
 * status, the ends of the double's range, and a host program whose
 * LC_NUMERIC writes the decimal point as a comma (a locale built for the
 * tests: HEVSIM_TEST_LOCPATH, tests/CMakeLists.txt). */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <locale.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "core/decimal.h"

static void status_is(const char *text, hev__decimal_status want) {
  double x = -12345.0;
  hev__decimal_status got = hev__decimal(text, &x);
  if (got != want) fail_msg("'%s': status %d, expected %d", text, (int)got, (int)want);
  if (got != HEV__DECIMAL_OK && x != -12345.0) fail_msg("'%s': *out written on status %d", text, (int)got);
}

static void value_is(const char *text, double want) {
  double x = 0.0;
  hev__decimal_status got = hev__decimal(text, &x);
  if (got != HEV__DECIMAL_OK) fail_msg("'%s': status %d", text, (int)got);
  if (memcmp(&x, &want, sizeof x) != 0) fail_msg("'%s': %.17g, expected %.17g", text, x, want);
}

static void decimal_notation(void **state) {
  (void)state;
  value_is("1500", 1500.0);
  value_is("-2.5e3", -2500.0);
  value_is("+0.125", 0.125);
  value_is(".5", 0.5);
  value_is("5.", 5.0);
  value_is("1E2", 100.0);
  value_is("1e+2", 100.0);
  value_is("-0", -0.0); /* the sign of zero kept */
  value_is("0e-999", 0.0); /* zero is no underflow, whatever its exponent */
  value_is("0.000", 0.0);
  status_is("", HEV__DECIMAL_NOT_NUMBER);
  status_is("+", HEV__DECIMAL_NOT_NUMBER);
  status_is("fast", HEV__DECIMAL_NOT_NUMBER);
  status_is("e5", HEV__DECIMAL_NOT_NUMBER);
  status_is(" 5", HEV__DECIMAL_NOT_NUMBER); /* blanks are the caller's to trim */
  status_is(".", HEV__DECIMAL_SYNTAX);
  status_is("0x1A", HEV__DECIMAL_SYNTAX); /* strtod reads hexadecimal; the rule does not */
  status_is("1.5.5", HEV__DECIMAL_SYNTAX);
  status_is("1e", HEV__DECIMAL_SYNTAX);
  status_is("1e+", HEV__DECIMAL_SYNTAX);
  status_is("1e5e3", HEV__DECIMAL_SYNTAX);
  status_is("5 ", HEV__DECIMAL_SYNTAX);
  status_is("1,5", HEV__DECIMAL_SYNTAX); /* the text's point is '.', whatever the locale */
}

/* The text is handed to strtod without its point (digits as an integer,
 * the exponent less the fraction's digits): the same decimal value, so the
 * same double as strtod of the text itself in the C locale, for a spread
 * of mantissas, points and exponents. */
static void same_bits_as_strtod(void **state) {
  (void)state;
  unsigned long long x = 88172645463325252ULL; /* xorshift64: a fixed spread */
  char text[64];
  for (int i = 0; i < 20000; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    int digits = 1 + (int)(x % 19), at = (int)((x >> 8) % (unsigned)(digits + 1)), e = (int)((x >> 16) % 601) - 300;
    char m[32];
    snprintf(m, sizeof m, "%019llu", x % 10000000000000000000ULL);
    int k = 0;
    if ((x >> 40) & 1) text[k++] = '-';
    for (int d = 0; d < digits; d++) {
      if (d == at) text[k++] = '.';
      text[k++] = m[d];
    }
    if (at == digits) text[k++] = '.';
    snprintf(text + k, sizeof text - (size_t)k, "e%d", e);
    double want = strtod(text, NULL), got = 0.0;
    hev__decimal_status st = hev__decimal(text, &got);
    if (!isfinite(want)) { /* beyond DBL_MAX */
      if (st != HEV__DECIMAL_NOT_FINITE) fail_msg("'%s': status %d, strtod %g", text, (int)st, want);
      continue;
    }
    if (fabs(want) < DBL_MIN && want != 0.0) continue; /* subnormal: refused, as range_of_a_double checks */
    if (want == 0.0 && strspn(text, "-0.") < strcspn(text, "e")) continue; /* nonzero digits read as 0 */
    if (st != HEV__DECIMAL_OK || memcmp(&got, &want, sizeof got) != 0)
      fail_msg("'%s': status %d, %.17g, strtod %.17g", text, (int)st, got, want);
  }
}

static void range_of_a_double(void **state) {
  (void)state;
  value_is("1.7976931348623157e308", DBL_MAX);
  value_is("2.2250738585072014e-308", DBL_MIN); /* the smallest normal double: read */
  value_is("-2.2250738585072014e-308", -DBL_MIN);
  status_is("1.8e308", HEV__DECIMAL_NOT_FINITE); /* beyond DBL_MAX: overflows */
  status_is("-1e999", HEV__DECIMAL_NOT_FINITE);
  status_is("nan", HEV__DECIMAL_NOT_FINITE);
  status_is("-NaN", HEV__DECIMAL_NOT_FINITE);
  status_is("inf", HEV__DECIMAL_NOT_FINITE);
  status_is("+Infinity", HEV__DECIMAL_NOT_FINITE);
  status_is("infinit", HEV__DECIMAL_NOT_NUMBER);
  /* below DBL_MIN a nonzero decimal reads as 0 or a subnormal: refused */
  status_is("1e-400", HEV__DECIMAL_UNDERFLOW);
  status_is("1e-310", HEV__DECIMAL_UNDERFLOW);
  status_is("-2.2e-308", HEV__DECIMAL_UNDERFLOW); /* just below DBL_MIN = 2.2250738585072014e-308 */
  status_is("0.0000001e-302", HEV__DECIMAL_UNDERFLOW);
  /* a text a hair below DBL_MIN that rounds to it is DBL_MIN (strtod's
   * ERANGE comes before the rounding) */
  value_is("2.2250738585072012e-308", DBL_MIN);
}

static void length_limit(void **state) {
  (void)state;
  char text[HEV__DECIMAL_MAX_LEN + 2];
  /* "0.000...01" of exactly HEV__DECIMAL_MAX_LEN characters: read */
  memset(text, '0', sizeof text);
  text[1] = '.';
  text[HEV__DECIMAL_MAX_LEN - 1] = '1';
  text[HEV__DECIMAL_MAX_LEN] = '\0';
  double x = 0.0;
  assert_int_equal(hev__decimal(text, &x), HEV__DECIMAL_OK);
  assert_true(x > 0.0 && x < 1e-250);
  /* one more digit: refused, not cut */
  text[HEV__DECIMAL_MAX_LEN] = '0';
  text[HEV__DECIMAL_MAX_LEN + 1] = '\0';
  status_is(text, HEV__DECIMAL_TOO_LONG);
}

/* A host program in a locale with a decimal comma: the texts still use
 * '.', and read the same bits. */
static void comma_locale(void **state) {
  (void)state;
  const char *locpath = getenv("HEVSIM_TEST_LOCPATH");
  if (!locpath || !*locpath) {
    print_message("no test locale was built (localedef not found): the comma locale is not tried\n");
    skip();
  }
  if (!setlocale(LC_NUMERIC, "de_DE.UTF-8")) fail_msg("the test locale de_DE.UTF-8 in %s cannot be set", locpath);
  assert_string_equal(localeconv()->decimal_point, ",");
  value_is("-2.5e3", -2500.0);
  value_is("0.1", 0.1);
  value_is("1500", 1500.0);
  status_is("1,5", HEV__DECIMAL_SYNTAX);
  char longest[HEV__DECIMAL_MAX_LEN + 1];
  memset(longest, '9', sizeof longest);
  longest[0] = '0';
  longest[1] = '.';
  longest[HEV__DECIMAL_MAX_LEN] = '\0';
  double x = 0.0;
  assert_int_equal(hev__decimal(longest, &x), HEV__DECIMAL_OK);
  assert_true(x == 1.0); /* 0.999... with 253 nines rounds to 1 */
  setlocale(LC_NUMERIC, "C");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(decimal_notation),
      cmocka_unit_test(same_bits_as_strtod),
      cmocka_unit_test(range_of_a_double),
      cmocka_unit_test(length_limit),
      cmocka_unit_test(comma_locale),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
