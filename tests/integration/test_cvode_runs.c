/* The CVODE integrator over whole runs: on every preset over WLTC 3b it and
 * the explicit step differ by less than 0.5 % CO2 (docs/model/integration.md);
 * asking for it in a build without it is refused with a clear message.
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

static void cvode_matches_explicit(void **state) {
  (void)state;
  if (!hev_integrator_available(HEV_INTEGRATOR_CVODE)) skip();
  hev_context *ctx;
  hev_cycle *c;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_cycle_builtin(ctx, "wltc3b", &c), HEV_OK);
  for (int32_t i = 0; i < hev_preset_count(); i++) {
    const char *name = hev_preset_name(i);
    hev_spec *s;
    hev_vehicle *v;
    assert_int_equal(hev_spec_from_preset(ctx, name, &s), HEV_OK);
    assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
    double co2[3], soc[3];
    for (int32_t k = 0; k < 3; k++) { /* explicit, CVODE, explicit with 1000 sub-steps a step */
      hev_run_options o = HEV_RUN_OPTIONS_INIT;
      o.integrator = k == 1 ? HEV_INTEGRATOR_CVODE : HEV_INTEGRATOR_EXPLICIT;
      o.substeps = k == 2 ? 1000 : 0;
      hev_summary sum = {0};
      sum.struct_size = sizeof sum;
      if (hev_run(v, c, &o, &sum, NULL, NULL)) fail_msg("%s: %s", name, hev_vehicle_error(v));
      assert_int_equal(sum.integrator, o.integrator);
      assert_true(fabs(sum.audit_residual_rel) < 1e-9); /* the audit closes with either */
      co2[k] = sum.co2_g_per_km, soc[k] = sum.soc_end;
    }
    double rel = co2[1] / co2[0] - 1.0;
    printf("  %-28s explicit %.3f cvode %.3f g/km (%+.4f %%), SoC end %.6f / %.6f\n", name, co2[0], co2[1],
           100.0 * rel, soc[0], soc[1]);
    if (!(fabs(rel) < 0.005)) fail_msg("%s: cvode and explicit differ by %.3f %%", name, 100.0 * rel);
    /* The explicit step refined 1000 times converges on CVODE's result: it ends
     * nearer CVODE's SoC than the single step does, within 2e-5, with the CO2
     * within 1e-4. Not closer: CVODE's relative tolerance (1e-8 of the SoC a
     * step) adds up over 1800 steps to about 1e-5, and each step's choice sees
     * the SoC, so tiny differences can change a later choice. */
    printf("  %-28s explicit x1000 %.3f g/km, SoC end %.7f (CVODE %.7f, single step %.7f)\n", name, co2[2], soc[2],
           soc[1], soc[0]);
    double off1 = fabs(soc[0] - soc[1]), off1000 = fabs(soc[2] - soc[1]);
    if (!(off1000 < 2e-5 && (off1 < 1e-6 || off1000 < off1) && fabs(co2[2] / co2[1] - 1.0) < 1e-4))
      fail_msg("%s: the sub-stepped explicit run (%.7f, %.4f g/km) does not match CVODE (%.7f, %.4f g/km)", name,
               soc[2], co2[2], soc[1], co2[1]);
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
  }
  hev_cycle_destroy(c);
  hev_context_destroy(ctx);
}

/* The battery's window with the power held over a step (CVODE, sub-steps):
 * a power split with a 1 kW ICE drains its battery to soc_min on FTP-75, and
 * in 30 s steps a parallel hybrid with a 5 kW ICE does on a cycle of long
 * steps; the SoC never leaves the window (it went 1e-7 and 2e-4 below with
 * the limit of the explicit step's prediction, docs/model/integration.md). */
static void window_with_the_power_held(void **state) {
  (void)state;
  hev_context *ctx;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  hev_cycle *ftp = NULL, *slow = NULL;
  assert_int_equal(hev_cycle_builtin(ctx, "ftp75", &ftp), HEV_OK);
  enum { N_SLOW = 41 };
  double t[N_SLOW], kmh[N_SLOW];
  for (int i = 0; i < N_SLOW; i++) { /* 30 s steps up and down between 0 and 100 km/h */
    t[i] = 30.0 * i;
    kmh[i] = i == 0 || i == N_SLOW - 1 ? 0.0 : 50.0 + 50.0 * sin(0.7 * i);
  }
  for (int i = 0; i < N_SLOW; i++) kmh[i] /= 3.6;
  assert_int_equal(hev_cycle_from_arrays(ctx, N_SLOW, t, kmh, NULL, &slow), HEV_OK);
  static const struct {
    const char *preset;
    double ice_kW;
    int slow;
  } cases[] = {{"powersplit-full-hatchback", 1.0, 0}, {"parallel-full-suv", 5.0, 1}};
  int32_t n = 2474; /* FTP-75's steps, the longer cycle */
  hev_state *tr = calloc((size_t)n, sizeof *tr);
  assert_non_null(tr);
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    hev_spec *s;
    hev_vehicle *v;
    assert_int_equal(hev_spec_from_preset(ctx, cases[i].preset, &s), HEV_OK);
    assert_int_equal(hev_spec_set(s, "ice.rated_power_kW", cases[i].ice_kW), HEV_OK);
    double lo;
    assert_int_equal(hev_spec_get(s, "battery.soc_min", &lo), HEV_OK);
    if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
    for (int k = 0; k < 2; k++) { /* CVODE (where built), 20 sub-steps */
      if (k == 0 && !hev_integrator_available(HEV_INTEGRATOR_CVODE)) continue;
      hev_run_options o = HEV_RUN_OPTIONS_INIT;
      o.integrator = k == 0 ? HEV_INTEGRATOR_CVODE : HEV_INTEGRATOR_EXPLICIT;
      o.substeps = k == 1 ? 20 : 0;
      tr[0].struct_size = sizeof *tr;
      o.trace = tr;
      o.trace_capacity = n;
      hev_summary sum = {0};
      sum.struct_size = sizeof sum;
      const hev_cycle *c = cases[i].slow ? slow : ftp;
      if (hev_run(v, c, &o, &sum, NULL, NULL)) fail_msg("%s: %s", cases[i].preset, hev_vehicle_error(v));
      double least = 1.0;
      for (int64_t j = 0; j < sum.n_steps; j++) least = fmin(least, tr[j].soc);
      printf("  %-28s %s: least SoC %.12f (window from %.3f)\n", cases[i].preset, k == 0 ? "cvode" : "x20", least, lo);
      if (!(least >= lo)) fail_msg("%s: SoC %.17g below the window's %.17g", cases[i].preset, least, lo);
      if (!(least < lo + 0.01)) fail_msg("%s: the run did not reach the window's edge (%.6f)", cases[i].preset, least);
    }
    hev_vehicle_destroy(v);
    hev_spec_destroy(s);
  }
  free(tr);
  /* Far from the window the bound is not the window's: an R0 that climbs
   * fifty-fold towards soc_min (0.6 mOhm above SoC 0.4, 30 mOhm at 0.3)
   * must not cap a run that stays above 0.42 (it cut US06's 42.5 kW peak
   * to 17.5 kW and made a deficit, the edge's maximum power applied to every
   * step). */
  hev_spec *s;
  hev_vehicle *v;
  assert_int_equal(hev_spec_from_preset(ctx, "parallel-full-suv", &s), HEV_OK);
  assert_int_equal(hev_spec_set_text(s, "battery.r0.soc", "[0, 0.3, 0.4, 1]"), HEV_OK);
  assert_int_equal(hev_spec_set_text(s, "battery.r0.discharge_ohm", "[0.03, 0.03, 0.0006, 0.0006]"), HEV_OK);
  if (hev_vehicle_create(ctx, s, &v)) fail_msg("%s", hev_last_error(ctx));
  hev_cycle *us06 = NULL;
  assert_int_equal(hev_cycle_builtin(ctx, "us06", &us06), HEV_OK);
  double co2[2];
  for (int k = 0; k < 2; k++) {
    hev_run_options o = HEV_RUN_OPTIONS_INIT;
    o.substeps = k == 0 ? 0 : 2;
    hev_summary sum = {0};
    sum.struct_size = sizeof sum;
    if (hev_run(v, us06, &o, &sum, NULL, NULL)) fail_msg("%s", hev_vehicle_error(v));
    assert_int_equal(sum.trace_deficit_steps, 0);
    co2[k] = sum.co2_g_per_km;
  }
  if (!(fabs(co2[1] / co2[0] - 1.0) < 0.005)) fail_msg("x2 %.3f against %.3f g/km", co2[1], co2[0]);
  hev_cycle_destroy(us06);
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_cycle_destroy(slow);
  hev_cycle_destroy(ftp);
  hev_context_destroy(ctx);
}

static void refused_without_cvode(void **state) {
  (void)state;
  assert_int_equal(hev_integrator_available(HEV_INTEGRATOR_EXPLICIT), 1);
  assert_int_equal(hev_integrator_available(7), 0);
  hev_context *ctx;
  hev_spec *s;
  hev_vehicle *v;
  assert_int_equal(hev_context_create(NULL, &ctx), HEV_OK);
  assert_int_equal(hev_spec_from_preset(ctx, "conventional", &s), HEV_OK);
  assert_int_equal(hev_vehicle_create(ctx, s, &v), HEV_OK);
  hev_run_options o = HEV_RUN_OPTIONS_INIT;
  o.substeps = 1001;
  assert_int_equal(hev_vehicle_reset(v, &o), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(v), "substeps: must be within [1, 1000], or 0 for 1, got 1001");
  o.substeps = 10;
  o.integrator = HEV_INTEGRATOR_CVODE;
  assert_int_equal(hev_vehicle_reset(v, &o), HEV_ERR_INCONSISTENT);
  CONTAINS(hev_vehicle_error(v), "substeps: sub-steps are the explicit integrator's");
  o.substeps = 0;
  o.integrator = 7;
  assert_int_equal(hev_vehicle_reset(v, &o), HEV_ERR_RANGE);
  CONTAINS(hev_vehicle_error(v), "integrator: must be an enum hev_integrator (0 explicit, 1 cvode), got 7");
  o.integrator = HEV_INTEGRATOR_CVODE;
  if (hev_integrator_available(HEV_INTEGRATOR_CVODE)) {
    assert_int_equal(hev_vehicle_reset(v, &o), HEV_OK);
  } else {
    assert_int_equal(hev_vehicle_reset(v, &o), HEV_ERR_UNSUPPORTED);
    CONTAINS(hev_vehicle_error(v), "this build of the library has no CVODE");
  }
  hev_vehicle_destroy(v);
  hev_spec_destroy(s);
  hev_context_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cvode_matches_explicit),
      cmocka_unit_test(window_with_the_power_held),
      cmocka_unit_test(refused_without_cvode),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
