/* Long-option matching for the commands' argument loops.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "core/decimal.h"

/* A decimal number as the vehicle keys and CSV readers take one
 * (core/decimal.h: [+-]digits[.digits][e[+-]digits], finite, not below
 * the smallest normal double): strtod alone also reads hexadecimal, "inf",
 * "nan" and leading blanks. */
int cli_decimal(const char *text, double *out) { return hev__decimal(text, out) == HEV__DECIMAL_OK; }

/* A whole number in decimal digits (an optional sign), any size: *out is
 * its value when it fits a long, else the sign's LONG_MIN / LONG_MAX (the
 * caller's range check then refuses it, quoting the text). */
int cli_whole(const char *text, long *out) {
  const char *p = text + (*text == '+' || *text == '-');
  if (!isdigit((unsigned char)*p)) return 0;
  while (isdigit((unsigned char)*p)) p++;
  if (*p != '\0') return 0;
  *out = strtol(text, NULL, 10); /* saturates on overflow */
  return 1;
}

int cli_is_help(const char *arg) {
  return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0;
}

int cli_opt_flag(const char *arg, const char *name) {
  return strcmp(arg, name) == 0;
}

int cli_opt_value(int argc, char **argv, int *i, const char *cmd, const char *name,
                  const char **value) {
  const char *arg = argv[*i];
  size_t n = strlen(name);
  if (strncmp(arg, name, n) != 0) return 0;
  if (arg[n] == '=') {
    *value = arg + n + 1;
    return 1;
  }
  if (arg[n] != '\0') return 0;
  if (*i + 1 >= argc) {
    cli_usage_error(cmd, "option %s needs an argument", name);
    return -1;
  }
  *value = argv[++*i];
  return 1;
}

int cli_same_file(const char *a, const char *b) {
  struct stat sa, sb;
  if (strcmp(a, b) == 0) return 1;
  /* another spelling of the same file (./x, an absolute path, a link) */
  return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int cli_is_builtin_cycle(const char *name) {
  for (int32_t i = 0; i < hev_cycle_builtin_count(); i++) {
    const char *b = hev_cycle_builtin_name(i);
    if (b && strcmp(b, name) == 0) return 1;
  }
  return 0;
}
