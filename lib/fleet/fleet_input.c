/* Reading a fleet file with libcsv, a chunk of rows at a time: the file is
 * streamed, so memory does not grow with the fleet. A malformed data row
 * becomes a row with an error (the rest of its line is skipped), so that
 * one bad line costs one vehicle, not the fleet.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <csv.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "fleet/fleet.h"

/* Longest field (a path, a JSON array of map values). */
#define FIELD_MAX 65536

struct hev__fleet_reader {
  hev__alloc a;
  hev__err *err;
  FILE *f;
  char shown[200]; /* the path for messages (its tail when long) */
  struct csv_parser p;
  unsigned char *fieldbuf;
  char block[16384];
  size_t block_len, block_pos;
  int first_block, at_eof;
  int status;
  int header_done;
  int skip;      /* count rows, keep nothing */
  long line;     /* 1-based line being read */
  long row_line; /* the line where the row being read began */
  int after_eol; /* the last byte fed ended a line (line is then one past the file's last) */
  int after_cr;  /* ... and it was a CR: a LF next is the same line end (CRLF) */
  int skip_line; /* after a malformed row: drop bytes up to the next line end */
  int32_t row_fields; /* fields of the row being read so far */
  char bad[96];  /* why the row being read is malformed, "" when it is not */
  int64_t rows_seen;
  /* the header row */
  hev__fbuf header;
  size_t *header_off;
  int32_t n_header;
  /* the chunk: fields as NUL-terminated text in one buffer */
  hev__fbuf text;
  size_t *off;
  int32_t n_off, cap_off;
  int32_t row_start;
  hev__fleet_row *rows;
  int32_t n_rows, cap_rows;
};

static void *refuse_realloc(void *p, size_t n) {
  (void)p;
  (void)n;
  return NULL;
}

static void keep_buffer(void *p) { (void)p; }

/* libcsv's pstate between rows (csv_init's state). */
#define LIBCSV_ROW_NOT_BEGUN 0

/* The parser set up afresh: at the start, and to drop a malformed row's
 * state (libcsv keeps parsing from its state after an error). The entry
 * buffer is ours and fixed, so a field cannot grow past FIELD_MAX. */
static void parser_start(hev__fleet_reader *r) {
  csv_init(&r->p, CSV_STRICT | CSV_STRICT_FINI);
  csv_set_realloc_func(&r->p, refuse_realloc);
  csv_set_free_func(&r->p, keep_buffer);
  r->p.entry_buf = r->fieldbuf;
  r->p.entry_size = FIELD_MAX;
}

static int grow(hev__fleet_reader *r, void **arr, int32_t *cap, size_t elem) {
  int32_t n = *cap ? *cap * 2 : 64;
  if (*cap > INT32_MAX / 2) return hev__fail(r->err, HEV_ERR_NOMEM, "%s: too many fields in a chunk", r->shown);
  void *d = hev__calloc(&r->a, (size_t)n, elem);
  if (!d) return hev__fail(r->err, HEV_ERR_NOMEM, "%s: out of memory reading rows", r->shown);
  if (*arr) memcpy(d, *arr, (size_t)*cap * elem);
  hev__free(&r->a, *arr);
  *arr = d;
  *cap = n;
  return HEV_OK;
}

static void on_field(void *s, size_t len, void *data) {
  hev__fleet_reader *r = data;
  r->row_fields++;
  if (r->status || r->skip) return;
  if (memchr(s, '\0', len) && !r->bad[0])
    snprintf(r->bad, sizeof r->bad, "field %d holds a NUL byte", (int)r->row_fields);
  if (r->n_off == r->cap_off && (r->status = grow(r, (void **)&r->off, &r->cap_off, sizeof *r->off))) return;
  r->off[r->n_off++] = r->text.len;
  hev__fbuf_add(&r->text, s, len);
  hev__fbuf_add(&r->text, "", 1); /* the terminating NUL is part of the text */
  if (r->text.failed) r->status = hev__fail(r->err, HEV_ERR_NOMEM, "%s: out of memory reading rows", r->shown);
}

/* End the data row being read, malformed when why is not NULL (its complete
 * fields are kept: the id may be among them). */
static void end_row(hev__fleet_reader *r, const char *why, long last_line) {
  r->rows_seen++;
  r->row_fields = 0;
  if (r->skip) {
    r->bad[0] = '\0';
    return;
  }
  if (r->n_rows == r->cap_rows && (r->status = grow(r, (void **)&r->rows, &r->cap_rows, sizeof *r->rows))) return;
  hev__fleet_row *row = &r->rows[r->n_rows++];
  row->number = r->rows_seen;
  row->first_field = r->row_start;
  row->n_fields = r->n_off - r->row_start;
  row->line = r->row_line;
  row->last_line = last_line;
  row->status = why ? HEV_ERR_PARSE : HEV_OK;
  row->message = r->text.len;
  if (why) {
    hev__fbuf_str(&r->text, why);
    hev__fbuf_add(&r->text, "", 1);
    if (r->text.failed) r->status = hev__fail(r->err, HEV_ERR_NOMEM, "%s: out of memory reading rows", r->shown);
  }
  r->row_start = r->n_off;
  r->bad[0] = '\0'; /* last: why may be r->bad */
}

static void on_row(int c, void *data) {
  (void)c;
  hev__fleet_reader *r = data;
  if (r->status) return;
  if (!r->header_done) {
    if (r->bad[0]) {
      r->status = hev__fail(r->err, HEV_ERR_PARSE, "%s:%ld: the header row: %s", r->shown, r->line, r->bad);
      return;
    }
    r->header_done = 1;
    r->n_header = r->n_off;
    r->header_off = hev__calloc(&r->a, (size_t)(r->n_off > 0 ? r->n_off : 1), sizeof *r->header_off);
    hev__fbuf_add(&r->header, r->text.data ? r->text.data : "", r->text.len);
    if (!r->header_off || r->header.failed) {
      r->status = hev__fail(r->err, HEV_ERR_NOMEM, "%s: out of memory reading the header", r->shown);
      return;
    }
    memcpy(r->header_off, r->off, (size_t)r->n_off * sizeof *r->off);
    r->n_off = r->row_start = 0;
    r->row_fields = 0;
    r->text.len = 0;
    return;
  }
  end_row(r, r->bad[0] ? r->bad : NULL, r->line);
}

/* libcsv stopped at byte c of the line being read: the row is malformed.
 * In the header that stops the run; a data row is kept with the reason and
 * the parser starts afresh (the caller skips the rest of the line). */
static void malformed(hev__fleet_reader *r, unsigned char c) {
  char why[sizeof r->bad];
  int e = csv_error(&r->p), field = (int)r->row_fields + 1;
  if (e == CSV_ENOMEM || e == CSV_ETOOBIG)
    snprintf(why, sizeof why, "field %d is longer than %d bytes", field, FIELD_MAX);
  else if (e == CSV_EPARSE && c == '"' && !r->p.quoted)
    snprintf(why, sizeof why, "a quote in unquoted field %d (quote the field and double its quotes)", field);
  else if (e == CSV_EPARSE)
    snprintf(why, sizeof why,
             c > ' ' && c < 127 ? "'%c' after the closing quote of field %d (double a quote inside quotes)"
                                : "byte 0x%02x after the closing quote of field %d (double a quote inside quotes)",
             c, field);
  else
    snprintf(why, sizeof why, "field %d: %s", field, csv_strerror(e));
  if (!r->header_done) {
    r->status = hev__fail(r->err, HEV_ERR_PARSE, "%s:%ld: the header row: %s", r->shown, r->line, why);
    return;
  }
  end_row(r, why, r->line);
  parser_start(r);
}

/* Feed the block to libcsv one line at a time (a CR or LF ends a piece),
 * so that a piece completes at most one row; stop once want rows are in,
 * or when the header row is complete. A quoted field may span lines: its
 * pieces follow one another in the parser's state. */
static void feed(hev__fleet_reader *r, int32_t want) {
  int had_header = r->header_done;
  while (r->block_pos < r->block_len && !r->status && (!r->header_done || r->skip || r->n_rows < want)) {
    const char *s = r->block + r->block_pos;
    size_t n = r->block_len - r->block_pos, len = 0;
    while (len < n && s[len] != '\n' && s[len] != '\r') len++;
    int ends_line = len < n;
    if (ends_line) len++;
    if (r->skip_line) { /* the rest of a malformed row's line, which went past the last block */
      r->skip_line = !ends_line;
    } else {
      if (r->p.pstate == LIBCSV_ROW_NOT_BEGUN) r->row_line = r->line;
      size_t done = csv_parse(&r->p, s, len, on_field, on_row, r);
      if (done != len && !r->status) {
        malformed(r, (unsigned char)s[done]);
        r->skip_line = !ends_line; /* resynchronise at the next line end */
      }
    }
    /* lines end at LF, CR or CRLF, as libcsv ends rows */
    char last = s[len - 1];
    if (last == '\r' || (last == '\n' && !r->after_cr)) r->line++;
    r->after_eol = last == '\r' || last == '\n';
    r->after_cr = last == '\r';
    r->block_pos += len;
    if (!had_header && r->header_done) break;
  }
}

/* Read on until want rows are in the chunk (every row in skip mode, the
 * header alone before it is read) or the file ends. */
static int fill(hev__fleet_reader *r, int32_t want) {
  while (!r->status && (!r->header_done || r->skip || r->n_rows < want)) {
    if (r->block_pos < r->block_len) {
      int had_header = r->header_done;
      feed(r, want);
      if (!had_header && r->header_done) break;
      continue;
    }
    if (r->at_eof) break;
    r->block_len = fread(r->block, 1, sizeof r->block, r->f);
    r->block_pos = 0;
    if (r->first_block && r->block_len >= 3 && memcmp(r->block, "\xEF\xBB\xBF", 3) == 0) r->block_pos = 3;
    r->first_block = 0;
    if (r->block_len == 0) {
      if (ferror(r->f)) return r->status = hev__fail(r->err, HEV_ERR_IO, "%s: read error: %s", r->shown, strerror(errno));
      r->at_eof = 1;
      if (csv_fini(&r->p, on_field, on_row, r) != 0 && !r->status) {
        /* the field's quote took every line after it as its text */
        if (!r->header_done) {
          r->status = hev__fail(r->err, HEV_ERR_PARSE, "%s:%ld: unterminated quoted field", r->shown, r->line);
        } else {
          char why[sizeof r->bad];
          snprintf(why, sizeof why, "quoted field %d is not closed by the end of the file", (int)r->row_fields + 1);
          end_row(r, why, r->after_eol ? r->line - 1 : r->line);
          parser_start(r);
        }
      }
    }
  }
  return r->status;
}

int hev__fleet_reader_open(const hev__alloc *a, hev__err *err, const char *path, hev__fleet_reader **out) {
  *out = NULL;
  hev__fleet_reader *r = hev__calloc(a, 1, sizeof *r);
  if (!r) return hev__fail(err, HEV_ERR_NOMEM, "out of memory opening the fleet file");
  r->a = *a;
  r->err = err;
  r->line = 1;
  r->first_block = 1;
  hev__fbuf_init(&r->header, &r->a);
  hev__fbuf_init(&r->text, &r->a);
  size_t plen = strlen(path);
  if (plen >= sizeof r->shown)
    snprintf(r->shown, sizeof r->shown, "...%s", path + plen - (sizeof r->shown - 4));
  else
    memcpy(r->shown, path, plen + 1);
  r->fieldbuf = hev__malloc(a, FIELD_MAX);
  if (!r->fieldbuf) {
    hev__free(a, r);
    return hev__fail(err, HEV_ERR_NOMEM, "out of memory opening the fleet file");
  }
  parser_start(r);
  r->f = fopen(path, "rb");
  if (!r->f) {
    int st = hev__fail(err, HEV_ERR_IO, "%s: cannot open: %s", r->shown, strerror(errno));
    hev__fleet_reader_close(r);
    return st;
  }
  int st = fill(r, 0);
  if (!st && !r->header_done)
    st = hev__fail(err, HEV_ERR_PARSE, "%s:1: empty file, expected a header row naming the columns", r->shown);
  if (st) {
    hev__fleet_reader_close(r);
    return st;
  }
  *out = r;
  return HEV_OK;
}

void hev__fleet_reader_close(hev__fleet_reader *r) {
  if (!r) return;
  if (r->f) fclose(r->f);
  csv_free(&r->p);
  hev__free(&r->a, r->fieldbuf);
  hev__fbuf_free(&r->header);
  hev__fbuf_free(&r->text);
  hev__free(&r->a, r->header_off);
  hev__free(&r->a, r->off);
  hev__free(&r->a, r->rows);
  hev__alloc a = r->a;
  hev__free(&a, r);
}

int32_t hev__fleet_reader_columns(const hev__fleet_reader *r) { return r->n_header; }

const char *hev__fleet_reader_column(const hev__fleet_reader *r, int32_t i) {
  return r->header.data + r->header_off[i];
}

int hev__fleet_reader_next(hev__fleet_reader *r, int32_t max, int32_t *n) {
  r->n_rows = r->n_off = r->row_start = 0;
  r->text.len = 0;
  int st = fill(r, max);
  *n = st ? 0 : r->n_rows;
  return st;
}

const hev__fleet_row *hev__fleet_reader_row(const hev__fleet_reader *r, int32_t i) { return &r->rows[i]; }

const char *hev__fleet_reader_field(const hev__fleet_reader *r, const hev__fleet_row *row, int32_t j) {
  return r->text.data + r->off[row->first_field + j];
}

const char *hev__fleet_reader_malformed(const hev__fleet_reader *r, const hev__fleet_row *row) {
  return row->status && r->text.data ? r->text.data + row->message : "";
}

int hev__fleet_reader_skip_all(hev__fleet_reader *r, int64_t *n) {
  int64_t before = r->rows_seen;
  r->skip = 1;
  int st = fill(r, 0);
  r->skip = 0;
  *n = r->rows_seen - before;
  return st;
}
