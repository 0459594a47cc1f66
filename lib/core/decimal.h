/* The one reader of decimal numbers in text: the vehicle keys given as
 * text (--set, fleet columns), the cycle files, and the command line tool
 * (which compiles this file too: it links only the public API). Internal.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_CORE_DECIMAL_H
#define HEV_CORE_DECIMAL_H

/* What hev__decimal read. */
typedef enum hev__decimal_status {
  HEV__DECIMAL_OK = 0,
  HEV__DECIMAL_NOT_NUMBER, /* no digit to begin with (a word, blanks, empty) */
  HEV__DECIMAL_SYNTAX,     /* begins as a number but is not decimal notation ("0x1A", "1.5.5", "2e") */
  HEV__DECIMAL_NOT_FINITE, /* "nan", "inf", "infinity" (any case, signed), or beyond the largest double */
  HEV__DECIMAL_UNDERFLOW,  /* nonzero but below the smallest normal double: it would read as 0 or lose digits */
  HEV__DECIMAL_TOO_LONG    /* longer than HEV__DECIMAL_MAX_LEN characters (17 significant digits suffice) */
} hev__decimal_status;

/* The longest text read as a number. */
#define HEV__DECIMAL_MAX_LEN 255

/* The smallest magnitude a nonzero decimal may have (DBL_MIN), as messages
 * quote it. */
#define HEV__DECIMAL_MIN_TEXT "2.2250738585072014e-308"

/* Read the whole of text (NUL-terminated) as [+-]digits[.digits][(e|E)[+-]digits],
 * digits on at least one side of the point, independent of the C locale's
 * decimal point. *out is set only on HEV__DECIMAL_OK. */
hev__decimal_status hev__decimal(const char *text, double *out);

#endif /* HEV_CORE_DECIMAL_H */
