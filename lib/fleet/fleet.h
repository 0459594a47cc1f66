/* Fleet runs (hev_fleet_run): the fleet file read a chunk of rows at a
 * time, the rows simulated on threads, the results formatted and committed
 * to the output through a journal. Internal to lib/fleet.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_FLEET_FLEET_H
#define HEV_FLEET_FLEET_H

#include <stdint.h>
#include <stdio.h>

#include "core/core.h"

/* ------------------------------------------------------------- text buffer */

/* A growable byte buffer. Appends after a failed allocation are dropped and
 * leave failed set, so a caller checks once at the end. */
typedef struct hev__fbuf {
  const hev__alloc *a;
  char *data;
  size_t len, cap;
  int failed;
} hev__fbuf;

void hev__fbuf_init(hev__fbuf *b, const hev__alloc *a);
void hev__fbuf_free(hev__fbuf *b);
void hev__fbuf_add(hev__fbuf *b, const char *s, size_t n);
void hev__fbuf_str(hev__fbuf *b, const char *s);
void hev__fbuf_printf(hev__fbuf *b, const char *fmt, ...) HEV__PRINTF(2, 3);
/* A CSV field: quoted when it holds a comma, quote, CR or LF. */
void hev__fbuf_csv(hev__fbuf *b, const char *s);
/* A JSON string with its quotes (invalid UTF-8 as U+FFFD). */
void hev__fbuf_json(hev__fbuf *b, const char *s);
/* The shortest "%.Ng" (N = 15..17) that reads back as x; "null" (JSON) or
 * "" (CSV) when x is not finite. */
void hev__fbuf_number(hev__fbuf *b, double x, int json);

/* -------------------------------------------------------- result columns */

/* A figure of hev_summary or hev_procedure_result, by the name that
 * `hevsim run --json` gives it. */
typedef struct hev__fleet_field {
  const char *name;
  size_t offset;
  int is_int; /* int32_t, else double */
} hev__fleet_field;

const hev__fleet_field *hev__fleet_summary_fields(int32_t *n);
const hev__fleet_field *hev__fleet_procedure_fields(int32_t *n);
double hev__fleet_field_value(const void *base, const hev__fleet_field *f);

/* Short name of a status for the output's status column ("key", "range"). */
const char *hev__fleet_status_name(int status);

/* ---------------------------------------------------------- reading rows */

typedef struct hev__fleet_row {
  int64_t number;      /* 1-based data row number */
  int32_t first_field; /* index into the reader's field table */
  int32_t n_fields;    /* of a malformed row: the fields complete before the error */
  int32_t status;      /* HEV_OK, or HEV_ERR_PARSE: malformed (hev__fleet_reader_malformed says why) */
  long line, last_line; /* the physical lines the row spans, 1-based */
  size_t message;      /* of a malformed row: offset of the reason in the chunk's text */
} hev__fleet_row;

typedef struct hev__fleet_reader hev__fleet_reader;

/* Open the file and read its header row. */
int hev__fleet_reader_open(const hev__alloc *a, hev__err *err, const char *path, hev__fleet_reader **out);
void hev__fleet_reader_close(hev__fleet_reader *r);
/* The header's cells. */
int32_t hev__fleet_reader_columns(const hev__fleet_reader *r);
const char *hev__fleet_reader_column(const hev__fleet_reader *r, int32_t i);
/* Read up to max rows into the reader's chunk (the previous chunk's rows
 * are gone); *n says how many, 0 at the end of the file. A data row that
 * is not well-formed CSV (a stray quote, a field over 64 KiB, a quote not
 * closed by the end of the file, a NUL byte) is kept as a row with status
 * HEV_ERR_PARSE, and reading goes on at the line after the one where the
 * error was found: one bad line does not stop a fleet. A bad header, a read
 * error or no memory still fail the call. */
int hev__fleet_reader_next(hev__fleet_reader *r, int32_t max, int32_t *n);
/* Row i of the chunk, and field j of a row (NUL-terminated). */
const hev__fleet_row *hev__fleet_reader_row(const hev__fleet_reader *r, int32_t i);
const char *hev__fleet_reader_field(const hev__fleet_reader *r, const hev__fleet_row *row, int32_t j);
/* Why a row with status HEV_ERR_PARSE is malformed (no file or row prefix). */
const char *hev__fleet_reader_malformed(const hev__fleet_reader *r, const hev__fleet_row *row);
/* Count the data rows of the file from here without keeping them. */
int hev__fleet_reader_skip_all(hev__fleet_reader *r, int64_t *n);

/* --------------------------------------------------------------- journal */

/* What a run has committed, as stored next to the output. */
typedef struct hev__fleet_journal {
  uint64_t fingerprint; /* of the input and the options: a journal of another run is refused */
  int32_t chunk_rows;
  int32_t complete;     /* every chunk of the part is in the work file */
  int64_t next_chunk;   /* first chunk index not committed */
  int64_t rows_done;    /* rows of this part committed */
  int64_t output_bytes; /* length of the work file up to the last commit */
} hev__fleet_journal;

/* The files of a run: the work file the chunks are appended to, its
 * journal, and the final output (the work file of a part is the part file). */
typedef struct hev__fleet_paths {
  char *out, *work, *journal, *journal_tmp;
} hev__fleet_paths;

int hev__fleet_paths_make(const hev__alloc *a, hev__err *err, const char *out, int32_t part_index,
                          int32_t part_count, hev__fleet_paths *p);
void hev__fleet_paths_free(const hev__alloc *a, hev__fleet_paths *p);
/* Read a journal: HEV_OK, HEV_ERR_NOT_FOUND when there is none, HEV_ERR_PARSE. */
int hev__fleet_journal_read(hev__err *err, const char *path, hev__fleet_journal *j);
/* Write it to tmp, flush it to the disk, rename it over path. */
int hev__fleet_journal_write(hev__err *err, const char *path, const char *tmp, const hev__fleet_journal *j);
/* fflush + fsync of a stream. */
int hev__fleet_sync(hev__err *err, FILE *f, const char *path);
/* fsync of the directory holding path (so that a rename is durable). */
void hev__fleet_sync_dir(const char *path);

/* The part file's head line and chunk marker (docs/fleet.md). */
#define HEV__FLEET_PART_MAGIC "#hevsim-fleet-part"
#define HEV__FLEET_CHUNK_MAGIC "#chunk"

/* 64-bit FNV-1a hash, continued from h (start with HEV__FNV_START). */
#define HEV__FNV_START 1469598103934665603ull
uint64_t hev__fnv(uint64_t h, const void *data, size_t n);

#endif /* HEV_FLEET_FLEET_H */
