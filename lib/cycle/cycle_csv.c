/* Driving cycles from CSV files (format: docs/cycles.md), parsed with
 * libcsv. Every rejection names the file, the line, the field (number and
 * column name), the value and the rule.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <csv.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/decimal.h"
#include "cycle/cycle.h"

/* The quantities a column can carry; EXTRA is slope or altitude. */
enum { Q_TIME = 0, Q_SPEED = 1, Q_EXTRA = 2, Q_COUNT = 3 };
enum { EXTRA_NONE = 0, EXTRA_SLOPE = 1, EXTRA_ALTITUDE = 2 };

/* libcsv's field buffer. Numbers are short; a longer field is an error. */
#define FIELD_MAX 1024
/* A value quoted in a message. */
#define TEXT_MAX 48

typedef struct known_col {
  const char *name;
  int q;
  int kind; /* Q_SPEED: 1 = km/h; Q_EXTRA: EXTRA_* */
} known_col;

static const known_col known_cols[] = {
    {"time_s", Q_TIME, 0},
    {"speed_kmh", Q_SPEED, 1},
    {"speed_mps", Q_SPEED, 0},
    {"slope_percent", Q_EXTRA, EXTRA_SLOPE},
    {"altitude_m", Q_EXTRA, EXTRA_ALTITUDE},
};
#define N_KNOWN ((int)(sizeof known_cols / sizeof known_cols[0]))

typedef struct row {
  double x[Q_COUNT];
  int32_t line;
} row;

typedef struct parse_state {
  const hev__alloc *a;
  hev__err *err;
  const char *file; /* as shown in messages */
  int status;       /* first failure; parsing stops there */
  int32_t line;     /* physical line being fed, 1-based; lines end at LF, CR or CRLF */
  int after_cr;     /* the last line ended at a CR: an LF right after it ends no other */
  int32_t row_line; /* line on which the current row started */
  int in_row;       /* bytes of a row fed since the last row's end (a quoted field may span lines) */
  int32_t open_line; /* where that row began */
  int header_done;
  int32_t header_line;
  int32_t nfields; /* fields seen so far in the current row */
  int32_t ncols;   /* fields of the header row */
  int field_q[Q_COUNT];          /* quantity of header field i */
  const char *field_name[Q_COUNT]; /* column name of header field i */
  int32_t q_field[Q_COUNT];      /* header field of quantity q, -1 if absent */
  int speed_kmh;
  int extra;
  row cur;
  char cur_time[TEXT_MAX];
  int have_prev;
  double prev_time;
  char prev_time_text[TEXT_MAX];
  row *rows;
  int32_t nrows;
  int32_t caprows;
} parse_state;

/* Field text as a C string for messages, in TEXT_MAX bytes, a cut marked
 * "..."; a byte outside printable ASCII (a NUL, a stray 0xff) as \xNN, so
 * that the message shows what the field holds and stays text. */
static void quote_text(char *dst, const char *s, size_t len) {
  size_t k = 0;
  for (size_t i = 0; i < len; i++) {
    unsigned char ch = (unsigned char)s[i];
    int plain = ch >= 0x20 && ch < 0x7f;
    if (k + (plain ? 1 : 4) > TEXT_MAX - 4) { /* cut: marked */
      memcpy(dst + k, "...", 4);
      return;
    }
    if (plain)
      dst[k++] = (char)ch;
    else
      k += (size_t)snprintf(dst + k, TEXT_MAX - k, "\\x%02x", ch);
  }
  dst[k] = '\0';
}

static int fail_field(parse_state *st, int32_t field, int status, const char *fmt, ...)
    HEV__PRINTF(4, 5);

/* "file:line:field (name): " + the rule. */
static int fail_field(parse_state *st, int32_t field, int status, const char *fmt, ...) {
  char rule[HEV__ERR_LEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(rule, sizeof rule, fmt, ap);
  va_end(ap);
  st->status = hev__fail(st->err, status, "%s:%ld:%ld (%s): %s", st->file, (long)st->row_line,
                         (long)field + 1, st->field_name[field], rule);
  return st->status;
}

static void header_field(parse_state *st, const char *s, size_t len) {
  int32_t i = st->nfields++;
  char text[TEXT_MAX];
  quote_text(text, s, len);
  const known_col *k = NULL;
  for (int j = 0; j < N_KNOWN; j++)
    if (strlen(known_cols[j].name) == len && memcmp(known_cols[j].name, s, len) == 0)
      k = &known_cols[j];
  if (!k) {
    st->status = hev__fail(st->err, HEV_ERR_PARSE,
                           "%s:%ld:%ld (%s): unknown column; the columns are time_s, speed_kmh "
                           "or speed_mps, and optionally slope_percent or altitude_m",
                           st->file, (long)st->row_line, (long)i + 1, text);
    return;
  }
  int32_t other = st->q_field[k->q];
  if (other >= 0) {
    if (strcmp(st->field_name[other], k->name) == 0)
      st->status = hev__fail(st->err, HEV_ERR_PARSE,
                             "%s:%ld:%ld (%s): duplicate column, also field %ld", st->file,
                             (long)st->row_line, (long)i + 1, k->name, (long)other + 1);
    else
      st->status = hev__fail(st->err, HEV_ERR_PARSE,
                             "%s:%ld:%ld (%s): conflicts with %s (field %ld); give only one "
                             "%s column",
                             st->file, (long)st->row_line, (long)i + 1, k->name,
                             st->field_name[other], (long)other + 1,
                             k->q == Q_SPEED ? "speed" : "slope or altitude");
    return;
  }
  /* Three distinct quantities: a fourth field is unknown or a repeat. */
  st->field_q[i] = k->q;
  st->field_name[i] = k->name;
  st->q_field[k->q] = i;
  if (k->q == Q_SPEED) st->speed_kmh = k->kind;
  if (k->q == Q_EXTRA) st->extra = k->kind;
}

static void header_end(parse_state *st) {
  st->ncols = st->nfields;
  st->header_done = 1;
  st->header_line = st->row_line;
  if (st->q_field[Q_TIME] < 0)
    st->status = hev__fail(st->err, HEV_ERR_PARSE, "%s:%ld: missing column time_s", st->file,
                           (long)st->row_line);
  else if (st->q_field[Q_SPEED] < 0)
    st->status = hev__fail(st->err, HEV_ERR_PARSE,
                           "%s:%ld: missing speed column: give speed_kmh or speed_mps", st->file,
                           (long)st->row_line);
}

static void data_field(parse_state *st, const char *s, size_t len) {
  int32_t i = st->nfields++;
  if (i >= st->ncols) return; /* counted; reported at the end of the row */
  char text[TEXT_MAX];
  quote_text(text, s, len);
  if (len == 0) {
    fail_field(st, i, HEV_ERR_PARSE, "empty field, expected a number");
    return;
  }
  if (len > FIELD_MAX) { /* libcsv's buffer bounds it; guard anyway */
    fail_field(st, i, HEV_ERR_PARSE, "field longer than %d bytes", FIELD_MAX);
    return;
  }
  char num[FIELD_MAX + 1];
  memcpy(num, s, len);
  num[len] = '\0';
  double x = 0.0;
  /* a NUL byte inside the field would end the text early */
  hev__decimal_status ds = memchr(s, '\0', len) ? HEV__DECIMAL_NOT_NUMBER : hev__decimal(num, &x);
  if (ds == HEV__DECIMAL_NOT_FINITE) { /* "nan", "inf", or 1e999, which overflows */
    fail_field(st, i, HEV_ERR_PARSE, "value must be a finite number, got %s", text);
    return;
  }
  if (ds == HEV__DECIMAL_UNDERFLOW) {
    fail_field(st, i, HEV_ERR_PARSE, "%s is below the smallest nonzero number read (" HEV__DECIMAL_MIN_TEXT
               "); write 0 for zero", text);
    return;
  }
  if (ds == HEV__DECIMAL_TOO_LONG) {
    fail_field(st, i, HEV_ERR_PARSE, "a number of at most %d characters, got %zu", HEV__DECIMAL_MAX_LEN, len);
    return;
  }
  if (ds != HEV__DECIMAL_OK) {
    fail_field(st, i, HEV_ERR_PARSE, "not a %snumber: '%s'", ds == HEV__DECIMAL_SYNTAX ? "decimal " : "", text);
    return;
  }
  int q = st->field_q[i];
  if (q == Q_TIME) {
    if (st->have_prev && !(x > st->prev_time)) {
      fail_field(st, i, HEV_ERR_CYCLE, "time must increase strictly, got %s after %s", text,
                 st->prev_time_text);
      return;
    }
    memcpy(st->cur_time, text, sizeof text);
  } else if (q == Q_SPEED && x < 0.0) {
    fail_field(st, i, HEV_ERR_CYCLE, "speed must be >= 0, got %s", text);
    return;
  }
  st->cur.x[q] = x;
}

static int append_row(parse_state *st) {
  if (st->nrows == st->caprows) {
    if (st->caprows > INT32_MAX / 2) {
      st->status = hev__fail(st->err, HEV_ERR_NOMEM, "%s: too many rows", st->file);
      return st->status;
    }
    int32_t cap = st->caprows ? 2 * st->caprows : 1024;
    row *r = hev__calloc(st->a, (size_t)cap, sizeof *r);
    if (!r) {
      st->status = hev__fail(st->err, HEV_ERR_NOMEM, "%s:%ld: out of memory for %ld rows",
                             st->file, (long)st->row_line, (long)cap);
      return st->status;
    }
    if (st->nrows) memcpy(r, st->rows, (size_t)st->nrows * sizeof *r);
    hev__free(st->a, st->rows);
    st->rows = r;
    st->caprows = cap;
  }
  st->cur.line = st->row_line;
  st->rows[st->nrows++] = st->cur;
  return HEV_OK;
}

static void data_end(parse_state *st) {
  if (st->nfields != st->ncols) {
    char names[64];
    snprintf(names, sizeof names, "%s%s%s%s%s", st->field_name[0],
             st->ncols > 1 ? ", " : "", st->ncols > 1 ? st->field_name[1] : "",
             st->ncols > 2 ? ", " : "", st->ncols > 2 ? st->field_name[2] : "");
    if (st->nfields > st->ncols)
      st->status = hev__fail(st->err, HEV_ERR_PARSE,
                             "%s:%ld:%ld: expected %ld fields (%s), got %ld", st->file,
                             (long)st->row_line, (long)st->ncols + 1, (long)st->ncols, names,
                             (long)st->nfields);
    else
      st->status = hev__fail(st->err, HEV_ERR_PARSE,
                             "%s:%ld:%ld (%s): missing field; expected %ld fields (%s), got %ld",
                             st->file, (long)st->row_line, (long)st->nfields + 1,
                             st->field_name[st->nfields], (long)st->ncols, names,
                             (long)st->nfields);
    return;
  }
  if (append_row(st) != HEV_OK) return;
  st->have_prev = 1;
  st->prev_time = st->cur.x[Q_TIME];
  memcpy(st->prev_time_text, st->cur_time, sizeof st->prev_time_text);
}

/* libcsv callbacks: one per field, one per end of row. */
static void on_field(void *s, size_t len, void *data) {
  parse_state *st = data;
  if (st->status != HEV_OK) return;
  if (st->nfields == 0) st->row_line = st->line;
  if (st->header_done)
    data_field(st, s, len);
  else
    header_field(st, s, len);
}

static void on_row(int c, void *data) {
  (void)c;
  parse_state *st = data;
  if (st->status != HEV_OK) return;
  if (st->header_done)
    data_end(st);
  else
    header_end(st);
  st->nfields = 0;
  st->in_row = 0;
}

/* libcsv grows its field buffer with realloc and has no opaque pointer for
 * an allocator. The parser gets a fixed buffer from the handle's allocator
 * instead, and these refuse to grow or free it: a longer field fails with
 * CSV_ENOMEM, reported as a parse error. */
static void *refuse_realloc(void *p, size_t n) {
  (void)p;
  (void)n;
  return NULL;
}

static void keep_buffer(void *p) { (void)p; }

/* Feed one block to libcsv, line by line, so that callbacks know their line
 * (libcsv ends rows at LF, CR or CRLF; so do the line numbers). */
static void feed(parse_state *st, struct csv_parser *p, const char *buf, size_t n) {
  while (n > 0 && st->status == HEV_OK) {
    size_t len = 0;
    while (len < n && buf[len] != '\n' && buf[len] != '\r') len++;
    int eol = len < n;
    int blank = 1; /* libcsv skips a line of blanks without a row */
    for (size_t j = 0; blank && j < len; j++) blank = buf[j] == ' ' || buf[j] == '\t';
    if (!st->in_row && !blank) { /* a row's first bytes: where an unterminated quote is reported */
      st->in_row = 1;
      st->open_line = st->line;
    }
    if (eol) len++;
    if (csv_parse(p, buf, len, on_field, on_row, st) != len && st->status == HEV_OK) {
      int e = csv_error(p);
      if (e == CSV_ENOMEM || e == CSV_ETOOBIG)
        st->status = hev__fail(st->err, HEV_ERR_PARSE, "%s:%ld: field longer than %d bytes",
                               st->file, (long)st->line, FIELD_MAX);
      else if (e == CSV_EPARSE) /* libcsv's strict mode: a stray quote */
        st->status = hev__fail(st->err, HEV_ERR_PARSE,
                               "%s:%ld:%ld: malformed CSV: a quote inside an unquoted field, or text after a "
                               "closing quote (quote the whole field and double the quotes in it)",
                               st->file, (long)st->line, (long)st->nfields + 1);
      else
        st->status = hev__fail(st->err, HEV_ERR_PARSE, "%s:%ld: malformed CSV: %s", st->file,
                               (long)st->line, csv_strerror(e));
    }
    if (eol) {
      char end = buf[len - 1];
      if (end == '\r' || !st->after_cr || len > 1) st->line++;
      st->after_cr = end == '\r';
    } else {
      st->after_cr = 0;
    }
    buf += len;
    n -= len;
  }
}

static int build(parse_state *st, const char *name, struct hev_cycle **out) {
  if (!st->header_done)
    return hev__fail(st->err, HEV_ERR_PARSE,
                     "%s:1: empty file, expected a header row naming the columns", st->file);
  if (st->nrows < 2)
    return hev__fail(st->err, HEV_ERR_CYCLE, "%s:%ld: at least 2 samples needed, got %ld",
                     st->file, (long)st->header_line, (long)st->nrows);
  struct hev_cycle *c;
  int status = hev__cycle_alloc(st->a, st->err, st->nrows, name, &c);
  if (status != HEV_OK) return status;
  double to_mps = st->speed_kmh ? 1.0 / 3.6 : 1.0;
  for (int32_t i = 0; i < st->nrows; i++) {
    c->time_s[i] = st->rows[i].x[Q_TIME];
    c->speed_mps[i] = st->rows[i].x[Q_SPEED] * to_mps;
  }
  if (st->extra == EXTRA_SLOPE) {
    for (int32_t i = 0; i < st->nrows; i++) {
      /* each sample as given, before the steps' means, which 1e308 and
       * -1e308 would pass and two 1e308 overflow */
      double x = st->rows[i].x[Q_EXTRA];
      if (!(fabs(x) <= HEV__STEP_MAX_SLOPE_PERCENT)) {
        char got[40];
        hev__cycle_fmt_num(got, sizeof got, x);
        hev__cycle_free(c);
        return hev__fail(st->err, HEV_ERR_CYCLE, "%s:%ld:%ld (slope_percent): the road slope must stay within +-%g %%, got %s",
                         st->file, (long)st->rows[i].line, (long)st->q_field[Q_EXTRA] + 1, HEV__STEP_MAX_SLOPE_PERCENT,
                         got);
      }
      c->slope_percent[i] = x;
    }
    hev__cycle_slopes_from_samples(c);
  } else if (st->extra == EXTRA_ALTITUDE) {
    /* The row array has stride Q_COUNT; the altitude needs its own. Reuse
     * the per-sample slope array, which the call overwrites only behind
     * the step it is reading. */
    double *alt = c->slope_percent;
    for (int32_t i = 0; i < st->nrows; i++) alt[i] = st->rows[i].x[Q_EXTRA];
    double dh = 0.0, ds = 0.0;
    int32_t k = hev__cycle_slopes_from_altitude(c, alt, &dh, &ds);
    if (k >= 0) {
      char a[80], b[32];
      if (isfinite(dh))
        snprintf(a, sizeof a, "by %.6g m", dh);
      else /* beyond a double: the two altitudes say it */
        snprintf(a, sizeof a, "from %.6g m to %.6g m", alt[k], alt[k + 1]);
      snprintf(b, sizeof b, "%.6g", ds);
      hev__cycle_free(c);
      return hev__fail(st->err, HEV_ERR_CYCLE,
                       "%s:%ld:%ld (altitude_m): altitude changes %s over %s m travelled "
                       "since line %ld; the rise must be smaller than the distance",
                       st->file, (long)st->rows[k + 1].line, (long)st->q_field[Q_EXTRA] + 1, a,
                       b, (long)st->rows[k].line);
    }
  }
  hev__cycle_violation bad;
  if (hev__cycle_find_violation(c, &bad)) {
    char got[40];
    hev__cycle_fmt_num(got, sizeof got, bad.value);
    /* name the column the user wrote: speed_kmh / speed_mps, slope or altitude */
    int q = bad.limit == HEV__LIMIT_DT ? Q_TIME : bad.limit == HEV__LIMIT_SLOPE ? Q_EXTRA : Q_SPEED;
    long line = (long)st->rows[bad.sample].line, col = (long)st->q_field[q] + 1;
    const char *colname = q == Q_TIME ? "time_s" : q == Q_SPEED ? (st->speed_kmh ? "speed_kmh" : "speed_mps")
                                                  : st->extra == EXTRA_ALTITUDE ? "altitude_m" : "slope_percent";
    if (bad.limit == HEV__LIMIT_SPEED && st->speed_kmh) snprintf(got, sizeof got, "%.10g", bad.value * 3.6);
    hev__cycle_free(c);
    return hev__fail(st->err, HEV_ERR_CYCLE, "%s:%ld:%ld (%s): %s, got %s%s", st->file, line, col, colname, bad.rule,
                     got, bad.limit == HEV__LIMIT_ACCEL ? " m/s^2" : "");
  }
  *out = c;
  return HEV_OK;
}

int hev__cycle_csv_load(const hev__alloc *a, hev__err *err, const char *path,
                        struct hev_cycle **out) {
  *out = NULL;
  /* Long paths keep their tail, where the file name is. */
  size_t plen = strlen(path);
  char shown[200];
  if (plen >= sizeof shown)
    snprintf(shown, sizeof shown, "...%s", path + plen - (sizeof shown - 4));
  else
    memcpy(shown, path, plen + 1);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
#ifdef _WIN32
  const char *bs = strrchr(base, '\\');
  if (bs) base = bs + 1;
#endif

  FILE *f = fopen(path, "rb");
  if (!f) return hev__fail(err, HEV_ERR_IO, "%s: cannot open: %s", shown, strerror(errno));

  parse_state st;
  memset(&st, 0, sizeof st);
  st.a = a;
  st.err = err;
  st.file = shown;
  st.status = HEV_OK;
  st.line = 1;
  st.row_line = 1;
  for (int q = 0; q < Q_COUNT; q++) st.q_field[q] = -1;

  unsigned char *fieldbuf = hev__malloc(a, FIELD_MAX);
  if (!fieldbuf) {
    fclose(f);
    return hev__fail(err, HEV_ERR_NOMEM, "%s: out of memory", shown);
  }
  struct csv_parser p;
  csv_init(&p, CSV_STRICT | CSV_STRICT_FINI);
  csv_set_realloc_func(&p, refuse_realloc);
  csv_set_free_func(&p, keep_buffer);
  p.entry_buf = fieldbuf;
  p.entry_size = FIELD_MAX;

  char buf[8192];
  int first = 1;
  size_t n;
  while (st.status == HEV_OK && (n = fread(buf, 1, sizeof buf, f)) > 0) {
    const char *s = buf;
    /* A UTF-8 byte-order mark is not part of the first column's name. */
    if (first && n >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0) {
      s += 3;
      n -= 3;
    }
    first = 0;
    feed(&st, &p, s, n);
  }
  if (st.status == HEV_OK && ferror(f))
    st.status = hev__fail(err, HEV_ERR_IO, "%s: read error: %s", shown, strerror(errno));
  if (st.status == HEV_OK && csv_fini(&p, on_field, on_row, &st) != 0 && st.status == HEV_OK)
    st.status = hev__fail(err, HEV_ERR_PARSE, "%s:%ld: unterminated quoted field", shown,
                          (long)(st.in_row ? st.open_line : st.row_line));
  fclose(f);
  csv_free(&p);
  hev__free(a, fieldbuf);

  int status = st.status;
  if (status == HEV_OK) status = build(&st, base, out);
  hev__free(a, st.rows);
  return status;
}
