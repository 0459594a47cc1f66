/* Driving cycles: built-in tables against the regulation's own checksums
 * and the distances of lib/data/cycles/README.md, the step convention by
 * hand, CSV and array input with every rejection, and memory ownership.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cycle/cycle.h"
#include "hevsim/hevsim.h"

#define KMH (1.0 / 3.6)
#define MPH 0.44704 /* m/s, exact by definition */

/* ------------------------------------------------------------- helpers */

/* |a - b| <= eps in double precision (cmocka 1.1.5 compares floats only);
 * NaN always fails. */
#define assert_near(a, b, eps) near_impl((a), (b), (eps), #a, __FILE__, __LINE__)

static void near_impl(double a, double b, double eps, const char *expr, const char *file,
                      int line) {
  if (fabs(a - b) <= eps) return;
  print_error("%s = %.17g, expected %.17g +- %g\n", expr, a, b, eps);
  _fail(file, line);
}

/* Fixtures live in $HEVSIM_TEST_DATA/cycles (set by ctest); when the test
 * is run by hand, next to this source file (CMake compiles it by its
 * absolute path). */
static void fixture(char *buf, size_t size, const char *name) {
  const char *dir = getenv("HEVSIM_TEST_DATA");
  if (dir) {
    snprintf(buf, size, "%s/cycles/%s", dir, name);
    return;
  }
  const char *src = __FILE__, *cut = strstr(src, "unit/test_cycle.c");
  if (!cut) fail_msg("HEVSIM_TEST_DATA is not set");
  snprintf(buf, size, "%.*sdata/cycles/%s", (int)(cut - src), src, name);
}

static hev_cycle_info info_of(const hev_cycle *c) {
  hev_cycle_info info = HEV_CYCLE_INFO_INIT;
  assert_int_equal(hev_cycle_get_info(c, &info), HEV_OK);
  return info;
}

static hev_phase_info phase_of(const hev_cycle *c, int32_t i) {
  hev_phase_info ph = HEV_PHASE_INFO_INIT;
  assert_int_equal(hev_cycle_get_phase(c, i, &ph), HEV_OK);
  return ph;
}

static double speed_at(const hev_cycle *c, int32_t i) {
  double t, v, s;
  assert_int_equal(hev_cycle_get_sample(c, i, &t, &v, &s), HEV_OK);
  return v;
}

static void assert_contains(const char *text, const char *needle) {
  if (!strstr(text, needle)) fail_msg("message \"%s\" lacks \"%s\"", text, needle);
}

/* Counts live blocks; fails every allocation from number fail_at on. */
typedef struct counter {
  long live;
  long calls;
  long fail_at; /* -1: never */
} counter;

static void *count_alloc(void *opaque, size_t size) {
  counter *k = opaque;
  if (k->fail_at >= 0 && k->calls >= k->fail_at) return NULL;
  k->calls++;
  void *p = malloc(size);
  if (p) k->live++;
  return p;
}

static void count_free(void *opaque, void *ptr) {
  counter *k = opaque;
  if (!ptr) return;
  k->live--;
  free(ptr);
}

static hev_context *counting_context(counter *k) {
  hev_allocator a = {sizeof(hev_allocator), count_alloc, count_free, k};
  k->live = k->calls = 0;
  k->fail_at = -1;
  hev_context *ctx = NULL;
  assert_int_equal(hev_context_create(&a, &ctx), HEV_OK);
  return ctx;
}

/* ------------------------------------------------- built-in references */

/* lib/data/cycles/README.md: durations, Table A1/13 checksums (sum of the
 * 1 Hz speeds of the phase, km/h), distances (0.1 m) and v_max (km/h). */
typedef struct phase_ref {
  const char *name;
  double t0, t1, checksum_kmh, distance_m, vmax_kmh;
} phase_ref;

typedef struct wltc_ref {
  const char *name;
  int32_t n_samples;
  double duration_s, distance_m, vmax_kmh;
  int32_t n_phases;
  phase_ref ph[4];
} wltc_ref;

static const wltc_ref wltc_refs[] = {
    {"wltc3b", 1801, 1800, 23266.3, 131.3, 4,
     {{"low", 0, 589, 11140.3, 3094.5, 56.5},
      {"medium", 589, 1022, 17121.2, 4755.9, 76.6},
      {"high", 1022, 1477, 25782.2, 7161.7, 97.4},
      {"extra_high", 1477, 1800, 29714.9, 8254.1, 131.3}}},
    {"wltc3a", 1801, 1800, 23193.6, 131.3, 4,
     {{"low", 0, 589, 11140.3, 3094.5, 56.5},
      {"medium", 589, 1022, 16995.7, 4721.0, 76.6},
      {"high", 1022, 1477, 25646.0, 7123.9, 97.4},
      {"extra_high", 1477, 1800, 29714.9, 8254.1, 131.3}}},
    {"wltc2", 1801, 1800, 22649.1, 123.1, 4,
     {{"low", 0, 589, 11162.2, 3100.6, 51.4},
      {"medium", 589, 1022, 17054.3, 4737.3, 74.7},
      {"high", 1022, 1477, 24450.6, 6791.8, 85.2},
      {"extra_high", 1477, 1800, 28869.8, 8019.4, 123.1}}},
    {"wltc1", 1612, 1611, 11427.7, 64.4, 3,
     {{"low", 0, 589, 11988.4, 3330.1, 49.1},
      {"medium", 589, 1022, 17162.8, 4767.4, 64.4},
      {"low_2", 1022, 1611, 11988.4, 3330.1, 49.1}}},
};

/* Largest and smallest 1 s accelerations (README, to 0.001 m/s^2). */
static void assert_accel_range(const hev_cycle *c, double amax, double amin) {
  double hi = -1e9, lo = 1e9;
  for (int32_t k = 0; k + 1 < c->n; k++) {
    double a;
    hev__cycle_step(c, k, NULL, NULL, &a, NULL);
    if (a > hi) hi = a;
    if (a < lo) lo = a;
  }
  assert_near(hi, amax, 0.0005);
  assert_near(lo, amin, 0.0005);
}

/* The step convention integrates to the trapezoid distance. */
static void assert_steps_sum_to_distance(const hev_cycle *c) {
  double d = 0.0;
  for (int32_t k = 0; k + 1 < c->n; k++) {
    double dt, v;
    hev__cycle_step(c, k, &dt, &v, NULL, NULL);
    d += v * dt;
  }
  assert_near(d, info_of(c).distance_m, 1e-9 * d);
}

static void test_wltc(void **state) {
  (void)state;
  for (size_t r = 0; r < sizeof wltc_refs / sizeof wltc_refs[0]; r++) {
    const wltc_ref *ref = &wltc_refs[r];
    hev_cycle *c = NULL;
    assert_int_equal(hev_cycle_builtin(NULL, ref->name, &c), HEV_OK);
    hev_cycle_info info = info_of(c);
    assert_string_equal(info.name, ref->name);
    assert_int_equal(info.n_samples, ref->n_samples);
    assert_int_equal(info.n_phases, ref->n_phases);
    assert_near(info.duration_s, ref->duration_s, 0.0);
    assert_near(info.distance_m, ref->distance_m, 0.05);
    assert_near(info.max_speed_mps, ref->vmax_kmh * KMH, 1e-9);
    assert_near(info.mean_speed_mps, info.distance_m / ref->duration_s, 1e-12);
    for (int32_t p = 0; p < ref->n_phases; p++) {
      const phase_ref *pr = &ref->ph[p];
      hev_phase_info ph = phase_of(c, p);
      assert_string_equal(ph.name, pr->name);
      assert_near(ph.t_start_s, pr->t0, 0.0);
      assert_near(ph.t_end_s, pr->t1, 0.0);
      assert_int_equal(ph.first_sample, (int32_t)pr->t0); /* 1 Hz from t = 0 */
      assert_int_equal(ph.last_sample, (int32_t)pr->t1);
      assert_near(ph.distance_m, pr->distance_m, 0.05);
      assert_near(ph.distance_m, hev__cycle_distance(c, ph.first_sample, ph.last_sample),
                          0.0);
      /* Table A1/13 lists the rows of a phase as seconds t0 + 1 .. t1
       * (0 .. 589 for the first). */
      double sum = 0.0, vmax = 0.0;
      for (int32_t i = p == 0 ? 0 : ph.first_sample + 1; i <= ph.last_sample; i++) {
        double v = speed_at(c, i);
        sum += v * 3.6;
        if (v > vmax) vmax = v;
      }
      assert_near(sum, pr->checksum_kmh, 1e-6);
      assert_near(vmax, pr->vmax_kmh * KMH, 1e-9);
    }
    assert_steps_sum_to_distance(c);
    hev_cycle_destroy(c);
  }
}

static void test_wltc3b_reference(void **state) {
  (void)state;
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_builtin(NULL, "wltc3b", &c), HEV_OK);
  hev_cycle_info info = info_of(c);
  assert_near(info.distance_m / 1000.0, 23.266, 0.001);
  /* v_max 131.3 km/h at t = 1724. */
  assert_near(speed_at(c, 1724), 131.3 * KMH, 1e-12);
  assert_accel_range(c, 1.667, -1.500);
  hev_cycle_destroy(c);

  assert_int_equal(hev_cycle_builtin(NULL, "wltc2", &c), HEV_OK);
  assert_accel_range(c, 0.972, -1.111);
  hev_cycle_destroy(c);
  assert_int_equal(hev_cycle_builtin(NULL, "wltc1", &c), HEV_OK);
  assert_accel_range(c, 0.806, -1.111);
  hev_cycle_destroy(c);
}

/* GTR 15 Table A1/7 (Low3): 0.2 km/h at 12 s, 1.7 km/h at 13 s. By hand:
 * dt = 1 s, mean speed 0.95 km/h = 0.263889 m/s, a = 1.5 / 3.6 m/s^2. */
static void test_step_by_hand(void **state) {
  (void)state;
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_builtin(NULL, "wltc3b", &c), HEV_OK);
  double dt, v, a, s;
  hev__cycle_step(c, 12, &dt, &v, &a, &s);
  assert_near(dt, 1.0, 0.0);
  assert_near(v, 0.263888889, 1e-9);
  assert_near(a, 0.416666667, 1e-9);
  assert_near(s, 0.0, 0.0);
  /* Outside 0..n-2: zeros, never a read past the arrays. */
  hev__cycle_step(c, 1800, &dt, &v, &a, &s);
  assert_near(dt, 0.0, 0.0);
  hev__cycle_step(c, -1, &dt, &v, &a, &s);
  assert_near(dt, 0.0, 0.0);
  assert_near(hev__cycle_distance(c, 5, 5), 0.0, 0.0);
  hev_cycle_destroy(c);
}

static void test_nedc(void **state) {
  (void)state;
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_builtin(NULL, "nedc", &c), HEV_OK);
  hev_cycle_info info = info_of(c);
  assert_int_equal(info.n_samples, 1181);
  assert_near(info.duration_s, 1180.0, 0.0);
  assert_near(info.distance_m, 11013.2, 0.05);
  assert_near(info.max_speed_mps, 120.0 * KMH, 1e-9);
  assert_near(speed_at(c, 1116), 120.0 * KMH, 1e-9);
  assert_int_equal(info.n_phases, 2);
  hev_phase_info udc = phase_of(c, 0), eudc = phase_of(c, 1);
  assert_string_equal(udc.name, "udc");
  assert_near(udc.t_end_s, 780.0, 0.0);
  assert_near(udc.distance_m, 4058.3, 0.05);
  assert_string_equal(eudc.name, "eudc");
  assert_near(eudc.t_start_s, 780.0, 0.0);
  assert_near(eudc.t_end_s, 1180.0, 0.0);
  assert_near(eudc.distance_m, 6954.9, 0.05);
  /* The UDC is four ECE 15 of 3652.5 km/h s each (hand check, README). */
  assert_near(udc.distance_m, 4.0 * 3652.5 / 3.6, 0.05);
  assert_steps_sum_to_distance(c);
  hev_cycle_destroy(c);
}

/* EPA figures: README distances in km to 0.1 m, speeds in 0.1 mph. */
static void test_us_cycles(void **state) {
  (void)state;
  hev_cycle *c = NULL;
  const double tol = 0.0501; /* the README's 4th decimal of a km */

  assert_int_equal(hev_cycle_builtin(NULL, "udds", &c), HEV_OK);
  hev_cycle_info info = info_of(c);
  assert_int_equal(info.n_samples, 1370);
  assert_near(info.duration_s, 1369.0, 0.0);
  assert_near(info.distance_m, 11990.2, tol);
  assert_near(info.max_speed_mps, 56.7 * MPH, 1e-9);
  assert_near(speed_at(c, 240), 56.7 * MPH, 1e-9);
  assert_near(info.mean_speed_mps / MPH, 19.59, 0.005); /* EPA: 19.59 mph */
  assert_int_equal(info.n_phases, 2);
  assert_string_equal(phase_of(c, 0).name, "bag1");
  assert_near(phase_of(c, 0).t_end_s, 505.0, 0.0);
  assert_near(phase_of(c, 0).distance_m, 5779.2, 0.05);
  assert_string_equal(phase_of(c, 1).name, "bag2");
  assert_near(phase_of(c, 1).t_end_s, 1369.0, 0.0);
  assert_near(phase_of(c, 1).distance_m, 6211.0, 0.05);
  assert_steps_sum_to_distance(c);
  hev_cycle_destroy(c);

  assert_int_equal(hev_cycle_builtin(NULL, "ftp75", &c), HEV_OK);
  info = info_of(c);
  assert_int_equal(info.n_samples, 1875);
  assert_near(info.duration_s, 1874.0, 0.0);
  assert_near(info.distance_m, 17769.4, tol);
  assert_int_equal(info.n_phases, 3);
  const char *bags[] = {"bag1", "bag2", "bag3"};
  const double bag_t[] = {0, 505, 1369, 1874}, bag_d[] = {5779.2, 6211.0, 5779.2};
  for (int32_t p = 0; p < 3; p++) {
    hev_phase_info ph = phase_of(c, p);
    assert_string_equal(ph.name, bags[p]);
    assert_near(ph.t_start_s, bag_t[p], 0.0);
    assert_near(ph.t_end_s, bag_t[p + 1], 0.0);
    assert_near(ph.distance_m, bag_d[p], 0.05);
  }
  hev_cycle_destroy(c);

  assert_int_equal(hev_cycle_builtin(NULL, "hwfet", &c), HEV_OK);
  info = info_of(c);
  assert_int_equal(info.n_samples, 766);
  assert_near(info.duration_s, 765.0, 0.0);
  assert_near(info.distance_m, 16506.5, tol);
  assert_near(info.max_speed_mps, 59.9 * MPH, 1e-9);
  assert_int_equal(info.n_phases, 0);
  hev_phase_info ph = HEV_PHASE_INFO_INIT;
  assert_int_equal(hev_cycle_get_phase(c, 0, &ph), HEV_ERR_ARG);
  hev_cycle_destroy(c);

  assert_int_equal(hev_cycle_builtin(NULL, "us06", &c), HEV_OK);
  info = info_of(c);
  assert_int_equal(info.n_samples, 601);
  assert_near(info.duration_s, 600.0, 0.0);
  assert_near(info.distance_m, 12887.6, tol);
  assert_near(info.max_speed_mps, 80.3 * MPH, 1e-9);
  assert_int_equal(info.n_phases, 0);
  assert_accel_range(c, 3.755, -3.085);
  hev_cycle_destroy(c);
}

static void test_builtin_names(void **state) {
  (void)state;
  const char *names[] = {"wltc1", "wltc2", "wltc3a", "wltc3b", "nedc",
                         "udds",  "ftp75", "hwfet",  "us06"};
  assert_int_equal(hev_cycle_builtin_count(), 9);
  for (int32_t i = 0; i < 9; i++) {
    assert_string_equal(hev_cycle_builtin_name(i), names[i]);
    hev_cycle *c = NULL;
    assert_int_equal(hev_cycle_builtin(NULL, names[i], &c), HEV_OK);
    assert_string_equal(info_of(c).name, names[i]);
    /* Built-in cycles are flat. */
    for (int32_t k = 0; k + 1 < c->n; k++) assert_near(c->step_slope_percent[k], 0.0, 0.0);
    hev_cycle_destroy(c);
  }
  assert_null(hev_cycle_builtin_name(-1));
  assert_null(hev_cycle_builtin_name(9));
}

static void test_builtin_unknown(void **state) {
  (void)state;
  counter k;
  hev_context *ctx = counting_context(&k);
  hev_cycle *c = (hev_cycle *)&k; /* must be reset to NULL */
  assert_int_equal(hev_cycle_builtin(ctx, "wltc4", &c), HEV_ERR_NOT_FOUND);
  assert_null(c);
  assert_contains(hev_last_error(ctx), "'wltc4'");
  assert_contains(hev_last_error(ctx), "wltc3b");
  assert_int_equal(hev_cycle_builtin(NULL, "WLTC3B", &c), HEV_ERR_NOT_FOUND);
  /* A success clears the previous message. */
  assert_int_equal(hev_cycle_builtin(ctx, "nedc", &c), HEV_OK);
  assert_string_equal(hev_last_error(ctx), "");
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
  assert_int_equal(k.live, 0);
}

/* ----------------------------------------------------------------- CSV */

static hev_cycle *load_ok(const char *name) {
  char path[1024];
  fixture(path, sizeof path, name);
  hev_context *ctx = NULL;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_cycle *c = NULL;
  int st = hev_cycle_from_csv(ctx, path, &c);
  if (st != HEV_OK) fail_msg("%s: status %d: %s", name, st, hev_last_error(ctx));
  hev_context_destroy(ctx);
  return c;
}

static void test_csv_kmh(void **state) {
  (void)state;
  hev_cycle *c = load_ok("good_kmh.csv");
  hev_cycle_info info = info_of(c);
  assert_string_equal(info.name, "good_kmh.csv");
  assert_int_equal(info.n_samples, 5);
  assert_int_equal(info.n_phases, 0);
  assert_near(info.duration_s, 5.0, 0.0);
  /* 0, 1, 2, 2, 0 m/s at 0, 1, 2, 4, 5 s: 0.5 + 1.5 + 4 + 1 = 7 m. */
  assert_near(info.distance_m, 7.0, 1e-12);
  assert_near(info.max_speed_mps, 2.0, 1e-15);
  assert_near(info.mean_speed_mps, 1.4, 1e-12);
  double t, v, s;
  assert_int_equal(hev_cycle_get_sample(c, 3, &t, &v, &s), HEV_OK);
  assert_near(t, 4.0, 0.0);
  assert_near(v, 2.0, 1e-15);
  assert_near(s, 0.0, 0.0);
  double dt, vm, a, sl;
  hev__cycle_step(c, 2, &dt, &vm, &a, &sl);
  assert_near(dt, 2.0, 0.0);
  assert_near(vm, 2.0, 1e-15);
  assert_near(a, 0.0, 1e-15);
  hev__cycle_step(c, 3, &dt, &vm, &a, &sl);
  assert_near(vm, 1.0, 1e-15);
  assert_near(a, -2.0, 1e-15);
  assert_near(sl, 0.0, 0.0);
  hev_cycle_destroy(c);
}

/* CRLF, a blank line, a quoted number, spaces around fields, no final
 * newline: 0, 1, 2, 0 m/s at 1 s steps = 0.5 + 1.5 + 1 = 3 m. */
static void test_csv_crlf(void **state) {
  (void)state;
  hev_cycle *c = load_ok("good_crlf.csv");
  hev_cycle_info info = info_of(c);
  assert_int_equal(info.n_samples, 4);
  assert_near(info.distance_m, 3.0, 1e-12);
  hev_cycle_destroy(c);
  /* A UTF-8 byte-order mark before the header is skipped. */
  c = load_ok("good_bom.csv");
  assert_int_equal(info_of(c).n_samples, 2);
  assert_near(info_of(c).distance_m, 0.5, 1e-15);
  hev_cycle_destroy(c);
}

/* Columns in any order; the step slope is the mean of its two samples:
 * (2 + 4) / 2 = 3, (4 - 1) / 2 = 1.5. */
static void test_csv_slope_column(void **state) {
  (void)state;
  hev_cycle *c = load_ok("good_slope_reordered.csv");
  assert_int_equal(c->n, 3);
  double t, v, s, sl;
  assert_int_equal(hev_cycle_get_sample(c, 2, &t, &v, &s), HEV_OK);
  assert_near(t, 2.0, 0.0);
  assert_near(v, 2.0, 1e-15);
  assert_near(s, -1.0, 0.0);
  hev__cycle_step(c, 0, NULL, NULL, NULL, &sl);
  assert_near(sl, 3.0, 1e-15);
  hev__cycle_step(c, 1, NULL, NULL, NULL, &sl);
  assert_near(sl, 1.5, 1e-15);
  hev_cycle_destroy(c);
}

/* Hand-computed from the altitude profile (3-4-5 triangles):
 *  step 0: ds = 5 m,   dh = +3   -> 100 * 3 / 4     = 75 %
 *  step 1: ds = 2.5 m, dh = +1.5 -> 100 * 1.5 / 2   = 75 %
 *  step 2: standstill (dh = 0.2 m of noise ignored)  = 75 % (previous step)
 *  step 3: dt = 2 s, ds = 10 m, dh = -6 -> -6 / 8    = -75 %
 *  step 4: ds = 10 m, dh = 0                          = 0 % */
static void test_csv_altitude(void **state) {
  (void)state;
  hev_cycle *c = load_ok("alt_345.csv");
  const double expect[] = {75.0, 75.0, 75.0, -75.0, 0.0};
  assert_int_equal(c->n, 6);
  for (int32_t k = 0; k < 5; k++) {
    double sl;
    hev__cycle_step(c, k, NULL, NULL, NULL, &sl);
    assert_near(sl, expect[k], 1e-9);
    double s;
    assert_int_equal(hev_cycle_get_sample(c, k, NULL, NULL, &s), HEV_OK);
    assert_near(s, expect[k], 1e-9); /* sample k: the step it starts */
  }
  double s_last;
  assert_int_equal(hev_cycle_get_sample(c, 5, NULL, NULL, &s_last), HEV_OK);
  assert_near(s_last, 0.0, 1e-9);
  /* Speeds are m/s as given: ds = 5 + 2.5 + 0 + 10 + 10 m. */
  assert_near(info_of(c).distance_m, 27.5, 1e-12);
  hev_cycle_destroy(c);

  /* A first step at standstill gets 0 %; then ds = 1 m, dh = 0.6 -> 75 %. */
  c = load_ok("alt_standstill_start.csv");
  const double expect2[] = {0.0, 75.0, 0.0};
  for (int32_t k = 0; k < 3; k++) {
    double sl;
    hev__cycle_step(c, k, NULL, NULL, NULL, &sl);
    assert_near(sl, expect2[k], 1e-9);
  }
  hev_cycle_destroy(c);
}

typedef struct csv_case {
  const char *file;
  int status;
  const char *needle[3];
} csv_case;

/* Each message names the file, the line (and field, where there is one)
 * and the offending value or rule. */
static const csv_case csv_cases[] = {
    {"err_time_decreasing.csv", HEV_ERR_CYCLE,
     {"err_time_decreasing.csv:6:1 (time_s)", "time must increase strictly", "got 3 after 4"}},
    {"err_time_repeated.csv", HEV_ERR_CYCLE,
     {"err_time_repeated.csv:4:1 (time_s)", "got 1 after 1", NULL}},
    {"err_negative_speed.csv", HEV_ERR_CYCLE,
     {"err_negative_speed.csv:4:2 (speed_kmh)", "speed must be >= 0", "got -3.6"}},
    {"err_nan.csv", HEV_ERR_PARSE, {"err_nan.csv:4:2 (speed_kmh)", "finite", "got nan"}},
    {"err_inf.csv", HEV_ERR_PARSE, {"err_inf.csv:5:2 (speed_kmh)", "finite", "got inf"}},
    {"err_hex.csv", HEV_ERR_PARSE, {"err_hex.csv:3:1 (time_s)", "not a decimal number", "'0x1A'"}},
    {"err_underflow.csv", HEV_ERR_PARSE,
     {"err_underflow.csv:3:2 (speed_kmh)", "1e-400 is below the smallest nonzero number read (2.2250738585072014e-308)",
      "write 0 for zero"}},
    {"err_not_decimal.csv", HEV_ERR_PARSE, {"err_not_decimal.csv:3:2 (speed_kmh)", "not a decimal number", "'1.5.5'"}},
    {"err_not_number.csv", HEV_ERR_PARSE,
     {"err_not_number.csv:3:2 (speed_kmh)", "not a number", "'fast'"}},
    {"err_empty_field.csv", HEV_ERR_PARSE, {"err_empty_field.csv:3:2 (speed_kmh)", "empty field", NULL}},
    {"err_missing_speed.csv", HEV_ERR_PARSE,
     {"err_missing_speed.csv:1:", "missing speed column", "speed_kmh or speed_mps"}},
    {"err_missing_time.csv", HEV_ERR_PARSE, {"err_missing_time.csv:1:", "missing column time_s", NULL}},
    {"err_unknown_column.csv", HEV_ERR_PARSE,
     {"err_unknown_column.csv:1:3 (gear)", "unknown column", NULL}},
    {"err_duplicate_column.csv", HEV_ERR_PARSE,
     {"err_duplicate_column.csv:1:3 (time_s)", "duplicate column", "also field 1"}},
    {"err_two_speeds.csv", HEV_ERR_PARSE,
     {"err_two_speeds.csv:1:3 (speed_mps)", "conflicts with speed_kmh (field 2)", NULL}},
    {"err_field_count.csv", HEV_ERR_PARSE,
     {"err_field_count.csv:4:3", "expected 2 fields (time_s, speed_kmh)", "got 3"}},
    {"err_short_row.csv", HEV_ERR_PARSE,
     {"err_short_row.csv:3:2 (speed_kmh)", "missing field", "got 1"}},
    {"err_long_field.csv", HEV_ERR_PARSE, {"err_long_field.csv:3:", "longer than 1024 bytes", NULL}},
    {"err_altitude.csv", HEV_ERR_CYCLE,
     {"err_altitude.csv:4:3 (altitude_m)", "altitude changes by 6 m over 5 m travelled",
      "since line 3"}},
    {"err_one_sample.csv", HEV_ERR_CYCLE,
     {"err_one_sample.csv:1:", "at least 2 samples", "got 1"}},
    {"err_empty.csv", HEV_ERR_PARSE, {"err_empty.csv:1:", "empty file", NULL}},
    /* the limits hev_step accepts, checked when the cycle is made */
    {"err_too_fast.csv", HEV_ERR_CYCLE,
     {"err_too_fast.csv:3:2 (speed_kmh)", "at most 150 m/s (540 km/h)", "got 600"}},
    {"err_long_step.csv", HEV_ERR_CYCLE,
     {"err_long_step.csv:3:1 (time_s)", "at most 3600 s", "got 5000"}},
    {"err_acceleration.csv", HEV_ERR_CYCLE,
     {"err_acceleration.csv:3:2 (speed_mps)", "within +-50 m/s^2", "got 60 m/s^2"}},
    /* a sample's slope, as given (its step's mean, (0 + 300) / 2, was quoted before) */
    {"err_steep.csv", HEV_ERR_CYCLE, {"err_steep.csv:3:3 (slope_percent)", "within +-100 %", "got 300"}},
    /* 1e308 and -1e308: their step's mean is 0 (accepted before) */
    {"err_steep_samples.csv", HEV_ERR_CYCLE, {"err_steep_samples.csv:2:3 (slope_percent)", "within +-100 %", "got -1e+308"}},
    /* 4.9 m rise over 5 m travelled: 100 * 4.9 / sqrt(25 - 24.01) = 492.4685 % */
    {"err_steep_altitude.csv", HEV_ERR_CYCLE,
     {"err_steep_altitude.csv:3:3 (altitude_m)", "within +-100 %", "got 492.468529477"}},
    {"err_unterminated_quote.csv", HEV_ERR_PARSE,
     {"err_unterminated_quote.csv:3:", "unterminated", NULL}},
    /* the row that never ends begins on line 4, after the last complete row */
    {"err_quote_at_line_start.csv", HEV_ERR_PARSE, {"err_quote_at_line_start.csv:4:", "unterminated", NULL}},
    /* a byte that is no text is shown escaped, the field whole */
    {"err_nul_byte.csv", HEV_ERR_PARSE, {"err_nul_byte.csv:3:2 (speed_kmh)", "not a number", "'1\\x00'"}},
    /* a rise beyond a double names the two altitudes, not "inf" */
    {"err_altitude_overflow.csv", HEV_ERR_CYCLE,
     {"err_altitude_overflow.csv:3:3 (altitude_m)", "altitude changes from -1e+308 m to 1e+308 m over", NULL}},
    /* libcsv's strict mode: the line, the field and what to do */
    {"err_stray_quote.csv", HEV_ERR_PARSE,
     {"err_stray_quote.csv:3:2: malformed CSV", "a quote inside an unquoted field", "double the quotes"}},
    /* a line of blanks (which libcsv skips) does not begin the row */
    {"err_quote_after_blanks.csv", HEV_ERR_PARSE, {"err_quote_after_blanks.csv:4:", "unterminated", NULL}},
    /* lines end at CR too, as the rows do */
    {"err_cr_lines.csv", HEV_ERR_PARSE, {"err_cr_lines.csv:3:2 (speed_kmh)", "not a number", "'fast'"}},
};

static void test_csv_errors(void **state) {
  (void)state;
  counter k;
  hev_context *ctx = counting_context(&k);
  for (size_t i = 0; i < sizeof csv_cases / sizeof csv_cases[0]; i++) {
    const csv_case *cc = &csv_cases[i];
    char path[1024];
    fixture(path, sizeof path, cc->file);
    hev_cycle *c = (hev_cycle *)&k;
    int st = hev_cycle_from_csv(ctx, path, &c);
    const char *msg = hev_last_error(ctx);
    if (st != cc->status) fail_msg("%s: status %d, expected %d (%s)", cc->file, st, cc->status, msg);
    assert_null(c);
    for (int j = 0; j < 3 && cc->needle[j]; j++) assert_contains(msg, cc->needle[j]);
    assert_int_equal(k.live, 1); /* only the context */
  }
  /* Without a context: the same status, no message to read. */
  char path[1024];
  fixture(path, sizeof path, "err_nan.csv");
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_from_csv(NULL, path, &c), HEV_ERR_PARSE);
  assert_null(c);
  hev_context_destroy(ctx);
  assert_int_equal(k.live, 0);
}

static void test_csv_missing_file(void **state) {
  (void)state;
  hev_context *ctx = NULL;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  char path[1024];
  fixture(path, sizeof path, "no_such_file.csv");
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_from_csv(ctx, path, &c), HEV_ERR_IO);
  assert_null(c);
  assert_contains(hev_last_error(ctx), "no_such_file.csv");
  assert_contains(hev_last_error(ctx), strerror(ENOENT));
  hev_context_destroy(ctx);
}

/* -------------------------------------------------------------- arrays */

static void test_arrays(void **state) {
  (void)state;
  double t[] = {0, 1, 3}, v[] = {0, 2, 2}, s[] = {1, 3, -1};
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_from_arrays(NULL, 3, t, v, s, &c), HEV_OK);
  /* Copied: changing the caller's arrays changes nothing. */
  t[2] = 100;
  v[1] = 50;
  s[0] = 9;
  hev_cycle_info info = info_of(c);
  assert_string_equal(info.name, "custom");
  assert_int_equal(info.n_samples, 3);
  assert_near(info.duration_s, 3.0, 0.0);
  assert_near(info.distance_m, 1.0 + 4.0, 1e-15);
  double dt, vm, a, sl;
  hev__cycle_step(c, 0, &dt, &vm, &a, &sl);
  assert_near(dt, 1.0, 0.0);
  assert_near(vm, 1.0, 0.0);
  assert_near(a, 2.0, 0.0);
  assert_near(sl, 2.0, 0.0);
  hev__cycle_step(c, 1, &dt, &vm, &a, &sl);
  assert_near(dt, 2.0, 0.0);
  assert_near(a, 0.0, 0.0);
  assert_near(sl, 1.0, 0.0);
  double st, sv, ss;
  assert_int_equal(hev_cycle_get_sample(c, 0, &st, &sv, &ss), HEV_OK);
  assert_near(ss, 1.0, 0.0);
  hev_cycle_destroy(c);

  /* No slope: flat. */
  assert_int_equal(hev_cycle_from_arrays(NULL, 3, t, v, NULL, &c), HEV_OK);
  hev__cycle_step(c, 1, NULL, NULL, NULL, &sl);
  assert_near(sl, 0.0, 0.0);
  hev_cycle_destroy(c);
}

static void test_arrays_errors(void **state) {
  (void)state;
  hev_context *ctx = NULL;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_cycle *c = NULL;
  const double t_bad[] = {0, 1, 0.5}, t[] = {0, 1, 2}, v[] = {0, 1, 0}, v_bad[] = {0, -2, 0};
  const double t_nan[] = {NAN, 1, 2}, s_inf[] = {0, INFINITY, 0}, v_nan[] = {0, 0, NAN};

  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t_bad, v, NULL, &c), HEV_ERR_CYCLE);
  assert_null(c);
  assert_contains(hev_last_error(ctx), "sample 2 (time_s)");
  assert_contains(hev_last_error(ctx), "got 0.5 after 1");

  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t, v_bad, NULL, &c), HEV_ERR_CYCLE);
  assert_contains(hev_last_error(ctx), "sample 1 (speed_mps)");
  assert_contains(hev_last_error(ctx), "got -2");

  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t_nan, v, NULL, &c), HEV_ERR_CYCLE);
  assert_contains(hev_last_error(ctx), "sample 0 (time_s)");
  assert_contains(hev_last_error(ctx), "nan");

  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t, v_nan, NULL, &c), HEV_ERR_CYCLE);
  assert_contains(hev_last_error(ctx), "sample 2 (speed_mps)");

  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t, v, s_inf, &c), HEV_ERR_CYCLE);
  assert_contains(hev_last_error(ctx), "sample 1 (slope_percent)");
  assert_contains(hev_last_error(ctx), "inf");

  const double v_fast[] = {0, 1000, 0}, t_long[] = {-1e308, 0, 1e308};
  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t, v_fast, NULL, &c), HEV_ERR_CYCLE);
  assert_contains(hev_last_error(ctx), "sample 1 (speed): speed must be at most 150 m/s");
  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t_long, v, NULL, &c), HEV_ERR_CYCLE);
  assert_contains(hev_last_error(ctx), "sample 1 (time_s): a step may last at most 3600 s");
  assert_null(c);

  assert_int_equal(hev_cycle_from_arrays(ctx, 1, t, v, NULL, &c), HEV_ERR_CYCLE);
  assert_contains(hev_last_error(ctx), "at least 2 samples");
  assert_contains(hev_last_error(ctx), "got 1");

  assert_int_equal(hev_cycle_from_arrays(ctx, -1, t, v, NULL, &c), HEV_ERR_ARG);
  assert_contains(hev_last_error(ctx), "n must not be negative, got -1");
  assert_int_equal(hev_cycle_from_arrays(ctx, 3, NULL, v, NULL, &c), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t, NULL, NULL, &c), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t, v, NULL, NULL), HEV_ERR_ARG);
  assert_null(c);
  hev_context_destroy(ctx);
}

/* ------------------------------------------------------ argument checks */

static void test_null_args(void **state) {
  (void)state;
  hev_cycle *c = (hev_cycle *)state;
  assert_int_equal(hev_cycle_builtin(NULL, NULL, &c), HEV_ERR_ARG);
  assert_null(c);
  assert_int_equal(hev_cycle_builtin(NULL, "wltc3b", NULL), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_from_csv(NULL, NULL, &c), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_from_csv(NULL, "x.csv", NULL), HEV_ERR_ARG);
  hev_cycle_destroy(NULL);

  hev_cycle_info info = HEV_CYCLE_INFO_INIT;
  hev_phase_info ph = HEV_PHASE_INFO_INIT;
  double t, v, s;
  assert_int_equal(hev_cycle_get_info(NULL, &info), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_get_phase(NULL, 0, &ph), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_get_sample(NULL, 0, &t, &v, &s), HEV_ERR_ARG);

  assert_int_equal(hev_cycle_builtin(NULL, "wltc3b", &c), HEV_OK);
  assert_int_equal(hev_cycle_get_info(c, NULL), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_get_phase(c, 0, NULL), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_get_phase(c, -1, &ph), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_get_phase(c, 4, &ph), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_get_sample(c, -1, &t, &v, &s), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_get_sample(c, 1801, &t, &v, &s), HEV_ERR_ARG);
  assert_int_equal(hev_cycle_get_sample(c, 1800, &t, NULL, NULL), HEV_OK);
  assert_near(t, 1800.0, 0.0);

  /* struct_size below the first version's size: rejected, nothing written. */
  info.struct_size = 0;
  assert_int_equal(hev_cycle_get_info(c, &info), HEV_ERR_ARG);
  info.struct_size = sizeof info - 1;
  info.n_samples = -7;
  assert_int_equal(hev_cycle_get_info(c, &info), HEV_ERR_ARG);
  assert_int_equal(info.n_samples, -7);
  ph.struct_size = 8;
  assert_int_equal(hev_cycle_get_phase(c, 0, &ph), HEV_ERR_ARG);
  hev_cycle_destroy(c);
}

/* A caller with a newer, larger struct: the library writes only what it
 * knows and leaves the rest alone. */
static void test_struct_size(void **state) {
  (void)state;
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_builtin(NULL, "nedc", &c), HEV_OK);
  union {
    hev_cycle_info info;
    unsigned char raw[sizeof(hev_cycle_info) + 32];
  } big;
  memset(&big, 0xAB, sizeof big);
  big.info.struct_size = (uint32_t)sizeof big;
  assert_int_equal(hev_cycle_get_info(c, &big.info), HEV_OK);
  assert_int_equal(big.info.struct_size, sizeof big);
  assert_int_equal(big.info.n_samples, 1181);
  for (size_t i = sizeof(hev_cycle_info); i < sizeof big; i++) assert_int_equal(big.raw[i], 0xAB);

  union {
    hev_phase_info ph;
    unsigned char raw[sizeof(hev_phase_info) + 32];
  } bigp;
  memset(&bigp, 0xCD, sizeof bigp);
  bigp.ph.struct_size = (uint32_t)sizeof bigp;
  assert_int_equal(hev_cycle_get_phase(c, 1, &bigp.ph), HEV_OK);
  assert_string_equal(bigp.ph.name, "eudc");
  for (size_t i = sizeof(hev_phase_info); i < sizeof bigp; i++) assert_int_equal(bigp.raw[i], 0xCD);
  hev_cycle_destroy(c);
}

/* --------------------------------------------------------------- memory */

static int make_all(hev_context *ctx, hev_cycle **out, int which) {
  static const double t[] = {0, 1, 2}, v[] = {0, 1, 0}, s[] = {0, 1, 2};
  char path[1024];
  switch (which) {
  case 0: return hev_cycle_builtin(ctx, "wltc3b", out);
  case 1: fixture(path, sizeof path, "alt_345.csv"); return hev_cycle_from_csv(ctx, path, out);
  case 2: fixture(path, sizeof path, "good_slope_reordered.csv"); return hev_cycle_from_csv(ctx, path, out);
  default: return hev_cycle_from_arrays(ctx, 3, t, v, s, out);
  }
}

static void test_allocator(void **state) {
  (void)state;
  counter k;
  hev_context *ctx = counting_context(&k);
  assert_int_equal(k.live, 1);
  hev_cycle *c[4];
  for (int w = 0; w < 4; w++) {
    long before = k.calls;
    assert_int_equal(make_all(ctx, &c[w], w), HEV_OK);
    assert_true(k.calls > before); /* the cycle came from this allocator */
  }
  /* A cycle keeps its own copy of the allocator: it outlives the context. */
  hev_context_destroy(ctx);
  assert_int_equal(info_of(c[0]).n_samples, 1801);
  for (int w = 0; w < 4; w++) hev_cycle_destroy(c[w]);
  assert_int_equal(k.live, 0);

  /* Every allocation failing in turn: HEV_ERR_NOMEM, out NULL, no leak. */
  for (int w = 0; w < 4; w++) {
    ctx = counting_context(&k);
    int st = HEV_ERR_NOMEM;
    for (long fail = 0; st == HEV_ERR_NOMEM; fail++) {
      k.fail_at = k.calls + fail;
      hev_cycle *x = (hev_cycle *)&k;
      st = make_all(ctx, &x, w);
      if (st == HEV_ERR_NOMEM) {
        assert_null(x);
        assert_int_equal(k.live, 1);
      } else {
        assert_int_equal(st, HEV_OK);
        assert_true(fail > 0);
        hev_cycle_destroy(x);
      }
      k.fail_at = -1;
    }
    hev_context_destroy(ctx);
    assert_int_equal(k.live, 0);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_wltc),
      cmocka_unit_test(test_wltc3b_reference),
      cmocka_unit_test(test_step_by_hand),
      cmocka_unit_test(test_nedc),
      cmocka_unit_test(test_us_cycles),
      cmocka_unit_test(test_builtin_names),
      cmocka_unit_test(test_builtin_unknown),
      cmocka_unit_test(test_csv_kmh),
      cmocka_unit_test(test_csv_crlf),
      cmocka_unit_test(test_csv_slope_column),
      cmocka_unit_test(test_csv_altitude),
      cmocka_unit_test(test_csv_errors),
      cmocka_unit_test(test_csv_missing_file),
      cmocka_unit_test(test_arrays),
      cmocka_unit_test(test_arrays_errors),
      cmocka_unit_test(test_null_args),
      cmocka_unit_test(test_struct_size),
      cmocka_unit_test(test_allocator),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
