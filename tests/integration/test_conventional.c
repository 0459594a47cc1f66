/* The conventional vehicle end to end through the public API: cycle energy
 * against GTR 15 Annex 7, the energy audit on every built-in cycle, the
 * driveline chain by hand, deficits, error paths, no allocation in runs. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "support/contains.h"
#include "support/near.h"

#include "hevsim/hevsim.h"


/* A counting allocator: proves every allocation goes through the handle's
 * allocator, that runs allocate nothing, and that destroy frees all. */
typedef struct counter {
  long allocs, frees;
} counter;
static void *count_alloc(void *op, size_t n) {
  ((counter *)op)->allocs++;
  return malloc(n);
}
static void count_free(void *op, void *p) {
  if (p) ((counter *)op)->frees++;
  free(p);
}

static hev_vehicle *make(hev_context *ctx, const char *preset, const char *key, double value) {
  hev_spec *s = NULL;
  hev_vehicle *v = NULL;
  assert_int_equal(hev_spec_from_preset(ctx, preset, &s), HEV_OK);
  if (key) assert_int_equal(hev_spec_set(s, key, value), HEV_OK);
  int st = hev_vehicle_create(ctx, s, &v);
  if (st) fail_msg("%s", hev_last_error(ctx));
  hev_spec_destroy(s);
  return v;
}

static hev_summary run(hev_vehicle *v, const hev_cycle *c, hev_trace_fn fn, void *user) {
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  int st = hev_run(v, c, NULL, &sum, fn, user);
  if (st) fail_msg("%s", hev_vehicle_error(v));
  return sum;
}

/* Positive wheel energy per WLTC phase, from the trace. */
typedef struct phases {
  double bound[5];
  double e[4];
} phases;
static int phase_energy(void *user, const hev_state *s) {
  phases *p = user;
  for (int i = 0; i < 4; i++)
    if (s->time_s > p->bound[i] && s->time_s <= p->bound[i + 1] && s->wheel_power_W > 0)
      p->e[i] += s->wheel_power_W * s->dt_s / 3.6e6;
  return 0;
}

static void cycle_energy_matches_gtr15_annex7(void **state) {
  (void)state;
  hev_context *ctx;
  hev_cycle *c;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  /* regulation note section 5: TM 1500 kg, f0 120 N, f1 0.30, f2 0.035, 1.03 TM:
   * 0.3544 + 0.6108 + 0.9218 + 1.4481 = 3.3351 kWh. The preset is that vehicle. */
  hev_vehicle *v = make(ctx, "conventional", NULL, 0);
  phases p = {{0, 589, 1022, 1477, 1800}, {0, 0, 0, 0}};
  hev_summary s = run(v, c, phase_energy, &p);
  assert_double_near(s.distance_km, 23.266, 0.001);
  assert_double_near(s.wheel_energy_pos_kWh, 3.3351, 0.00005);
  assert_double_near(p.e[0], 0.3544, 0.00005);
  assert_double_near(p.e[1], 0.6108, 0.00005);
  assert_double_near(p.e[2], 0.9218, 0.00005);
  assert_double_near(p.e[3], 1.4481, 0.00005);
  assert_true(s.wheel_energy_neg_kWh < 0.0);
  assert_int_equal(s.n_steps, 1800);
  assert_double_near(s.duration_s, 1800.0, 0.0);
  /* a plausible CO2 for a 1500 kg petrol car on the WLTC */
  assert_true(s.co2_g_per_km > 100.0 && s.co2_g_per_km < 220.0);
  assert_int_equal(s.trace_deficit_steps, 0);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* What the per-step invariants need to know of the vehicle. */
typedef struct limits {
  double rated_W;  /* a step runs short of power only when it asks for most of this */
  double lhv_J_per_g; /* docs/model/fuel.md: E10 41 463.6, B7 42 712.5 */
  double peak_efficiency;
} limits;

/* Per-step invariants: nothing NaN, losses and brake power >= 0, the clutch
 * slips in first gear only, and the ICE never converts fuel better than its
 * peak brake efficiency. */
static int check_step(void *user, const hev_state *s) {
  const limits *l = user;
  if (l && s->deficit && s->wheel_power_W < 0.75 * l->rated_W) return 1;
  if (s->clutch_slip && s->gear != 1) return 1;
  if (l && s->ice_power_W > 0 && s->ice_power_W > l->peak_efficiency * (1 + 1e-9) * s->fuel_rate_g_per_s * l->lhv_J_per_g)
    return 1;
  const double *f = &s->time_s;
  const double *end = &s->fc_eq_g_per_s + 1; /* the doubles of the state */
  for (; f < end; f++)
    if (!isfinite(*f)) return 1;
  if (s->fuel_rate_g_per_s < 0 || s->brake_power_W < 0) return 1;
  return 0;
}

static void audit_closes_on_every_builtin_cycle(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  const char *presets[] = {"conventional", "conventional_diesel"};
  const limits lim[] = {{100e3, 41463.6, 0.37}, {85e3, 42712.5, 0.41}};
  for (int p = 0; p < 2; p++) {
    hev_vehicle *v = make(ctx, presets[p], NULL, 0);
    limits l = lim[p];
    for (int32_t i = 0; i < hev_cycle_builtin_count(); i++) {
      hev_cycle *c;
      assert_int_equal(hev_cycle_builtin(ctx, hev_cycle_builtin_name(i), &c), HEV_OK);
      hev_summary s = run(v, c, check_step, &l);
      if (!(fabs(s.audit_residual_rel) < 1e-9))
        fail_msg("%s on %s: audit residual %g", presets[p], hev_cycle_builtin_name(i), s.audit_residual_rel);
      assert_true(s.loss_engine_kWh > 0 && s.loss_gearbox_kWh > 0 && s.loss_final_drive_kWh > 0);
      assert_true(s.loss_brakes_kWh >= 0 && s.loss_clutch_kWh >= 0 && s.aux_energy_kWh > 0);
      assert_true(s.fuel_g > 0 && s.co2_g > s.fuel_g);
      /* The petrol car follows every cycle; the 85 kW diesel runs short for
       * two seconds of US06 (84.7 and 79.1 kW demanded at the wheels). */
      if (p == 0 || strcmp(hev_cycle_builtin_name(i), "us06") != 0) assert_int_equal(s.trace_deficit_steps, 0);
      hev_cycle_destroy(c);
    }
    hev_vehicle_destroy(v);
  }
  hev_context_destroy(ctx);
}

static void driveline_chain_by_hand(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_vehicle *v = make(ctx, "conventional", NULL, 0);
  hev_step_input in = HEV_STEP_INPUT_INIT;
  hev_state st;
  memset(&st, 0, sizeof st);
  st.struct_size = sizeof st;
  in.speed_mps = 50.0 / 3.6;
  assert_int_equal(hev_step(v, &in, &st), HEV_OK);
  /* 50 km/h steady: F = 120 + 0.3 * 50 + 0.035 * 2500 = 222.5 N, P = F v */
  assert_double_near(st.wheel_force_N, 222.5, 1e-9);
  assert_double_near(st.wheel_power_W, 222.5 * 50.0 / 3.6, 1e-9);
  /* ICE power = P / (0.98 * 0.96) + 300 W / 0.67 (final drive, gearbox, alternator) */
  assert_double_near(st.ice_power_W, st.wheel_power_W / (0.98 * 0.96) + 300.0 / 0.67, 1e-6);
  assert_true(st.gear >= 1 && st.gear <= 6);
  /* speed from the gear: v / r * i_fd * i_gear, in rpm */
  const double ratios[] = {3.62, 2.12, 1.39, 1.03, 0.81, 0.67};
  assert_double_near(st.ice_speed_rpm, 50.0 / 3.6 / 0.31 * 3.94 * ratios[st.gear - 1] * 30.0 / 3.14159265358979323846, 1e-6);
  assert_true(st.ice_speed_rpm >= 1150.0);
  assert_int_equal(st.mode, HEV_MODE_ICE);

  /* At rest the ICE idles and carries the alternator only. */
  in.speed_mps = 0;
  assert_int_equal(hev_step(v, &in, &st), HEV_OK);
  assert_int_equal(st.gear, 0);
  assert_double_near(st.ice_speed_rpm, 800.0, 1e-9);
  assert_double_near(st.ice_power_W, 300.0 / 0.67, 1e-9);
  assert_true(st.fuel_rate_g_per_s > 0.0);
  assert_int_equal(st.mode, HEV_MODE_STANDSTILL);

  /* Hard braking at 100 km/h: fuel cut off, the brakes take what the ICE
   * drag and the driveline cannot. */
  in.speed_mps = 100.0 / 3.6;
  in.accel_mps2 = -3.0;
  assert_int_equal(hev_step(v, &in, &st), HEV_OK);
  assert_int_equal(st.mode, HEV_MODE_BRAKE);
  assert_int_equal(st.fuel_cut, 1);
  assert_double_near(st.fuel_rate_g_per_s, 0.0, 0.0);
  assert_true(st.brake_power_W > 0.0);
  assert_true(st.ice_torque_Nm < 0.0);
  assert_double_near(st.wheel_power_delivered_W, st.wheel_power_W, 1e-6);
  hev_vehicle_destroy(v);
  hev_context_destroy(ctx);
}

static void slope_adds_potential_energy(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  double t[101], vv[101], flat[101], hill[101];
  for (int i = 0; i <= 100; i++) {
    t[i] = i;
    vv[i] = 10.0;
    flat[i] = 0.0;
    hill[i] = 5.0;
  }
  hev_cycle *a, *b;
  assert_int_equal(hev_cycle_from_arrays(ctx, 101, t, vv, flat, &a), HEV_OK);
  assert_int_equal(hev_cycle_from_arrays(ctx, 101, t, vv, hill, &b), HEV_OK);
  hev_vehicle *v = make(ctx, "conventional", NULL, 0);
  hev_summary sa = run(v, a, NULL, NULL), sb = run(v, b, NULL, NULL);
  /* 1000 m along a 5 % road climbs 1000 * 0.05 / sqrt(1.0025) m */
  double dh = 1000.0 * 0.05 / sqrt(1.0025);
  assert_double_near((sb.wheel_energy_pos_kWh - sa.wheel_energy_pos_kWh) * 3.6e6, 1500.0 * 9.80665 * dh, 1e-3);
  assert_true(fabs(sb.audit_residual_rel) < 1e-9);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(a);
  hev_cycle_destroy(b);
  hev_context_destroy(ctx);
}

static void deficit_is_reported_not_hidden(void **state) {
  (void)state;
  hev_context *ctx;
  hev_cycle *c;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "us06", &c), HEV_OK);
  hev_vehicle *v = make(ctx, "conventional", "ice.rated_power_kW", 25.0);
  hev_summary s = run(v, c, check_step, NULL);
  assert_true(s.trace_deficit_steps > 0);
  assert_true(s.deficit_energy_kWh > 0.0);
  assert_true(fabs(s.audit_residual_rel) < 1e-9); /* the audit uses what was delivered */
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

static int stop_at_ten(void *user, const hev_state *s) {
  (void)user;
  return s->step >= 10;
}

static void errors_and_no_allocation(void **state) {
  (void)state;
  counter cnt = {0, 0};
  hev_allocator al = {sizeof al, count_alloc, count_free, &cnt};
  hev_context *ctx;
  hev_cycle *c;
  assert_int_equal(hev_context_create(&al, &ctx), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  hev_vehicle *v = make(ctx, "conventional", NULL, 0);
  long before = cnt.allocs;
  hev_summary s1 = run(v, c, NULL, NULL), s2 = run(v, c, NULL, NULL);
  assert_int_equal(cnt.allocs, before); /* hev_run and hev_step allocate nothing */
  assert_memory_equal(&s1, &s2, sizeof s1); /* and are deterministic */

  hev_step_input in = HEV_STEP_INPUT_INIT;
  in.speed_mps = NAN;
  assert_int_equal(hev_step(v, &in, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(v), "speed_mps must be >= 0");
  CONTAINS(hev_vehicle_error(v), "got nan");
  in.speed_mps = 10;
  in.dt_s = 0;
  assert_int_equal(hev_step(v, &in, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(v), "dt_s must be > 0");
  in.dt_s = 1;
  in.slope_percent = INFINITY;
  assert_int_equal(hev_step(v, &in, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(v), "slope_percent");
  in.struct_size = 4;
  assert_int_equal(hev_step(v, &in, NULL), HEV_ERR_ARG);
  assert_int_equal(hev_step(NULL, &in, NULL), HEV_ERR_ARG);

  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  hev_state buf[3];
  buf[0].struct_size = sizeof buf[0];
  o.trace = buf;
  o.trace_capacity = 3;
  assert_int_equal(hev_run(v, c, &o, NULL, NULL, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(v), "room for 3 states, the cycle has 1800 steps");
  o.trace = NULL;
  o.trace_capacity = 0;
  o.initial_soc = 1.5;
  assert_int_equal(hev_run(v, c, &o, NULL, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(v), "initial_soc");
  assert_int_equal(hev_run(v, c, NULL, NULL, stop_at_ten, NULL), HEV_ERR_ABORTED);
  hev_summary part;
  memset(&part, 0, sizeof part);
  part.struct_size = sizeof part;
  assert_int_equal(hev_get_summary(v, &part), HEV_OK);
  assert_int_equal(part.n_steps, 10);
  assert_int_equal(hev_run(v, NULL, NULL, NULL, NULL, NULL), HEV_ERR_ARG);

  /* a full trace into a caller buffer equals the callback's view */
  hev_state *trace = calloc(1800, sizeof *trace);
  trace[0].struct_size = sizeof *trace;
  o = (hev_run_options)HEV_RUN_OPTIONS_INIT;
  o.trace = trace;
  o.trace_capacity = 1800;
  assert_int_equal(hev_run(v, c, &o, NULL, NULL, NULL), HEV_OK);
  assert_int_equal(trace[1799].step, 1800);
  assert_double_near(trace[1799].distance_m, s1.distance_km * 1000.0, 1e-6);
  free(trace);

  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
  assert_int_equal(cnt.allocs, cnt.frees);
}

static void create_errors(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_vehicle *v = (hev_vehicle *)&v;
  assert_int_equal(hev_vehicle_create(ctx, NULL, &v), HEV_ERR_ARG);
  assert_null(v);
  assert_int_equal(hev_context_create(NULL, NULL), HEV_ERR_ARG);
  hev_allocator bad = {sizeof bad, NULL, NULL, NULL};
  hev_context *c2 = NULL;
  assert_int_equal(hev_context_create(&bad, &c2), HEV_ERR_ARG);
  assert_null(c2);
  /* an alternator load the idling ICE cannot carry */
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "conventional", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "ice.rated_power_kW", 1.0), HEV_OK);
  assert_int_equal(hev_spec_set(s, "lv.load_W", 5000.0), HEV_OK);
  assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_ERR_INCONSISTENT);
  /* 5000 W / 0.67 = 7462.69 W at the crank */
  CONTAINS(hev_last_error(ctx), "lv.load_W: 5000 W through the alternator (efficiency 0.67) needs 7462.69 W at the "
                                "crank, more than the ICE gives at idle");
  hev_spec_destroy(s);
  /* a user map whose fuel falls as torque rises */
  assert_int_equal(hev_spec_from_json(ctx,
                                      "{\"ice\": {\"fuel_map\": {\"speed_rpm\": [1000, 6000], \"torque_Nm\": [0, 50],"
                                      " \"fuel_g_per_s\": [2, 1, 4, 5]}}}",
                                      &s),
                   HEV_OK);
  assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_last_error(ctx), "ice.fuel_map.fuel_g_per_s: value 1 must not be below");
  hev_spec_destroy(s);
  hev_vehicle_destroy(NULL);
  hev_context_destroy(ctx);
}

/* A user fuel map linear in speed and torque, fuel = 0.1 + 0.0005 n + 0.008 T
 * (g/s, n in rpm, T in N m), which every bilinear interpolation reproduces
 * exactly, on a constant 50 km/h: the fuel follows by hand from the
 * driveline chain and the documented gear rule (docs/model/driveline.md). */
static double lin_fuel(double rpm, double T) { return 0.1 + 0.0005 * rpm + 0.008 * T; }

static void fuel_by_hand_with_a_linear_map(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "conventional", &s), HEV_OK);
  const double ms[] = {500, 7000}, mt[] = {0, 300};
  const double mf[] = {lin_fuel(500, 0), lin_fuel(500, 300), lin_fuel(7000, 0), lin_fuel(7000, 300)};
  const double fl_n[] = {500, 7000}, fl_t[] = {250, 250};
  const double pi = 3.14159265358979323846;
  assert_int_equal(hev_spec_set_array(s, "ice.fuel_map.speed_rpm", ms, 2), HEV_OK);
  assert_int_equal(hev_spec_set_array(s, "ice.fuel_map.torque_Nm", mt, 2), HEV_OK);
  assert_int_equal(hev_spec_set_array(s, "ice.fuel_map.fuel_g_per_s", mf, 4), HEV_OK);
  assert_int_equal(hev_spec_set_array(s, "ice.full_load.speed_rpm", fl_n, 2), HEV_OK);
  assert_int_equal(hev_spec_set_array(s, "ice.full_load.torque_Nm", fl_t, 2), HEV_OK);
  assert_int_equal(hev_spec_set(s, "ice.rated_speed_rpm", 6200), HEV_OK);
  assert_int_equal(hev_spec_set(s, "ice.max_speed_rpm", 6200), HEV_OK);
  assert_int_equal(hev_spec_set(s, "ice.rated_power_kW", 250.0 * 6200 * pi / 30 / 1000), HEV_OK);
  /* the map alone: no cold-start factor (test_procedure checks that one) */
  assert_int_equal(hev_spec_set(s, "ice.thermal.efficiency_lag_K", 0.0), HEV_OK);
  hev_vehicle *v = NULL;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  double t[61], sp[61];
  for (int i = 0; i <= 60; i++) t[i] = i, sp[i] = 50.0 / 3.6;
  hev_cycle *c;
  assert_int_equal(hev_cycle_from_arrays(ctx, 61, t, sp, NULL, &c), HEV_OK);
  hev_summary sum = run(v, c, NULL, NULL);

  /* by hand: F = 120 + 0.3 * 50 + 0.035 * 50^2 = 222.5 N; P_ICE = F v / (0.98 * 0.96) + 300 / 0.67 */
  double p_ice = 222.5 * 50.0 / 3.6 / (0.98 * 0.96) + 300.0 / 0.67;
  const double ratios[] = {3.62, 2.12, 1.39, 1.03, 0.81, 0.67};
  double best = 1e300;
  for (int g = 0; g < 6; g++) {
    double rpm = 50.0 / 3.6 / 0.31 * 3.94 * ratios[g] * 30.0 / pi;
    double T = p_ice / (rpm * pi / 30.0);
    if (rpm > 6200 || (g > 0 && rpm < 1150) || T > 0.9 * 250) continue; /* admissible, preferred */
    if (lin_fuel(rpm, T) < best) best = lin_fuel(rpm, T);
  }
  assert_double_near(sum.fuel_g, 60.0 * best, 1e-9 * sum.fuel_g);
  /* CO2 per gram of E10 = 1 / (10 * 0.1206 * 0.273) (GTR 15 Annex 7, docs/model/fuel.md) */
  assert_double_near(sum.co2_g, sum.fuel_g / (10.0 * 0.1206 * 0.273), 1e-9 * sum.co2_g);
  double km = 60.0 * 50.0 / 3600.0;
  assert_double_near(sum.distance_km, km, 1e-12);
  assert_double_near(sum.co2_g_per_km, sum.co2_g / km, 1e-9 * sum.co2_g_per_km);
  /* FC = (0.1206 / rho) * 0.273 * CO2 with the E10 reference density 0.7495 kg/l */
  assert_double_near(sum.fuel_l_per_100km, 0.1206 / 0.7495 * 0.273 * sum.co2_g_per_km, 1e-9);
  assert_double_near(sum.fuel_l, sum.fuel_l_per_100km * km / 100.0, 1e-12);
  assert_double_near(sum.ice_mean_power_kW, p_ice / 1000.0, 1e-9);
  assert_int_equal(sum.gear_shifts, 0);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
}

static void over_speed_is_a_deficit(void **state) {
  (void)state;
  hev_context *ctx;
  hev_cycle *c;
  hev_spec *s;
  hev_vehicle *v = NULL;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  assert_int_equal(hev_spec_from_preset(ctx, "conventional", &s), HEV_OK);
  /* one gear of 3.5: 6200 rpm at 6200 / (3.5 * 3.94) * 2 pi / 60 * 0.31 m = 49.2 km/h */
  assert_int_equal(hev_spec_set_text(s, "gearbox.ratios", "[3.5]"), HEV_OK);
  assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
  hev_summary sum = run(v, c, check_step, NULL);
  assert_true(sum.trace_deficit_steps > 0);
  assert_true(sum.deficit_energy_kWh > 0.1);
  assert_true(fabs(sum.audit_residual_rel) < 1e-9);
  /* at 60 km/h steady no ICE path exists: nothing delivered */
  hev_step_input in = HEV_STEP_INPUT_INIT;
  hev_state st;
  memset(&st, 0, sizeof st);
  st.struct_size = sizeof st;
  in.speed_mps = 60.0 / 3.6;
  assert_int_equal(hev_step(v, &in, &st), HEV_OK);
  assert_int_equal(st.deficit, 1);
  assert_int_equal(st.gear, 0);
  assert_double_near(st.wheel_power_delivered_W, 0.0, 0.0);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

static void tiny_distance_and_trace_stride(void **state) {
  (void)state;
  hev_context *ctx;
  hev_cycle *c;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  const double t[] = {0, 1, 2}, sp[] = {0, 1e-310, 0};
  assert_int_equal(hev_cycle_from_arrays(ctx, 3, t, sp, NULL, &c), HEV_OK);
  hev_vehicle *v = make(ctx, "conventional", NULL, 0);
  hev_summary sum = run(v, c, NULL, NULL);
  /* below 1 m the per-km figures are 0, never inf or NaN */
  assert_double_near(sum.co2_g_per_km, 0.0, 0.0);
  assert_double_near(sum.fuel_l_per_100km, 0.0, 0.0);
  assert_true(isfinite(sum.fuel_l) && sum.fuel_l > 0.0);
  hev_state buf[2];
  buf[0].struct_size = 4;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.trace = buf;
  o.trace_capacity = 2;
  assert_int_equal(hev_run(v, c, &o, NULL, NULL, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(v), "trace[0].struct_size must be sizeof(hev_state)");
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

static int keep_last(void *user, const hev_state *s) {
  *(hev_state *)user = *s;
  return 0;
}

/* conventional-hatchback at a steady 72 km/h up a 3 % slope, ICE hot (k = 1,
 * docs/model/control.md section 5), every figure from outside the library:
 * road load eqs. A1-A5, the driveline chain of docs/model/driveline.md, and the
 * fuel rate of the default SI map rebuilt independently from its four source
 * files by docs/model/ice.md sections 1-5 (c = 0.97307). */
static void default_map_point_by_hand(void **state) {
  (void)state;
  hev_context *ctx;
  hev_cycle *c;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  double t[101], sp[101], sl[101];
  for (int i = 0; i <= 100; i++) {
    t[i] = i;
    sp[i] = 20.0;
    sl[i] = 3.0;
  }
  assert_int_equal(hev_cycle_from_arrays(ctx, 101, t, sp, sl, &c), HEV_OK);
  hev_vehicle *v = make(ctx, "conventional-hatchback", NULL, 0);
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.ice_start = HEV_ICE_START_HOT;
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  hev_state last;
  memset(&last, 0, sizeof last);
  if (hev_run(v, c, &o, &sum, keep_last, &last)) fail_msg("%s", hev_vehicle_error(v));
  /* A2: 96.13 + 0.57187 * 72 + 0.030657 * 72^2 = 296.230528 N; A4: 1304 * 9.80665
   * * 0.03 / sqrt(1.0009) = 383.463628 N; A5: x 20 m/s */
  assert_double_near(last.wheel_force_N, 679.6941561755516, 1e-9);
  assert_double_near(last.wheel_power_W, 13593.883123511032, 1e-7);
  /* 6th gear: 20 / 0.3016 * 3.611 * 0.690 rad/s = 1577.7806 rpm */
  assert_int_equal(last.gear, 6);
  assert_double_near(last.ice_speed_rpm, 1577.7806286140672, 1e-9);
  /* P_ICE = P_w / (0.98 * 0.96) + 300 / 0.67 = 14 897.04 W, T = 90.1623 N m */
  assert_double_near(last.ice_power_W, 14897.0417249727, 1e-7);
  assert_double_near(last.ice_torque_Nm, 90.16226153283178, 1e-9);
  /* the rebuilt map: 1.1450567 g/s there, brake efficiency 0.31377 */
  assert_double_near(last.fuel_rate_g_per_s, 1.1450566522365948, 1e-9);
  /* g CO2 per g fuel 1 / (10 * 0.1206 * 0.273) = 3.037316 (docs/model/fuel.md) */
  assert_double_near(sum.co2_g / sum.fuel_g, 1.0 / (10.0 * 0.1206 * 0.273), 1e-12);
  assert_double_near(sum.fuel_g, 100.0 * 1.1450566522365948, 1e-7);
  assert_double_near(sum.ice_energy_kWh, 100.0 * 14897.0417249727 / 3.6e6, 1e-9);
  assert_double_near(sum.ice_mean_power_kW, 14.8970417249727, 1e-9);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* From the trace callback, the calls that would change the vehicle in the
 * run are refused and the run goes on as without them; the readers work,
 * and so does another vehicle. */
typedef struct nested {
  hev_vehicle *v, *other;
  const hev_cycle *c;
  int calls, refused, read_ok, other_ok;
} nested;
static int call_back_in(void *user, const hev_state *s) {
  nested *n = user;
  hev_state g;
  memset(&g, 0, sizeof g);
  g.struct_size = sizeof g;
  if (hev_get_state(n->v, &g) == HEV_OK && memcmp(&g, s, sizeof g) == 0) n->read_ok++;
  if (++n->calls != 5) return 0;
  hev_step_input in = HEV_STEP_INPUT_INIT;
  hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
  hev_procedure_result pr;
  memset(&pr, 0, sizeof pr);
  pr.struct_size = sizeof pr;
  n->refused += hev_run(n->v, n->c, NULL, NULL, NULL, NULL) == HEV_ERR_ARG;
  CONTAINS(hev_vehicle_error(n->v), "hev_run: the vehicle is in a run");
  n->refused += hev_step(n->v, &in, NULL) == HEV_ERR_ARG;
  n->refused += hev_vehicle_reset(n->v, NULL) == HEV_ERR_ARG;
  n->refused += hev_procedure_run(n->v, &po, &pr) == HEV_ERR_ARG;
  n->other_ok = hev_run(n->other, n->c, NULL, NULL, NULL, NULL) == HEV_OK;
  return 0;
}

static void calls_from_the_trace_callback(void **state) {
  (void)state;
  hev_context *ctx;
  hev_cycle *c;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  hev_vehicle *v = make(ctx, "conventional", NULL, 0), *other = make(ctx, "conventional", NULL, 0);
  hev_summary ref = run(v, c, NULL, NULL);
  nested n = {v, other, c, 0, 0, 0, 0};
  hev_summary got = run(v, c, call_back_in, &n);
  assert_int_equal(n.refused, 4);
  assert_int_equal(n.read_ok, n.calls);
  assert_int_equal(n.other_ok, 1);
  assert_memory_equal(&got, &ref, sizeof got);
  hev_summary after = run(v, c, NULL, NULL);
  assert_memory_equal(&after, &ref, sizeof after);
  hev_vehicle_destroy(v);
  hev_vehicle_destroy(other);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(cycle_energy_matches_gtr15_annex7),
    cmocka_unit_test(audit_closes_on_every_builtin_cycle),
    cmocka_unit_test(driveline_chain_by_hand),
    cmocka_unit_test(slope_adds_potential_energy),
    cmocka_unit_test(deficit_is_reported_not_hidden),
    cmocka_unit_test(errors_and_no_allocation),
    cmocka_unit_test(create_errors),
    cmocka_unit_test(fuel_by_hand_with_a_linear_map),
    cmocka_unit_test(over_speed_is_a_deficit),
    cmocka_unit_test(tiny_distance_and_trace_stride),
    cmocka_unit_test(default_map_point_by_hand),
    cmocka_unit_test(calls_from_the_trace_callback),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
