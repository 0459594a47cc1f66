/* SPDX-License-Identifier: BSD-3-Clause */
#include "core/decimal.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <locale.h>
#include <math.h>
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
  const char *p = text + (*text == '+' || *text == '-');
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
  if (!digits) return p > text + (*text == '+' || *text == '-') ? HEV__DECIMAL_SYNTAX : HEV__DECIMAL_NOT_NUMBER;
  if (*p == 'e' || *p == 'E') {
    p++;
    if (*p == '+' || *p == '-') p++;
    if (!isdigit((unsigned char)*p)) return HEV__DECIMAL_SYNTAX;
    while (isdigit((unsigned char)*p)) p++;
  }
  if (*p != '\0') return HEV__DECIMAL_SYNTAX;
  /* strtod reads the decimal point of LC_NUMERIC, which the host program
   * may have set; the text always uses '.': put the locale's in its place
   * (in a copy: the text is the caller's) */
  const char *dp = localeconv()->decimal_point;
  char copy[HEV__DECIMAL_MAX_LEN + 16];
  const char *num = text;
  size_t dl = dp ? strlen(dp) : 0;
  if (point && dl > 0 && dl < 16 && strcmp(dp, ".") != 0) {
    size_t at = (size_t)(point - text);
    memcpy(copy, text, at);
    memcpy(copy + at, dp, dl);
    memcpy(copy + at + dl, point + 1, n - at); /* the rest and its NUL */
    num = copy;
  }
  int saved = errno;
  double x = strtod(num, NULL);
  errno = saved; /* strtod's ERANGE says nothing the value does not: glibc sets it before rounding up to DBL_MIN */
  if (!isfinite(x)) return HEV__DECIMAL_NOT_FINITE;
  /* nonzero digits that read as 0 or a subnormal */
  if (nonzero && fabs(x) < DBL_MIN) return HEV__DECIMAL_UNDERFLOW;
  *out = x;
  return HEV__DECIMAL_OK;
}
