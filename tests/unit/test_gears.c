/* The gear-selection rule (gearbox.selection = rule, lib/powertrain/gears.c,
 * docs/model/driveline.md) against gears worked out by hand, and what it
 * does to a step's columns: one gear's instead of every gear's.
 *
 * The hand vehicle: a flat full-load curve of 100 N*m, lossless gearbox and
 * final drive, no alternator load, wheel radius 0.3 m, final drive 4,
 * gears [3, 2, 1.5, 1, 0.75], shift speed 1200 rpm (125.66 rad/s), launch
 * 1300 rpm (136.14 rad/s), maximum speed 6000 rpm (628.32 rad/s), torque
 * reserve 0.1 (the rule's limit 90 N*m); rated power 62.5 kW (the flat
 * curve's 62.8 kW at the maximum speed, within the 5 % the reader allows). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sim/vehicle.h"

static const char *const hand[] = {
    "ice.full_load.speed_rpm=[500, 7000]", "ice.full_load.torque_Nm=[100, 100]", "ice.max_speed_rpm=6000",
    "ice.rated_speed_rpm=5500", "ice.rated_power_kW=62.5",          "gearbox.efficiency=1",               "final_drive.efficiency=1",
    "lv.load_W=0",                         "wheel.radius_m=0.3",                 "final_drive.ratio=4",
    "gearbox.ratios=[3, 2, 1.5, 1, 0.75]", "gearbox.shift_min_speed_rpm=1200",   "clutch.launch_speed_rpm=1300",
    "gearbox.torque_reserve=0.1",          NULL};

typedef struct fixture {
  hev_context *ctx;
  hev_vehicle *car;
} fixture;

static void set_key(hev_spec *spec, const char *kv) {
  char key[64];
  const char *eq = strchr(kv, '=');
  assert_non_null(eq);
  snprintf(key, sizeof key, "%.*s", (int)(eq - kv), kv);
  if (hev_spec_set_text(spec, key, eq + 1)) fail_msg("%s: %s", kv, hev_spec_error(spec));
}

/* preset with the settings of set (NULL-terminated, or NULL), then more (or NULL) */
static void open_vehicle(fixture *f, const char *preset, const char *const *set, const char *more) {
  hev_spec *spec = NULL;
  assert_int_equal(hev_context_create(NULL, &f->ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(f->ctx, preset, &spec), HEV_OK);
  for (int i = 0; set && set[i]; i++) set_key(spec, set[i]);
  if (more) set_key(spec, more);
  if (hev_vehicle_create(f->ctx, spec, &f->car)) fail_msg("%s", hev_last_error(f->ctx));
  hev_spec_destroy(spec);
}

static void close_vehicle(fixture *f) {
  hev_vehicle_destroy(f->car);
  hev_context_destroy(f->ctx);
}

/* The rule's gear (0-based) at speed v (m/s) and gearbox-input power p (W),
 * checking that it is one gear. */
static int32_t rule(const fixture *f, double v, double p) {
  const hev__powertrain *pt = &f->car->pt;
  int32_t first = -7, last = -7;
  hev__gear_span(pt, v / pt->wheel_radius_m * pt->fd.ratio, p, &first, &last);
  assert_int_equal(first, last);
  return first;
}

static void the_rule_by_hand(void **state) {
  (void)state;
  fixture f;
  open_vehicle(&f, "conventional-hatchback", hand, "gearbox.selection=rule");
  /* 15 m/s: the wheels at 50 rad/s, the final drive's input at 200; the
   * gearbox input at 600, 400, 300, 200, 150 rad/s, every gear admissible */
  /* 12 kW: 20, 30, 40, 60, 80 N*m, all within 90: the highest */
  assert_int_equal(rule(&f, 15.0, 12e3), 4);
  /* 14 kW: fifth gear's 93.3 N*m beyond the reserve, fourth's 70 within */
  assert_int_equal(rule(&f, 15.0, 14e3), 3);
  /* 28 kW: 46.7, 70, 93.3: second gear */
  assert_int_equal(rule(&f, 15.0, 28e3), 1);
  /* 57 kW: 95 N*m in first gear, none within the reserve; first at full load */
  assert_int_equal(rule(&f, 15.0, 57e3), 0);
  /* 70 kW: no gear can (116.7 N*m in first); the most power is first's
   * 100 N*m at 600 rad/s */
  assert_int_equal(rule(&f, 15.0, 70e3), 0);
  /* braking asks for no torque: the highest admissible gear */
  assert_int_equal(rule(&f, 15.0, -20e3), 4);
  /* 2 m/s: the gearbox input at 80 rad/s in first gear and below the
   * shift speed in the others: first (the clutch slips, the ICE at the
   * launch speed: 10 kW is 125 N*m at 80 rad/s, beyond full load) */
  assert_int_equal(rule(&f, 2.0, 1e3), 0);
  assert_int_equal(rule(&f, 2.0, 10e3), 0);
  /* 60 m/s: the final drive's input at 800 rad/s; only fifth gear's 600
   * is below 628.3 */
  assert_int_equal(rule(&f, 60.0, 5e3), 4);
  /* 70 m/s: fifth gear's 700 rad/s too fast for the ICE: no gear
   * admissible, top gear for the machines behind the clutch */
  assert_int_equal(rule(&f, 70.0, 5e3), 4);
  close_vehicle(&f);
  /* braking with the fuel cut-off at 1500 rpm (157.08 rad/s): fifth gear's
   * 150 rad/s cannot cut the fuel, fourth's 200 can */
  open_vehicle(&f, "conventional-hatchback", hand, "ice.fuel_cutoff_speed_rpm=1500");
  assert_int_equal(f.car->pt.gear_rule, 0); /* the candidates: every gear */
  f.car->pt.gear_rule = 1;
  assert_int_equal(rule(&f, 15.0, -20e3), 3);
  close_vehicle(&f);
  /* gears [2, 1.9, 1] at 15 m/s: the gearbox input at 400, 380, 200 rad/s */
  open_vehicle(&f, "conventional-hatchback", hand, "gearbox.ratios=[2, 1.9, 1]");
  f.car->pt.gear_rule = 1;
  /* 37 kW: 92.5, 97.4, 185 N*m, none within the reserve, two at full load:
   * the higher of them */
  assert_int_equal(rule(&f, 15.0, 37e3), 1);
  /* 45 kW: 112.5, 118.4, 225 N*m, none at full load: the most power is
   * first gear's 100 N*m at 400 rad/s (40 kW; 38 and 20 kW in the others) */
  assert_int_equal(rule(&f, 15.0, 45e3), 0);
  close_vehicle(&f);
}

/* No gear can, and the alternator's load is more than the ICE gives in any
 * gear: the clutch passes nothing in every one (its torque taken as 0, as
 * hev__limit_op takes it), so every gear gives the same 0 W and the tie
 * goes to the lower gear, first. The full-load curve falls from 100 N*m at
 * 3000 rpm to 10 at 6000 (at most 31.5 kW, at 3167 rpm); at 15 m/s the
 * gearbox input turns at 600, 400, 300, 200, 150 rad/s (5730, 3820, 2865,
 * 1910, 1432 rpm), where the ICE gives at most 10.9, 30.2, 30.0, 20.0,
 * 15.0 kW against an alternator's 40 kW. Without the clutch's floor the
 * most power would be second gear's -9.8 kW. A vehicle file cannot ask for
 * that load (the ICE must carry it at idle: test_spec), so it is set on the
 * powertrain here: the rule's last resort, alone. */
static void no_gear_covers_the_alternator(void **state) {
  (void)state;
  static const char *const falling[] = {"ice.full_load.speed_rpm=[500, 3000, 6000, 7000]",
                                        "ice.full_load.torque_Nm=[100, 100, 10, 10]", "ice.rated_speed_rpm=3167",
                                        "ice.rated_power_kW=31.5", NULL};
  fixture f;
  hev_spec *spec = NULL;
  assert_int_equal(hev_context_create(NULL, &f.ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(f.ctx, "conventional-hatchback", &spec), HEV_OK);
  for (int i = 0; hand[i]; i++) set_key(spec, hand[i]);
  for (int i = 0; falling[i]; i++) set_key(spec, falling[i]);
  set_key(spec, "gearbox.selection=rule");
  if (hev_vehicle_create(f.ctx, spec, &f.car)) fail_msg("%s", hev_last_error(f.ctx));
  hev_spec_destroy(spec);
  assert_int_equal(rule(&f, 15.0, 50e3), 1); /* without the load: second gear's 30.2 kW is the most */
  f.car->pt.aux_power_W = 40e3;
  assert_int_equal(rule(&f, 15.0, 50e3), 0);
  /* and the limit point agrees: first gear, nothing through the clutch */
  hev__demand d = {15.0, 50e3 / 15.0, 50e3};
  hev__op op;
  assert_int_equal(hev__limit_op(&f.car->pt, &d, &op), 1);
  assert_int_equal(op.gear, 1);
  assert_true(op.wheel_power_W == 0.0);
  close_vehicle(&f);
}

/* A gear that spins a machine beyond its speed limit is not the rule's:
 * parallel-full-suv with its P2 machine limited to 4500 rpm against the
 * preset's, from a crawl to 150 km/h at three demands (the highest needs a
 * low gear at speed). Where the two differ, the limited one is in a higher
 * gear (the machine slower). */
static void machines_within_their_speed(void **state) {
  (void)state;
  fixture f, free_p2;
  open_vehicle(&f, "parallel-full-suv", NULL, "em.p2.max_speed_rpm=4500");
  open_vehicle(&free_p2, "parallel-full-suv", NULL, NULL);
  f.car->pt.gear_rule = free_p2.car->pt.gear_rule = 1;
  const hev__powertrain *pt = &f.car->pt;
  const hev__em *p2 = &pt->em[HEV_EM_P2];
  int moved = 0;
  for (double kmh = 1.0; kmh <= 150.0; kmh += 1.0) {
    const double powers[] = {-15e3, 40e3, 120e3};
    for (int k = 0; k < 3; k++) {
      double w_fd = kmh / 3.6 / pt->wheel_radius_m * pt->fd.ratio;
      int32_t g = rule(&f, kmh / 3.6, powers[k]), g_free = rule(&free_p2, kmh / 3.6, powers[k]);
      double w_in = w_fd * pt->gb.ratio[g];
      if (w_in > pt->ice.max_speed_radps) continue; /* no gear for the ICE: top gear */
      assert_true(w_in * p2->reduction <= p2->max_speed_radps * (1.0 + 1e-9));
      assert_true(g >= g_free);
      moved += g != g_free;
    }
  }
  assert_true(moved > 0); /* the limit did bind */
  close_vehicle(&free_p2);
  close_vehicle(&f);
}

static void candidates_keep_every_gear(void **state) {
  (void)state;
  fixture f;
  open_vehicle(&f, "conventional-hatchback", hand, NULL);
  int32_t first = -7, last = -7;
  hev__gear_span(&f.car->pt, 200.0, 14e3, &first, &last);
  assert_int_equal(first, 0);
  assert_int_equal(last, 4);
  /* the conventional vehicle's candidates: one per admissible gear, or the rule's */
  hev__demand d = {15.0, 14e3 / 15.0, 14e3};
  hev__op ops[HEV__MAX_OPS];
  assert_int_equal(hev__candidates(&f.car->pt, &d, ops), 5);
  close_vehicle(&f);
  open_vehicle(&f, "conventional-hatchback", hand, "gearbox.selection=rule");
  assert_int_equal(hev__candidates(&f.car->pt, &d, ops), 1);
  assert_int_equal(ops[0].gear, 4);
  /* braking: the rule's gear (fifth, 150 rad/s above the cut-off) and neutral */
  hev__demand b = {15.0, -20e3 / 15.0, -20e3};
  assert_int_equal(hev__candidates(&f.car->pt, &b, ops), 2);
  assert_int_equal(ops[0].gear, 5);
  assert_int_equal(ops[1].gear, 0);
  close_vehicle(&f);
}

/* A parallel hybrid's moving step: with the rule one parallel column and
 * one electric column (its P2 machine in the rule's gear), without it one
 * of each per admissible gear. */
static void one_gear_a_step(void **state) {
  (void)state;
  const double v = 60.0 / 3.6, p = 15e3;
  int32_t counts[2][2]; /* [rule][parallel, electric] */
  for (int r = 0; r < 2; r++) {
    fixture f;
    open_vehicle(&f, "parallel-full-suv", NULL, r ? "gearbox.selection=rule" : NULL);
    struct hev_vehicle *car = f.car;
    hev__demand d = {v, p / v, p};
    int32_t n = hev__hybrid_columns(&car->pt, &d, 0.5, 1.0, 1.0, car->hstep, car->cols);
    int32_t first, last;
    hev__gear_span(&car->pt, car->hstep->w_fd, car->hstep->p_gb_in_W[0], &first, &last);
    counts[r][0] = counts[r][1] = 0;
    for (int32_t i = 0; i < n; i++) {
      const hev__column *c = &car->cols[i];
      if (c->kind != HEV__COL_PARALLEL && c->kind != HEV__COL_ELECTRIC) continue;
      counts[r][c->kind == HEV__COL_ELECTRIC]++;
      assert_true(c->gear >= first + 1 && c->gear <= last + 1);
    }
    close_vehicle(&f);
  }
  assert_int_equal(counts[1][0], 1);
  assert_int_equal(counts[1][1], 1);
  assert_true(counts[0][0] >= 3); /* 60 km/h: third gear and above turn the ICE above the shift speed */
  assert_int_equal(counts[0][1], 6);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_rule_by_hand),
      cmocka_unit_test(no_gear_covers_the_alternator),
      cmocka_unit_test(machines_within_their_speed),
      cmocka_unit_test(candidates_keep_every_gear),
      cmocka_unit_test(one_gear_a_step),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
