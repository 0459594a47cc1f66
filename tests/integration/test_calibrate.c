/* Fitting a fuel map through the public API (docs/calibration.md): a
 * bilinear map is recovered exactly; a curved one from 10 000 noisy samples
 * within the noise; the round trip simulate -> calibrate -> simulate keeps
 * the CO2 within 0.5 %; every refused input names the sample or option.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hevsim/hevsim.h"
#include "support/contains.h"
#include "support/near.h"

/* A repeatable uniform number in [0, 1) (no global state: the seed is the caller's). */
static double uniform(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) / 9007199254740992.0;
}

/* Bilinear in speed and torque: any bilinear grid holds it exactly, and its
 * second differences along either axis are 0 (the penalty costs nothing). */
static double bilinear_fuel(double n, double T) { return 0.42 + 2.8e-4 * n + 0.007 * T + 2.1e-6 * n * T; }
/* Curved in torque and speed. Over 1000 to 5000 rpm and 10 to 150 N*m on
 * petrol E10 both are engines of 3 to 43 % (bilinear) and 4 to 46 % brake
 * efficiency, below the unit check's 55 %. */
static double curved_fuel(double n, double T) {
  return 0.35 + 2.1e-4 * n + 0.007 * T + 1.4e-6 * n * T + 1.05e-5 * T * T + 1.4e-8 * n * n;
}

typedef struct samples {
  int64_t n;
  double *w, *t, *f;
} samples;

static samples make_samples(int64_t n, double (*fuel)(double, double), double noise, uint64_t seed) {
  samples s = {n, malloc(sizeof(double) * (size_t)n), malloc(sizeof(double) * (size_t)n),
               malloc(sizeof(double) * (size_t)n)};
  assert_non_null(s.w), assert_non_null(s.t), assert_non_null(s.f);
  for (int64_t k = 0; k < n; k++) {
    s.w[k] = 1000.0 + 4000.0 * uniform(&seed);
    s.t[k] = 10.0 + 140.0 * uniform(&seed);
    s.f[k] = fuel(s.w[k], s.t[k]) + noise * (uniform(&seed) - 0.5) * sqrt(12.0); /* standard deviation `noise` */
  }
  return s;
}

static void free_samples(samples *s) { free(s->w), free(s->t), free(s->f); }

static hev_spec *conventional(hev_context **ctx) {
  hev_spec *spec = NULL;
  assert_int_equal(hev_context_create(NULL, ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(*ctx, "conventional", &spec), HEV_OK);
  return spec;
}

/* The fitted map read back from the spec, bilinear like the model. */
static double map_at(const hev_spec *spec, double n, double T) {
  const double *ws, *ts, *fs;
  int32_t nw, nt, nf;
  assert_int_equal(hev_spec_get_array(spec, "ice.fuel_map.speed_rpm", &ws, &nw), HEV_OK);
  assert_int_equal(hev_spec_get_array(spec, "ice.fuel_map.torque_Nm", &ts, &nt), HEV_OK);
  assert_int_equal(hev_spec_get_array(spec, "ice.fuel_map.fuel_g_per_s", &fs, &nf), HEV_OK);
  assert_int_equal(nf, nw * nt);
  int32_t i = 0, j = 0;
  while (i < nw - 2 && ws[i + 1] <= n) i++;
  while (j < nt - 2 && ts[j + 1] <= T) j++;
  double a = (n - ws[i]) / (ws[i + 1] - ws[i]), b = (T - ts[j]) / (ts[j + 1] - ts[j]);
  double v0 = fs[i * nt + j] + b * (fs[i * nt + j + 1] - fs[i * nt + j]);
  double v1 = fs[(i + 1) * nt + j] + b * (fs[(i + 1) * nt + j + 1] - fs[(i + 1) * nt + j]);
  return v0 + a * (v1 - v0);
}

static void bilinear_recovered_exactly(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = conventional(&ctx);
  samples s = make_samples(2000, bilinear_fuel, 0.0, 1);
  hev_fit_report r = {0};
  r.struct_size = sizeof r;
  int st = hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, NULL, &r);
  if (st == HEV_ERR_UNSUPPORTED) skip(); /* a build without KLU */
  assert_int_equal(st, HEV_OK);
  assert_int_equal(r.n_samples, 2000);
  assert_int_equal(r.n_nodes, 100);
  assert_true(r.max_abs_residual < 1e-9);
  assert_true(r.r_squared > 1.0 - 1e-12);
  assert_int_equal(r.n_clamped, 0);
  for (double n = 1100.0; n < 4900.0; n += 370.0)
    for (double T = 15.0; T < 145.0; T += 13.0) assert_double_near(map_at(spec, n, T), bilinear_fuel(n, T), 1e-9);
  free_samples(&s);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

/* Samples on one operating line (a CVT's or a series hybrid's): the data fix
 * the map along the line only. The fit still fits them, and extends the map
 * from them flat instead of leaving it undetermined. */
static void operating_line(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = conventional(&ctx);
  samples s = make_samples(401, bilinear_fuel, 0.0, 1);
  double f_max = 0.0;
  for (int64_t k = 0; k < s.n; k++) {
    s.w[k] = 1000.0 + 10.0 * (double)k;
    s.t[k] = 20.0 + 0.025 * (s.w[k] - 1000.0);
    s.f[k] = bilinear_fuel(s.w[k], s.t[k]);
    f_max = fmax(f_max, s.f[k]);
  }
  hev_fit_report r = {0};
  r.struct_size = sizeof r;
  int st = hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, NULL, &r);
  if (st == HEV_ERR_UNSUPPORTED) skip();
  if (st) fail_msg("%s", hev_spec_error(spec));
  assert_true(r.rms_residual < 1e-6);
  assert_true(r.n_empty_cells > 0); /* most of the grid has no sample: reported */
  const double *fs;
  int32_t nf;
  assert_int_equal(hev_spec_get_array(spec, "ice.fuel_map.fuel_g_per_s", &fs, &nf), HEV_OK);
  for (int32_t c = 0; c < nf; c++) /* the corners far from the line stay within the data's range */
    if (!(fs[c] >= 0.0 && fs[c] <= 1.5 * f_max)) fail_msg("node %d: %g g/s, the data reach %g", (int)c, fs[c], f_max);
  free_samples(&s);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

/* 10 000 samples with noise of 0.02 g/s (standard deviation): the residual
 * is the noise, and the map is within 0.01 g/s of the truth inside the data. */
static void curved_with_noise(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = conventional(&ctx);
  samples s = make_samples(10000, curved_fuel, 0.02, 7);
  hev_ice_fit_options o = HEV_ICE_FIT_OPTIONS_INIT;
  o.n_speed = 12, o.n_torque = 12;
  hev_fit_report r = {0};
  r.struct_size = sizeof r;
  int st = hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, &o, &r);
  if (st == HEV_ERR_UNSUPPORTED) skip();
  assert_int_equal(st, HEV_OK);
  assert_int_equal(r.n_nodes, 144);
  assert_int_equal(r.n_empty_cells, 0);
  assert_true(fabs(r.rms_residual - 0.02) < 0.002);
  double worst = 0.0;
  for (double n = 1100.0; n < 4900.0; n += 190.0)
    for (double T = 15.0; T < 145.0; T += 6.5) worst = fmax(worst, fabs(map_at(spec, n, T) - curved_fuel(n, T)));
  if (!(worst < 0.01)) fail_msg("fitted map off the truth by %g g/s", worst);
  free_samples(&s);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

/* simulate -> calibrate from the trace -> simulate: the CO2 within 0.5 %. */
static void round_trip(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = conventional(&ctx);
  assert_int_equal(hev_spec_set(spec, "ice.thermal.efficiency_lag_K", 0.0), HEV_OK); /* the map alone */
  hev_vehicle *v;
  hev_cycle *c;
  assert_int_equal(hev_vehicle_create(ctx, spec, &v), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  hev_state *trace = calloc(1800, sizeof *trace);
  assert_non_null(trace);
  trace[0].struct_size = sizeof *trace;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.trace = trace;
  o.trace_capacity = 1800;
  o.charge_sustaining = 1;
  hev_summary before = {0};
  before.struct_size = sizeof before;
  assert_int_equal(hev_run(v, c, &o, &before, NULL, NULL), HEV_OK);
  samples s = {0, malloc(sizeof(double) * 1800), malloc(sizeof(double) * 1800), malloc(sizeof(double) * 1800)};
  for (int k = 0; k < 1800; k++) /* the fuelled points: fuel cut-off is not on the map */
    if (trace[k].ice_on && trace[k].fuel_rate_g_per_s > 0.0) {
      s.w[s.n] = trace[k].ice_speed_rpm, s.t[s.n] = trace[k].ice_torque_Nm, s.f[s.n] = trace[k].fuel_rate_g_per_s;
      s.n++;
    }
  hev_ice_fit_options fo = HEV_ICE_FIT_OPTIONS_INIT;
  fo.n_speed = 16, fo.n_torque = 16;
  hev_fit_report r = {0};
  r.struct_size = sizeof r;
  int st = hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, &fo, &r);
  if (st == HEV_ERR_UNSUPPORTED) skip();
  if (st) fail_msg("%s", hev_spec_error(spec));
  hev_vehicle *v2;
  if (hev_vehicle_create(ctx, spec, &v2)) fail_msg("%s", hev_last_error(ctx));
  hev_summary after = {0};
  after.struct_size = sizeof after;
  assert_int_equal(hev_run(v2, c, NULL, &after, NULL, NULL), HEV_OK);
  printf("  round trip: %.3f -> %.3f g/km (%+.3f %%), fit rms %.4g g/s over %d samples, %d empty cells\n",
         before.co2_g_per_km, after.co2_g_per_km, 100.0 * (after.co2_g_per_km / before.co2_g_per_km - 1.0),
         r.rms_residual, (int)r.n_samples, (int)r.n_empty_cells);
  assert_true(fabs(after.co2_g_per_km / before.co2_g_per_km - 1.0) < 0.005);
  free_samples(&s);
  free(trace);
  hev_vehicle_destroy(v2);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

static void refused(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = conventional(&ctx);
  samples s = make_samples(200, bilinear_fuel, 0.0, 3);
  assert_int_equal(hev_calibrate_ice_map(NULL, s.n, s.w, s.t, s.f, NULL, NULL), HEV_ERR_ARG);
  assert_int_equal(hev_calibrate_ice_map(spec, s.n, NULL, s.t, s.f, NULL, NULL), HEV_ERR_ARG);
  CONTAINS(hev_spec_error(spec), "speed_rpm must not be NULL");
  assert_int_equal(hev_calibrate_ice_map(spec, 0, s.w, s.t, s.f, NULL, NULL), HEV_ERR_ARG);
  CONTAINS(hev_spec_error(spec), "n must be > 0, got 0");
  s.t[17] = NAN;
  assert_int_equal(hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "sample 18: torque_Nm must be a finite number, got nan");
  s.t[17] = 50.0;
  s.f[3] = -0.1;
  assert_int_equal(hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "sample 4: fuel_g_per_s must be >= 0, got -0.1");
  s.f[3] = bilinear_fuel(s.w[3], s.t[3]) / 1000.0; /* in kg/s by mistake */
  assert_int_equal(hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "sample 4: brake power");
  CONTAINS(hev_spec_error(spec), "are the units right");
  s.f[3] = bilinear_fuel(s.w[3], s.t[3]);
  assert_int_equal(hev_calibrate_ice_map(spec, 50, s.w, s.t, s.f, NULL, NULL), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_spec_error(spec), "50 samples are too few for a 10 x 10 grid");
  double same_w[200];
  for (int k = 0; k < 200; k++) same_w[k] = 2000.0;
  assert_int_equal(hev_calibrate_ice_map(spec, s.n, same_w, s.t, s.f, NULL, NULL), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_spec_error(spec), "no excitation in speed");
  hev_ice_fit_options o = HEV_ICE_FIT_OPTIONS_INIT;
  o.n_torque = 1;
  assert_int_equal(hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, &o, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "n_torque: must be within [2, 64], or 0 for 10, got 1");
  o.n_torque = 0;
  o.struct_size = 4;
  assert_int_equal(hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, &o, NULL), HEV_ERR_ARG);
  CONTAINS(hev_spec_error(spec), "hev_ice_fit_options: struct_size 4");
  /* a fit beyond a key's range (fuel in g/h taken for g/s: 3600 times too much)
   * is refused before anything is set, with its message */
  for (int64_t k = 0; k < s.n; k++) s.f[k] = 3600.0 * bilinear_fuel(s.w[k], s.t[k]);
  int gh = hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, NULL, NULL);
  if (gh != HEV_ERR_UNSUPPORTED) { /* a build with KLU fits, then refuses */
    assert_int_equal(gh, HEV_ERR_RANGE);
    CONTAINS(hev_spec_error(spec), "the fitted ice.fuel_map.fuel_g_per_s[");
    CONTAINS(hev_spec_error(spec), "outside the key's range [0, 1000]");
  }
  /* nothing refused left a map behind */
  const double *arr;
  int32_t na;
  assert_int_equal(hev_spec_get_array(spec, "ice.fuel_map.speed_rpm", &arr, &na), HEV_OK);
  const double *def;
  int32_t nd;
  hev_spec *fresh = NULL;
  assert_int_equal(hev_spec_from_preset(ctx, "conventional", &fresh), HEV_OK);
  assert_int_equal(hev_spec_get_array(fresh, "ice.fuel_map.speed_rpm", &def, &nd), HEV_OK);
  assert_int_equal(na, nd);
  hev_spec_destroy(fresh);
  free_samples(&s);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

/* A pack with a curved OCV and R0 (pack values), the truth of the battery fits. */
static double ocv_true(double s) { return 230.0 + 60.0 * s + 10.0 * s * s; }
static double r_dis_true(double s) { return 0.30 + 0.1 * (s - 0.5) * (s - 0.5); }
static double r_chg_true(double s) { return 0.35 + 0.05 * s; }

/* The fitted pack curves read back: cell values x n_s (OCV) and
 * x n_s r0_factor / n_p (R0). */
static double curve_at(const hev_spec *spec, const char *key, double s) {
  const double *xs, *ys;
  int32_t n, m;
  assert_int_equal(hev_spec_get_array(spec, strstr(key, "ocv") ? "battery.ocv.soc" : "battery.r0.soc", &xs, &n), HEV_OK);
  assert_int_equal(hev_spec_get_array(spec, key, &ys, &m), HEV_OK);
  assert_int_equal(n, m);
  int32_t i = 0;
  while (i < n - 2 && xs[i + 1] <= s) i++;
  double a = (s - xs[i]) / (xs[i + 1] - xs[i]);
  return ys[i] + a * (ys[i + 1] - ys[i]);
}

/* 20 000 s of pulsed current from SoC 0.75, down to about 0.38, with charge
 * pulses; the voltage of the true curves plus 2 mV of noise. Fitted with the
 * SoC given, and again with the SoC integrated from the current. */
static void battery_recovered(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = NULL;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &spec), HEV_OK);
  double n_s, n_p, ah, eta, rf;
  assert_int_equal(hev_spec_get(spec, "battery.r0_factor", &rf), HEV_OK);
  assert_int_equal(hev_spec_get(spec, "battery.cells_series", &n_s), HEV_OK);
  assert_int_equal(hev_spec_get(spec, "battery.cells_parallel", &n_p), HEV_OK);
  assert_int_equal(hev_spec_get(spec, "battery.cell_capacity_Ah", &ah), HEV_OK);
  assert_int_equal(hev_spec_get(spec, "battery.coulombic_efficiency", &eta), HEV_OK);
  double q = n_p * ah * 3600.0;
  enum { N = 20000 };
  double *t = malloc(sizeof(double) * N), *i = malloc(sizeof(double) * N), *v = malloc(sizeof(double) * N),
         *soc = malloc(sizeof(double) * N);
  uint64_t seed = 21;
  double s = 0.75;
  for (int k = 0; k < N; k++) {
    t[k] = k;
    i[k] = 0.5 * q / 20000.0 * 0.8 + 20.0 * sin(0.05 * k) + 10.0 * (uniform(&seed) - 0.5);
    soc[k] = s;
    v[k] = ocv_true(s) - i[k] * (i[k] >= 0.0 ? r_dis_true(s) : r_chg_true(s)) + 0.002 * (uniform(&seed) - 0.5) * sqrt(12.0);
    s -= (i[k] < 0.0 ? eta : 1.0) * i[k] / q; /* eq. 8 over the 1 s step */
  }
  for (int pass = 0; pass < 2; pass++) {
    hev_battery_fit_options o = HEV_BATTERY_FIT_OPTIONS_INIT;
    o.initial_soc = 0.75;
    hev_fit_report r = {0};
    r.struct_size = sizeof r;
    int st = hev_calibrate_battery(spec, N, t, i, v, pass == 0 ? soc : NULL, &o, &r);
    if (st == HEV_ERR_UNSUPPORTED) skip();
    if (st) fail_msg("%s", hev_spec_error(spec));
    assert_int_equal(r.n_nodes, 33);
    assert_true(r.rms_residual < 0.01);
    double worst_ocv = 0.0, worst_r = 0.0;
    for (double x = 0.42; x < 0.74; x += 0.01) {
      worst_ocv = fmax(worst_ocv, fabs(n_s * curve_at(spec, "battery.ocv.voltage_V", x) - ocv_true(x)));
      worst_r = fmax(worst_r, fabs(n_s * rf / n_p * curve_at(spec, "battery.r0.discharge_ohm", x) - r_dis_true(x)));
      worst_r = fmax(worst_r, fabs(n_s * rf / n_p * curve_at(spec, "battery.r0.charge_ohm", x) - r_chg_true(x)));
    }
    printf("  battery fit (%s SoC): rms %.3g V, OCV within %.3g V, R0 within %.3g ohm of the truth\n",
           pass == 0 ? "given" : "integrated", r.rms_residual, worst_ocv, worst_r);
    assert_true(worst_ocv < 0.05);
    assert_true(worst_r < 0.01);
  }
  /* refusals */
  assert_int_equal(hev_calibrate_battery(spec, N, t, i, v, NULL, NULL, NULL), HEV_OK); /* initial SoC from the spec */
  double keep = i[100];
  i[100] = NAN;
  assert_int_equal(hev_calibrate_battery(spec, N, t, i, v, soc, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "sample 101: current_A must be a finite number");
  i[100] = keep;
  for (int k = 0; k < N; k++) i[k] *= 1000.0; /* mA taken for A: the integrated SoC leaves [0, 1] */
  assert_int_equal(hev_calibrate_battery(spec, N, t, i, v, NULL, NULL, NULL), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_spec_error(spec), "outside [0, 1]: check the current's sign");
  for (int k = 0; k < N; k++) i[k] = 5.0;
  assert_int_equal(hev_calibrate_battery(spec, N, t, i, v, soc, NULL, NULL), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_spec_error(spec), "current_A: no excitation");
  t[10] = t[9];
  assert_int_equal(hev_calibrate_battery(spec, N, t, i, v, soc, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "sample 11: time_s must increase");
  t[10] = 10.0;
  /* data no battery gives: the voltage rising with the discharge current
   * (V = -50 + 3 I, positive for I in 20..50 A) fit an OCV of -50 V: refused */
  for (int k = 0; k < N; k++) i[k] = 35.0 + 15.0 * sin(0.05 * k), v[k] = -50.0 + 3.0 * i[k];
  assert_int_equal(hev_calibrate_battery(spec, N, t, i, v, soc, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "the fitted battery.ocv.voltage_V[");
  free(t), free(i), free(v), free(soc);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

/* 3000 s of pulsed current from SoC 0.7 on spec's pack, the voltage of the
 * true curves without noise: a time series any option test can fit. */
typedef struct battery_series {
  double t[3000], i[3000], v[3000], soc[3000];
} battery_series;

static void make_battery_series(const hev_spec *spec, battery_series *b) {
  double n_p, ah;
  assert_int_equal(hev_spec_get(spec, "battery.cells_parallel", &n_p), HEV_OK);
  assert_int_equal(hev_spec_get(spec, "battery.cell_capacity_Ah", &ah), HEV_OK);
  double q = n_p * ah * 3600.0, s = 0.7;
  for (int k = 0; k < 3000; k++) {
    b->t[k] = k;
    b->i[k] = 0.3 * q / 3000.0 + 20.0 * sin(0.05 * k);
    b->soc[k] = s;
    b->v[k] = ocv_true(s) - b->i[k] * (b->i[k] >= 0.0 ? r_dis_true(s) : r_chg_true(s));
    s -= b->i[k] / q;
  }
}

/* NaN in an option is refused, naming it: it is neither a value nor the
 * documented "<= 0" / "< 0" of the default, which -inf still is. */
static void nan_options_refused(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = conventional(&ctx);
  samples s = make_samples(200, bilinear_fuel, 0.0, 5);
  hev_ice_fit_options o = HEV_ICE_FIT_OPTIONS_INIT;
  o.smoothness = NAN;
  assert_int_equal(hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, &o, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "smoothness: must be below 1e6, or <= 0 for 0.001, got nan");
  o.smoothness = -INFINITY;
  int st = hev_calibrate_ice_map(spec, s.n, s.w, s.t, s.f, &o, NULL);
  assert_true(st == HEV_OK || st == HEV_ERR_UNSUPPORTED);
  free_samples(&s);
  hev_spec_destroy(spec);
  spec = NULL;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &spec), HEV_OK);
  battery_series *b = malloc(sizeof *b);
  assert_non_null(b);
  make_battery_series(spec, b);
  hev_battery_fit_options bo = HEV_BATTERY_FIT_OPTIONS_INIT;
  bo.initial_soc = NAN;
  assert_int_equal(hev_calibrate_battery(spec, 3000, b->t, b->i, b->v, NULL, &bo, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "initial_soc: must be within [0, 1], or < 0 for battery.initial_soc, got nan");
  assert_int_equal(hev_calibrate_battery(spec, 3000, b->t, b->i, b->v, b->soc, &bo, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "initial_soc: must be within [0, 1], or < 0 for battery.initial_soc, got nan");
  bo.initial_soc = -INFINITY; /* battery.initial_soc */
  bo.smoothness = NAN;
  assert_int_equal(hev_calibrate_battery(spec, 3000, b->t, b->i, b->v, NULL, &bo, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_spec_error(spec), "smoothness: must be");
  CONTAINS(hev_spec_error(spec), "or <= 0 for 0.001, got nan");
  bo.smoothness = -INFINITY;
  bo.initial_soc = 0.7;
  st = hev_calibrate_battery(spec, 3000, b->t, b->i, b->v, NULL, &bo, NULL);
  if (st != HEV_ERR_UNSUPPORTED && st != HEV_OK) fail_msg("%s", hev_spec_error(spec));
  free(b);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

/* The battery fit's smoothness has the fuel map's bound: beyond it the
 * penalty swamps the data in the normal equations (inf: no solve at all). */
static void battery_smoothness_bounded(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = NULL;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &spec), HEV_OK);
  battery_series *b = malloc(sizeof *b);
  assert_non_null(b);
  make_battery_series(spec, b);
  hev_battery_fit_options o = HEV_BATTERY_FIT_OPTIONS_INIT;
  const double refused_values[3] = {INFINITY, 1e300, 1e6};
  const char *const texts[3] = {"got inf", "got 1e+300", "got 1e+06"};
  for (int k = 0; k < 3; k++) {
    o.smoothness = refused_values[k];
    assert_int_equal(hev_calibrate_battery(spec, 3000, b->t, b->i, b->v, b->soc, &o, NULL), HEV_ERR_RANGE);
    CONTAINS(hev_spec_error(spec), "smoothness: must be below 1e6, or <= 0 for 0.001");
    CONTAINS(hev_spec_error(spec), texts[k]);
  }
  o.smoothness = 9.9e5; /* the curves straight in SoC, the data still fitted */
  hev_fit_report r = {0};
  r.struct_size = sizeof r;
  int st = hev_calibrate_battery(spec, 3000, b->t, b->i, b->v, b->soc, &o, &r);
  if (st != HEV_ERR_UNSUPPORTED) {
    if (st) fail_msg("%s", hev_spec_error(spec));
    assert_true(isfinite(r.rms_residual) && r.rms_residual < 1.0);
  }
  free(b);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

/* A vehicle without a traction battery has no pack to fit: refused up front,
 * with the key that says so, not as a sign mistake of the current (its
 * capacity is 0) nor with curves its spec would refuse (SoC measured). */
static void battery_fit_needs_a_battery(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *hybrid = NULL;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &hybrid), HEV_OK);
  battery_series *b = malloc(sizeof *b);
  assert_non_null(b);
  make_battery_series(hybrid, b);
  hev_spec *spec = NULL;
  assert_int_equal(hev_spec_from_preset(ctx, "conventional", &spec), HEV_OK);
  for (int measured = 0; measured < 2; measured++) {
    assert_int_equal(hev_calibrate_battery(spec, 3000, b->t, b->i, b->v, measured ? b->soc : NULL, NULL, NULL),
                     HEV_ERR_INCONSISTENT);
    CONTAINS(hev_spec_error(spec), "the vehicle has no traction battery (battery.energy_kWh is 0)");
    assert_false(hev_spec_is_set(spec, "battery.ocv.soc"));
  }
  assert_int_equal(hev_spec_validate(spec), HEV_OK);
  free(b);
  hev_spec_destroy(spec);
  hev_spec_destroy(hybrid);
  hev_context_destroy(ctx);
}

/* simulate a hybrid -> fit its battery to the trace -> simulate: CO2 within
 * 0.5 %. Both runs charge-sustaining: a run that does not balance the battery
 * books the fitted battery's other charge balance as CO2. */
static void battery_round_trip(void **state) {
  (void)state;
  hev_context *ctx;
  hev_spec *spec = NULL;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &spec), HEV_OK);
  hev_vehicle *v;
  hev_cycle *c;
  assert_int_equal(hev_vehicle_create(ctx, spec, &v), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  hev_state *trace = calloc(1800, sizeof *trace);
  trace[0].struct_size = sizeof *trace;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.trace = trace;
  o.trace_capacity = 1800;
  o.charge_sustaining = 1;
  hev_summary before = {0};
  before.struct_size = sizeof before;
  assert_int_equal(hev_run(v, c, &o, &before, NULL, NULL), HEV_OK);
  /* a step's current and voltage are at the SoC it starts from */
  double *t = malloc(sizeof(double) * 1800), *i = malloc(sizeof(double) * 1800), *u = malloc(sizeof(double) * 1800),
         *s = malloc(sizeof(double) * 1800);
  for (int k = 0; k < 1800; k++) {
    t[k] = trace[k].time_s, i[k] = trace[k].battery_current_A, u[k] = trace[k].battery_voltage_V;
    s[k] = k ? trace[k - 1].soc : before.soc_start;
  }
  hev_battery_fit_options fo = HEV_BATTERY_FIT_OPTIONS_INIT;
  fo.n_soc = 6;
  hev_fit_report r = {0};
  r.struct_size = sizeof r;
  int st = hev_calibrate_battery(spec, 1800, t, i, u, s, &fo, &r);
  if (st == HEV_ERR_UNSUPPORTED) skip();
  if (st) fail_msg("%s", hev_spec_error(spec));
  hev_vehicle *v2;
  if (hev_vehicle_create(ctx, spec, &v2)) fail_msg("%s", hev_last_error(ctx));
  hev_summary after = {0};
  after.struct_size = sizeof after;
  hev_run_options cs = HEV_RUN_OPTIONS_INIT;
  cs.charge_sustaining = 1;
  assert_int_equal(hev_run(v2, c, &cs, &after, NULL, NULL), HEV_OK);
  printf("  battery round trip, charge-sustaining: %.3f -> %.3f g/km (%+.3f %%; delta SoC %+.5f, %+.5f), fit rms %.3g V\n",
         before.co2_g_per_km, after.co2_g_per_km, 100.0 * (after.co2_g_per_km / before.co2_g_per_km - 1.0),
         before.delta_soc, after.delta_soc, r.rms_residual);
  assert_true(fabs(after.co2_g_per_km / before.co2_g_per_km - 1.0) < 0.005);
  free(t), free(i), free(u), free(s), free(trace);
  hev_vehicle_destroy(v2);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_spec_destroy(spec);
  hev_context_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bilinear_recovered_exactly),
      cmocka_unit_test(operating_line),
      cmocka_unit_test(curved_with_noise),
      cmocka_unit_test(round_trip),
      cmocka_unit_test(refused),
      cmocka_unit_test(battery_recovered),
      cmocka_unit_test(nan_options_refused),
      cmocka_unit_test(battery_smoothness_bounded),
      cmocka_unit_test(battery_fit_needs_a_battery),
      cmocka_unit_test(battery_round_trip),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
