/* hev_fleet_run: rows in chunks from the fleet file, the chunk's rows on
 * OpenMP threads (one vehicle per thread, rebuilt for each row), the
 * chunk's output in input order, committed through the journal.
 * SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "control/memo.h"
#include "fleet/fleet.h"
#include "sim/vehicle.h"
#include "spec/spec.h"

#define HAS_FIELD(o, f) ((o)->struct_size >= offsetof(hev_fleet_options, f) + sizeof((o)->f))
#define FLEET_OPTIONS_V0_SIZE (offsetof(hev_fleet_options, progress_user) + sizeof(void *))
#define FLEET_REPORT_V0_SIZE (offsetof(hev_fleet_report, first_failed_row) + sizeof(int64_t))
#define DEFAULT_CHUNK_ROWS 256
#define MAX_JOBS 1024
#define MAX_PARTS 4096
/* Base vehicles kept loaded; beyond this the cache starts afresh at a chunk. */
#define BASE_CACHE_MAX 256

/* One run of every vehicle: a procedure or a cycle. */
typedef struct fleet_task {
  int32_t procedure; /* enum hev_procedure, or -1 for a cycle */
  const char *name;  /* the procedure's name or the cycle as given */
  hev_cycle *cycle;
} fleet_task;

/* One output column of figures: the field of each kind of run (NULL: empty). */
typedef struct fleet_column {
  const char *name;
  const hev__fleet_field *of_procedure, *of_cycle;
} fleet_column;

typedef struct base_entry {
  char *name;
  struct hev_spec *spec; /* NULL when loading failed */
  int status;
  char *message;
} base_entry;

/* A thread's tools: a scratch spec and one vehicle rebuilt for each row. */
typedef struct worker {
  hev__alloc a;
  hev__err err;
  struct hev_spec *spec;
  struct hev_vehicle *v;
  hev__vehicle_parts *parts; /* the last rows' ICEs and machines, taken again by a row with the same ones */
  int built;
} worker;

/* The output of one row of the chunk. */
typedef struct row_out {
  hev__fbuf text;
  int32_t failed;   /* results with an error status */
  int32_t base;     /* index into the base cache, -1 for none */
} row_out;

typedef struct engine {
  hev__alloc a;
  hev__err *err;
  const hev_fleet_options *o;
  int32_t format, cs, jobs, chunk_rows, part_index, part_count;
  const char *fleet_path;
  char *base_dir; /* with a trailing '/', or NULL */
  fleet_task *tasks;
  int32_t n_tasks;
  fleet_column *columns;
  int32_t n_columns;
  hev__fleet_reader *reader;
  int32_t n_in, id_col, base_col;
  int32_t *key_of; /* per input column: key index, -1 unknown key, -2 id or base */
  base_entry *bases;
  int32_t n_bases;
  worker *workers;
  row_out *outs;
  hev__fleet_paths paths;
  FILE *work;
  hev__fleet_journal j;
  hev_fleet_report rep;
  uint64_t run_fp; /* of the input, the runs and the chunking: equal in every part */
} engine;

int32_t hev_fleet_max_jobs(void) {
#ifdef _OPENMP
  int n = omp_get_num_procs();
  return n < 1 ? 1 : n > MAX_JOBS ? MAX_JOBS : (int32_t)n;
#else
  return 1;
#endif
}

/* ----------------------------------------------------------------- setup */

static int check_options(hev__err *err, const hev_fleet_options *o) {
  if (hev__check_struct_size(o->struct_size, FLEET_OPTIONS_V0_SIZE))
    return hev__fail(err, HEV_ERR_ARG, "hev_fleet_options: struct_size %u is smaller than %zu", o->struct_size,
                     (size_t)FLEET_OPTIONS_V0_SIZE);
  if (o->format != HEV_FLEET_CSV && o->format != HEV_FLEET_JSONL)
    return hev__fail(err, HEV_ERR_RANGE, "format: must be an enum hev_fleet_format (0 csv, 1 jsonl), got %d",
                     (int)o->format);
  if (o->n_procedures < 0 || o->n_cycles < 0)
    return hev__fail(err, HEV_ERR_ARG, "n_procedures and n_cycles: must be >= 0, got %d and %d", (int)o->n_procedures,
                     (int)o->n_cycles);
  if (o->n_procedures + (int64_t)o->n_cycles < 1)
    return hev__fail(err, HEV_ERR_ARG, "a fleet run needs at least one procedure or cycle, got none");
  if (o->n_procedures + (int64_t)o->n_cycles > 1000)
    return hev__fail(err, HEV_ERR_RANGE, "procedures and cycles: at most 1000 runs per vehicle, got %lld",
                     (long long)o->n_procedures + o->n_cycles);
  if ((o->n_procedures > 0 && !o->procedures) || (o->n_cycles > 0 && !o->cycles))
    return hev__fail(err, HEV_ERR_ARG, "%s: %d names given with a NULL array", o->n_cycles && !o->cycles ? "cycles" : "procedures",
                     (int)(o->n_cycles && !o->cycles ? o->n_cycles : o->n_procedures));
  for (int32_t i = 0; i < o->n_procedures; i++)
    if (!o->procedures[i]) return hev__fail(err, HEV_ERR_ARG, "procedures[%d]: NULL", (int)i);
  for (int32_t i = 0; i < o->n_cycles; i++)
    if (!o->cycles[i] || !o->cycles[i][0]) return hev__fail(err, HEV_ERR_ARG, "cycles[%d]: empty or NULL", (int)i);
  if (o->charge_sustaining != 0 && o->charge_sustaining != 1)
    return hev__fail(err, HEV_ERR_RANGE, "charge_sustaining: must be 0 or 1, got %d", (int)o->charge_sustaining);
  if (o->jobs < 0 || o->jobs > MAX_JOBS)
    return hev__fail(err, HEV_ERR_RANGE, "jobs: must be within [1, %d], or 0 for one per core, got %d", MAX_JOBS,
                     (int)o->jobs);
  if (o->chunk_rows < 0 || o->chunk_rows > 1000000)
    return hev__fail(err, HEV_ERR_RANGE, "chunk_rows: must be within [1, 1000000], or 0 for %d, got %d",
                     DEFAULT_CHUNK_ROWS, (int)o->chunk_rows);
  if (o->resume != 0 && o->resume != 1)
    return hev__fail(err, HEV_ERR_RANGE, "resume: must be 0 or 1, got %d", (int)o->resume);
  if (o->part_count < 0 || o->part_count > MAX_PARTS)
    return hev__fail(err, HEV_ERR_RANGE, "part_count: must be within [1, %d], or 0 for no parts, got %d", MAX_PARTS,
                     (int)o->part_count);
  if (o->part_count > 1 ? (o->part_index < 0 || o->part_index >= o->part_count) : o->part_index != 0)
    return hev__fail(err, HEV_ERR_RANGE, "part_index: must be within [0, %d], got %d",
                     (int)(o->part_count > 1 ? o->part_count - 1 : 0), (int)o->part_index);
  return HEV_OK;
}

static int is_preset(const char *name) {
  for (int32_t i = 0; i < hev_preset_count(); i++)
    if (strcmp(hev_preset_name(i), name) == 0) return 1;
  return 0;
}

static int is_builtin_cycle(const char *name) {
  for (int32_t i = 0; i < hev_cycle_builtin_count(); i++)
    if (strcmp(hev_cycle_builtin_name(i), name) == 0) return 1;
  return 0;
}

static int load_tasks(engine *e) {
  const hev_fleet_options *o = e->o;
  e->n_tasks = o->n_procedures + o->n_cycles;
  e->tasks = hev__calloc(&e->a, (size_t)e->n_tasks, sizeof *e->tasks);
  if (!e->tasks) return hev__fail(e->err, HEV_ERR_NOMEM, "out of memory for the runs");
  for (int32_t i = 0; i < o->n_procedures; i++) {
    fleet_task *t = &e->tasks[i];
    t->name = o->procedures[i];
    if (hev_procedure_from_name(t->name, &t->procedure) != HEV_OK)
      return hev__fail(e->err, HEV_ERR_NOT_FOUND, "procedure '%s': not one of wltp, phev-wltp, ftp75, hwfet, us06",
                       t->name);
  }
  hev_context c = {e->a, {{0}}};
  for (int32_t i = 0; i < o->n_cycles; i++) {
    fleet_task *t = &e->tasks[o->n_procedures + i];
    t->procedure = -1;
    t->name = o->cycles[i];
    int st = is_builtin_cycle(t->name) ? hev_cycle_builtin(&c, t->name, &t->cycle)
                                       : hev_cycle_from_csv(&c, t->name, &t->cycle);
    if (st) return hev__fail(e->err, st, "cycle '%s': %s", t->name, c.err.text);
  }
  return HEV_OK;
}

/* The figure columns: the procedures' fields, then the cycles' that are not
 * among them (a column of both kinds holds each kind's figure). */
static int make_columns(engine *e) {
  int32_t np = 0, ns = 0;
  const hev__fleet_field *pf = hev__fleet_procedure_fields(&np), *sf = hev__fleet_summary_fields(&ns);
  e->columns = hev__calloc(&e->a, (size_t)(np + ns), sizeof *e->columns);
  if (!e->columns) return hev__fail(e->err, HEV_ERR_NOMEM, "out of memory for the columns");
  int any_p = e->o->n_procedures > 0, any_s = e->o->n_cycles > 0;
  for (int32_t i = 0; any_p && i < np; i++) {
    fleet_column *c = &e->columns[e->n_columns++];
    c->name = pf[i].name;
    c->of_procedure = &pf[i];
    for (int32_t k = 0; any_s && k < ns; k++)
      if (strcmp(sf[k].name, pf[i].name) == 0) c->of_cycle = &sf[k];
  }
  for (int32_t k = 0; any_s && k < ns; k++) {
    int shared = 0;
    for (int32_t i = 0; any_p && i < np && !shared; i++) shared = strcmp(sf[k].name, pf[i].name) == 0;
    if (shared) continue;
    fleet_column *c = &e->columns[e->n_columns++];
    c->name = sf[k].name;
    c->of_cycle = &sf[k];
  }
  return HEV_OK;
}

static int read_header(engine *e) {
  int32_t n = e->n_in = hev__fleet_reader_columns(e->reader);
  e->id_col = e->base_col = -1;
  e->key_of = hev__calloc(&e->a, (size_t)(n > 0 ? n : 1), sizeof *e->key_of);
  if (!e->key_of) return hev__fail(e->err, HEV_ERR_NOMEM, "out of memory for the columns");
  for (int32_t i = 0; i < n; i++) {
    const char *name = hev__fleet_reader_column(e->reader, i);
    if (!name[0]) return hev__fail(e->err, HEV_ERR_PARSE, "%s:1: column %d has no name", e->fleet_path, (int)i + 1);
    for (int32_t k = 0; k < i; k++)
      if (strcmp(name, hev__fleet_reader_column(e->reader, k)) == 0)
        return hev__fail(e->err, HEV_ERR_PARSE, "%s:1: column '%s' is given twice (columns %d and %d)", e->fleet_path,
                         name, (int)k + 1, (int)i + 1);
    if (strcmp(name, "id") == 0) e->id_col = i, e->key_of[i] = -2;
    else if (strcmp(name, "base") == 0) e->base_col = i, e->key_of[i] = -2;
    else e->key_of[i] = hev__key_find(name); /* -1: unknown, reported in the rows that give it a value */
  }
  if (e->id_col < 0 || e->base_col < 0)
    return hev__fail(e->err, HEV_ERR_PARSE, "%s:1: the header needs the columns 'id' and 'base'; '%s' is missing",
                     e->fleet_path, e->id_col < 0 ? "id" : "base");
  return HEV_OK;
}

/* ------------------------------------------------- output over the input */

/* Whether two paths name one directory entry: the same name in the same
 * directory (by device and inode, so any spelling of the directory). */
static int same_entry(const hev__alloc *a, const char *p, const char *q) {
  const char *names[2] = {p, q};
  struct stat dirs[2];
  const char *base[2];
  for (int k = 0; k < 2; k++) {
    const char *slash = strrchr(names[k], '/');
    base[k] = slash ? slash + 1 : names[k];
    size_t n = slash ? (size_t)(slash - names[k]) : 0;
    char *dir = hev__malloc(a, n + 2);
    if (!dir) return 0;
    if (!slash) memcpy(dir, ".", 2);
    else if (n == 0) memcpy(dir, "/", 2);
    else {
      memcpy(dir, names[k], n);
      dir[n] = '\0';
    }
    int ok = stat(dir, &dirs[k]) == 0;
    hev__free(a, dir);
    if (!ok) return 0;
  }
  return base[0][0] && strcmp(base[0], base[1]) == 0 && dirs[0].st_dev == dirs[1].st_dev &&
         dirs[0].st_ino == dirs[1].st_ino;
}

/* Whether writing or renaming onto path would destroy the fleet file fs
 * (at fleet): the same file under another name (./x, a link), compared by
 * device and inode since a string compare misses those; when path does not
 * exist yet, the same name, or the same entry of the same directory. */
static int is_fleet_file(const hev__alloc *a, const char *path, const char *fleet, const struct stat *fs) {
  struct stat sb;
  if (stat(path, &sb) == 0) return sb.st_dev == fs->st_dev && sb.st_ino == fs->st_ino;
  return strcmp(path, fleet) == 0 || same_entry(a, path, fleet);
}

/* Refuse an output, or a file the run makes next to it, that is the fleet file. */
static int check_outputs(engine *e, const char *out_path) {
  struct stat fs;
  if (stat(e->fleet_path, &fs) != 0)
    return hev__fail(e->err, HEV_ERR_IO, "%s: cannot stat: %s", e->fleet_path, strerror(errno));
  const struct {
    const char *what, *path;
  } files[] = {{"the output", e->paths.out},
               {e->part_count > 1 ? "its part file" : "its work file", e->paths.work},
               {"its journal", e->paths.journal},
               {"its journal's temporary file", e->paths.journal_tmp}};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; k++)
    if (is_fleet_file(&e->a, files[k].path, e->fleet_path, &fs)) {
      if (k == 0)
        return hev__fail(e->err, HEV_ERR_INCONSISTENT,
                         "hev_fleet_run: the output %s is the fleet file %s: writing it would destroy the input; "
                         "choose another output",
                         out_path, e->fleet_path);
      return hev__fail(e->err, HEV_ERR_INCONSISTENT,
                       "hev_fleet_run: for the output %s, %s %s is the fleet file %s: writing it would destroy the "
                       "input; choose another output",
                       out_path, files[k].what, files[k].path, e->fleet_path);
    }
  return HEV_OK;
}

/* ------------------------------------------------------------ base cache */

static void bases_clear(engine *e) {
  for (int32_t i = 0; i < e->n_bases; i++) {
    hev__free(&e->a, e->bases[i].name);
    hev__free(&e->a, e->bases[i].message);
    hev__spec_free(e->bases[i].spec);
  }
  e->n_bases = 0;
}

/* The cache entry of a base, loaded now if new; -1 when out of memory
 * (nothing is added then). A base that fails to load is cached with its
 * status and message. */
static int32_t base_find(engine *e, const char *name) {
  for (int32_t i = 0; i < e->n_bases; i++)
    if (strcmp(e->bases[i].name, name) == 0) return i;
  base_entry *b = &e->bases[e->n_bases];
  memset(b, 0, sizeof *b);
  if (!(b->name = hev__strdup(&e->a, name))) return -1;
  e->n_bases++;
  hev_context c = {e->a, {{0}}};
  hev_spec *spec = NULL;
  if (!name[0]) {
    b->status = hev__fail(&c.err, HEV_ERR_PARSE, "empty: a preset name or a vehicle file is needed");
  } else if (is_preset(name)) {
    b->status = hev_spec_from_preset(&c, name, &spec);
  } else if (name[0] != '/' && e->base_dir) {
    size_t n = strlen(e->base_dir), m = strlen(name);
    char *path = hev__malloc(&e->a, n + m + 1);
    if (path) {
      memcpy(path, e->base_dir, n);
      memcpy(path + n, name, m + 1);
      b->status = hev_spec_from_file(&c, path, &spec);
      hev__free(&e->a, path);
    } else {
      b->status = hev__fail(&c.err, HEV_ERR_NOMEM, "out of memory");
    }
  } else {
    b->status = hev_spec_from_file(&c, name, &spec);
  }
  if (b->status == HEV_ERR_IO && !strchr(name, '/')) { /* a mistyped preset reads as a missing file */
    char text[HEV__ERR_LEN];
    snprintf(text, sizeof text, "%s", c.err.text);
    hev__fail(&c.err, HEV_ERR_IO, "%s (and not a preset either: 'hevsim presets' lists them)", text);
  }
  b->spec = spec;
  if (b->status) b->message = hev__strdup(&e->a, c.err.text); /* NULL: "out of memory" is said */
  return e->n_bases - 1;
}

/* ------------------------------------------------------------------ rows */

static int worker_init(engine *e, worker *w) {
  memset(w, 0, sizeof *w);
  w->a = e->a;
  w->spec = hev__spec_new(&w->a);
  w->v = hev__calloc(&w->a, 1, sizeof *w->v);
  w->parts = hev__calloc(&w->a, 1, sizeof *w->parts);
  if (!w->spec || !w->v || !w->parts)
    return hev__fail(e->err, HEV_ERR_NOMEM, "out of memory for the threads' vehicles");
  return HEV_OK;
}

static void worker_free(worker *w) {
  if (w->built) hev__vehicle_release(w->v); /* and its memo */
  else if (w->v) hev__memo_destroy(&w->a, w->v->memo);
  if (w->parts) hev__vehicle_free_parts(&w->a, w->parts);
  hev__free(&w->a, w->parts);
  hev__free(&w->a, w->v);
  hev__spec_free(w->spec);
  memset(w, 0, sizeof *w);
}

/* The thread's vehicle made anew from its spec, as hev_vehicle_create
 * would make it, in the same struct. */
static int worker_rebuild(worker *w) {
  /* the charge-sustaining memo (control/memo.h) passes from row to row:
   * every search clears it, and its pages stay mapped */
  struct hev__memo *memo = w->v->memo;
  w->v->memo = NULL;
  /* so do the ICEs' and the machines' tables (the last rows' few): a row
   * with the same parameters takes them (the same bits: a build is a
   * function of them) */
  if (w->built) {
    hev__vehicle_keep_parts(w->v, w->parts);
    hev__vehicle_release(w->v);
  }
  w->built = 0;
  memset(w->v, 0, sizeof *w->v);
  w->v->alloc = w->a;
  int st = hev__vehicle_build_from(w->v, w->spec, w->parts, &w->err);
  if (st) { /* the build released what it had made */
    memset(w->v, 0, sizeof *w->v);
    w->v->alloc = w->a;
    hev__memo_destroy(&w->a, memo);
    return st;
  }
  w->v->memo = memo;
  w->built = 1;
  w->v->state.struct_size = sizeof w->v->state;
  return hev_vehicle_reset(w->v, NULL);
}

/* The leading cells of an output row: row, id, base, procedure, cycle. */
static void row_head(const engine *e, hev__fbuf *b, const hev__fleet_row *row, const char *id, const char *base,
                     const fleet_task *t) {
  const char *proc = t->procedure >= 0 ? t->name : NULL, *cyc = t->procedure >= 0 ? NULL : t->name;
  if (e->format == HEV_FLEET_JSONL) {
    hev__fbuf_printf(b, "{\"row\": %lld, \"id\": ", (long long)row->number);
    hev__fbuf_json(b, id);
    hev__fbuf_str(b, ", \"base\": ");
    hev__fbuf_json(b, base);
    hev__fbuf_str(b, ", \"procedure\": ");
    if (proc) hev__fbuf_json(b, proc); else hev__fbuf_str(b, "null");
    hev__fbuf_str(b, ", \"cycle\": ");
    if (cyc) hev__fbuf_json(b, cyc); else hev__fbuf_str(b, "null");
  } else {
    hev__fbuf_printf(b, "%lld,", (long long)row->number);
    hev__fbuf_csv(b, id);
    hev__fbuf_add(b, ",", 1);
    hev__fbuf_csv(b, base);
    hev__fbuf_add(b, ",", 1);
    hev__fbuf_csv(b, proc ? proc : "");
    hev__fbuf_add(b, ",", 1);
    hev__fbuf_csv(b, cyc ? cyc : "");
  }
}

static void row_failed(const engine *e, row_out *out, const hev__fleet_row *row, const char *id, const char *base,
                       const fleet_task *t, int status, const char *message) {
  hev__fbuf *b = &out->text;
  out->failed++;
  row_head(e, b, row, id, base, t);
  if (e->format == HEV_FLEET_JSONL) {
    hev__fbuf_printf(b, ", \"status\": \"%s\", \"error\": ", hev__fleet_status_name(status));
    hev__fbuf_json(b, message);
    hev__fbuf_str(b, "}\n");
  } else {
    hev__fbuf_printf(b, ",%s,", hev__fleet_status_name(status));
    hev__fbuf_csv(b, message);
    for (int32_t c = 0; c < e->n_columns; c++) hev__fbuf_add(b, ",", 1);
    hev__fbuf_add(b, "\n", 1);
  }
}

static void row_ok(const engine *e, row_out *out, const hev__fleet_row *row, const char *id, const char *base,
                   const fleet_task *t, const void *result) {
  /* a figure that is not finite is no result (it would be an empty cell or
   * a null with status ok): the row says so instead */
  for (int32_t c = 0; c < e->n_columns; c++) {
    const hev__fleet_field *f = t->procedure >= 0 ? e->columns[c].of_procedure : e->columns[c].of_cycle;
    double x = f ? hev__fleet_field_value(result, f) : 0.0;
    if (!isfinite(x)) {
      char msg[128];
      snprintf(msg, sizeof msg, "internal error: %s is not finite (%g)", f->name, x);
      row_failed(e, out, row, id, base, t, HEV_ERR_SIMULATION, msg);
      return;
    }
  }
  hev__fbuf *b = &out->text;
  int json = e->format == HEV_FLEET_JSONL;
  row_head(e, b, row, id, base, t);
  hev__fbuf_str(b, json ? ", \"status\": \"ok\"" : ",ok,");
  for (int32_t c = 0; c < e->n_columns; c++) {
    const hev__fleet_field *f = t->procedure >= 0 ? e->columns[c].of_procedure : e->columns[c].of_cycle;
    if (json) {
      if (!f) continue;
      hev__fbuf_str(b, ", \"");
      hev__fbuf_str(b, f->name);
      hev__fbuf_str(b, "\": ");
    } else {
      hev__fbuf_add(b, ",", 1);
      if (!f) continue;
    }
    hev__fbuf_number(b, hev__fleet_field_value(result, f), json);
  }
  hev__fbuf_str(b, json ? "}\n" : "\n");
}

/* Simulate one row over every run into out (called on the row's thread). */
/* "row N (id 'x')", or "row N" when the id was not read. */
static const char *row_label(char *buf, size_t size, const hev__fleet_row *row, const char *id) {
  if (id[0])
    snprintf(buf, size, "row %lld (id '%s')", (long long)row->number, id);
  else
    snprintf(buf, size, "row %lld", (long long)row->number);
  return buf;
}

static void run_row(const engine *e, worker *w, const hev__fleet_row *row, row_out *out) {
  const hev__fleet_reader *r = e->reader;
  int whole = row->status == HEV_OK && row->n_fields == e->n_in;
  const char *id = row->n_fields > e->id_col ? hev__fleet_reader_field(r, row, e->id_col) : "";
  const char *base =
      whole || (row->status && row->n_fields > e->base_col) ? hev__fleet_reader_field(r, row, e->base_col) : "";
  char msg[HEV__ERR_LEN + 512], label[HEV__ERR_LEN / 2];
  int st = HEV_OK;
  out->text.len = 0;
  out->failed = 0;
  hev__err_clear(&w->err);
  if (row->status) { /* the id when it was read before the error; the lines always */
    char where[64];
    if (row->last_line > row->line)
      snprintf(where, sizeof where, "lines %ld-%ld", row->line, row->last_line);
    else
      snprintf(where, sizeof where, "line %ld", row->line);
    st = row->status;
    snprintf(msg, sizeof msg, "%s, %s: malformed CSV: %s", row_label(label, sizeof label, row, id), where,
             hev__fleet_reader_malformed(r, row));
  } else if (!whole) {
    st = HEV_ERR_PARSE;
    snprintf(msg, sizeof msg, "%s: %d field%s, the header has %d", row_label(label, sizeof label, row, id),
             (int)row->n_fields, row->n_fields == 1 ? "" : "s", (int)e->n_in);
  } else if (!id[0]) {
    st = HEV_ERR_PARSE;
    snprintf(msg, sizeof msg, "row %lld: column 'id' is empty", (long long)row->number);
  } else if (out->base < 0 || e->bases[out->base].status) {
    st = out->base < 0 ? HEV_ERR_NOMEM : e->bases[out->base].status;
    snprintf(msg, sizeof msg, "row %lld (id '%s'), column 'base' = '%s': %s", (long long)row->number, id, base,
             out->base < 0 || !e->bases[out->base].message ? "out of memory" : e->bases[out->base].message);
  } else if (hev__spec_copy(w->spec, e->bases[out->base].spec)) {
    st = HEV_ERR_NOMEM;
    snprintf(msg, sizeof msg, "row %lld (id '%s'): out of memory copying the base", (long long)row->number, id);
  }
  for (int32_t c = 0; !st && c < e->n_in; c++) {
    const char *text = hev__fleet_reader_field(r, row, c);
    if (e->key_of[c] == -2 || !text[0]) continue;
    if (e->key_of[c] == -1) {
      st = HEV_ERR_KEY;
      snprintf(msg, sizeof msg, "row %lld (id '%s'), column '%s' = '%s': unknown parameter key (hevsim params lists the keys)",
               (long long)row->number, id, hev__fleet_reader_column(r, c), text);
    } else if ((st = hev__spec_set_text(w->spec, e->key_of[c], text, &w->err))) {
      snprintf(msg, sizeof msg, "row %lld (id '%s'), column '%s' = '%s': %s", (long long)row->number, id,
               hev__fleet_reader_column(r, c), text, w->err.text);
    }
  }
  if (!st && (st = worker_rebuild(w))) {
    /* a rule between keys: the column of the key the message begins with,
     * if the row gives it (else the base gave it) */
    size_t kl = strcspn(w->err.text, ": ");
    int32_t col = -1;
    for (int32_t c = 0; c < e->n_in && col < 0; c++) {
      const char *name = hev__fleet_reader_column(r, c);
      if (e->key_of[c] >= 0 && strlen(name) == kl && strncmp(name, w->err.text, kl) == 0 &&
          hev__fleet_reader_field(r, row, c)[0])
        col = c;
    }
    if (col >= 0)
      snprintf(msg, sizeof msg, "row %lld (id '%s'), column '%s' = '%s': %s", (long long)row->number, id,
               hev__fleet_reader_column(r, col), hev__fleet_reader_field(r, row, col), w->err.text);
    else
      snprintf(msg, sizeof msg, "row %lld (id '%s'): %s", (long long)row->number, id, w->err.text);
  }
  for (int32_t k = 0; k < e->n_tasks; k++) {
    const fleet_task *t = &e->tasks[k];
    if (st) {
      row_failed(e, out, row, id, base, t, st, msg);
      continue;
    }
    int rs;
    if (t->procedure >= 0) {
      hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
      hev_procedure_result pr;
      memset(&pr, 0, sizeof pr);
      pr.struct_size = sizeof pr;
      po.procedure = t->procedure;
      if (!(rs = hev_procedure_run(w->v, &po, &pr))) row_ok(e, out, row, id, base, t, &pr);
    } else {
      hev_run_options ro = HEV_RUN_OPTIONS_INIT;
      hev_summary s;
      memset(&s, 0, sizeof s);
      s.struct_size = sizeof s;
      ro.charge_sustaining = e->cs;
      if (!(rs = hev_run(w->v, t->cycle, &ro, &s, NULL, NULL))) row_ok(e, out, row, id, base, t, &s);
    }
    if (rs) {
      char run_msg[HEV__ERR_LEN + 512];
      const char *why = hev_vehicle_error(w->v);
      size_t nl = strlen(t->name);
      /* a procedure's message names it already ("phev-wltp: ..."): once */
      int named = strncmp(why, t->name, nl) == 0 && why[nl] == ':';
      snprintf(run_msg, sizeof run_msg, "row %lld (id '%s'), %s%s%s", (long long)row->number, id,
               named ? "" : t->name, named ? "" : ": ", why);
      row_failed(e, out, row, id, base, t, rs, run_msg);
    }
  }
}

/* ---------------------------------------------------------- the chunks */

static void header_text(const engine *e, hev__fbuf *b) {
  if (e->format != HEV_FLEET_CSV) return;
  hev__fbuf_str(b, "row,id,base,procedure,cycle,status,error");
  for (int32_t c = 0; c < e->n_columns; c++) {
    hev__fbuf_add(b, ",", 1);
    hev__fbuf_str(b, e->columns[c].name);
  }
  hev__fbuf_add(b, "\n", 1);
}

static int fingerprint(engine *e, const hev__fbuf *header) {
  struct stat sb;
  if (stat(e->fleet_path, &sb) != 0)
    return hev__fail(e->err, HEV_ERR_IO, "%s: cannot stat: %s", e->fleet_path, strerror(errno));
  uint64_t h = hev__fnv(HEV__FNV_START, "hevsim-fleet-1", 14);
  int64_t nums[7] = {(int64_t)sb.st_size, (int64_t)sb.st_mtim.tv_sec, (int64_t)sb.st_mtim.tv_nsec, e->format, e->cs,
                     e->chunk_rows, e->part_count};
  h = hev__fnv(h, nums, sizeof nums);
  for (int32_t k = 0; k < e->n_tasks; k++) h = hev__fnv(h, e->tasks[k].name, strlen(e->tasks[k].name) + 1);
  for (int32_t i = 0; i < e->n_in; i++) {
    const char *c = hev__fleet_reader_column(e->reader, i);
    h = hev__fnv(h, c, strlen(c) + 1);
  }
  h = hev__fnv(h, header->data ? header->data : "", header->len);
  e->run_fp = h;
  e->j.fingerprint = hev__fnv(h, &e->part_index, sizeof e->part_index);
  return HEV_OK;
}

static int commit(engine *e) { return hev__fleet_journal_write(e->err, e->paths.journal, e->paths.journal_tmp, &e->j); }

static int write_bytes(engine *e, const char *data, size_t n) {
  if (n && fwrite(data, 1, n, e->work) != n)
    return hev__fail(e->err, HEV_ERR_IO, "%s: cannot write: %s", e->paths.work, strerror(errno));
  e->j.output_bytes += (int64_t)n;
  return HEV_OK;
}

/* A fresh work file: the part head, the header row; committed. */
static int start_fresh(engine *e, const hev__fbuf *header) {
  e->work = fopen(e->paths.work, "wb");
  if (!e->work) return hev__fail(e->err, HEV_ERR_IO, "%s: cannot create: %s", e->paths.work, strerror(errno));
  e->j.next_chunk = e->j.rows_done = e->j.output_bytes = 0;
  e->j.complete = 0;
  e->j.chunk_rows = e->chunk_rows;
  int st = HEV_OK;
  if (e->part_count > 1) {
    char head[128];
    int n = snprintf(head, sizeof head, HEV__FLEET_PART_MAGIC " 1 %d %d %016llx %lld\n", (int)e->part_index,
                     (int)e->part_count, (unsigned long long)e->run_fp, (long long)header->len);
    st = write_bytes(e, head, (size_t)n);
  }
  if (!st) st = write_bytes(e, header->data ? header->data : "", header->len);
  if (!st) st = hev__fleet_sync(e->err, e->work, e->paths.work);
  if (!st) st = commit(e);
  return st;
}

/* Reopen the work file at its last commit. */
static int reopen(engine *e) {
  e->work = fopen(e->paths.work, "r+b");
  if (!e->work)
    return hev__fail(e->err, HEV_ERR_INCONSISTENT, "%s: the journal %s says %lld rows are done, but: %s", e->paths.work,
                     e->paths.journal, (long long)e->j.rows_done, strerror(errno));
  struct stat sb;
  if (fstat(fileno(e->work), &sb) != 0 || (int64_t)sb.st_size < e->j.output_bytes)
    return hev__fail(e->err, HEV_ERR_INCONSISTENT, "%s: shorter than the %lld bytes its journal committed",
                     e->paths.work, (long long)e->j.output_bytes);
  /* what was written after the last commit is dropped */
  if (ftruncate(fileno(e->work), (off_t)e->j.output_bytes) != 0 || fseek(e->work, 0, SEEK_END) != 0)
    return hev__fail(e->err, HEV_ERR_IO, "%s: cannot cut to its last commit: %s", e->paths.work, strerror(errno));
  return HEV_OK;
}

/* Simulate chunk k (n rows, read) and append its output. */
static int run_chunk(engine *e, int64_t k, int32_t n) {
  if (e->n_bases > BASE_CACHE_MAX) bases_clear(e);
  for (int32_t i = 0; i < n; i++) {
    const hev__fleet_row *row = hev__fleet_reader_row(e->reader, i);
    e->outs[i].base = -1;
    if (row->status == HEV_OK && row->n_fields == e->n_in)
      e->outs[i].base = base_find(e, hev__fleet_reader_field(e->reader, row, e->base_col));
  }
  int32_t jobs = e->jobs < n ? e->jobs : n;
#ifdef _OPENMP
  if (jobs > 1) {
#pragma omp parallel for num_threads(jobs) schedule(dynamic, 1)
    for (int32_t i = 0; i < n; i++)
      run_row(e, &e->workers[omp_get_thread_num()], hev__fleet_reader_row(e->reader, i), &e->outs[i]);
  } else
#endif
  {
    (void)jobs;
    for (int32_t i = 0; i < n; i++) run_row(e, &e->workers[0], hev__fleet_reader_row(e->reader, i), &e->outs[i]);
  }
  size_t bytes = 0;
  for (int32_t i = 0; i < n; i++) {
    if (e->outs[i].text.failed) return hev__fail(e->err, HEV_ERR_NOMEM, "out of memory formatting the results");
    bytes += e->outs[i].text.len;
    e->rep.results += e->n_tasks;
    e->rep.results_failed += e->outs[i].failed;
    if (e->outs[i].failed && !e->rep.first_failed_row)
      e->rep.first_failed_row = hev__fleet_reader_row(e->reader, i)->number;
  }
  int st = HEV_OK;
  if (e->part_count > 1) {
    char mark[64];
    int m = snprintf(mark, sizeof mark, HEV__FLEET_CHUNK_MAGIC " %lld %llu\n", (long long)k,
                     (unsigned long long)bytes);
    st = write_bytes(e, mark, (size_t)m);
  }
  for (int32_t i = 0; i < n && !st; i++) st = write_bytes(e, e->outs[i].text.data, e->outs[i].text.len);
  return st;
}

/* Rows of this part of a fleet of `rows` rows. */
static int64_t part_rows(const engine *e, int64_t rows) {
  if (e->part_count <= 1) return rows;
  int64_t total = 0, chunks = (rows + e->chunk_rows - 1) / e->chunk_rows;
  for (int64_t k = e->part_index; k < chunks; k += e->part_count)
    total += rows - k * e->chunk_rows < e->chunk_rows ? rows - k * e->chunk_rows : e->chunk_rows;
  return total;
}

static int progress(engine *e, int64_t total) {
  if (!e->o->progress) return HEV_OK;
  if (e->o->progress(e->o->progress_user, e->j.rows_done, total))
    return hev__fail(e->err, HEV_ERR_ABORTED, "fleet run stopped by its progress callback after %lld rows; resume continues",
                     (long long)e->j.rows_done);
  return HEV_OK;
}

/* Finish: the journal says complete; the work file becomes the output. */
static int finish(engine *e) {
  e->j.complete = 1;
  int st = commit(e);
  if (st || e->part_count > 1) return st;
  if (access(e->paths.work, F_OK) == 0 && rename(e->paths.work, e->paths.out) != 0)
    return hev__fail(e->err, HEV_ERR_IO, "%s: cannot rename to %s: %s", e->paths.work, e->paths.out, strerror(errno));
  hev__fleet_sync_dir(e->paths.out);
  remove(e->paths.journal);
  return HEV_OK;
}

static int run_all(engine *e) {
  int st;
  hev__fbuf header;
  hev__fbuf_init(&header, &e->a);
  header_text(e, &header);
  if (header.failed) { /* what the header holds so far is freed too */
    hev__fbuf_free(&header);
    return hev__fail(e->err, HEV_ERR_NOMEM, "out of memory for the header");
  }
  int fresh = 1;
  if (e->o->resume) {
    hev__fleet_journal j;
    st = hev__fleet_journal_read(e->err, e->paths.journal, &j);
    if (st && st != HEV_ERR_NOT_FOUND) goto done;
    if (!st) {
      if (e->o->chunk_rows && e->o->chunk_rows != j.chunk_rows) {
        st = hev__fail(e->err, HEV_ERR_INCONSISTENT, "chunk_rows: %d, but the run to resume (%s) has %d",
                       (int)e->o->chunk_rows, e->paths.journal, (int)j.chunk_rows);
        goto done;
      }
      e->chunk_rows = j.chunk_rows;
      if ((st = fingerprint(e, &header))) goto done;
      if (j.fingerprint != e->j.fingerprint) {
        st = hev__fail(e->err, HEV_ERR_INCONSISTENT,
                       "%s is the journal of another run (the fleet file, its header, the runs, the format or the "
                       "parts differ); remove it, or run without resume",
                       e->paths.journal);
        goto done;
      }
      e->j = j;
      e->rep.rows_resumed = j.rows_done;
      fresh = 0;
    }
  }
  if (fresh) {
    if ((st = fingerprint(e, &header))) goto done;
    st = start_fresh(e, &header);
  } else if (!e->j.complete) {
    st = reopen(e);
  }
  if (st) goto done;

  int64_t total = -1;
  if (e->o->progress) { /* a first pass counts the rows */
    hev__fleet_reader *counter = NULL;
    if ((st = hev__fleet_reader_open(&e->a, e->err, e->fleet_path, &counter))) goto done;
    st = hev__fleet_reader_skip_all(counter, &total);
    hev__fleet_reader_close(counter);
    if (st) goto done;
    total = part_rows(e, total);
  }
  if (!e->j.complete) {
    if ((st = progress(e, total))) goto done;
    e->outs = hev__calloc(&e->a, (size_t)e->chunk_rows, sizeof *e->outs);
    if (!e->outs) {
      st = hev__fail(e->err, HEV_ERR_NOMEM, "out of memory for a chunk of %d rows", (int)e->chunk_rows);
      goto done;
    }
    for (int32_t i = 0; i < e->chunk_rows; i++) hev__fbuf_init(&e->outs[i].text, &e->a);
  }
  for (int64_t k = 0;; k++) {
    int32_t n = 0;
    if ((st = hev__fleet_reader_next(e->reader, e->chunk_rows, &n))) goto done;
    if (n == 0) break;
    e->rep.rows += n;
    int mine = e->part_count <= 1 || k % e->part_count == e->part_index;
    if (mine) e->rep.rows_part += n;
    if (!mine || k < e->j.next_chunk || e->j.complete) continue;
    if ((st = run_chunk(e, k, n))) goto done;
    if ((st = hev__fleet_sync(e->err, e->work, e->paths.work))) goto done;
    e->j.next_chunk = k + 1;
    e->j.rows_done += n;
    if ((st = commit(e)) || (st = progress(e, total))) goto done;
  }
  if (e->work) {
    fclose(e->work);
    e->work = NULL;
  }
  st = finish(e);
done:
  hev__fbuf_free(&header);
  return st;
}

int hev_fleet_run(hev_context *ctx, const char *fleet_path, const char *out_path, const hev_fleet_options *options,
                  hev_fleet_report *report) {
  hev__err *err = hev__ctx_err(ctx);
  hev__err_clear(err);
  if (!fleet_path || !fleet_path[0] || !out_path || !out_path[0])
    return hev__fail(err, HEV_ERR_ARG, "hev_fleet_run: %s must be a file name, got %s",
                     !fleet_path || !fleet_path[0] ? "fleet_path" : "out_path",
                     (!fleet_path || !fleet_path[0] ? fleet_path : out_path) ? "\"\"" : "NULL");
  if (!options) return hev__fail(err, HEV_ERR_ARG, "hev_fleet_run: options must not be NULL (HEV_FLEET_OPTIONS_INIT)");
  if (report && hev__check_struct_size(report->struct_size, FLEET_REPORT_V0_SIZE))
    return hev__fail(err, HEV_ERR_ARG, "hev_fleet_report: struct_size %u is smaller than %zu", report->struct_size,
                     (size_t)FLEET_REPORT_V0_SIZE);
  int st = check_options(err, options);
  if (st) return st;

  engine e;
  memset(&e, 0, sizeof e);
  e.a = hev__ctx_alloc(ctx);
  e.err = err;
  e.o = options;
  e.fleet_path = fleet_path;
  e.format = options->format;
  e.cs = options->charge_sustaining;
  e.jobs = options->jobs ? options->jobs : hev_fleet_max_jobs();
#ifndef _OPENMP
  e.jobs = 1; /* a build without OpenMP runs on the calling thread */
#endif
  e.chunk_rows = options->chunk_rows ? options->chunk_rows : DEFAULT_CHUNK_ROWS;
  e.part_count = options->part_count > 1 ? options->part_count : 1;
  e.part_index = options->part_count > 1 ? options->part_index : 0;
  e.rep.struct_size = sizeof e.rep;
  e.rep.jobs = e.jobs;

  const char *bd = options->base_dir;
  const char *slash = strrchr(fleet_path, '/');
  size_t bdn = bd ? strlen(bd) : slash ? (size_t)(slash - fleet_path) + 1 : 0;
  if (bdn) {
    e.base_dir = hev__malloc(&e.a, bdn + 2);
    if (!e.base_dir) return hev__fail(err, HEV_ERR_NOMEM, "out of memory");
    memcpy(e.base_dir, bd ? bd : fleet_path, bdn);
    if (e.base_dir[bdn - 1] != '/') e.base_dir[bdn++] = '/';
    e.base_dir[bdn] = '\0';
  }
  if (!(st = load_tasks(&e)) && !(st = make_columns(&e)) &&
      !(st = hev__fleet_reader_open(&e.a, err, fleet_path, &e.reader)) && !(st = read_header(&e)) &&
      !(st = hev__fleet_paths_make(&e.a, err, out_path, e.part_index, e.part_count, &e.paths)) &&
      !(st = check_outputs(&e, out_path))) {
    e.bases = hev__calloc(&e.a, (size_t)BASE_CACHE_MAX + (size_t)e.chunk_rows + 1, sizeof *e.bases);
    e.workers = hev__calloc(&e.a, (size_t)e.jobs, sizeof *e.workers);
    if (!e.bases || !e.workers) st = hev__fail(err, HEV_ERR_NOMEM, "out of memory for %d threads", (int)e.jobs);
    for (int32_t t = 0; !st && t < e.jobs; t++) st = worker_init(&e, &e.workers[t]);
    if (!st) st = run_all(&e);
  }

  if (e.work) fclose(e.work);
  if (e.outs)
    for (int32_t i = 0; i < e.chunk_rows; i++) hev__fbuf_free(&e.outs[i].text);
  hev__free(&e.a, e.outs);
  for (int32_t t = 0; e.workers && t < e.jobs; t++) worker_free(&e.workers[t]);
  hev__free(&e.a, e.workers);
  if (e.bases) bases_clear(&e);
  hev__free(&e.a, e.bases);
  for (int32_t k = 0; e.tasks && k < e.n_tasks; k++) hev_cycle_destroy(e.tasks[k].cycle);
  hev__free(&e.a, e.tasks);
  hev__free(&e.a, e.columns);
  hev__free(&e.a, e.key_of);
  hev__free(&e.a, e.base_dir);
  hev__fleet_reader_close(e.reader);
  hev__fleet_paths_free(&e.a, &e.paths);
  if (report) {
    uint32_t size = report->struct_size;
    memcpy(report, &e.rep, size < sizeof e.rep ? size : sizeof e.rep);
    report->struct_size = size;
  }
  return st;
}
