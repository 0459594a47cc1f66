/* hevsim calibrate ice|battery FILE.csv: fit the fuel map
 * (hev_calibrate_ice_map) or the battery's curves (hev_calibrate_battery)
 * to measured samples and print them as a vehicle-file fragment. The CSV is
 * read with libcsv in strict mode, as the cycle and fleet readers read
 * theirs: a header row naming the columns (others are ignored), then one
 * sample a row, each with the header's number of fields.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <csv.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "core/decimal.h"

#define MAX_COLS 4

/* The columns a fit reads: the first n_required must be there. */
typedef struct columns {
  int n, n_required;
  const char *names[MAX_COLS];
  const char *needs; /* for the message: "speed_rpm, torque_Nm, fuel_g_per_s" */
} columns;

static const columns k_ice = {3, 3, {"speed_rpm", "torque_Nm", "fuel_g_per_s"}, "speed_rpm, torque_Nm, fuel_g_per_s"};
static const columns k_battery = {4, 3, {"time_s", "current_A", "voltage_V", "soc"}, "time_s, current_A, voltage_V"};

/* A number's text: longer is no number this command reads. */
/* A value quoted in a message. */
#define TEXT_MAX 48

typedef struct table {
  const char *path;
  const columns *cols;
  long line;         /* physical line being fed, 1-based */
  long row_line;     /* line on which the current row started */
  long header_line;
  int in_row;        /* the current row has begun (a quoted field may span lines) */
  int in_quote;      /* inside a quoted field at the end of the last line fed */
  int after_cr;      /* the last piece fed ended with a CR (a LF next completes that line end) */
  int field;         /* field of the current row */
  int n_header;      /* fields of the header row */
  int col[MAX_COLS]; /* field index of each wanted column, -1 if absent */
  int header_done;
  int failed;        /* a message was reported */
  double row[MAX_COLS];
  double *v[MAX_COLS];
  long n, cap;
} table;

/* Messages as the cycle reader's: "FILE:LINE[:FIELD (column)]: rule". */
static void fail(table *t, const char *fmt, ...) CLI_PRINTF(2, 3);
static void fail(table *t, const char *fmt, ...) {
  if (t->failed) return;
  t->failed = 1;
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  cli_error("%s:%s", t->path, msg);
}

static void header_field(table *t, const char *s, size_t len) {
  for (int c = 0; c < t->cols->n; c++) {
    const char *name = t->cols->names[c];
    if (strlen(name) != len || memcmp(name, s, len) != 0) continue;
    if (t->col[c] >= 0) /* the later would silently win over the earlier */
      fail(t, "%ld:%d (%s): duplicate column, also field %d", t->row_line, t->field + 1, name, t->col[c] + 1);
    else
      t->col[c] = t->field;
  }
}

static void data_field(table *t, const char *s, size_t len) {
  for (int c = 0; c < t->cols->n; c++) {
    if (t->col[c] != t->field) continue;
    const char *name = t->cols->names[c];
    char text[TEXT_MAX];
    size_t shown = len < TEXT_MAX ? len : TEXT_MAX - 1;
    memcpy(text, s, shown);
    text[shown] = '\0';
    const char *more = len > shown ? "..." : "";
    if (len == 0) {
      fail(t, "%ld:%d (%s): empty field, expected a number", t->row_line, t->field + 1, name);
      return;
    }
    if (len > HEV__DECIMAL_MAX_LEN) {
      fail(t, "%ld:%d (%s): a number of at most %d characters, got %zu", t->row_line, t->field + 1, name,
           HEV__DECIMAL_MAX_LEN, len);
      return;
    }
    char num[HEV__DECIMAL_MAX_LEN + 1];
    memcpy(num, s, len);
    num[len] = '\0';
    /* the cycle reader's rule and messages (core/decimal.h); a NUL byte
     * would end the text early */
    double x = 0.0;
    hev__decimal_status ds = memchr(s, '\0', len) ? HEV__DECIMAL_NOT_NUMBER : hev__decimal(num, &x);
    if (ds == HEV__DECIMAL_NOT_FINITE) {
      fail(t, "%ld:%d (%s): value must be a finite number, got %s", t->row_line, t->field + 1, name, text);
      return;
    }
    if (ds == HEV__DECIMAL_UNDERFLOW) {
      fail(t, "%ld:%d (%s): %s is below the smallest nonzero number read (" HEV__DECIMAL_MIN_TEXT
           "); write 0 for zero", t->row_line, t->field + 1, name, text);
      return;
    }
    if (ds != HEV__DECIMAL_OK) {
      fail(t, "%ld:%d (%s): not a %snumber: '%s'%s", t->row_line, t->field + 1, name,
           ds == HEV__DECIMAL_SYNTAX ? "decimal " : "", text, more);
      return;
    }
    t->row[c] = x;
  }
}

static void on_field(void *s, size_t len, void *data) {
  table *t = data;
  if (t->failed) return;
  if (t->header_done) data_field(t, s, len);
  else header_field(t, s, len);
  t->field++;
}

static void header_end(table *t) {
  t->header_done = 1;
  t->header_line = t->row_line;
  t->n_header = t->field;
  for (int c = 0; c < t->cols->n_required; c++)
    if (t->col[c] < 0) {
      fail(t, "%ld: the header has no column %s (it needs %s)", t->row_line, t->cols->names[c], t->cols->needs);
      return;
    }
}

static void data_end(table *t) {
  /* a field too many or too few is a shifted row, whichever columns are read */
  if (t->field > t->n_header) {
    fail(t, "%ld:%d: expected %d fields (as the header on line %ld), got %d", t->row_line, t->n_header + 1,
         t->n_header, t->header_line, t->field);
    return;
  }
  if (t->field < t->n_header) {
    fail(t, "%ld:%d: missing field; expected %d fields (as the header on line %ld), got %d", t->row_line,
         t->field + 1, t->n_header, t->header_line, t->field);
    return;
  }
  if (t->n == t->cap) {
    long cap = t->cap ? 2 * t->cap : 1024;
    for (int c = 0; c < t->cols->n; c++) {
      double *p = realloc(t->v[c], sizeof(double) * (size_t)cap);
      if (!p) {
        fail(t, "%ld: out of memory for %ld samples", t->row_line, cap);
        return;
      }
      t->v[c] = p;
    }
    t->cap = cap;
  }
  for (int c = 0; c < t->cols->n; c++) t->v[c][t->n] = t->row[c];
  t->n++;
}

static void on_row(int ch, void *data) {
  (void)ch;
  table *t = data;
  if (t->failed) return;
  if (t->header_done) data_end(t);
  else header_end(t);
  t->field = 0;
  t->in_row = 0;
}

/* Feed one block to libcsv a line at a time, so that messages give the
 * physical line on which a row starts: blank lines are skipped by libcsv,
 * and a quoted field may hold line breaks (in strict mode every quote
 * belongs to a quoted field, so their parity says whether a line ends
 * inside one). */
static void feed(table *t, struct csv_parser *p, const char *buf, size_t n) {
  while (n > 0 && !t->failed) {
    /* a line ends at LF, CR or CRLF (a CR-only file has lines too) */
    if (t->after_cr && buf[0] == '\n') { /* the LF of a CRLF the last piece began */
      t->after_cr = 0;
      if (csv_parse(p, buf, 1, on_field, on_row, t) != 1)
        fail(t, "%ld: malformed CSV: %s", t->line - 1, csv_strerror(csv_error(p)));
      buf++, n--;
      continue;
    }
    size_t len = 0;
    while (len < n && buf[len] != '\n' && buf[len] != '\r') len++;
    const char *nl = len < n ? buf + len : NULL;
    if (nl && *nl == '\r' && len + 1 < n && buf[len + 1] == '\n') len++; /* CRLF: one line end */
    t->after_cr = nl && buf[len] == '\r';
    len = nl ? len + 1 : n;
    int blank = 1, quotes = 0;
    for (size_t j = 0; j < len; j++) {
      blank &= buf[j] == ' ' || buf[j] == '\t' || buf[j] == '\r' || buf[j] == '\n';
      quotes += buf[j] == '"';
    }
    if (!t->in_row && !blank) t->row_line = t->line, t->in_row = 1;
    t->in_quote ^= quotes & 1;
    if (csv_parse(p, buf, len, on_field, on_row, t) != len)
      fail(t, "%ld: malformed CSV: %s", t->line, csv_strerror(csv_error(p)));
    if (!t->in_quote && nl) t->in_row = 0; /* the row, if any, ended with the line */
    if (nl) t->line++;
    buf += len;
    n -= len;
  }
}

/* Read the samples; 0, or an exit code after reporting. */
static int read_table(const char *path, const columns *cols, table *t) {
  memset(t, 0, sizeof *t);
  t->path = path;
  t->cols = cols;
  t->line = t->row_line = 1;
  for (int c = 0; c < MAX_COLS; c++) t->col[c] = -1;
  FILE *f = fopen(path, "rb");
  if (!f) {
    cli_error("%s: cannot open: %s", path, strerror(errno));
    return CLI_INPUT;
  }
  struct csv_parser p;
  if (csv_init(&p, CSV_STRICT | CSV_STRICT_FINI) != 0) {
    fclose(f);
    cli_error("out of memory");
    return CLI_INTERNAL;
  }
  char buf[65536];
  size_t got;
  int first = 1;
  while (!t->failed && (got = fread(buf, 1, sizeof buf, f)) > 0) {
    const char *s = buf;
    /* a UTF-8 byte-order mark is not part of the first column's name */
    if (first && got >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0) s += 3, got -= 3;
    first = 0;
    feed(t, &p, s, got);
  }
  if (!t->failed && ferror(f)) fail(t, " read error: %s", strerror(errno));
  if (!t->failed && csv_fini(&p, on_field, on_row, t) != 0) fail(t, "%ld: unterminated quoted field", t->row_line);
  csv_free(&p);
  fclose(f);
  if (!t->failed && !t->header_done) fail(t, "1: empty file, expected a header row naming the columns");
  if (!t->failed && t->n == 0) fail(t, "%ld: no samples after the header", t->header_line);
  return t->failed ? CLI_INPUT : CLI_OK;
}

static void json_array(FILE *out, const double *x, int32_t n) {
  fputc('[', out);
  for (int32_t i = 0; i < n; i++) {
    if (i) fputs(", ", out);
    json_number(out, x[i]);
  }
  fputc(']', out);
}

static void print_ice(const hev_spec *spec, const hev_fit_report *r) {
  const double *ws, *ts, *fs;
  int32_t nw, nt, nf;
  hev_spec_get_array(spec, "ice.fuel_map.speed_rpm", &ws, &nw);
  hev_spec_get_array(spec, "ice.fuel_map.torque_Nm", &ts, &nt);
  hev_spec_get_array(spec, "ice.fuel_map.fuel_g_per_s", &fs, &nf);
  fputs("{\n  \"ice\": {\n    \"fuel_map\": {\n      \"speed_rpm\": ", stdout);
  json_array(stdout, ws, nw);
  fputs(",\n      \"torque_Nm\": ", stdout);
  json_array(stdout, ts, nt);
  fputs(",\n      \"fuel_g_per_s\": ", stdout);
  json_array(stdout, fs, nf);
  fputs("\n    }\n  }\n}\n", stdout);
  fprintf(stderr,
          "hevsim: fit: %d samples, %d x %d nodes, rms residual %.4g g/s, largest %.4g g/s, R^2 %.6f, %d of %d cells "
          "without samples (extrapolated), %d nodes below 0 set to 0\n",
          (int)r->n_samples, (int)nw, (int)nt, r->rms_residual, r->max_abs_residual, r->r_squared,
          (int)r->n_empty_cells, (int)((nw - 1) * (nt - 1)), (int)r->n_clamped);
}

static void print_battery(const hev_spec *spec, const hev_fit_report *r) {
  static const char *const keys[5] = {"battery.ocv.soc", "battery.ocv.voltage_V", "battery.r0.soc",
                                      "battery.r0.discharge_ohm", "battery.r0.charge_ohm"};
  static const char *const names[5] = {"soc", "voltage_V", "soc", "discharge_ohm", "charge_ohm"};
  fputs("{\n  \"battery\": {", stdout);
  for (int k = 0; k < 5; k++) {
    const double *x;
    int32_t n = 0;
    if (hev_spec_get_array(spec, keys[k], &x, &n) != HEV_OK || n == 0) continue; /* no charge samples: none */
    if (k == 0 || k == 2) fprintf(stdout, "%s\n    \"%s\": {", k ? "\n    }," : "", k ? "r0" : "ocv");
    fprintf(stdout, "%s\n      \"%s\": ", k == 0 || k == 2 ? "" : ",", names[k]);
    json_array(stdout, x, n);
  }
  fputs("\n    }\n  }\n}\n", stdout);
  fprintf(stderr,
          "hevsim: fit: %d samples, %d unknowns, rms residual %.4g V, largest %.4g V, R^2 %.6f, %d of %d SoC cells "
          "without samples (extrapolated), %d nodes set to the nearest allowed value\n",
          (int)r->n_samples, (int)r->n_nodes, r->rms_residual, r->max_abs_residual, r->r_squared,
          (int)r->n_empty_cells, (int)(r->n_nodes / 3 - 1), (int)r->n_clamped);
}

int cmd_calibrate(int argc, char **argv) {
  const char *what = NULL, *file = NULL, *preset = NULL, *vehicle = NULL, *grid = NULL, *smooth = NULL, *soc0 = NULL;
  for (int i = 1; i < argc; i++) {
    const char *v = NULL;
    int r;
    if (cli_is_help(argv[i])) {
      cli_help("calibrate", stdout);
      return CLI_OK;
    }
    if ((r = cli_opt_value(argc, argv, &i, "calibrate", "--preset", &v)) != 0) {
      if (r < 0) return CLI_USAGE;
      preset = v;
    } else if ((r = cli_opt_value(argc, argv, &i, "calibrate", "--vehicle", &v)) != 0) {
      if (r < 0) return CLI_USAGE;
      vehicle = v;
    } else if ((r = cli_opt_value(argc, argv, &i, "calibrate", "--grid", &v)) != 0) {
      if (r < 0) return CLI_USAGE;
      grid = v;
    } else if ((r = cli_opt_value(argc, argv, &i, "calibrate", "--smoothness", &v)) != 0) {
      if (r < 0) return CLI_USAGE;
      smooth = v;
    } else if ((r = cli_opt_value(argc, argv, &i, "calibrate", "--initial-soc", &v)) != 0) {
      if (r < 0) return CLI_USAGE;
      soc0 = v;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return cli_usage_error("calibrate", "unknown option '%s'", argv[i]);
    } else if (!what) {
      what = argv[i];
    } else if (!file) {
      file = argv[i];
    } else {
      return cli_usage_error("calibrate", "unexpected argument '%s'", argv[i]);
    }
  }
  int battery = what && strcmp(what, "battery") == 0;
  if (!what || (!battery && strcmp(what, "ice") != 0))
    return cli_usage_error("calibrate", "what to calibrate: 'ice' (the fuel map) or 'battery' (OCV and R0), got '%s'",
                           what ? what : "");
  if (!file) return cli_usage_error("calibrate", "the samples' CSV file is missing");
  if (preset && vehicle) return cli_usage_error("calibrate", "--preset and --vehicle exclude each other");
  hev_ice_fit_options o = HEV_ICE_FIT_OPTIONS_INIT;
  hev_battery_fit_options bo = HEV_BATTERY_FIT_OPTIONS_INIT;
  if (grid) {
    /* N or NxM in decimal digits (no sign, no blanks) */
    char part[2][32] = {"", ""};
    const char *x = battery ? NULL : strchr(grid, 'x');
    size_t n0 = x ? (size_t)(x - grid) : strlen(grid);
    long n = 0, m = 0, top = battery ? 101 : 64;
    int ok = n0 < sizeof part[0] && strlen(grid) < sizeof part[0];
    if (ok) {
      memcpy(part[0], grid, n0);
      snprintf(part[1], sizeof part[1], "%s", x ? x + 1 : part[0]);
      for (int k = 0; k < 2; k++) ok = ok && isdigit((unsigned char)part[k][0]) && cli_whole(part[k], k ? &m : &n);
    }
    if (!ok || n < 2 || n > top || m < 2 || m > top)
      return cli_usage_error("calibrate", battery ? "--grid needs N SoC nodes, 2..101, got '%s'"
                                                  : "--grid needs N or NxM nodes, each 2..64, got '%s'",
                             grid);
    o.n_speed = (int32_t)n, o.n_torque = (int32_t)m, bo.n_soc = (int32_t)n;
  }
  if (smooth) {
    /* the library's bound for both fits (hevsim.h); inf would pass a "> 0" test */
    if (!cli_decimal(smooth, &o.smoothness) || !(o.smoothness > 0.0 && o.smoothness < 1e6))
      return cli_usage_error("calibrate", "--smoothness needs a number > 0 and below 1e6, got '%s'", smooth);
    bo.smoothness = o.smoothness;
  }
  if (soc0) {
    if (!battery || !cli_decimal(soc0, &bo.initial_soc) || !(bo.initial_soc >= 0.0 && bo.initial_soc <= 1.0))
      return cli_usage_error("calibrate", "--initial-soc needs a number within [0, 1] (battery only), got '%s'", soc0);
  }
  table t;
  memset(&t, 0, sizeof t);
  hev_context *ctx = NULL;
  hev_spec *spec = NULL;
  int rc = CLI_OK;
  if (hev_context_create(NULL, &ctx) != HEV_OK) {
    rc = cli_report(HEV_ERR_NOMEM, NULL, NULL);
    goto done;
  }
  if (!vehicle && !preset) preset = battery ? "parallel-full-suv" : "conventional";
  int st = vehicle ? hev_spec_from_file(ctx, vehicle, &spec) : hev_spec_from_preset(ctx, preset, &spec);
  if (st) {
    rc = cli_report(st, hev_last_error(ctx), vehicle);
    goto done;
  }
  /* before the samples are read: the vehicle, not the file, is at fault
   * (the library refuses it too, but would be reported against the file) */
  double kwh = 0.0;
  if (battery && hev_spec_get(spec, "battery.energy_kWh", &kwh) == HEV_OK && !(kwh > 0.0)) {
    cli_error("%s%s: the vehicle has no traction battery (battery.energy_kWh is 0): a battery fit needs a hybrid's "
              "pack (--preset or --vehicle)",
              vehicle ? "" : "preset ", vehicle ? vehicle : preset);
    rc = CLI_INPUT;
    goto done;
  }
  if ((rc = read_table(file, battery ? &k_battery : &k_ice, &t))) goto done;
  hev_fit_report r = {0};
  r.struct_size = sizeof r;
  st = battery ? hev_calibrate_battery(spec, t.n, t.v[0], t.v[1], t.v[2], t.col[3] >= 0 ? t.v[3] : NULL, &bo, &r)
               : hev_calibrate_ice_map(spec, t.n, t.v[0], t.v[1], t.v[2], &o, &r);
  if (st) {
    rc = cli_report(st, hev_spec_error(spec), file);
    goto done;
  }
  battery ? print_battery(spec, &r) : print_ice(spec, &r);
done:
  for (int c = 0; c < MAX_COLS; c++) free(t.v[c]);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
  return rc;
}
