/* The CVODE integrator of a step's states against analytic solutions
 * (docs/model/integration.md): a constant-power discharge with a linear OCV
 * (SoC from a quadratic), the ICE warm-up at constant heat (an exponential)
 * and its landing on the thermostat; the explicit step's first-order error
 * on the same cases. Without CVODE in the build: the refusal.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "sim/integrator.h"
#include "support/contains.h"
#include "support/near.h"

static const double k_soc01[2] = {0.0, 1.0};

/* One cell of OCV 300 V at SoC 0 rising linearly to 400 V at SoC 1, R0 at
 * the library's least (1e-9 ohm: as good as none), 6.5 Ah. */
static void linear_battery(hev__battery *b, double ocv[2], double r[2]) {
  ocv[0] = 300.0, ocv[1] = 400.0;
  r[0] = r[1] = HEV__BATTERY_MIN_R0;
  hev__battery_params p;
  memset(&p, 0, sizeof p);
  p.chemistry = HEV__CHEM_NMC;
  p.n_series = p.n_parallel = 1;
  p.cell_capacity_Ah = 6.5;
  p.coulombic_efficiency = 1.0;
  p.soc_min = 0.0, p.soc_max = 1.0;
  p.cell_voltage_min_V = 100.0, p.cell_voltage_max_V = 1000.0;
  p.cell_current_max_discharge_A = p.cell_current_max_charge_A = INFINITY;
  p.power_max_discharge_W = p.power_max_charge_W = INFINITY;
  p.r0_factor = 1.0;
  p.n_ocv = 2, p.ocv_soc = k_soc01, p.ocv_V = ocv;
  p.n_r0 = 2, p.r0_soc = k_soc01, p.r0_discharge_ohm = r, p.r0_charge_ohm = r;
  hev__err err;
  hev__alloc a = hev__alloc_default();
  if (hev__battery_build(b, &p, &a, &err)) fail_msg("%s", err.text);
}

static hev__ice_thermal warm_up_model(void) {
  hev__ice_thermal t = {30000.0, 0.35, 10.0, 90.0, 23.0, 0.0, 0.0, 0.0};
  return t;
}

/* P = OCV(S) I with OCV = a + b S and no resistance: (a + b S) dS = -P dt / Q,
 * so a (S - S0) + b / 2 (S^2 - S0^2) = -P t / Q, a quadratic in S. */
static double soc_exact(double s0, double p_W, double t_s, double q_As) {
  const double a = 300.0, b = 100.0;
  double c = a * s0 + 0.5 * b * s0 * s0 - p_W * t_s / q_As;
  return (-a + sqrt(a * a + 2.0 * b * c)) / b;
}

static void constant_power_discharge(void **state) {
  (void)state;
  if (!hev__cvode_available()) skip();
  hev__battery b;
  double ocv[2], r[2];
  linear_battery(&b, ocv, r);
  hev__ice_thermal t = warm_up_model();
  hev__alloc a = hev__alloc_default();
  hev__err err;
  hev__cvode *c = NULL;
  assert_int_equal(hev__cvode_create(&a, &b, &t, &c, &err), HEV_OK);
  /* 30 kW for 60 s from SoC 0.8: by hand S = 0.59188, the explicit step 0.59757 */
  hev__held h = {30000.0, 0.0, 0.0};
  double soc = 0.8, T = 23.0;
  assert_int_equal(hev__cvode_step(c, &h, 60.0, &soc, &T, &err), HEV_OK);
  double exact = soc_exact(0.8, 30000.0, 60.0, b.capacity_As);
  assert_double_near(exact, 0.59188, 1e-5);
  assert_double_near(soc, exact, 1e-6); /* CVODE's tolerance: 1e-8 relative, 1e-10 absolute, over a few steps */
  /* the explicit step (eq. 8 at the start's current) is first order: off by ~0.0057 */
  hev__battery_op op;
  hev__battery_solve(&b, 0.8, 30000.0, &op);
  double explicit_soc = hev__battery_soc_after(&b, 0.8, op.current_A, 60.0);
  assert_double_near(explicit_soc, 0.8 - 30000.0 / 380.0 * 60.0 / b.capacity_As, 1e-9);
  assert_true(fabs(explicit_soc - exact) > 1e-3);
  /* its error falls as the step shrinks: 60 steps of 1 s */
  double s1 = 0.8;
  for (int k = 0; k < 60; k++) {
    hev__battery_solve(&b, s1, 30000.0, &op);
    s1 = hev__battery_soc_after(&b, s1, op.current_A, 1.0);
  }
  assert_true(fabs(s1 - exact) < fabs(explicit_soc - exact) / 30.0);
  /* charging at 20 kW: the same quadratic with P < 0 */
  hev__held ch = {-20000.0, 0.0, 0.0};
  soc = 0.3;
  assert_int_equal(hev__cvode_step(c, &ch, 120.0, &soc, &T, &err), HEV_OK);
  assert_double_near(soc, soc_exact(0.3, -20000.0, 120.0, b.capacity_As), 1e-6);
  hev__cvode_free(c);
  hev__battery_free(&b, &a);
}

/* Constant heat f (P_fuel - P_brake) = 0.35 * 20 kW = 7 kW into C = 30 kJ/K,
 * G = 10 W/K: T(t) = T_eq - (T_eq - T0) exp(-G t / C), T_eq = 23 + 700 degC;
 * after 60 s 723 - 700 x 0.980199 = 36.8609 degC (the explicit step: 37.0). Past the thermostat
 * (90 degC) the radiator holds it there. */
static void warm_up_exponential(void **state) {
  (void)state;
  if (!hev__cvode_available()) skip();
  hev__ice_thermal t = warm_up_model();
  hev__alloc a = hev__alloc_default();
  hev__err err;
  hev__cvode *c = NULL;
  assert_int_equal(hev__cvode_create(&a, NULL, &t, &c, &err), HEV_OK);
  hev__held h = {0.0, 30000.0, 10000.0};
  double soc = 0.5, T = 23.0;
  assert_int_equal(hev__cvode_step(c, &h, 60.0, &soc, &T, &err), HEV_OK);
  double exact = 723.0 - 700.0 * exp(-10.0 * 60.0 / 30000.0);
  assert_double_near(exact, 36.8609, 1e-4);
  assert_double_near(T, exact, 1e-5);
  assert_double_near(soc, 0.5, 0.0); /* no battery: the SoC stays */
  double explicit_T = hev__ice_thermal_step(&t, 23.0, 30000.0, 10000.0, 60.0);
  assert_double_near(explicit_T, 37.0, 1e-12);
  assert_true(fabs(explicit_T - exact) > 0.1);
  /* a long step reaches the thermostat and stays */
  T = 23.0;
  assert_int_equal(hev__cvode_step(c, &h, 600.0, &soc, &T, &err), HEV_OK);
  assert_double_near(T, 90.0, 1e-6);
  /* cooling with the ICE off: T_amb + (T0 - T_amb) exp(-G t / C) */
  hev__held off = {0.0, 0.0, 0.0};
  T = 90.0;
  assert_int_equal(hev__cvode_step(c, &off, 300.0, &soc, &T, &err), HEV_OK);
  assert_double_near(T, 23.0 + 67.0 * exp(-10.0 * 300.0 / 30000.0), 1e-5);
  hev__cvode_free(c);
}

static void without_cvode(void **state) {
  (void)state;
  if (hev__cvode_available()) skip();
  hev__ice_thermal t = warm_up_model();
  hev__alloc a = hev__alloc_default();
  hev__err err;
  hev__cvode *c = (hev__cvode *)&t; /* set to NULL on failure */
  assert_int_equal(hev__cvode_create(&a, NULL, &t, &c, &err), HEV_ERR_UNSUPPORTED);
  assert_null(c);
  CONTAINS(err.text, "this build has no CVODE");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(constant_power_discharge),
      cmocka_unit_test(warm_up_exponential),
      cmocka_unit_test(without_cvode),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
