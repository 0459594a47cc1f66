/* Phase results and test procedures through the public API: the phases of
 * a run add up to its totals and cover the cycle's phases; each
 * procedure's headline is recomputed here from the figures it reports
 * (the FTP-75 bags, the plug-in's phases with a utility-factor curve coded
 * again below, the WLTP criterion and corrections); the ICE start
 * options; every refused input names what is wrong.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hevsim/hevsim.h"
#include "support/contains.h"
#include "support/near.h"

typedef struct fixture {
  hev_context *ctx;
  hev_spec *spec;
  hev_vehicle *v;
} fixture;

static void make(fixture *f, const char *preset) {
  assert_int_equal(hev_context_create(NULL, &f->ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(f->ctx, preset, &f->spec), HEV_OK);
  assert_int_equal(hev_vehicle_create(f->ctx, f->spec, &f->v), HEV_OK);
}

static void drop(fixture *f) {
  hev_vehicle_destroy(f->v);
  hev_spec_destroy(f->spec);
  hev_context_destroy(f->ctx);
}

static hev_cycle *cycle(const fixture *f, const char *name) {
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_builtin(f->ctx, name, &c), HEV_OK);
  return c;
}

/* The European UF curve, coded again from docs/reference (regulation 2.2). */
static double uf_curve(double d) {
  static const double c[10] = {26.25, -38.94, -631.05, 5964.83, -25094.6, 60380.21, -87517.16, 75513.77,
                               -35748.77, 7154.94};
  double s = 0.0;
  for (int i = 0; i < 10; i++) s += c[i] * pow(d / 800.0, i + 1);
  return 1.0 - exp(-s);
}

/* Run options writing phase results to ph (n elements, all offered). */
static hev_run_options phase_options(hev_phase_result *ph, int n) {
  memset(ph, 0, sizeof *ph * (size_t)n);
  ph[0].struct_size = sizeof ph[0];
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.phases = ph;
  o.phase_capacity = n;
  return o;
}

/* The phases of a twice-driven WLTC: they tile the run, add up to its
 * totals, and each has the distance of its cycle phase. */
static void phases_add_up(void **state) {
  (void)state;
  fixture f;
  make(&f, "powersplit-full-hatchback");
  hev_cycle *c = cycle(&f, "wltc3b");
  hev_phase_result ph[8];
  hev_run_options o = phase_options(ph, 8);
  o.repeat = 2;
  hev_summary s = {0};
  s.struct_size = sizeof s;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
  assert_int_equal(s.n_phases, 8);
  double d = 0.0, fuel = 0.0, e = 0.0, on = 0.0, wheel = 0.0, t = 0.0;
  for (int k = 0; k < 8; k++) {
    hev_phase_info pi = HEV_PHASE_INFO_INIT;
    assert_int_equal(hev_cycle_get_phase(c, k % 4, &pi), HEV_OK);
    assert_string_equal(ph[k].name, pi.name);
    assert_int_equal(ph[k].cycle_index, k / 4);
    assert_int_equal(ph[k].phase_index, k % 4);
    /* the run's distance is the sum of mean speeds times dt: the trapezoid of the cycle */
    assert_rel(ph[k].distance_km, pi.distance_m / 1000.0, 1e-12);
    assert_double_near(ph[k].t_start_s, t, 1e-9);
    t = ph[k].t_end_s;
    assert_rel(ph[k].co2_g_per_km, ph[k].co2_g / ph[k].distance_km, 1e-12);
    d += ph[k].distance_km, fuel += ph[k].fuel_g, e += ph[k].delta_e_reess_Wh, on += ph[k].ice_on_time_s;
    wheel += ph[k].wheel_energy_pos_kWh;
  }
  assert_double_near(t, s.duration_s, 1e-9);
  assert_rel(d, s.distance_km, 1e-12);
  assert_rel(fuel, s.fuel_g, 1e-12);
  assert_rel(e, s.delta_e_reess_Wh, 1e-9);
  assert_double_near(on, s.ice_on_time_s, 1e-9);
  assert_rel(wheel, s.wheel_energy_pos_kWh, 1e-12);
  /* a cycle without phases is one, named by the cycle */
  hev_cycle *h = cycle(&f, "hwfet");
  o.repeat = 1;
  assert_int_equal(hev_run(f.v, h, &o, &s, NULL, NULL), HEV_OK);
  assert_int_equal(s.n_phases, 1);
  assert_string_equal(ph[0].name, "hwfet");
  assert_rel(ph[0].fuel_g, s.fuel_g, 1e-12);
  hev_cycle_destroy(h);
  hev_cycle_destroy(c);
  drop(&f);
}

static int stop_at_1000(void *user, const hev_state *s) {
  (void)user;
  return s->step >= 1000;
}

/* A run the trace callback stops: its summary counts no phase of the
 * unfinished drive. */
static void phases_of_a_stopped_run(void **state) {
  (void)state;
  fixture f;
  make(&f, "conventional-hatchback");
  hev_cycle *c = cycle(&f, "wltc3b");
  hev_phase_result ph[8];
  hev_run_options o = phase_options(ph, 8);
  o.repeat = 2;
  hev_summary s = {0};
  s.struct_size = sizeof s;
  assert_int_equal(hev_run(f.v, c, &o, &s, stop_at_1000, NULL), HEV_ERR_ABORTED);
  assert_int_equal(s.n_phases, 0);
  hev_cycle_destroy(c);
  drop(&f);
}

static void phases_refused(void **state) {
  (void)state;
  fixture f;
  make(&f, "conventional-hatchback");
  hev_cycle *c = cycle(&f, "wltc3b");
  hev_phase_result ph[4];
  hev_run_options o = phase_options(ph, 4);
  o.phase_capacity = 3;
  assert_int_equal(hev_run(f.v, c, &o, NULL, NULL, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(f.v), "phases: room for 3 results, the run has 4 phases");
  o.phase_capacity = 4;
  ph[0].struct_size = 12;
  assert_int_equal(hev_run(f.v, c, &o, NULL, NULL, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(f.v), "phases[0].struct_size");
  o.phases = NULL;
  assert_int_equal(hev_run(f.v, c, &o, NULL, NULL, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(f.v), "phases: 4 elements given with a NULL buffer");
  hev_cycle_destroy(c);
  drop(&f);
}

/* ICE starts: cold at ambient, hot at the thermostat, or as given; a
 * temperature the lumped model would clamp is refused. */
static void ice_start_options(void **state) {
  (void)state;
  fixture f;
  make(&f, "parallel-full-suv");
  hev_cycle *c = cycle(&f, "wltc3b");
  hev_summary s = {0};
  s.struct_size = sizeof s;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  double ambient, thermostat;
  assert_int_equal(hev_spec_get(f.spec, "ambient_C", &ambient), HEV_OK);
  assert_int_equal(hev_spec_get(f.spec, "ice.thermal.thermostat_C", &thermostat), HEV_OK);
  o.ice_start = HEV_ICE_START_COLD;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
  assert_double_near(s.ice_start_temperature_C, ambient, 0.0);
  double cold_fuel = s.fuel_g;
  o.ice_start = HEV_ICE_START_HOT;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
  assert_int_equal(s.ice_start, HEV_ICE_START_HOT);
  assert_double_near(s.ice_start_temperature_C, thermostat, 0.0);
  /* a warm ICE is not kept running to warm up: it burns no more */
  assert_true(s.fuel_g <= cold_fuel);
  o.ice_start = HEV_ICE_START_GIVEN;
  o.ice_temperature_C = 50.0;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
  assert_double_near(s.ice_start_temperature_C, 50.0, 0.0);
  o.ice_temperature_C = thermostat + 1.0;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(f.v), "ice_temperature_C: must be within [-40, 90] (ice.thermal.thermostat_C)");
  /* the run's ambient: a colder cold start burns more; refused out of range */
  o.ice_start = HEV_ICE_START_COLD;
  o.ambient_C = -7.0;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
  assert_double_near(s.ambient_C, -7.0, 0.0);
  assert_double_near(s.ice_start_temperature_C, -7.0, 0.0);
  assert_true(s.fuel_g > cold_fuel);
  double cold7_fuel = s.fuel_g;
  /* the vehicle's own start, ice.initial_temperature_C not given: its
   * default is the run's ambient (a cold start), not the vehicle file's
   * ambient_C (it stayed at 23 degC under -7) */
  o.ice_start = HEV_ICE_START_VEHICLE;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
  assert_double_near(s.ice_start_temperature_C, -7.0, 0.0);
  assert_double_near(s.fuel_g, cold7_fuel, 0.0);
  {
    /* given, the vehicle's start stays where it is given */
    hev_spec *given;
    hev_vehicle *vg;
    assert_int_equal(hev_spec_from_preset(f.ctx, "parallel-full-suv", &given), HEV_OK);
    assert_int_equal(hev_spec_set(given, "ice.initial_temperature_C", 50.0), HEV_OK);
    assert_int_equal(hev_vehicle_create(f.ctx, given, &vg), HEV_OK);
    assert_int_equal(hev_run(vg, c, &o, &s, NULL, NULL), HEV_OK);
    assert_double_near(s.ice_start_temperature_C, 50.0, 0.0);
    assert_double_near(s.ambient_C, -7.0, 0.0);
    hev_vehicle_destroy(vg);
    hev_spec_destroy(given);
  }
  o.ice_start = HEV_ICE_START_COLD;
  o.ambient_C = 70.0;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(f.v), "ambient_C: must be within [-40, 60] degC, or below -273.15 for the vehicle's, got 70");
  o.ambient_C = NAN; /* not the sentinel: it meant the vehicle's before */
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(f.v), "ambient_C: must be within [-40, 60] degC");
  CONTAINS(hev_vehicle_error(f.v), "got nan");
  o.ambient_C = -300.0; /* the vehicle's again */
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
  assert_double_near(s.ambient_C, ambient, 0.0);
  assert_double_near(s.fuel_g, cold_fuel, 0.0);
  o.ice_start = 7;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(f.v), "ice_start: must be an enum hev_ice_start (0..3), got 7");
  hev_cycle_destroy(c);
  drop(&f);
}

/* The cold-start fuel factor on a conventional vehicle (docs/model/control.md
 * section 5): a cold start burns more, most of it in the Low phase; with the
 * factor off the temperature changes nothing. */
static void cold_start_conventional(void **state) {
  (void)state;
  fixture f;
  make(&f, "conventional-hatchback");
  hev_cycle *c = cycle(&f, "wltc3b");
  double fuel[2][2], low[2];
  for (int off = 0; off < 2; off++) {
    if (off) {
      hev_vehicle_destroy(f.v);
      assert_int_equal(hev_spec_set(f.spec, "ice.thermal.efficiency_lag_K", 0.0), HEV_OK);
      assert_int_equal(hev_vehicle_create(f.ctx, f.spec, &f.v), HEV_OK);
    }
    for (int hot = 0; hot < 2; hot++) {
      hev_phase_result ph[4];
      hev_run_options o = phase_options(ph, 4);
      o.ice_start = hot ? HEV_ICE_START_HOT : HEV_ICE_START_COLD;
      hev_summary s = {0};
      s.struct_size = sizeof s;
      assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
      fuel[off][hot] = s.fuel_g;
      if (!off) low[hot] = ph[0].fuel_g;
    }
  }
  assert_true(fuel[0][0] > fuel[0][1]);
  /* most of the extra fuel is burnt in the Low phase, while the ICE warms */
  assert_true(low[0] - low[1] > 0.5 * (fuel[0][0] - fuel[0][1]));
  /* the Low phase's penalty is of the order the literature reports: a few to
   * a few tens of per cent, not a factor */
  assert_true(low[0] / low[1] > 1.02 && low[0] / low[1] < 1.5);
  assert_double_near(fuel[1][0], fuel[1][1], 0.0); /* no factor: the temperature does not matter */
  assert_double_near(fuel[0][1], fuel[1][1], 1e-9 * fuel[1][1]); /* a warm start runs on the map */
  hev_cycle_destroy(c);
  drop(&f);
}

static hev_procedure_result run_procedure(fixture *f, int32_t p, hev_phase_result *ph, int64_t cap) {
  hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
  po.procedure = p;
  if (ph) ph[0].struct_size = sizeof ph[0];
  po.phases = ph;
  po.phase_capacity = cap;
  hev_procedure_result r;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  int st = hev_procedure_run(f->v, &po, &r);
  if (st) fail_msg("%s: %s", hev_procedure_name(p), hev_vehicle_error(f->v));
  return r;
}

/* WLTP: the criterion from the reported energies, the headline chosen by
 * it, the corrections consistent with K and the Willans factor. */
static void wltp_headline(void **state) {
  (void)state;
  fixture f;
  make(&f, "parallel-full-suv");
  hev_phase_result ph[4];
  hev_procedure_result r = run_procedure(&f, HEV_PROCEDURE_WLTP, ph, 4);
  assert_int_equal(r.n_phases, 4);
  assert_rel(r.rcb_criterion_percent, 100.0 * 0.0036 * fabs(r.cs_delta_e_reess_Wh) / r.cs_fuel_energy_MJ, 1e-12);
  assert_double_near(r.rcb_threshold_percent, 0.5, 0.0);
  /* the cold start costs CO2: the same test from a warm ICE emits less */
  assert_true(r.cs_hot_co2_g_per_km < r.cs_co2_g_per_km);
  hev_procedure_result hw = run_procedure(&f, HEV_PROCEDURE_HWFET, NULL, 0);
  assert_double_near(hw.cs_hot_co2_g_per_km, hw.cs_co2_g_per_km, 0.0); /* HWFET starts warm */
  assert_int_equal(r.rcb_applies, r.cs_delta_e_reess_Wh < 0.0 && r.rcb_criterion_percent > 0.5);
  assert_int_equal(r.rcb_regression_status, HEV_RCB_REGRESSION_OK);
  assert_true(r.rcb_runs >= 3);
  assert_rel(r.co2_rcb_regression_g_per_km, r.cs_co2_g_per_km - r.rcb_k_co2_g_per_km_per_Wh * r.cs_delta_e_reess_Wh,
             1e-12);
  /* petrol E10, natural aspiration: 174 g/MJ, eta 0.67 */
  assert_rel(r.co2_rcb_willans_g_per_km,
             r.cs_co2_g_per_km - 0.0036 * r.cs_delta_e_reess_Wh / 0.67 * 174.0 / r.distance_km, 1e-12);
  double expect = !r.rcb_applies ? r.cs_co2_g_per_km : r.co2_rcb_regression_g_per_km;
  assert_double_near(r.co2_g_per_km, expect, 0.0);
  /* the uncorrected test's phases add up to it */
  double co2 = 0.0, d = 0.0;
  for (int k = 0; k < 4; k++) co2 += ph[k].co2_g, d += ph[k].distance_km;
  assert_rel(co2 / d, r.cs_co2_g_per_km, 1e-12);
  /* the balanced run is balanced; the regression slope is positive (charging the battery costs fuel) and of
   * the size of an ICE making electricity: 0.2 .. 2 g CO2 per Wh stored over the cycle's distance */
  assert_int_equal(r.cs_status, HEV_CS_BALANCED);
  assert_true(fabs(r.balanced_delta_soc) <= 0.0005);
  assert_true(r.rcb_k_co2_g_per_km_per_Wh * r.distance_km > 0.2 && r.rcb_k_co2_g_per_km_per_Wh * r.distance_km < 2.0);
  /* l/100 km by Annex 7 for E10 at 0.7495 kg/l; US units */
  assert_rel(r.fuel_l_per_100km, 0.1206 / 0.7495 * 0.273 * r.co2_g_per_km, 1e-12);
  assert_rel(r.co2_g_per_mi, r.co2_g_per_km * 1.609344, 1e-12);
  assert_rel(r.fuel_mpg, 235.2145833 / r.fuel_l_per_100km, 1e-8);
  drop(&f);
}

/* FTP: the headline is the 0.43 / 0.57 weighting of the bags it reports:
 * a conventional car's three FTP-75 bags (bag 2 counts in both halves), a
 * hybrid's four bags of the UDDS driven twice (40 CFR 600.115(c)), from its
 * balanced run. */
static void ftp75_weighting(void **state) {
  (void)state;
  fixture f;
  make(&f, "conventional-hatchback");
  hev_phase_result ph[4];
  hev_procedure_result r = run_procedure(&f, HEV_PROCEDURE_FTP75, ph, 4);
  assert_int_equal(r.n_phases, 3);
  assert_string_equal(ph[0].name, "bag1");
  assert_string_equal(ph[2].name, "bag3");
  double cold = (ph[0].co2_g + ph[1].co2_g) / (ph[0].distance_km + ph[1].distance_km);
  double hot = (ph[2].co2_g + ph[1].co2_g) / (ph[2].distance_km + ph[1].distance_km);
  assert_rel(r.co2_g_per_km, 0.43 * cold + 0.57 * hot, 1e-12);
  assert_double_near(r.rcb_threshold_percent, 1.0, 0.0);
  drop(&f);

  make(&f, "powersplit-full-hatchback");
  r = run_procedure(&f, HEV_PROCEDURE_FTP75, ph, 4);
  assert_int_equal(r.n_phases, 4);
  const char *names[4] = {"bag1", "bag2", "bag1", "bag2"};
  for (int k = 0; k < 4; k++) {
    assert_string_equal(ph[k].name, names[k]);
    assert_int_equal(ph[k].cycle_index, k / 2);
  }
  cold = (ph[0].co2_g + ph[1].co2_g) / (ph[0].distance_km + ph[1].distance_km);
  hot = (ph[2].co2_g + ph[3].co2_g) / (ph[2].distance_km + ph[3].distance_km);
  assert_rel(r.co2_g_per_km, 0.43 * cold + 0.57 * hot, 1e-12);
  assert_double_near(r.co2_g_per_km, r.co2_balanced_g_per_km, 0.0);
  /* balanced over the four bags together */
  double e = 0.0;
  for (int k = 0; k < 4; k++) e += ph[k].delta_e_reess_Wh;
  assert_true(fabs(r.balanced_delta_soc) <= 0.0005);
  assert_true(fabs(e) < 0.01 * r.cs_fuel_energy_MJ / 0.0036);
  drop(&f);
}

/* phev-wltp: the weighting recomputed from the reported phases with the UF
 * curve above, the break-off criterion from the reported energies. */
static void phev_weighting(void **state) {
  (void)state;
  fixture f;
  make(&f, "parallel-phev-suv");
  hev_phase_result ph[64];
  hev_procedure_result r = run_procedure(&f, HEV_PROCEDURE_PHEV_WLTP, ph, 64);
  assert_int_equal(r.cd_break_off_reached, 1);
  assert_true(r.cd_cycles >= 2);
  assert_int_equal(r.cd_transition_cycle, r.cd_cycles - 1);
  assert_int_equal(r.n_phases, 4 * r.cd_cycles);
  /* break-off: each cycle before the confirmation cycle changed the battery
   * by 4 % or more of its energy demand, the confirmation cycle by less */
  for (int cyc = 0; cyc < r.cd_cycles; cyc++) {
    double e = 0.0, demand = 0.0;
    for (int p = 0; p < 4; p++) e += ph[4 * cyc + p].delta_e_reess_Wh, demand += ph[4 * cyc + p].wheel_energy_pos_kWh;
    double rel = 100.0 * fabs(e) / (1000.0 * demand);
    if (cyc < r.cd_cycles - 1)
      assert_true(rel >= 4.0);
    else
      assert_true(rel < 4.0);
  }
  int k = 4 * r.cd_transition_cycle;
  double dist = 0.0, before = 0.0, co2_w = 0.0, ec_w = 0.0, uf_sum = 0.0;
  for (int j = 0; j < k; j++) {
    dist += ph[j].distance_km;
    double now = uf_curve(dist), uf = now - before;
    before = now;
    uf_sum += uf;
    co2_w += uf * ph[j].co2_g_per_km;
    ec_w += uf * -ph[j].delta_e_reess_Wh / ph[j].distance_km;
  }
  assert_rel(r.cd_range_km, dist, 1e-12);
  assert_rel(r.uf_sum, uf_sum, 1e-9);
  double cs = !r.rcb_applies ? r.cs_co2_g_per_km
              : r.rcb_regression_status == HEV_RCB_REGRESSION_OK ? r.co2_rcb_regression_g_per_km
                                                                 : r.co2_rcb_willans_g_per_km;
  assert_double_near(r.co2_cs_g_per_km, cs, 0.0);
  assert_rel(r.co2_weighted_g_per_km, co2_w + (1.0 - uf_sum) * cs, 1e-9);
  assert_double_near(r.co2_g_per_km, r.co2_weighted_g_per_km, 0.0);
  assert_rel(r.co2_cd_g_per_km, co2_w / uf_sum, 1e-9);
  assert_rel(r.ec_weighted_Wh_per_km, ec_w, 1e-9);
  assert_rel(r.fuel_weighted_l_per_100km, 0.1206 / 0.7495 * 0.273 * r.co2_weighted_g_per_km, 1e-12);
  /* the plug-in's charge-depleting test uses electricity and saves fuel */
  assert_true(r.co2_cd_g_per_km < r.cs_co2_g_per_km);
  assert_true(r.ec_weighted_Wh_per_km > 0.0);
  assert_true(r.cd_electric_range_km > 0.0 && r.cd_electric_range_km <= r.cd_range_km + 23.3);
  drop(&f);
}

/* A balanced run that jumps (no s_const within the tolerance): the Kia
 * Niro of the validation set on US06 (docs/validation.md). The balanced CO2
 * is the line through the search's two bracketing runs at delta SoC = 0,
 * recomputed here from those two runs. */
static void jump_interpolated(void **state) {
  (void)state;
  fixture f;
  char path[1024];
  const char *d = getenv("HEVSIM_TEST_DATA");
  snprintf(path, sizeof path, "%.800s/../regression/validation/kia-niro-hev-DE-U1G6GD170F.json", d ? d : "tests/data");
  assert_int_equal(hev_context_create(NULL, &f.ctx), HEV_OK);
  assert_int_equal(hev_spec_from_file(f.ctx, path, &f.spec), HEV_OK);
  assert_int_equal(hev_vehicle_create(f.ctx, f.spec, &f.v), HEV_OK);
  hev_procedure_result r = run_procedure(&f, HEV_PROCEDURE_US06, NULL, 0);
  if (r.cs_status != HEV_CS_JUMP) {
    /* a model change moved the staircase: the case needs another vehicle */
    fail_msg("the Niro's US06 no longer jumps (cs_status %d): choose another jump case", (int)r.cs_status);
  }
  assert_int_equal(r.balanced_interpolated, 1);
  /* the search again, to read its bracketing runs, then each of them */
  hev_cycle *c = cycle(&f, "us06");
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.ice_start = HEV_ICE_START_HOT;
  o.charge_sustaining = 1;
  hev_summary s = {0};
  s.struct_size = sizeof s;
  assert_int_equal(hev_run(f.v, c, &o, &s, NULL, NULL), HEV_OK);
  assert_true(s.cs_delta_soc_lo < 0.0 && s.cs_delta_soc_hi > 0.0);
  double co2[2], g[2], sc[2] = {s.cs_s_lo, s.cs_s_hi};
  for (int k = 0; k < 2; k++) {
    hev_run_options ok = HEV_RUN_OPTIONS_INIT;
    ok.ice_start = HEV_ICE_START_HOT;
    ok.s_const = sc[k];
    hev_summary sk = {0};
    sk.struct_size = sizeof sk;
    assert_int_equal(hev_run(f.v, c, &ok, &sk, NULL, NULL), HEV_OK);
    co2[k] = sk.co2_g_per_km, g[k] = sk.delta_soc;
  }
  assert_double_near(g[0], s.cs_delta_soc_lo, 1e-12);
  assert_double_near(g[1], s.cs_delta_soc_hi, 1e-12);
  double w = -g[0] / (g[1] - g[0]);
  assert_rel(r.co2_balanced_g_per_km, co2[0] + w * (co2[1] - co2[0]), 1e-12);
  assert_rel(r.co2_g_per_km, r.co2_balanced_g_per_km, 1e-15); /* the EPA headline */
  assert_true(r.co2_balanced_g_per_km > fmin(co2[0], co2[1]) && r.co2_balanced_g_per_km < fmax(co2[0], co2[1]));
  hev_cycle_destroy(c);
  drop(&f);
}

static void procedure_refused(void **state) {
  (void)state;
  fixture f;
  make(&f, "conventional-hatchback");
  hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
  hev_procedure_result r;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  assert_int_equal(hev_procedure_run(NULL, &po, &r), HEV_ERR_ARG);
  assert_int_equal(hev_procedure_run(f.v, NULL, &r), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(f.v), "options must not be NULL");
  assert_int_equal(hev_procedure_run(f.v, &po, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(f.v), "result must not be NULL");
  r.struct_size = 8;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(f.v), "hev_procedure_result: struct_size 8");
  r.struct_size = sizeof r;
  po.procedure = 9;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(f.v), "procedure: must be an enum hev_procedure (0..4), got 9");
  po.procedure = HEV_PROCEDURE_PHEV_WLTP;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_UNSUPPORTED);
  CONTAINS(hev_vehicle_error(f.v), "phev-wltp: the vehicle has no traction battery");
  po.procedure = HEV_PROCEDURE_WLTP;
  po.rcb_efficiency = 1.5;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(f.v), "rcb_efficiency: must be within [0.1, 1], or <= 0 for 0.67, got 1.5");
  po.rcb_efficiency = 5e-324; /* the Willans correction divided by it: -inf, returned as a result before */
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(f.v), "rcb_efficiency: must be within [0.1, 1], or <= 0 for 0.67, got 4.94066e-324");
  po.rcb_efficiency = NAN;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_RANGE);
  po.rcb_efficiency = 0.0;
  po.max_cd_cycles = -1;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(f.v), "max_cd_cycles");
  po.max_cd_cycles = 0;
  po.phase_capacity = 3;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(f.v), "phases: 3 elements given with a NULL buffer");
  po.phase_capacity = 0;
  /* FTP-75 needs its three bags */
  hev_cycle *h = cycle(&f, "hwfet");
  po.procedure = HEV_PROCEDURE_FTP75;
  po.cycle = h;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_vehicle_error(f.v), "ftp75: the cycle must have three phases (the FTP-75's bags 1, 2, 3) or two");
  CONTAINS(hev_vehicle_error(f.v), "hwfet has 0");
  hev_cycle_destroy(h);
  /* names */
  int32_t p = -1;
  assert_int_equal(hev_procedure_from_name("phev-wltp", &p), HEV_OK);
  assert_int_equal(p, HEV_PROCEDURE_PHEV_WLTP);
  assert_int_equal(hev_procedure_from_name("nedc", &p), HEV_ERR_NOT_FOUND);
  assert_int_equal(hev_procedure_from_name(NULL, &p), HEV_ERR_ARG);
  assert_null(hev_procedure_name(5));
  assert_string_equal(hev_procedure_name(HEV_PROCEDURE_US06), "us06");
  drop(&f);
}

/* A charge-sustaining test that burnt no fuel but drained the battery (a
 * range extender from a full battery on the hot-start HWFET): its RCB
 * criterion |dE_REESS| / E_fuel has no value. It was reported as 0 %, "no
 * correction", with a headline of 0 g/km; now refused, naming the rule. */
static void cs_test_without_fuel_refused(void **state) {
  (void)state;
  fixture f;
  assert_int_equal(hev_context_create(NULL, &f.ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(f.ctx, "series-rex-hatchback", &f.spec), HEV_OK);
  assert_int_equal(hev_spec_set(f.spec, "battery.initial_soc", 0.9), HEV_OK);
  assert_int_equal(hev_spec_set(f.spec, "ecms.soc_target", 0.25), HEV_OK);
  assert_int_equal(hev_vehicle_create(f.ctx, f.spec, &f.v), HEV_OK);
  hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
  hev_procedure_result r = {0};
  r.struct_size = sizeof r;
  po.procedure = HEV_PROCEDURE_HWFET;
  assert_int_equal(hev_procedure_run(f.v, &po, &r), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_vehicle_error(f.v), "hwfet: the charge-sustaining test burnt no fuel while the battery changed by -");
  CONTAINS(hev_vehicle_error(f.v), "|dE_REESS| / E_fuel (GTR 15 Annex 8 Appendix 2) has no value");
  assert_double_near(r.co2_g_per_km, 0.0, 0.0); /* nothing returned */
  drop(&f);
}

/* phev-wltp of the fixture's vehicle with max_cd_cycles (0: 64). */
static int phev_wltp(fixture *f, int32_t max_cd_cycles, hev_procedure_result *r) {
  hev_procedure_options po = HEV_PROCEDURE_OPTIONS_INIT;
  po.procedure = HEV_PROCEDURE_PHEV_WLTP;
  po.max_cd_cycles = max_cd_cycles;
  memset(r, 0, sizeof *r);
  r->struct_size = sizeof *r;
  return hev_procedure_run(f->v, &po, r);
}

/* A charge-depleting test cut short by max_cd_cycles before its break-off,
 * and short of d_n = 800 km, would weigh the undriven rest of the depletion
 * as charge-sustaining (62 g/km against 11 for the range extender): refused,
 * naming the option. With enough cycles the same vehicle breaks off. */
static void cd_test_cut_short_refused(void **state) {
  (void)state;
  fixture f;
  hev_procedure_result r;
  make(&f, "series-rex-hatchback");
  assert_int_equal(phev_wltp(&f, 2, &r), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_vehicle_error(f.v), "phev-wltp: no cycle of the charge-depleting test reached the break-off criterion");
  CONTAINS(hev_vehicle_error(f.v), "within max_cd_cycles = 2 (46.5 km, less than the 800 km over which the utility "
                                   "factor grows): raise max_cd_cycles");
  assert_int_equal(phev_wltp(&f, 0, &r), HEV_OK);
  assert_int_equal(r.cd_break_off_reached, 1);
  assert_true(r.cd_cycles > 2);
  drop(&f);
}

/* phev-wltp weights by the utility factor only a vehicle charged from the
 * mains (GTR 15 Annex 8 para. 4.2.1): a full hybrid is refused, naming the
 * key; with the key set it runs. */
static void phev_wltp_needs_off_vehicle_charging(void **state) {
  (void)state;
  fixture f;
  hev_procedure_result r;
  make(&f, "parallel-full-suv");
  assert_int_equal(phev_wltp(&f, 0, &r), HEV_ERR_UNSUPPORTED);
  CONTAINS(hev_vehicle_error(f.v), "phev-wltp: the vehicle is not charged off-vehicle (battery.off_vehicle_charging is "
                                   "no)");
  hev_vehicle_destroy(f.v);
  assert_int_equal(hev_spec_set_string(f.spec, "battery.off_vehicle_charging", "yes"), HEV_OK);
  assert_int_equal(hev_vehicle_create(f.ctx, f.spec, &f.v), HEV_OK);
  assert_int_equal(phev_wltp(&f, 0, &r), HEV_OK);
  assert_true(r.cd_cycles >= 1);
  drop(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(phases_add_up),  cmocka_unit_test(phases_refused),  cmocka_unit_test(phases_of_a_stopped_run),  cmocka_unit_test(ice_start_options),
      cmocka_unit_test(wltp_headline),  cmocka_unit_test(ftp75_weighting), cmocka_unit_test(jump_interpolated), cmocka_unit_test(phev_weighting),
      cmocka_unit_test(procedure_refused),   cmocka_unit_test(cold_start_conventional), cmocka_unit_test(cs_test_without_fuel_refused),
      cmocka_unit_test(cd_test_cut_short_refused),
      cmocka_unit_test(phev_wltp_needs_off_vehicle_charging),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
