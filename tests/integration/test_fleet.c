/* Fleet runs through the public API (hev_fleet_run, hev_fleet_merge): the
 * output does not depend on threads, chunks or parts; a run stopped at a
 * chunk, or with a torn write after its last commit, resumes to the same
 * bytes; a row's figures are those of hev_run and hev_procedure_run of the
 * same vehicle; every bad row is reported with its row, id, column and
 * value while the good rows are finished; a malformed CSV line costs its
 * row only; every refused input says why.
 * SPDX-License-Identifier: BSD-3-Clause */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "hevsim/hevsim.h"
#include "support/contains.h"
#include "support/counting_alloc.h"

static char dir[64];

static const char *path(const char *name) {
  static char buf[4][256];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

static void write_file(const char *name, const char *text) {
  FILE *f = fopen(path(name), "wb");
  assert_non_null(f);
  assert_int_equal(fputs(text, f) >= 0, 1);
  assert_int_equal(fclose(f), 0);
}

/* The whole file (caller frees), or NULL when there is none. */
static char *read_file(const char *p, size_t *n) {
  FILE *f = fopen(p, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)len + 1);
  assert_non_null(s);
  assert_int_equal(fread(s, 1, (size_t)len, f), (size_t)len);
  s[len] = '\0';
  fclose(f);
  if (n) *n = (size_t)len;
  return s;
}

static void assert_same_file(const char *a, const char *b) {
  size_t na = 0, nb = 0;
  char *sa = read_file(a, &na), *sb = read_file(b, &nb);
  assert_non_null(sa);
  assert_non_null(sb);
  if (na != nb || memcmp(sa, sb, na) != 0) fail_msg("%s and %s differ (%zu and %zu bytes)", a, b, na, nb);
  free(sa);
  free(sb);
}

static int exists(const char *p) { return access(p, F_OK) == 0; }

/* Six good rows (conventional vehicles, one mild hybrid, a vehicle file,
 * a quoted id with a comma) and six bad ones. */
static const char *const fleet_text =
    "id,base,mass_kg,roadload.f0_N,no.such_key\n"
    "c1,conventional,,,\n"
    "c2,conventional,1620,135,\n"
    "\"comma, quoted\",conventional_diesel,1700,,\n"
    "bad-mass,conventional,-5,,\n"
    "bad-key,conventional,,,3\n"
    "missing,no_such_file.json,,,\n"
    "mild,parallel-mild-hatchback,1300,,\n"
    "file,car.json,,110,\n"
    ",conventional,,,\n"
    "short,conventional\n"
    "bad-text,conventional,heavy,,\n"
    "c3,conventional-hatchback,1250,,\n";

static const char *runs_cycles[] = {"us06"};
static const char *runs_procedures[] = {"hwfet"};

static hev_fleet_options options(int jobs, int chunk) {
  hev_fleet_options o = HEV_FLEET_OPTIONS_INIT;
  o.jobs = jobs;
  o.chunk_rows = chunk;
  o.cycles = runs_cycles;
  o.n_cycles = 1;
  o.procedures = runs_procedures;
  o.n_procedures = 1;
  return o;
}

static int setup(void **state) {
  (void)state;
  snprintf(dir, sizeof dir, "test_fleet_XXXXXX");
  if (!mkdtemp(dir)) return -1;
  write_file("fleet.csv", fleet_text);
  write_file("car.json", "{\"base\": \"conventional\", \"mass_kg\": 1450}\n");
  return 0;
}

static int teardown(void **state) {
  (void)state;
  static const char *const names[] = {"fleet.csv", "car.json", "one.csv", "two.csv", "four.csv", "p2.csv",
                                      "p3.csv", "stop.csv", "stop_ref.csv", "torn.csv", "r.jsonl", "other.csv",
                                      "alloc.csv", "bad.csv", "nohead.csv", "dup.csv", "quote.csv", "x.csv",
                                      "x.csv.partial", "x.csv.partial.journal", "p2.csv.part-0-of-2",
                                      "p2.csv.part-0-of-2.journal", "stop.csv.partial",
                                      "stop.csv.partial.journal", "torn.csv.partial", "torn.csv.partial.journal",
                                      "bad.csv.partial", "bad.csv.partial.journal", "mal.csv", "mal1.csv",
                                      "mal2.csv", "mal4.csv", "malstop.csv", "malp.csv", "victim.csv",
                                      "victim.link", "v.csv.partial", "v.csv.part-1-of-2", "cr.csv", "cr_out.csv",
                                      "nomem.csv", "nomem.csv.partial", "nomem.csv.partial.journal",
                                      "nomem_fleet.csv", "proc_fleet.csv", "proc.csv", "rule_fleet.csv", "rule.csv"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) remove(path(names[i]));
  return rmdir(dir) == 0 ? 0 : -1;
}

static void run_ok(const char *out, const hev_fleet_options *o, hev_fleet_report *rep) {
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  rep->struct_size = sizeof *rep;
  int st = hev_fleet_run(ctx, path("fleet.csv"), path(out), o, rep);
  if (st != HEV_OK) fail_msg("hev_fleet_run: %s", hev_last_error(ctx));
  hev_context_destroy(ctx);
}

/* 1, 2 and 4 threads, chunks of 1, 3 and 256 rows: the same bytes. */
static void same_output_for_any_threads_and_chunks(void **state) {
  (void)state;
  hev_fleet_report r1 = {0}, r2 = {0}, r4 = {0};
  hev_fleet_options o = options(1, 1);
  run_ok("one.csv", &o, &r1);
  o = options(2, 3);
  run_ok("two.csv", &o, &r2);
  o = options(4, 0);
  run_ok("four.csv", &o, &r4);
  assert_same_file(path("one.csv"), path("two.csv"));
  assert_same_file(path("one.csv"), path("four.csv"));
  int32_t max = hev_fleet_max_jobs();
  assert_int_equal(r1.jobs, 1);
  assert_int_equal(r2.jobs, max > 1 ? 2 : 1);
  assert_int_equal(r4.jobs, max > 1 ? 4 : 1);
  assert_int_equal(r1.rows, 12);
  assert_int_equal(r1.rows_part, 12);
  assert_int_equal(r1.results, 24);
  assert_int_equal(r1.results_failed, 12);
  assert_int_equal(r1.first_failed_row, 4);
  assert_false(exists(path("one.csv.partial")));
  assert_false(exists(path("one.csv.partial.journal")));
}

/* The line of row `row` and run `run` ("hwfet," or ",us06") of a CSV output. */
static const char *line_of(const char *text, int row, const char *run, char *buf, size_t n) {
  char head[32];
  snprintf(head, sizeof head, "\n%d,", row);
  for (const char *p = strstr(text, head); p; p = strstr(p + 1, head)) {
    const char *end = strchr(p + 1, '\n');
    size_t len = end ? (size_t)(end - p - 1) : strlen(p + 1);
    if (len >= n) len = n - 1;
    memcpy(buf, p + 1, len);
    buf[len] = '\0';
    if (strstr(buf, run)) return buf;
  }
  fail_msg("no line for row %d, run %s", row, run);
  return NULL;
}

/* Every bad row is reported in both of its output rows, naming the row,
 * the id, the column and the value; the good rows are all there. */
static void bad_rows_are_reported_and_good_ones_finished(void **state) {
  (void)state;
  char *text = read_file(path("one.csv"), NULL);
  assert_non_null(text);
  char buf[4096];
  static const struct {
    int row;
    const char *status, *needle;
  } bad[] = {
      {4, "range", "row 4 (id 'bad-mass'), column 'mass_kg' = '-5': mass_kg: must be >= 50, got -5"},
      {5, "key", "row 5 (id 'bad-key'), column 'no.such_key' = '3': unknown parameter key"},
      {6, "io", "row 6 (id 'missing'), column 'base' = 'no_such_file.json': "},
      {9, "parse", "row 9: column 'id' is empty"},
      {10, "parse", "row 10 (id 'short'): 2 fields, the header has 5"},
      {11, "type", "row 11 (id 'bad-text'), column 'mass_kg' = 'heavy': "},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
    for (int k = 0; k < 2; k++) {
      const char *l = line_of(text, bad[i].row, k ? "hwfet,," : ",us06,", buf, sizeof buf);
      char status[32];
      snprintf(status, sizeof status, ",%s,", bad[i].status);
      CONTAINS(l, status);
      CONTAINS(l, bad[i].needle);
    }
  CONTAINS(line_of(text, 6, ",us06,", buf, sizeof buf), "cannot open");
  /* a mistyped preset reads as a missing file: the message says it is neither */
  CONTAINS(line_of(text, 6, ",us06,", buf, sizeof buf), "(and not a preset either: 'hevsim presets' lists them)");
  static const int good[] = {1, 2, 3, 7, 8, 12};
  for (size_t i = 0; i < sizeof good / sizeof good[0]; i++)
    for (int k = 0; k < 2; k++) CONTAINS(line_of(text, good[i], k ? "hwfet,," : ",us06,", buf, sizeof buf), ",ok,,");
  CONTAINS(text, "\n3,\"comma, quoted\",conventional_diesel,,us06,ok,,");
  assert_int_equal(strncmp(text, "row,id,base,procedure,cycle,status,error,n_phases,distance_km,co2_g_per_km,", 75), 0);
  free(text);
}

/* The number after "key": in a JSON line. */
static double json_value(const char *line, const char *key) {
  char k[80];
  snprintf(k, sizeof k, "\"%s\": ", key);
  const char *p = strstr(line, k);
  if (!p) fail_msg("no %s in %s", key, line);
  return strtod(p + strlen(k), NULL);
}

/* A row's figures are exactly those of the same vehicle run directly. */
static void rows_equal_direct_runs(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_fleet_options o = options(2, 2);
  o.format = HEV_FLEET_JSONL;
  hev_fleet_report rep = {0};
  rep.struct_size = sizeof rep;
  assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), path("r.jsonl"), &o, &rep), HEV_OK);
  char *text = read_file(path("r.jsonl"), NULL);
  assert_non_null(text);

  /* row 7: parallel-mild-hatchback with mass_kg 1300 */
  hev_spec *spec;
  hev_vehicle *v;
  hev_cycle *us06;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-mild-hatchback", &spec), HEV_OK);
  assert_int_equal(hev_spec_set_text(spec, "mass_kg", "1300"), HEV_OK);
  assert_int_equal(hev_vehicle_create(ctx, spec, &v), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "us06", &us06), HEV_OK);
  hev_summary s = {0};
  s.struct_size = sizeof s;
  assert_int_equal(hev_run(v, us06, NULL, &s, NULL, NULL), HEV_OK);
  hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
  po.procedure = HEV_PROCEDURE_HWFET;
  hev_procedure_result pr = {0};
  pr.struct_size = sizeof pr;
  assert_int_equal(hev_procedure_run(v, &po, &pr), HEV_OK);

  const char *cyc = strstr(text, "{\"row\": 7, \"id\": \"mild\", \"base\": \"parallel-mild-hatchback\", \"procedure\": null, \"cycle\": \"us06\", \"status\": \"ok\"");
  const char *proc = strstr(text, "{\"row\": 7, \"id\": \"mild\", \"base\": \"parallel-mild-hatchback\", \"procedure\": \"hwfet\", \"cycle\": null, \"status\": \"ok\"");
  assert_non_null(cyc);
  assert_non_null(proc);
  assert_true(json_value(cyc, "co2_g_per_km") == s.co2_g_per_km);
  assert_true(json_value(cyc, "fuel_g") == s.fuel_g);
  assert_true(json_value(cyc, "delta_soc") == s.delta_soc);
  assert_true(json_value(cyc, "candidates") == s.candidates);
  assert_true(json_value(cyc, "time_split_s") == s.time_propulsion_s[3]);
  assert_true(json_value(proc, "co2_g_per_km") == pr.co2_g_per_km);
  assert_true(json_value(proc, "cs_delta_e_reess_Wh") == pr.cs_delta_e_reess_Wh);
  assert_true(json_value(proc, "fuel_mpg") == pr.fuel_mpg);
  assert_true(s.co2_g_per_km > 0.0 && pr.co2_g_per_km > 0.0);
  /* a failed row has its status and message, no figures */
  const char *bad = strstr(text, "{\"row\": 4, \"id\": \"bad-mass\"");
  assert_non_null(bad);
  CONTAINS(bad, "\"status\": \"range\", \"error\": \"row 4 (id 'bad-mass'), column 'mass_kg' = '-5'");
  assert_int_equal(strncmp(strchr(bad, '}') - 1, "\"}", 2), 0);
  free(text);
  hev_cycle_destroy(us06);
  hev_vehicle_destroy(v);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

/* Parts of 2 and 3, joined: the bytes of the single run. */
static void parts_merge_to_the_single_output(void **state) {
  (void)state;
  static const struct {
    const char *out;
    int32_t parts;
  } cases[] = {{"p2.csv", 2}, {"p3.csv", 3}};
  for (size_t c = 0; c < 2; c++) {
    int64_t rows = 0;
    for (int32_t r = 0; r < cases[c].parts; r++) {
      hev_fleet_options o = options(2, 2);
      o.part_index = r;
      o.part_count = cases[c].parts;
      hev_fleet_report rep = {0};
      run_ok(cases[c].out, &o, &rep);
      rows += rep.rows_part;
      assert_int_equal(rep.rows, 12);
      assert_false(exists(path(cases[c].out)));
    }
    assert_int_equal(rows, 12);
    hev_context *ctx;
    assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
    int st = hev_fleet_merge(ctx, path(cases[c].out), cases[c].parts);
    if (st) fail_msg("hev_fleet_merge: %s", hev_last_error(ctx));
    hev_context_destroy(ctx);
    assert_same_file(path("one.csv"), path(cases[c].out));
    assert_false(exists(path("p2.csv.part-0-of-2")));
  }
}

typedef struct stopper {
  int calls, stop_at;
  int64_t last_done, last_total;
} stopper;

static int stop_after(void *user, int64_t done, int64_t total) {
  stopper *s = user;
  s->last_done = done;
  s->last_total = total;
  return ++s->calls >= s->stop_at;
}

/* Stopped after its second chunk, then resumed: the bytes of one run; so
 * too after a torn write behind the last commit. */
static void stopped_runs_resume_to_the_same_bytes(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  for (int torn = 0; torn < 2; torn++) {
    const char *out = path(torn ? "torn.csv" : "stop.csv");
    char partial[256], journal[256];
    snprintf(partial, sizeof partial, "%s.partial", out);
    snprintf(journal, sizeof journal, "%s.partial.journal", out);
    hev_fleet_options o = options(2, 3);
    stopper s = {0, 3, 0, 0};
    o.progress = stop_after;
    o.progress_user = &s;
    hev_fleet_report rep = {0};
    rep.struct_size = sizeof rep;
    assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), out, &o, &rep), HEV_ERR_ABORTED);
    CONTAINS(hev_last_error(ctx), "stopped by its progress callback after 6 rows");
    assert_int_equal(s.last_done, 6);
    assert_int_equal(s.last_total, 12);
    assert_true(exists(partial) && exists(journal) && !exists(out));
    if (torn) { /* a chunk half written when the process died */
      FILE *f = fopen(partial, "ab");
      assert_non_null(f);
      fputs("13,half a row", f);
      fclose(f);
    }
    o.progress = NULL;
    o.resume = 1;
    o.jobs = 1; /* resumed with other threads: the same bytes */
    o.chunk_rows = 0;
    assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), out, &o, &rep), HEV_OK);
    assert_int_equal(rep.rows_resumed, 6);
    assert_int_equal(rep.results, 12);
    assert_same_file(path("one.csv"), out);
    assert_false(exists(partial) || exists(journal));
  }
  hev_context_destroy(ctx);
}

/* A journal of another run is refused; its chunk size must be kept. */
static void resume_refuses_another_run(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_fleet_options o = options(1, 2);
  stopper s = {0, 2, 0, 0};
  o.progress = stop_after;
  o.progress_user = &s;
  assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), path("x.csv"), &o, NULL), HEV_ERR_ABORTED);
  o.progress = NULL;
  o.resume = 1;
  o.chunk_rows = 5;
  assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), path("x.csv"), &o, NULL), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "chunk_rows: 5, but the run to resume");
  o.chunk_rows = 0;
  o.n_procedures = 0; /* other runs */
  assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), path("x.csv"), &o, NULL), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "x.csv.partial.journal is the journal of another run");
  write_file("x.csv.partial.journal", "hevsim-fleet-journal 1\nfingerprint zz\n");
  assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), path("x.csv"), &o, NULL), HEV_ERR_PARSE);
  CONTAINS(hev_last_error(ctx), "not a fleet journal of this version (field 2 of 7 unreadable)");
  /* without resume the run starts afresh */
  o.resume = 0;
  assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), path("x.csv"), &o, NULL), HEV_OK);
  hev_context_destroy(ctx);
}

/* Every allocation goes through the context's allocator and is freed, on
 * several threads too. */
static void allocations_through_the_context(void **state) {
  (void)state;
  counter c = {0, 0, 0, 0};
  hev_allocator al = {sizeof al, count_alloc, count_free, &c};
  hev_context *ctx;
  assert_int_equal(hev_context_create(&al, &ctx), HEV_OK);
  hev_fleet_options o = options(1, 4);
  assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), path("alloc.csv"), &o, NULL), HEV_OK);
  hev_context_destroy(ctx);
  assert_true(c.allocations > 10);
  assert_int_equal(c.live_blocks, 0);
  assert_same_file(path("one.csv"), path("alloc.csv"));
}

/* An allocation that fails, at every point of a run: HEV_ERR_NOMEM (or a
 * row that reports it), and nothing left allocated. */
static void every_failed_allocation_is_freed(void **state) {
  (void)state;
  counter c = {0, 0, 0, 0};
  hev_allocator al = {sizeof al, count_alloc, count_free, &c};
  hev_fleet_options o = options(1, 0);
  write_file("nomem_fleet.csv", "id,base,mass_kg\nc1,conventional,1500\nm1,parallel-mild-hatchback,\n");
  long k = 1;
  for (;; k++) {
    hev_context *ctx;
    assert_int_equal(hev_context_create(&al, &ctx), HEV_OK);
    c.allocations = 0;
    c.fail_at = k;
    int st = hev_fleet_run(ctx, path("nomem_fleet.csv"), path("nomem.csv"), &o, NULL);
    c.fail_at = 0;
    if (st != HEV_OK && st != HEV_ERR_NOMEM) fail_msg("allocation %ld failing: status %d: %s", k, st, hev_last_error(ctx));
    hev_context_destroy(ctx);
    if (c.live_blocks != 0) fail_msg("allocation %ld failing: %ld blocks not freed", k, c.live_blocks);
    if (c.allocations < k) break; /* nothing failed: every point was tried */
  }
  assert_true(k > 10);
}

static void expect_fail(const char *fleet, const char *out, const hev_fleet_options *o, int status,
                        const char *needle) {
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_fleet_report rep = {0};
  rep.struct_size = sizeof rep;
  int st = hev_fleet_run(ctx, fleet, out, o, &rep);
  if (st != status) fail_msg("expected status %d, got %d: %s", status, st, hev_last_error(ctx));
  CONTAINS(hev_last_error(ctx), needle);
  hev_context_destroy(ctx);
}

static void refused_inputs_say_why(void **state) {
  (void)state;
  char fleet[256], out[256];
  snprintf(fleet, sizeof fleet, "%s", path("fleet.csv"));
  snprintf(out, sizeof out, "%s", path("bad.csv"));
  hev_fleet_options o = options(1, 0);
  expect_fail(NULL, out, &o, HEV_ERR_ARG, "fleet_path must be a file name, got NULL");
  expect_fail(fleet, "", &o, HEV_ERR_ARG, "out_path must be a file name, got \"\"");
  expect_fail(fleet, fleet, &o, HEV_ERR_INCONSISTENT, "is the fleet file");
  expect_fail(fleet, out, NULL, HEV_ERR_ARG, "options must not be NULL");
  o.struct_size = 8;
  expect_fail(fleet, out, &o, HEV_ERR_ARG, "hev_fleet_options: struct_size 8 is smaller than");
  o = options(1, 0);
  o.format = 7;
  expect_fail(fleet, out, &o, HEV_ERR_RANGE, "format: must be an enum hev_fleet_format (0 csv, 1 jsonl), got 7");
  o = options(1, 0);
  o.n_cycles = o.n_procedures = 0;
  expect_fail(fleet, out, &o, HEV_ERR_ARG, "at least one procedure or cycle, got none");
  o = options(1, 0);
  o.n_cycles = -1;
  expect_fail(fleet, out, &o, HEV_ERR_ARG, "must be >= 0, got 1 and -1");
  o = options(1, 0);
  o.cycles = NULL;
  expect_fail(fleet, out, &o, HEV_ERR_ARG, "cycles: 1 names given with a NULL array");
  o = options(1, 0);
  o.charge_sustaining = 2;
  expect_fail(fleet, out, &o, HEV_ERR_RANGE, "charge_sustaining: must be 0 or 1, got 2");
  o = options(-1, 0);
  expect_fail(fleet, out, &o, HEV_ERR_RANGE, "jobs: must be within [1, 1024], or 0 for one per core, got -1");
  o = options(1, 1000001);
  expect_fail(fleet, out, &o, HEV_ERR_RANGE, "chunk_rows: must be within [1, 1000000], or 0 for 256, got 1000001");
  o = options(1, 0);
  o.resume = 3;
  expect_fail(fleet, out, &o, HEV_ERR_RANGE, "resume: must be 0 or 1, got 3");
  o = options(1, 0);
  o.part_count = 3;
  o.part_index = 3;
  expect_fail(fleet, out, &o, HEV_ERR_RANGE, "part_index: must be within [0, 2], got 3");
  o.part_count = 5000;
  expect_fail(fleet, out, &o, HEV_ERR_RANGE, "part_count: must be within [1, 4096], or 0 for no parts, got 5000");
  o = options(1, 0);
  static const char *nope[] = {"wltp3"};
  o.procedures = nope;
  expect_fail(fleet, out, &o, HEV_ERR_NOT_FOUND, "procedure 'wltp3': not one of wltp");
  o = options(1, 0);
  static const char *no_cycle[] = {"no_such_cycle.csv"};
  o.cycles = no_cycle;
  expect_fail(fleet, out, &o, HEV_ERR_IO, "cycle 'no_such_cycle.csv': no_such_cycle.csv: cannot open");
  o = options(1, 0);
  expect_fail(path("no_fleet.csv"), out, &o, HEV_ERR_IO, "no_fleet.csv: cannot open");
  write_file("nohead.csv", "id,vehicle\na,conventional\n");
  expect_fail(path("nohead.csv"), out, &o, HEV_ERR_PARSE, "the header needs the columns 'id' and 'base'; 'base' is missing");
  write_file("dup.csv", "id,base,mass_kg,mass_kg\n");
  expect_fail(path("dup.csv"), out, &o, HEV_ERR_PARSE, "column 'mass_kg' is given twice (columns 3 and 4)");
  write_file("quote.csv", "id,b\"ase\na,conventional\n");
  expect_fail(path("quote.csv"), out, &o, HEV_ERR_PARSE, "quote.csv:1: the header row: a quote in unquoted field 2");
  write_file("quote.csv", "id,\"base\n");
  expect_fail(path("quote.csv"), out, &o, HEV_ERR_PARSE, "quote.csv:2: unterminated quoted field");
  write_file("bad.csv", "");
  expect_fail(path("bad.csv"), path("other.csv"), &o, HEV_ERR_PARSE, "empty file, expected a header row");
  hev_fleet_report small = {4, 0, 0, 0, 0, 0, 0, 0};
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_fleet_run(ctx, fleet, out, &o, &small), HEV_ERR_ARG);
  CONTAINS(hev_last_error(ctx), "hev_fleet_report: struct_size 4 is smaller than");
  hev_context_destroy(ctx);
}

static void merge_refusals(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_fleet_merge(ctx, NULL, 2), HEV_ERR_ARG);
  CONTAINS(hev_last_error(ctx), "out_path must be a file name, got NULL");
  assert_int_equal(hev_fleet_merge(ctx, path("p2.csv"), 1), HEV_ERR_ARG);
  CONTAINS(hev_last_error(ctx), "part_count must be within [2, 4096], got 1");
  assert_int_equal(hev_fleet_merge(ctx, path("p2.csv"), 2), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "part 0 of 2: no journal");
  /* part 0 stopped after its first chunk: incomplete */
  hev_fleet_options o = options(1, 2);
  o.part_count = 2;
  stopper s = {0, 2, 0, 0};
  o.progress = stop_after;
  o.progress_user = &s;
  assert_int_equal(hev_fleet_run(ctx, path("fleet.csv"), path("p2.csv"), &o, NULL), HEV_ERR_ABORTED);
  assert_int_equal(s.last_total, 6); /* chunks 0, 2, 4 of 2 rows */
  assert_int_equal(hev_fleet_merge(ctx, path("p2.csv"), 2), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "part 0 of 2 is incomplete");
  hev_context_destroy(ctx);
}

/* Malformed lines among good ones: a stray quote, a quoted field over two
 * lines (good), a field over 64 KiB, a character after a closing quote on
 * the second line of a quoted field, a quote left open to the end. */
static void write_malformed_fleet(void) {
  static const char *const head =
      "id,base,mass_kg\n"
      "ok1,conventional,1600\n"
      "bad\"q,conventional,1600\n"
      "\"multi\nline\",conventional,1650\n"
      "ok2,conventional,1700\n"
      "big,";
  static const char *const tail =
      ",1\n"
      "ok3,conventional,1500\n"
      "q,\"a\nb\"z,1\n"
      "ok4,conventional,1600\n"
      "unterm,\"conventional,1600\n";
  size_t nh = strlen(head), nbig = 70000, nt = strlen(tail);
  char *text = malloc(nh + nbig + nt + 1);
  assert_non_null(text);
  memcpy(text, head, nh);
  memset(text + nh, 'y', nbig);
  memcpy(text + nh + nbig, tail, nt + 1);
  write_file("mal.csv", text);
  free(text);
}

static void run_mal(const char *out, const hev_fleet_options *o, hev_fleet_report *rep) {
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  rep->struct_size = sizeof *rep;
  int st = hev_fleet_run(ctx, path("mal.csv"), path(out), o, rep);
  if (st != HEV_OK) fail_msg("hev_fleet_run: %s", hev_last_error(ctx));
  hev_context_destroy(ctx);
}

/* Lines end at LF, CR or CRLF, as libcsv ends rows: a malformed row's
 * message names its physical line with any of them. */
static void line_numbers_with_cr_and_crlf(void **state) {
  (void)state;
  static const char *const eol[] = {"\n", "\r", "\r\n"};
  for (size_t e = 0; e < sizeof eol / sizeof eol[0]; e++) {
    char text[512];
    snprintf(text, sizeof text, "id,base,mass_kg%sok1,conventional,1600%s%sbad\"q,conventional,1600%sok2,conventional,1700%s",
             eol[e], eol[e], eol[e], eol[e], eol[e]);
    write_file("cr.csv", text);
    hev_context *ctx;
    assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
    hev_fleet_options o = options(1, 0);
    hev_fleet_report rep = {0};
    rep.struct_size = sizeof rep;
    assert_int_equal(hev_fleet_run(ctx, path("cr.csv"), path("cr_out.csv"), &o, &rep), HEV_OK);
    hev_context_destroy(ctx);
    assert_int_equal(rep.rows, 3);
    char *out = read_file(path("cr_out.csv"), NULL);
    assert_non_null(out);
    char buf[1024];
    /* the blank line counts: the bad row is on line 4 */
    CONTAINS(line_of(out, 2, ",us06,", buf, sizeof buf), "row 2, line 4: malformed CSV: a quote in unquoted field 1");
    CONTAINS(line_of(out, 1, ",us06,", buf, sizeof buf), ",ok,,");
    CONTAINS(line_of(out, 3, ",us06,", buf, sizeof buf), ",ok,,");
    free(out);
  }
}

/* Each malformed row is one row with status parse naming its row, its id
 * when it was read and its lines; the rows after it all run; the same bytes
 * for any threads and chunks, stopped and resumed, and in parts. */
static void malformed_lines_fail_their_rows_only(void **state) {
  (void)state;
  write_malformed_fleet();
  hev_fleet_report r1 = {0}, r2 = {0}, r4 = {0};
  hev_fleet_options o = options(1, 1);
  run_mal("mal1.csv", &o, &r1);
  o = options(2, 3);
  run_mal("mal2.csv", &o, &r2);
  o = options(4, 0);
  run_mal("mal4.csv", &o, &r4);
  assert_same_file(path("mal1.csv"), path("mal2.csv"));
  assert_same_file(path("mal1.csv"), path("mal4.csv"));
  assert_int_equal(r1.rows, 9);
  assert_int_equal(r1.results, 18);
  assert_int_equal(r1.results_failed, 8);
  assert_int_equal(r1.first_failed_row, 2);

  char *text = read_file(path("mal1.csv"), NULL);
  assert_non_null(text);
  char buf[4096];
  static const struct {
    int row;
    const char *head, *needle;
  } bad[] = {
      {2, "2,,,", "row 2, line 3: malformed CSV: a quote in unquoted field 1 (quote the field and double its quotes)"},
      {5, "5,big,,", "row 5 (id 'big'), line 7: malformed CSV: field 2 is longer than 65536 bytes"},
      {7, "7,q,,", "row 7 (id 'q'), lines 9-10: malformed CSV: 'z' after the closing quote of field 2"},
      {9, "9,unterm,,", "row 9 (id 'unterm'), line 12: malformed CSV: quoted field 2 is not closed by the end of the file"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
    for (int k = 0; k < 2; k++) {
      const char *l = line_of(text, bad[i].row, k ? "hwfet,," : ",us06,", buf, sizeof buf);
      assert_int_equal(strncmp(l, bad[i].head, strlen(bad[i].head)), 0);
      CONTAINS(l, ",parse,");
      CONTAINS(l, bad[i].needle);
    }
  static const int good[] = {1, 4, 6, 8};
  for (size_t i = 0; i < sizeof good / sizeof good[0]; i++)
    for (int k = 0; k < 2; k++) CONTAINS(line_of(text, good[i], k ? "hwfet,," : ",us06,", buf, sizeof buf), ",ok,,");
  /* a line break in quotes is data, not a line end to resynchronise at */
  CONTAINS(text, "\n3,\"multi\nline\",conventional,hwfet,,ok,,");
  CONTAINS(text, "\n3,\"multi\nline\",conventional,,us06,ok,,");
  free(text);

  /* stopped after two chunks of 2 rows (the progress count has the bad
   * rows too), resumed: the same bytes, the bad rows once */
  o = options(2, 2);
  stopper s = {0, 3, 0, 0};
  o.progress = stop_after;
  o.progress_user = &s;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_fleet_report rep = {0};
  rep.struct_size = sizeof rep;
  assert_int_equal(hev_fleet_run(ctx, path("mal.csv"), path("malstop.csv"), &o, &rep), HEV_ERR_ABORTED);
  assert_int_equal(s.last_done, 4);
  assert_int_equal(s.last_total, 9);
  o.progress = NULL;
  o.resume = 1;
  o.jobs = 1;
  assert_int_equal(hev_fleet_run(ctx, path("mal.csv"), path("malstop.csv"), &o, &rep), HEV_OK);
  assert_int_equal(rep.rows_resumed, 4);
  assert_int_equal(rep.results, 10);
  assert_same_file(path("mal1.csv"), path("malstop.csv"));

  /* two parts joined */
  o = options(1, 2);
  o.part_count = 2;
  for (int32_t part = 0; part < 2; part++) {
    o.part_index = part;
    assert_int_equal(hev_fleet_run(ctx, path("mal.csv"), path("malp.csv"), &o, NULL), HEV_OK);
  }
  assert_int_equal(hev_fleet_merge(ctx, path("malp.csv"), 2), HEV_OK);
  assert_same_file(path("mal1.csv"), path("malp.csv"));
  hev_context_destroy(ctx);
}

/* The output, or a file the run makes next to it, naming the fleet file by
 * another spelling or through a link is refused, and the input is left as
 * it was. */
static void output_over_the_fleet_file_is_refused(void **state) {
  (void)state;
  static const char *const victim = "id,base\nv1,conventional\n";
  write_file("victim.csv", victim);
  assert_int_equal(symlink("victim.csv", path("victim.link")), 0);
  char fleet[256], dotted[300], linked[256], msg[700];
  snprintf(fleet, sizeof fleet, "%s", path("victim.csv"));
  snprintf(dotted, sizeof dotted, "%s/./victim.csv", dir);
  snprintf(linked, sizeof linked, "%s", path("victim.link"));
  hev_fleet_options o = options(1, 0);
  snprintf(msg, sizeof msg, "the output %s is the fleet file %s: writing it would destroy the input", dotted, fleet);
  expect_fail(fleet, dotted, &o, HEV_ERR_INCONSISTENT, msg);
  snprintf(msg, sizeof msg, "the output %s is the fleet file %s", linked, fleet);
  expect_fail(fleet, linked, &o, HEV_ERR_INCONSISTENT, msg);
  snprintf(msg, sizeof msg, "the output %s is the fleet file %s", fleet, linked);
  expect_fail(linked, fleet, &o, HEV_ERR_INCONSISTENT, msg);
  /* the work file and the part file named after the output */
  write_file("v.csv.partial", victim);
  expect_fail(path("v.csv.partial"), path("v.csv"), &o, HEV_ERR_INCONSISTENT, "its work file");
  write_file("v.csv.part-1-of-2", victim);
  o.part_count = 2;
  o.part_index = 1;
  expect_fail(path("v.csv.part-1-of-2"), path("v.csv"), &o, HEV_ERR_INCONSISTENT, "its part file");
  static const char *const names[] = {"victim.csv", "v.csv.partial", "v.csv.part-1-of-2"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    char *text = read_file(path(names[i]), NULL);
    assert_non_null(text);
    assert_string_equal(text, victim);
    free(text);
  }
}

/* The output (caller frees) of fleet file `name` holding `text`, run
 * into `out` with options o on one thread. */
static char *small_fleet_output(const char *name, const char *text, const char *out, hev_fleet_options o) {
  write_file(name, text);
  o.jobs = 1;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_fleet_report rep = {0};
  rep.struct_size = sizeof rep;
  int st = hev_fleet_run(ctx, path(name), path(out), &o, &rep);
  if (st != HEV_OK) fail_msg("hev_fleet_run: %s", hev_last_error(ctx));
  hev_context_destroy(ctx);
  char *result = read_file(path(out), NULL);
  assert_non_null(result);
  return result;
}

/* A failed procedure's message names the procedure once: the row's prefix
 * and the procedure's own ("phev-wltp: ...") are not both written; a row
 * of one field says "1 field". */
static void a_failed_procedure_is_named_once(void **state) {
  (void)state;
  static const char *procs[] = {"phev-wltp"};
  hev_fleet_options o = HEV_FLEET_OPTIONS_INIT;
  o.procedures = procs;
  o.n_procedures = 1;
  char *text = small_fleet_output("proc_fleet.csv", "id,base\nhev,parallel-full-suv\nlonely\n", "proc.csv", o);
  CONTAINS(text, "row 1 (id 'hev'), phev-wltp: the vehicle is not charged off-vehicle");
  assert_null(strstr(text, "phev-wltp: phev-wltp:"));
  CONTAINS(text, "row 2 (id 'lonely'): 1 field, the header has 2"); /* and a row of one field is one field */
  free(text);
}

/* A rule between keys broken by a row names the row's column and value
 * when the message's key is one of the row's columns. */
static void a_rule_between_keys_names_its_column(void **state) {
  (void)state;
  static const char *cycles[] = {"us06"};
  hev_fleet_options o = HEV_FLEET_OPTIONS_INIT;
  o.cycles = cycles;
  o.n_cycles = 1;
  char *text =
      small_fleet_output("rule_fleet.csv", "id,base,battery.soc_min\nlow,parallel-full-suv,0.95\n", "rule.csv", o);
  CONTAINS(text, "row 1 (id 'low'), column 'battery.soc_min' = '0.95': battery.soc_min: must be below "
                 "battery.soc_max (0.7), got 0.95");
  free(text);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(same_output_for_any_threads_and_chunks),
      cmocka_unit_test(bad_rows_are_reported_and_good_ones_finished),
      cmocka_unit_test(rows_equal_direct_runs),
      cmocka_unit_test(parts_merge_to_the_single_output),
      cmocka_unit_test(stopped_runs_resume_to_the_same_bytes),
      cmocka_unit_test(resume_refuses_another_run),
      cmocka_unit_test(allocations_through_the_context),
      cmocka_unit_test(every_failed_allocation_is_freed),
      cmocka_unit_test(refused_inputs_say_why),
      cmocka_unit_test(merge_refusals),
      cmocka_unit_test(malformed_lines_fail_their_rows_only),
      cmocka_unit_test(line_numbers_with_cr_and_crlf),
      cmocka_unit_test(output_over_the_fleet_file_is_refused),
      cmocka_unit_test(a_failed_procedure_is_named_once),
      cmocka_unit_test(a_rule_between_keys_names_its_column),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
