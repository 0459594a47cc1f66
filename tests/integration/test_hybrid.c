/* A hybrid through the public API on a short trip: no allocation while
 * stepping, the SoC follows eq. 8 from the reported current, infeasible
 * requests are reported, the state's machine figures are consistent. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "support/contains.h"
#include "support/near.h"

#include "hevsim/hevsim.h"
#include "support/counting_alloc.h"


/* hev_run refuses options o with status st and a message that contains text. */
#define RUN_REFUSED(v, c, o, st, text)                                   \
  do {                                                                   \
    hev_summary refused_;                                                \
    memset(&refused_, 0, sizeof refused_);                               \
    refused_.struct_size = sizeof refused_;                              \
    assert_int_equal(hev_run((v), (c), &(o), &refused_, NULL, NULL), st); \
    CONTAINS(hev_vehicle_error(v), text);                                \
  } while (0)

/* 0 -> 60 km/h in 20 s, 40 s cruise, 20 s to rest, 10 s standing. */
static hev_cycle *trip(hev_context *ctx) {
  double t[91], v[91];
  for (int i = 0; i <= 90; i++) {
    t[i] = i;
    v[i] = i <= 20 ? i * 60.0 / 3.6 / 20.0 : i <= 60 ? 60.0 / 3.6 : i <= 80 ? (80 - i) * 60.0 / 3.6 / 20.0 : 0.0;
  }
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_from_arrays(ctx, 91, t, v, NULL, &c), HEV_OK);
  return c;
}

typedef struct check {
  double q_As; /* pack charge, for eq. 8 */
  double soc;
  int bad;
} check;

static int follow(void *user, const hev_state *s) {
  check *c = user;
  /* eq. 8 with unit coulombic efficiency (NMC): dSoC = -I dt / Q */
  double expect = c->soc - s->battery_current_A * s->dt_s / c->q_As;
  if (fabs(s->soc - expect) > 1e-12) c->bad++;
  c->soc = s->soc;
  for (int p = 0; p < HEV_EM_COUNT; p++) /* eq. 1: electric beyond mechanical in both directions */
    if (s->em_power_el_W[p] < s->em_power_mech_W[p] - 1e-9) c->bad++;
  return 0;
}

static void no_allocation_and_eq8(void **state) {
  (void)state;
  counter cnt = {0, 0, 0, 0};
  hev_allocator al = {sizeof al, count_alloc, count_free, &cnt};
  hev_context *ctx;
  assert_int_equal(hev_context_create(&al, &ctx), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_cycle *c = trip(ctx);
  double ah, np, soc0;
  assert_int_equal(hev_spec_get(s, "battery.cell_capacity_Ah", &ah), HEV_OK);
  assert_int_equal(hev_spec_get(s, "battery.cells_parallel", &np), HEV_OK);
  assert_int_equal(hev_spec_get(s, "battery.initial_soc", &soc0), HEV_OK);
  check k = {ah * np * 3600.0, soc0, 0};
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  long before = cnt.allocations;
  assert_int_equal(hev_run(v, c, NULL, &sum, follow, &k), HEV_OK);
  assert_int_equal(cnt.allocations, before); /* hev_run and hev_step allocate nothing */
  assert_int_equal(k.bad, 0);
  assert_true(fabs(sum.audit_residual_rel) < 1e-9);
  /* delta SoC against the charge the callback counted from the currents (eq. 8) */
  assert_double_near(sum.delta_soc, k.soc - soc0, 1e-12);
  assert_true(sum.loss_em_kWh > 0 && sum.loss_battery_kWh > 0 && sum.loss_dcdc_kWh > 0);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
  assert_int_equal(cnt.live_blocks, 0);
}

/* The mode of each step follows what the machines do (not the bus's
 * auxiliary load the battery carries anyway), and the ICE starts counted in
 * the summary are the off -> on changes of the trace. */
typedef struct modes {
  int prev_on, starts, bad, ea, ch, ice_only;
  double prev_power_W, rise_W_per_s; /* the ICE manager's rate limit */
  int too_steep;
} modes;

static int classify(void *user, const hev_state *s) {
  modes *m = user;
  double el = 0.0;
  for (int p = 0; p < HEV_EM_COUNT; p++) el += s->em_power_el_W[p];
  if (s->ice_on && !m->prev_on) m->starts++;
  /* the ICE power rises at most by the rate limit (from 0 at a start) */
  double base = m->prev_on && m->prev_power_W > 0.0 ? m->prev_power_W : 0.0;
  if (s->ice_on && s->ice_power_W > base + m->rise_W_per_s * s->dt_s * (1.0 + 1e-12)) m->too_steep++;
  m->prev_power_W = s->ice_power_W;
  m->prev_on = s->ice_on;
  switch (s->mode) {
    case HEV_MODE_EA: m->ea++; m->bad += !(s->ice_on && el > 1.0); break;
    case HEV_MODE_CH: m->ch++; m->bad += !(s->ice_on && el < -1.0); break;
    case HEV_MODE_ICE: m->ice_only++; m->bad += !(s->ice_on && fabs(el) <= 1.0); break;
    case HEV_MODE_EP: m->bad += s->ice_on || s->wheel_power_W < 0.0; break;
    case HEV_MODE_RB: m->bad += !(s->wheel_power_W < 0.0 && el < 0.0); break;
    default: break;
  }
  return 0;
}

static void modes_and_starts_follow_the_machines(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "eps.hv_aux_W", 500.0), HEV_OK); /* the battery always carries 0.5 kW */
  /* a tight rate limit (the default, 0.5, seldom binds on the WLTC) */
  assert_int_equal(hev_spec_set(s, "ice_manager.max_power_rate_per_s", 0.1), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  double rated_kW, rate;
  assert_int_equal(hev_spec_get(s, "ice.rated_power_kW", &rated_kW), HEV_OK);
  assert_int_equal(hev_spec_get(s, "ice_manager.max_power_rate_per_s", &rate), HEV_OK);
  modes m = {0, 0, 0, 0, 0, 0, 0.0, rate * rated_kW * 1e3, 0};
  assert_int_equal(hev_run(v, c, NULL, &sum, classify, &m), HEV_OK);
  assert_int_equal(m.bad, 0);
  /* a steeper rise only where nothing admitted was feasible */
  assert_true(m.too_steep <= sum.control_overrides);
  assert_int_equal(m.starts, sum.ice_starts);
  assert_true(sum.ice_starts > 5);
  assert_true(m.ea > 0 && m.ch > 0 && m.ice_only > 0); /* every case is seen */
  /* without the limit the optimiser does jump (so the rule is what holds it) */
  hev_vehicle_destroy(v);
  assert_int_equal(hev_spec_set(s, "ice_manager.max_power_rate_per_s", 0.0), HEV_OK);
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  modes free_run = {0, 0, 0, 0, 0, 0, 0.0, rate * rated_kW * 1e3, 0};
  assert_int_equal(hev_run(v, c, NULL, &sum, classify, &free_run), HEV_OK);
  assert_true(free_run.too_steep > sum.control_overrides);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
}

static void infeasible_requests_are_reported(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_cycle *c = trip(ctx);
  /* a 1 kW traction machine for a series range extender: it cannot follow */
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "series-rex-hatchback", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "em.p3r.rated_power_kW", 1.0), HEV_OK);
  assert_int_equal(hev_spec_set(s, "em.p3r.max_torque_Nm", 5.0), HEV_OK);
  hev_vehicle *v = NULL;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  /* The 1 kW machine cannot drive the trip: the run goes on, each such step
   * gets the largest share of its demand the powertrain can deliver, and
   * the steps and the energy not delivered are reported. */
  hev_state tr[90];
  tr[0].struct_size = sizeof tr[0];
  hev_run_options o1 = HEV_RUN_OPTIONS_INIT;
  o1.trace = tr;
  o1.trace_capacity = 90;
  if (hev_run(v, c, &o1, &sum, NULL, NULL)) fail_msg("%s", hev_vehicle_error(v));
  assert_true(sum.trace_deficit_steps > 30); /* the whole drive at 60 km/h */
  int deficits = 0;
  double missing_J = 0.0;
  for (int i = 0; i < 90; i++) {
    if (!tr[i].deficit) continue;
    deficits++;
    missing_J += (tr[i].wheel_power_W - tr[i].wheel_power_delivered_W) * tr[i].dt_s;
    /* never more than demanded, nor than the 1 kW machine gives */
    assert_true(tr[i].wheel_power_delivered_W <= tr[i].wheel_power_W);
    assert_true(tr[i].wheel_power_delivered_W >= 0.0 && tr[i].wheel_power_delivered_W <= 1.0e3);
    /* the largest share: cruising at 60 km/h the machine is at its rated
     * power, 1 kW less the final drive's 2 % (to the bisection's 1/4096) */
    if (fabs(tr[i].speed_mps - 60.0 / 3.6) < 1e-9 && tr[i].accel_mps2 == 0.0)
      assert_true(tr[i].wheel_power_delivered_W > 0.975e3);
  }
  assert_int_equal(deficits, sum.trace_deficit_steps);
  assert_double_near(sum.deficit_energy_kWh, missing_J / 3.6e6, 1e-9);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  /* an empty battery: the window's bottom is the start */
  assert_int_equal(hev_spec_from_preset(ctx, "powersplit-full-hatchback", &s), HEV_OK);
  double lo;
  assert_int_equal(hev_spec_get(s, "battery.soc_min", &lo), HEV_OK);
  assert_int_equal(hev_spec_set(s, "battery.initial_soc", lo), HEV_OK);
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  assert_int_equal(hev_run(v, c, NULL, &sum, NULL, NULL), HEV_OK); /* the ICE recharges it */
  assert_true(sum.soc_end >= lo - 1e-12);                           /* never below the window */
  /* a start below the window is refused with the rule */
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.initial_soc = lo / 2.0;
  RUN_REFUSED(v, c, o, HEV_ERR_RANGE, "initial_soc: must be within the battery's window");
  o = (hev_run_options)HEV_RUN_OPTIONS_INIT;
  o.s_const = NAN;
  RUN_REFUSED(v, c, o, HEV_ERR_RANGE, "s_const: must be within (0, 1000], or <= 0 for the vehicle's, got nan");
  o.s_const = 2000.0;
  RUN_REFUSED(v, c, o, HEV_ERR_RANGE, "got 2000");
  o.s_const = 25.0; /* beyond the default ECMS clamp [0.1, 20] */
  RUN_REFUSED(v, c, o, HEV_ERR_RANGE, "s_const: must be within [ecms.s_min, ecms.s_max] = [0.1, 20], got 25");
  o.s_const = 0.0;
  o.charge_sustaining = 2;
  RUN_REFUSED(v, c, o, HEV_ERR_RANGE, "charge_sustaining: must be 0 or 1, got 2");
  o.charge_sustaining = 0;
  o.reserved0 = 7;
  RUN_REFUSED(v, c, o, HEV_ERR_ARG, "reserved0: must be 0 (HEV_RUN_OPTIONS_INIT), got 7");
  o.reserved0 = 0;
  o.s_const = 2.75; /* a given s_const is the one the run uses */
  o.cs_tolerance = 0.5;
  RUN_REFUSED(v, c, o, HEV_ERR_RANGE, "cs_tolerance: must be below 0.5, or <= 0 for 0.0005, got 0.5");
  o.cs_tolerance = 0.0;
  assert_int_equal(hev_run(v, c, &o, &sum, NULL, NULL), HEV_OK);
  assert_double_near(sum.s_const, 2.75, 0.0);
  assert_int_equal(sum.cs_runs, 0);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* A parallel hybrid that starts at the bottom of its window: in light
 * braking the machines cannot absorb enough for the bus's loads and the
 * battery cannot give them, so the ICE gives power in gear while the brakes
 * take the rest (the fallback of docs/model/hybrid.md); the run completes,
 * the SoC never leaves the window and the audit balances. Before the
 * fallback both stopped with "no operating point": the mild hybrid's plain
 * run at step 622 of WLTC 3b, the full hybrid's charge-sustaining search
 * (a run at a low s) at step 901. */
static void braking_at_the_bottom_of_the_window(void **state) {
  (void)state;
  static const struct {
    const char *preset;
    int32_t cs, fallback; /* fallback: the final run needs it */
  } cases[] = {{"parallel-mild-hatchback", 0, 1}, {"parallel-full-suv", 1, 0}};
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_cycle *c = NULL;
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  enum { N = 1800 };
  hev_state *tr = calloc(N, sizeof *tr);
  assert_non_null(tr);
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    hev_spec *s;
    assert_int_equal(hev_spec_from_preset(ctx, cases[i].preset, &s), HEV_OK);
    double lo;
    assert_int_equal(hev_spec_get(s, "battery.soc_min", &lo), HEV_OK);
    assert_int_equal(hev_spec_set(s, "battery.initial_soc", lo), HEV_OK);
    hev_vehicle *v = NULL;
    if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
    hev_summary sum;
    memset(&sum, 0, sizeof sum);
    sum.struct_size = sizeof sum;
    tr[0].struct_size = sizeof tr[0];
    hev_run_options o = HEV_RUN_OPTIONS_INIT;
    o.trace = tr;
    o.trace_capacity = N;
    o.charge_sustaining = cases[i].cs;
    if (hev_run(v, c, &o, &sum, NULL, NULL)) fail_msg("%s: %s", cases[i].preset, hev_vehicle_error(v));
    int ice_gives_braking = 0;
    for (int k = 0; k < N; k++) {
      if (!(tr[k].soc >= lo - 1e-12))
        fail_msg("%s: step %d: SoC %.17g below %.17g", cases[i].preset, k + 1, tr[k].soc, lo);
      if (tr[k].wheel_power_W < 0.0 && tr[k].speed_mps > 0.0 && tr[k].ice_on && tr[k].ice_power_W > 0.0)
        ice_gives_braking++;
    }
    if (cases[i].fallback && ice_gives_braking == 0) fail_msg("%s: the fallback was not taken", cases[i].preset);
    assert_int_equal(sum.trace_deficit_steps, 0);
    assert_true(fabs(sum.audit_residual_rel) < 1e-9);
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
  }
  free(tr);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* A run that burns no fuel (a plug-in's charge-depleting FTP-75, twice):
 * the audit's residual is relative to the energy that flowed, below 1e-9
 * like a run with fuel's (it was the residual in joules, -1.2e-7). */
static void audit_without_fuel(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "series-parallel-phev-suv", &s), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, "ftp75", &c), HEV_OK);
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.charge_depleting = 1;
  o.repeat = 2;
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  if (hev_run(v, c, &o, &sum, NULL, NULL)) fail_msg("%s", hev_vehicle_error(v));
  assert_double_near(sum.fuel_energy_J, 0.0, 0.0); /* electric all the way */
  assert_true(sum.storage_change_kWh < -1.0);       /* the energy that flowed came from the battery */
  if (!(fabs(sum.audit_residual_rel) < 1e-9)) fail_msg("audit residual %g", sum.audit_residual_rel);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* A pack of 0.001 Ah cells can give and take only a few watts, against the
 * bus's 0.32 kW of loads. At rest the fallback below places the idle
 * column's top level mid-window; once the vehicle moves (step 12, at
 * 0.1 km/h) no candidate's level falls inside the window, and the step is
 * reported with the window and the loads, 0.3 kW / 0.925 (the LV load over
 * the DC/DC's efficiency) = 0.3243 kW. */
static void no_operating_point_names_the_window(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "battery.cell_capacity_Ah", 0.001), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  assert_int_equal(hev_run(v, c, NULL, NULL, NULL, NULL), HEV_ERR_SIMULATION);
  const char *e = hev_vehicle_error(v), *give = strstr(e, "the battery can give ");
  double dis = -1.0, chg = -1.0, loads = -1.0;
  if (!strstr(e, "step 12: no operating point at 0.1 km/h") || !give ||
      sscanf(give, "the battery can give %lf kW and take %lf kW, the bus's loads are %lf kW", &dis, &chg, &loads) != 3)
    fail_msg("%s", e);
  assert_double_near(loads, 0.3 / 0.925, 5e-5);
  assert_true(dis > 0.0 && dis < loads && chg > 0.0 && chg < 0.05 * loads); /* a window of a few watts */
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* A launch at a crawl, as wltc3b's (11 s at rest, then 0.1 km/h), with a
 * battery that can give 0.2 kW, less than the bus's 0.32 kW of loads: the
 * ICE must feed the bus while the launch clutch slips. The ICE runs at the
 * launch speed; what its crank power gives beyond what the gearbox input
 * needs through the clutch goes to the machine on the crank (P0) before P2,
 * so P0 charges and the run completes. (With P2 first it took the surplus
 * as torque at the gearbox input's few rpm, a few watts; the rest burnt in
 * the clutch, and the run stopped at 0.05 km/h, step 11, with "no
 * operating point".) */
typedef struct crawl {
  int slipping, p0_charging, bad;
} crawl;

static int crawl_steps(void *user, const hev_state *s) {
  crawl *k = user;
  if (s->clutch_slip) {
    k->slipping++;
    if (s->ice_on && s->em_power_el_W[HEV_EM_P0] < -1.0) k->p0_charging++;
  }
  if (s->deficit || s->brake_power_W < 0.0) k->bad++;
  return 0;
}

static void launch_at_a_crawl_charges_on_the_crank(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  static const double kmh[] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.1, 0.2, 0.5, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 10, 10, 8, 5, 2, 0, 0};
  enum { N = sizeof kmh / sizeof kmh[0] };
  double t[N], vk[N];
  for (int i = 0; i < N; i++) t[i] = i, vk[i] = kmh[i] / 3.6;
  hev_cycle *c;
  assert_int_equal(hev_cycle_from_arrays(ctx, N, t, vk, NULL, &c), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "battery.power_max_discharge_kW", 0.2), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  crawl k = {0, 0, 0};
  if (hev_run(v, c, NULL, &sum, crawl_steps, &k)) fail_msg("%s", hev_vehicle_error(v));
  assert_int_equal(k.bad, 0);
  assert_true(k.slipping >= 5 && k.p0_charging >= 1);
  assert_true(fabs(sum.audit_residual_rel) < 1e-9);
  assert_true(sum.loss_clutch_kWh >= 0.0 && sum.loss_em_kWh > 0.0 && sum.fuel_g > 0.0);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* At rest, a battery window that the idle column's charging levels (each a
 * quarter of what the machines on the ICE's shaft can absorb, kW) miss used
 * to stop the run with "no operating point": a pack of fifty times the
 * preset's resistance (0.27 kW to give, 0.19 kW to take, 0.32 kW of loads)
 * and an hour's standstill in one step, over which the SoC window allows
 * 0.31 kW either way. The top level is then placed where the battery's
 * power is mid-window: the run completes, the ICE idling and charging
 * within the window, the audit balanced. A moving step that no machine can
 * make names the speed limit it is beyond. */
static void narrow_windows_at_rest(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  static const double t[] = {0.0, 3600.0}, vk[] = {0.0, 0.0};
  hev_cycle *hour, *wltc;
  assert_int_equal(hev_cycle_from_arrays(ctx, 2, t, vk, NULL, &hour), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &wltc), HEV_OK);
  for (int k = 0; k < 3; k++) {
    hev_spec *s;
    assert_int_equal(hev_spec_from_preset(ctx, k == 2 ? "parallel-mild-hatchback" : "parallel-full-suv", &s), HEV_OK);
    if (k == 0) assert_int_equal(hev_spec_set(s, "battery.r0_factor", 50.0), HEV_OK);
    double lo, hi;
    assert_int_equal(hev_spec_get(s, "battery.soc_min", &lo), HEV_OK);
    assert_int_equal(hev_spec_get(s, "battery.soc_max", &hi), HEV_OK);
    hev_vehicle *v;
    if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
    hev_summary sum;
    memset(&sum, 0, sizeof sum);
    sum.struct_size = sizeof sum;
    if (hev_run(v, k == 0 ? wltc : hour, NULL, &sum, NULL, NULL)) fail_msg("case %d: %s", k, hev_vehicle_error(v));
    assert_true(sum.soc_end >= lo - 1e-9 && sum.soc_end <= hi + 1e-9);
    assert_true(sum.audit_residual_rel < 1e-9);
    if (k > 0) assert_true(sum.ice_on_time_s == 3600.0 && sum.fuel_g > 0.0); /* it idles, charging */
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
  }
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "em.p2.reduction", 50.0), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  assert_int_equal(hev_run(v, wltc, NULL, NULL, NULL, NULL), HEV_ERR_SIMULATION);
  CONTAINS(hev_vehicle_error(v), "; em.p2 turns at ");
  CONTAINS(hev_vehicle_error(v), "rpm, above em.p2.max_speed_rpm (7000) (wheel.radius_m, final_drive.ratio, "
                                 "gearbox.ratios and the machines' reduction set these speeds)");
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(hour);
  hev_cycle_destroy(wltc);
  hev_context_destroy(ctx);
}

typedef struct braking {
  double soc_min, soc; /* soc: at the step's start (the last step's end) */
  int32_t shared; /* braking steps at soc_min in which the brakes and the battery both take a part */
  int32_t bad;    /* a braking step with a deficit, or whose parts do not add up */
} braking;

static int braking_parts(void *user, const hev_state *s) {
  braking *b = user;
  double soc0 = b->soc;
  b->soc = s->soc;
  if (!(s->wheel_power_W < 0.0 && s->speed_mps > 0.0)) return 0;
  /* the vehicle follows the cycle while braking: the brakes can take any part */
  if (s->deficit || !(fabs(s->wheel_power_delivered_W - s->wheel_power_W) <= 1e-9 * fabs(s->wheel_power_W)) ||
      !(s->brake_power_W >= 0.0))
    b->bad++;
  if (soc0 <= b->soc_min + 1e-4 && s->brake_power_W > 0.0 && s->battery_power_W < 0.0) b->shared++;
  return 0;
}

/* A 60 t power split (mass_kg's upper end) cannot accelerate as WLTC 3b
 * asks (deficit steps), which drains its battery to soc_min; braking then
 * at up to -190 kW, the regeneration levels (a quarter of the demand and
 * more, or nothing) step over the battery's window: the smallest charges
 * beyond the battery's 30 kW, none leaves the bus's loads to a battery that
 * cannot give them. The powertrain then takes the largest share of the
 * braking it can and the brakes the rest; the run used to stop with "no
 * operating point" at step 292. */
static void heavy_braking_shared_with_the_brakes(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "powersplit-full-hatchback", &s), HEV_OK);
  assert_int_equal(hev_spec_set(s, "mass_kg", 60000.0), HEV_OK);
  braking b = {0.0, 0.0, 0, 0};
  assert_int_equal(hev_spec_get(s, "battery.soc_min", &b.soc_min), HEV_OK);
  assert_int_equal(hev_spec_get(s, "battery.initial_soc", &b.soc), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  if (hev_run(v, c, NULL, &sum, braking_parts, &b)) fail_msg("%s", hev_vehicle_error(v));
  assert_int_equal(b.bad, 0);
  assert_true(b.shared > 0);
  assert_true(sum.trace_deficit_steps > 0); /* it cannot accelerate as asked: reported */
  assert_true(sum.audit_residual_rel < 1e-9);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* A plug-in's charge-depleting run over WLTC 3b three times back to back:
 * from a full battery the vehicle drives electrically, starting its ICE only
 * when the power or the speed needs it, until the SoC comes down to the CS
 * level (ecms.soc_target); the summary splits the run there. */
static void charge_depleting_run(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-phev-suv", &s), HEV_OK);
  double target, max_ep_kW, ep_kmh, top, eta_gb, eta_fd;
  assert_int_equal(hev_spec_get(s, "gearbox.efficiency", &eta_gb), HEV_OK);
  assert_int_equal(hev_spec_get(s, "final_drive.efficiency", &eta_fd), HEV_OK);
  assert_int_equal(hev_spec_get(s, "ecms.soc_target", &target), HEV_OK);
  assert_int_equal(hev_spec_get(s, "supervisor.max_ep_kW", &max_ep_kW), HEV_OK);
  assert_int_equal(hev_spec_get(s, "ice_manager.ep_max_speed_kmh", &ep_kmh), HEV_OK);
  assert_int_equal(hev_spec_get(s, "battery.soc_max", &top), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_cycle *c;
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  enum { STEPS = 1800, REPEAT = 3 };
  hev_state *tr = calloc(STEPS * REPEAT, sizeof *tr);
  assert_non_null(tr);
  tr[0].struct_size = sizeof *tr;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.charge_depleting = 1;
  o.repeat = REPEAT;
  o.trace = tr;
  o.trace_capacity = STEPS * REPEAT - 1; /* one short: refused, naming both counts */
  hev_summary sum;
  memset(&sum, 0, sizeof sum);
  sum.struct_size = sizeof sum;
  RUN_REFUSED(v, c, o, HEV_ERR_ARG, "the run has 5400 steps (1800 steps x 3 repeats)");
  o.trace_capacity = STEPS * REPEAT;
  if (hev_run(v, c, &o, &sum, NULL, NULL)) fail_msg("%s", hev_vehicle_error(v));
  assert_int_equal(sum.n_steps, STEPS * REPEAT);
  assert_int_equal(sum.repeats, REPEAT);
  assert_double_near(sum.soc_start, top, 0.0); /* from a full battery */
  assert_int_equal(sum.cd_reached_cs_level, 1);
  /* the parts add up to the run */
  assert_double_near(sum.cd_range_km + sum.cs_part_distance_km, sum.distance_km, 1e-9);
  assert_double_near(sum.cd_fuel_g + sum.cs_part_fuel_g, sum.fuel_g, 1e-9);
  assert_double_near(sum.cd_co2_g + sum.cs_part_co2_g, sum.co2_g, 1e-9);
  assert_double_near(sum.cd_delta_e_reess_Wh + sum.cs_part_delta_e_reess_Wh, sum.delta_e_reess_Wh, 1e-6);
  /* the depleting part ends at the step that reached the CS level */
  int first = -1;
  double dist_m = 0.0;
  for (int k = 0; k < STEPS * REPEAT && first < 0; k++) {
    dist_m = tr[k].distance_m;
    if (tr[k].soc <= target) first = k;
  }
  assert_true(first > 0);
  assert_double_near(sum.cd_range_km, dist_m / 1000.0, 1e-9);
  /* a plausible range for 8.9 kWh from 0.95 to 0.30 (the Niro PHEV's WLTP
   * electric range is 49 km from its whole usable energy), and the energy
   * drawn is the battery's between the two SoCs */
  assert_true(sum.cd_range_km > 25.0 && sum.cd_range_km < 60.0);
  assert_true(sum.cd_delta_e_reess_Wh < -4000.0);
  /* depleting burns far less per km than sustaining */
  assert_true(sum.cd_fuel_g / sum.cd_range_km < 0.25 * sum.cs_part_fuel_g / sum.cs_part_distance_km);
  /* while depleting, the ICE starts only when the power or the speed needs
   * it: above what the P2 machine gives at the wheels (MAX_EP through the
   * gearbox and the final drive), or above the electric-drive speed limit */
  double ep_wheels_W = max_ep_kW * 1e3 * eta_gb * eta_fd;
  int starts = 0;
  for (int k = 1; k <= first; k++) {
    if (!tr[k].ice_on || tr[k - 1].ice_on) continue;
    starts++;
    if (!(tr[k].wheel_power_W > ep_wheels_W || tr[k].speed_mps * 3.6 > ep_kmh))
      fail_msg("step %d: the ICE started at %.1f kW and %.1f km/h while depleting", k + 1, tr[k].wheel_power_W / 1e3,
               tr[k].speed_mps * 3.6);
  }
  assert_true(starts > 0); /* the WLTC's high phases do ask for it */
  /* a cycle that does not end at its start speed cannot be repeated */
  double ts[3] = {0.0, 1.0, 2.0}, vs[3] = {0.0, 5.0, 10.0};
  hev_cycle *open_end;
  assert_int_equal(hev_cycle_from_arrays(ctx, 3, ts, vs, NULL, &open_end), HEV_OK);
  hev_run_options o2 = HEV_RUN_OPTIONS_INIT;
  o2.repeat = 2;
  RUN_REFUSED(v, open_end, o2, HEV_ERR_INCONSISTENT, "ends at 36 km/h and starts at 0 km/h");
  o2.repeat = 1; /* once is fine */
  assert_int_equal(hev_run(v, open_end, &o2, &sum, NULL, NULL), HEV_OK);
  hev_cycle_destroy(open_end);
  /* more steps than a run can count: refused before anything runs */
  enum { LONG = 2200001 };
  double *tl = malloc(LONG * sizeof *tl), *vl = calloc(LONG, sizeof *vl);
  assert_true(tl && vl);
  for (int i = 0; i < LONG; i++) tl[i] = i;
  hev_cycle *long_one;
  assert_int_equal(hev_cycle_from_arrays(ctx, LONG, tl, vl, NULL, &long_one), HEV_OK);
  o2.repeat = 1000;
  RUN_REFUSED(v, long_one, o2, HEV_ERR_RANGE, "repeat: 1000 x 2200000 steps is more than a run can count (2147483647)");
  hev_cycle_destroy(long_one);
  free(tl);
  free(vl);
  /* hev_step users get the same charge-depleting run from hev_vehicle_reset */
  hev_run_options ro = HEV_RUN_OPTIONS_INIT;
  ro.charge_depleting = 1;
  assert_int_equal(hev_vehicle_reset(v, &ro), HEV_OK);
  hev_step_input in = HEV_STEP_INPUT_INIT;
  for (int k = 0; k < 60; k++) {
    in.speed_mps = k < 30 ? k * 0.5 : 15.0;
    in.accel_mps2 = k < 30 ? 0.5 : 0.0;
    assert_int_equal(hev_step(v, &in, NULL), HEV_OK);
  }
  hev_summary ss;
  memset(&ss, 0, sizeof ss);
  ss.struct_size = sizeof ss;
  assert_int_equal(hev_get_summary(v, &ss), HEV_OK);
  assert_double_near(ss.soc_start, top, 0.0);
  assert_int_equal(ss.cd_reached_cs_level, 0); /* a minute is not enough to deplete it */
  assert_double_near(ss.cd_range_km, ss.distance_km, 0.0);
  assert_double_near(ss.cs_part_distance_km, 0.0, 0.0);
  assert_true(ss.ice_starts == 0); /* depleting: this gentle minute needs no ICE */
  /* the same minute from the same full battery without --cd: fig. 7 starts the
   * cold ICE to warm it up */
  ro.charge_depleting = 0;
  ro.initial_soc = top;
  assert_int_equal(hev_vehicle_reset(v, &ro), HEV_OK);
  for (int k = 0; k < 60; k++) {
    in.speed_mps = k < 30 ? k * 0.5 : 15.0;
    in.accel_mps2 = k < 30 ? 0.5 : 0.0;
    assert_int_equal(hev_step(v, &in, NULL), HEV_OK);
  }
  assert_int_equal(hev_get_summary(v, &ss), HEV_OK);
  assert_true(ss.ice_starts >= 1);
  assert_int_equal(ss.cd_reached_cs_level, 0);
  assert_double_near(ss.cd_range_km, 0.0, 0.0); /* not a charge-depleting run */
  /* the state before the first step: the ICE off, nothing decided */
  hev_state st0;
  memset(&st0, 0, sizeof st0);
  st0.struct_size = sizeof st0;
  assert_int_equal(hev_vehicle_reset(v, NULL), HEV_OK);
  assert_int_equal(hev_get_state(v, &st0), HEV_OK);
  assert_int_equal(st0.ice_on, 0);
  assert_int_equal(st0.propulsion_mode, HEV_PROPULSION_ELECTRIC);
  assert_int_equal(st0.supervisor_state, HEV_SUPERVISOR_HY);
  /* the options that do not go together, or are out of range */
  o.charge_sustaining = 1;
  RUN_REFUSED(v, c, o, HEV_ERR_INCONSISTENT, "charge_depleting and charge_sustaining exclude each other");
  o.charge_sustaining = 0;
  o.repeat = 1001;
  RUN_REFUSED(v, c, o, HEV_ERR_RANGE, "repeat: must be within [1, 1000], or 0 for 1, got 1001");
  o.repeat = 1;
  o.charge_depleting = 2;
  RUN_REFUSED(v, c, o, HEV_ERR_RANGE, "charge_depleting: must be 0 or 1, got 2");
  free(tr);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
}

/* A caller built against the 0.2 header passes the structs as they were then:
 * the library reads and writes only the bytes that struct_size declares, and
 * a field beyond it (charge_sustaining) is never read. */
static void callers_of_older_headers(void **state) {
  (void)state;
  enum { OLD_STATE = offsetof(hev_state, ice_temperature_C), STEPS = 90 };
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_spec *s;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  hev_vehicle *v;
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_cycle *c = trip(ctx);

  hev_summary full;
  memset(&full, 0, sizeof full);
  full.struct_size = sizeof full;
  hev_state *new_trace = calloc(STEPS, sizeof *new_trace);
  new_trace[0].struct_size = sizeof *new_trace;
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.trace = new_trace;
  o.trace_capacity = STEPS;
  assert_int_equal(hev_run(v, c, &o, &full, NULL, NULL), HEV_OK);

  unsigned char *old_trace = malloc((size_t)OLD_STATE * STEPS + 64);
  memset(old_trace, 0xAB, (size_t)OLD_STATE * STEPS + 64);
  ((hev_state *)old_trace)->struct_size = OLD_STATE;
  hev_summary old_sum; /* the 0.2 summary ends at soc_end */
  memset(&old_sum, 0xAB, sizeof old_sum);
  old_sum.struct_size = (uint32_t)offsetof(hev_summary, delta_soc);
  o.trace = (hev_state *)old_trace;
  o.charge_sustaining = 1; /* beyond the old struct_size: must be ignored */
  o.struct_size = (uint32_t)offsetof(hev_run_options, charge_sustaining);
  assert_int_equal(hev_run(v, c, &o, &old_sum, NULL, NULL), HEV_OK);

  assert_int_equal(old_sum.struct_size, offsetof(hev_summary, delta_soc));
  assert_double_near(old_sum.fuel_g, full.fuel_g, 0.0);
  assert_double_near(old_sum.soc_end, full.soc_end, 0.0);
  const unsigned char *tail = (const unsigned char *)&old_sum + offsetof(hev_summary, delta_soc);
  for (size_t i = 0; i < sizeof old_sum - offsetof(hev_summary, delta_soc); i++) assert_int_equal(tail[i], 0xAB);
  for (int k = 0; k < STEPS; k++) {
    hev_state old;
    memcpy(&old, old_trace + (size_t)k * OLD_STATE, OLD_STATE);
    assert_int_equal(old.struct_size, OLD_STATE);
    assert_int_equal(old.step, new_trace[k].step);
    assert_double_near(old.soc, new_trace[k].soc, 0.0);
    assert_double_near(old.fuel_rate_g_per_s, new_trace[k].fuel_rate_g_per_s, 0.0);
  }
  for (int i = 0; i < 64; i++) assert_int_equal(old_trace[(size_t)OLD_STATE * STEPS + i], 0xAB);
  hev_summary now;
  memset(&now, 0, sizeof now);
  now.struct_size = sizeof now;
  assert_int_equal(hev_get_summary(v, &now), HEV_OK);
  assert_int_equal(now.cs_runs, 0); /* charge_sustaining was not read */
  /* below a struct's first published size: refused, never half-written */
  hev_state small;
  memset(&small, 0xAB, sizeof small);
  small.struct_size = 8;
  hev_step_input in = HEV_STEP_INPUT_INIT;
  in.dt_s = 1.0;
  assert_int_equal(hev_step(v, &in, &small), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(v), "hev_state: struct_size 8 is smaller than");
  assert_int_equal(hev_get_state(v, &small), HEV_ERR_ARG);
  assert_int_equal(((const unsigned char *)&small)[8], 0xAB);
  hev_summary small_sum;
  memset(&small_sum, 0, sizeof small_sum);
  small_sum.struct_size = 16;
  assert_int_equal(hev_run(v, c, NULL, &small_sum, NULL, NULL), HEV_ERR_ARG);
  CONTAINS(hev_vehicle_error(v), "hev_summary: struct_size 16 is smaller than");
  assert_int_equal(hev_get_summary(v, &small_sum), HEV_ERR_ARG);
  free(old_trace);
  free(new_trace);
  hev_vehicle_destroy(v);
  hev_cycle_destroy(c);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(no_allocation_and_eq8),
    cmocka_unit_test(modes_and_starts_follow_the_machines),
    cmocka_unit_test(infeasible_requests_are_reported),
    cmocka_unit_test(braking_at_the_bottom_of_the_window),
    cmocka_unit_test(audit_without_fuel),
    cmocka_unit_test(no_operating_point_names_the_window),
    cmocka_unit_test(launch_at_a_crawl_charges_on_the_crank),
    cmocka_unit_test(narrow_windows_at_rest),
    cmocka_unit_test(heavy_braking_shared_with_the_brakes),
    cmocka_unit_test(charge_depleting_run),
    cmocka_unit_test(callers_of_older_headers),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
