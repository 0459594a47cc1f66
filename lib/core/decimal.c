/* SPDX-License-Identifier: BSD-3-Clause */
#include "core/decimal.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int is_word(const char *p, const char *word) {
  for (; *word; p++, word++)
    if (tolower((unsigned char)*p) != *word) return 0;
  return *p == '\0';
}

hev__decimal_status hev__decimal(const char *text, double *out) {
  size_t n = strlen(text);
  if (n > HEV__DECIMAL_MAX_LEN) return HEV__DECIMAL_TOO_LONG;
  const char *start = text + (*text == '+' || *text == '-'), *p = start; /* past the sign */
  if (is_word(p, "nan") || is_word(p, "inf") || is_word(p, "infinity")) return HEV__DECIMAL_NOT_FINITE;
  int digits = 0, nonzero = 0; /* of the significand */
  const char *point = NULL;
  for (; isdigit((unsigned char)*p) || (*p == '.' && !point); p++) {
    if (*p == '.') {
      point = p;
      continue;
    }
    digits++;
    nonzero |= *p != '0';
  }
  if (!digits) return p > start ? HEV__DECIMAL_SYNTAX : HEV__DECIMAL_NOT_NUMBER;
  const char *digits_end = p;
  long exp10 = 0; /* saturated: beyond 1e6 the value is 0 or infinite anyway */
  if (*p == 'e' || *p == 'E') {
    p++;
    int neg = *p == '-';
    if (*p == '+' || *p == '-') p++;
    if (!isdigit((unsigned char)*p)) return HEV__DECIMAL_SYNTAX;
    for (; isdigit((unsigned char)*p); p++)
      if (exp10 < 1000000) exp10 = 10 * exp10 + (*p - '0');
    if (neg) exp10 = -exp10;
  }
  if (*p != '\0') return HEV__DECIMAL_SYNTAX;
  /* strtod reads the decimal point of LC_NUMERIC, which the host program
   * may have set, and localeconv() that names it need not be thread-safe:
   * the number is handed over without a point instead, its digits as an
   * integer and the exponent less the fraction's digits (the same decimal
   * value, so strtod rounds it to the same double) */
  char num[HEV__DECIMAL_MAX_LEN + 16];
  size_t k = 0;
  if (*text == '-') num[k++] = '-';
  for (const char *q = start; q < digits_end; q++)
    if (*q != '.') num[k++] = *q;
  long frac = point ? (long)(digits_end - point - 1) : 0;
  snprintf(num + k, sizeof num - k, "e%ld", exp10 - frac);
  int saved = errno;
  double x = strtod(num, NULL);
  errno = saved; /* strtod's ERANGE says nothing the value does not: glibc sets it before rounding up to DBL_MIN */
  if (!isfinite(x)) return HEV__DECIMAL_NOT_FINITE;
  /* nonzero digits that read as 0 or a subnormal */
  if (nonzero && fabs(x) < DBL_MIN) return HEV__DECIMAL_UNDERFLOW;
  *out = x;
  return HEV__DECIMAL_OK;
}
