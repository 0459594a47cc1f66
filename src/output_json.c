/* JSON output: strings, numbers and the run summary object.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>

#include "cli.h"

/* Length of the valid UTF-8 sequence at s, or 0 if it is not one. */
static int utf8_length(const unsigned char *s) {
  int n;
  unsigned cp;
  if (s[0] < 0x80) return 1;
  if ((s[0] & 0xE0) == 0xC0) n = 2, cp = s[0] & 0x1Fu;
  else if ((s[0] & 0xF0) == 0xE0) n = 3, cp = s[0] & 0x0Fu;
  else if ((s[0] & 0xF8) == 0xF0) n = 4, cp = s[0] & 0x07u;
  else return 0;
  for (int k = 1; k < n; k++) {
    if ((s[k] & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (s[k] & 0x3Fu);
  }
  static const unsigned min_cp[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < min_cp[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

void json_string(FILE *out, const char *s) {
  const unsigned char *p = (const unsigned char *)(s ? s : "");
  fputc('"', out);
  while (*p) {
    int n = utf8_length(p);
    if (n == 0) { /* invalid UTF-8 (e.g. a file name): U+FFFD */
      fputs("\\ufffd", out);
      p++;
      continue;
    }
    if (n > 1) {
      fwrite(p, 1, (size_t)n, out);
      p += n;
      continue;
    }
    switch (*p) {
    case '"': fputs("\\\"", out); break;
    case '\\': fputs("\\\\", out); break;
    case '\n': fputs("\\n", out); break;
    case '\r': fputs("\\r", out); break;
    case '\t': fputs("\\t", out); break;
    default:
      if (*p < 0x20 || *p == 0x7F)
        fprintf(out, "\\u%04x", *p);
      else
        fputc(*p, out);
    }
    p++;
  }
  fputc('"', out);
}

void json_number(FILE *out, double x) {
  char buf[40];
  if (!isfinite(x)) {
    fputs("null", out);
    return;
  }
  fmt_double(buf, sizeof buf, x);
  fputs(buf, out);
}

/* "fields" of base at the current level: ,\n<indent>"name": value ... */
static void json_fields(FILE *out, const void *base, const summary_field *f, size_t n, const char *indent, int first) {
  for (size_t i = 0; i < n; i++) {
    fprintf(out, "%s\n%s\"%s\": ", first && i == 0 ? "" : ",", indent, f[i].name);
    json_number(out, field_value(base, &f[i]));
  }
}

void json_phases(FILE *out, const hev_phase_result *ph, int32_t n) {
  size_t nf;
  const summary_field *f = phase_fields(&nf);
  fputs(",\n  \"phases\": [", out);
  for (int32_t k = 0; k < n; k++) {
    fputs(k ? ",\n    {\n      \"name\": " : "\n    {\n      \"name\": ", out);
    json_string(out, ph[k].name);
    json_fields(out, &ph[k], f, nf, "      ", 0);
    fputs("\n    }", out);
  }
  fputs(n ? "\n  ]" : "]", out);
}

/* {"hevsim_version", "vehicle", ["procedure",] "cycle" */
static void json_head(FILE *out, const char *vehicle, const char *procedure, const char *cycle) {
  fputs("{\n  \"hevsim_version\": ", out);
  json_string(out, hev_version_string());
  fputs(",\n  \"vehicle\": ", out);
  json_string(out, vehicle);
  if (procedure) {
    fputs(",\n  \"procedure\": ", out);
    json_string(out, procedure);
  }
  fputs(",\n  \"cycle\": ", out);
  json_string(out, cycle);
}

void write_run_json(FILE *out, const hev_summary *s, const hev_phase_result *ph, int32_t n, const char *vehicle,
                    const char *cycle) {
  size_t nf;
  const summary_field *f = summary_fields(&nf);
  json_head(out, vehicle, NULL, cycle);
  json_fields(out, s, f, nf, "  ", 0);
  json_phases(out, ph, n);
  fputs("\n}\n", out);
}

void write_procedure_json(FILE *out, const hev_procedure_result *r, const hev_phase_result *ph, int32_t n,
                          const char *vehicle, const char *cycle) {
  size_t nf;
  const summary_field *f = procedure_fields(&nf);
  json_head(out, vehicle, hev_procedure_name(r->procedure), cycle);
  json_fields(out, r, f, nf, "  ", 0);
  json_phases(out, ph, n);
  fputs("\n}\n", out);
}
