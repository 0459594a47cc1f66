/* The CVODE integrator of a step's states against analytic solutions
 * (docs/model/integration.md): a constant-power discharge with a linear OCV
 * (SoC from a quadratic), the ICE warm-up at constant heat (an exponential)
 * and its landing on the thermostat, a two-node network and independent
 * nodes (exponentials; dense and, beyond HEV__CVODE_DENSE_MAX_STATES
 * states, KLU); the explicit step's first-order error on the same cases.
 * Without CVODE in the build: the refusal.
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

static const double k_ambient_C = 23.0;

/* The ICE node of the warm-up model (30 kJ/K, 35 % of the losses, 10 W/K,
 * thermostat 90 degC), an inert battery node and n_user user nodes of
 * 50 kJ/K with no conductance (the caller links them). */
static hev__thermal_net network(int32_t n_user) {
  hev__thermal_params p;
  memset(&p, 0, sizeof p);
  p.n_nodes = 2 + n_user;
  p.capacity_J_per_K[0] = 30000.0, p.sink_G_W_per_K[0] = 10.0;
  p.capacity_J_per_K[1] = 20000.0, p.sink_G_W_per_K[1] = 0.0;
  for (int32_t i = 0; i < p.n_nodes; i++) p.sink_C[i] = NAN;
  for (int32_t i = 2; i < p.n_nodes; i++) p.capacity_J_per_K[i] = 50000.0;
  p.ice_heat_fraction = 0.35;
  p.thermostat_C = 90.0;
  p.machines_node = -1;
  hev__thermal_net net;
  hev__err err;
  if (hev__thermal_build(&net, &p, &err)) fail_msg("%s", err.text);
  return net;
}

static hev__thermal_net warm_up_model(void) { return network(0); }

static int create(const hev__battery *b, const hev__thermal_net *net, hev__cvode **c, hev__err *err) {
  hev__alloc a = hev__alloc_default();
  hev__cvode_model m = {b, net, &k_ambient_C, 0.0, 25.0};
  return hev__cvode_create(&a, &m, c, err);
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
  hev__thermal_net t = warm_up_model();
  hev__alloc a = hev__alloc_default();
  hev__err err;
  hev__cvode *c = NULL;
  assert_int_equal(create(&b, &t, &c, &err), HEV_OK);
  /* 30 kW for 60 s from SoC 0.8: by hand S = 0.59188, the explicit step 0.59757 */
  hev__held h = {30000.0, 0.0, 0.0};
  double soc = 0.8, T[2] = {23.0, 23.0};
  assert_int_equal(hev__cvode_step(c, &h, 60.0, &soc, T, &err), HEV_OK);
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
  assert_int_equal(hev__cvode_step(c, &ch, 120.0, &soc, T, &err), HEV_OK);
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
  hev__thermal_net t = warm_up_model();
  hev__err err;
  hev__cvode *c = NULL;
  assert_int_equal(create(NULL, &t, &c, &err), HEV_OK);
  assert_false(hev__cvode_is_sparse(c));
  hev__held h = {0.0, 20000.0, 0.0}; /* 30 kW of fuel, 10 kW at the shaft */
  double soc = 0.5, T[2] = {23.0, 23.0};
  assert_int_equal(hev__cvode_step(c, &h, 60.0, &soc, T, &err), HEV_OK);
  double exact = 723.0 - 700.0 * exp(-10.0 * 60.0 / 30000.0);
  assert_double_near(exact, 36.8609, 1e-4);
  assert_double_near(T[0], exact, 1e-5);
  assert_double_near(T[1], 23.0, 1e-9); /* no heat, no conductance: the battery node stays */
  assert_double_near(soc, 0.5, 0.0);    /* no battery: the SoC stays */
  double q[2], explicit_T[2] = {23.0, 23.0};
  hev__thermal_heat heat = {20000.0, 0.0, 0.0};
  hev__thermal_node_heat(&t, &heat, q);
  hev__thermal_step(&t, explicit_T, q, 23.0, 60.0);
  assert_double_near(explicit_T[0], 37.0, 1e-12);
  assert_true(fabs(explicit_T[0] - exact) > 0.1);
  /* a long step reaches the thermostat and stays */
  T[0] = 23.0;
  assert_int_equal(hev__cvode_step(c, &h, 600.0, &soc, T, &err), HEV_OK);
  assert_double_near(T[0], 90.0, 1e-6);
  /* cooling with the ICE off: T_amb + (T0 - T_amb) exp(-G t / C) */
  hev__held off = {0.0, 0.0, 0.0};
  T[0] = 90.0;
  assert_int_equal(hev__cvode_step(c, &off, 300.0, &soc, T, &err), HEV_OK);
  assert_double_near(T[0], 23.0 + 67.0 * exp(-10.0 * 300.0 / 30000.0), 1e-5);
  hev__cvode_free(c);
}

/* Two user nodes of equal C = 50 kJ/K joined by G = 100 W/K, no other
 * path: their mean stays, their difference decays as exp(-2 G t / C). The
 * same pair beside 7 independent nodes (4 + 7 + 1 = 12 states: KLU),
 * each cooling to ambient as T_amb + (T0 - T_amb) exp(-G_i t / C). */
static void network_exponentials(int32_t n_single) {
  hev__thermal_net net = network(2 + n_single);
  net.p.n_links = 1;
  net.p.link_a[0] = 2, net.p.link_b[0] = 3, net.p.link_G_W_per_K[0] = 100.0;
  for (int32_t i = 0; i < n_single; i++) net.p.sink_G_W_per_K[4 + i] = 20.0 * (i + 1);
  hev__err err;
  hev__thermal_params p = net.p;
  assert_int_equal(hev__thermal_build(&net, &p, &err), HEV_OK);
  hev__cvode *c = NULL;
  assert_int_equal(create(NULL, &net, &c, &err), HEV_OK);
  assert_int_equal(hev__cvode_is_sparse(c), 1 + net.p.n_nodes > HEV__CVODE_DENSE_MAX_STATES && hev__cvode_sparse_available());
  double T[HEV__THERMAL_MAX_NODES], Te[HEV__THERMAL_MAX_NODES], soc = 0.0;
  for (int32_t i = 0; i < net.p.n_nodes; i++) T[i] = Te[i] = 23.0 + 5.0 * i;
  T[0] = Te[0] = 23.0;
  hev__held off = {0.0, 0.0, 0.0};
  const double t = 300.0;
  assert_int_equal(hev__cvode_step(c, &off, t, &soc, T, &err), HEV_OK);
  double mean = 0.5 * (Te[2] + Te[3]), half = 0.5 * (Te[3] - Te[2]) * exp(-2.0 * 100.0 * t / 50000.0);
  assert_double_near(T[2], mean - half, 1e-5);
  assert_double_near(T[3], mean + half, 1e-5);
  for (int32_t i = 0; i < n_single; i++) {
    double g = 20.0 * (i + 1);
    assert_double_near(T[4 + i], 23.0 + (Te[4 + i] - 23.0) * exp(-g * t / 50000.0), 1e-5);
  }
  /* the explicit step: first order, its error shrinks with the sub-step */
  double q[HEV__THERMAL_MAX_NODES] = {0.0}, e1[HEV__THERMAL_MAX_NODES], e60[HEV__THERMAL_MAX_NODES];
  memcpy(e1, Te, sizeof e1);
  memcpy(e60, Te, sizeof e60);
  hev__thermal_step(&net, e1, q, 23.0, t);
  for (int k = 0; k < 60; k++) hev__thermal_step(&net, e60, q, 23.0, t / 60.0);
  double err1 = fabs(e1[2] - (mean - half)), err60 = fabs(e60[2] - (mean - half));
  assert_true(err1 > 1e-2);
  assert_true(err60 < err1 / 10.0);
  hev__cvode_free(c);
}

static void two_nodes_dense(void **state) {
  (void)state;
  if (!hev__cvode_available()) skip();
  network_exponentials(0);
}

static void many_nodes_sparse(void **state) {
  (void)state;
  if (!hev__cvode_available()) skip();
  network_exponentials(7);
}

/* The network's rules, each named. */
static void network_refusals(void **state) {
  (void)state;
  hev__thermal_net net = network(2);
  hev__thermal_params p = net.p;
  hev__err err;
  p.n_links = 1, p.link_a[0] = 2, p.link_b[0] = 2, p.link_G_W_per_K[0] = 1.0;
  assert_int_equal(hev__thermal_build(&net, &p, &err), HEV_ERR_RANGE);
  CONTAINS(err.text, "thermal link 1: joins nodes 3 and 3");
  p.link_b[0] = 3, p.link_G_W_per_K[0] = -1.0;
  assert_int_equal(hev__thermal_build(&net, &p, &err), HEV_ERR_RANGE);
  CONTAINS(err.text, "conductance must be >= 0, got -1");
  p.link_G_W_per_K[0] = 1e9; /* 50 kJ/K over 1e9 W/K: 50 us */
  assert_int_equal(hev__thermal_build(&net, &p, &err), HEV_ERR_RANGE);
  CONTAINS(err.text, "the least is 0.001 s");
  CONTAINS(err.text, "thermal network: node 3 (thermal.nodes.heat_capacity_kJ_per_K[0]): its heat capacity");
  p.link_G_W_per_K[0] = 1.0, p.capacity_J_per_K[3] = 0.0;
  assert_int_equal(hev__thermal_build(&net, &p, &err), HEV_ERR_RANGE);
  CONTAINS(err.text, "thermal node 4: heat capacity must be > 0");
}

/* R0's Arrhenius factor by hand: Ea = 20 kJ/mol, T_ref = 25 degC; at 0 degC
 * exp(20000 / 8.314462618 (1/273.15 - 1/298.15)) = 2.09261. */
static void arrhenius_by_hand(void **state) {
  (void)state;
  assert_double_near(hev__thermal_arrhenius(20000.0, 25.0, 0.0), 2.09261, 1e-5);
  assert_double_near(hev__thermal_arrhenius(20000.0, 25.0, 25.0), 1.0, 0.0);
  assert_double_near(hev__thermal_arrhenius(20000.0, 25.0, 40.0), exp(20000.0 / 8.314462618 * (1.0 / 313.15 - 1.0 / 298.15)), 1e-15);
  assert_true(hev__thermal_arrhenius(20000.0, 25.0, 40.0) < 1.0);
  assert_double_near(hev__thermal_arrhenius(0.0, 25.0, -30.0), 1.0, 0.0);
  assert_double_near(hev__thermal_arrhenius(20000.0, 25.0, NAN), 1.0, 0.0);
}

static void without_cvode(void **state) {
  (void)state;
  if (hev__cvode_available()) skip();
  hev__thermal_net t = warm_up_model();
  hev__err err;
  hev__cvode *c = (hev__cvode *)&t; /* set to NULL on failure */
  assert_int_equal(create(NULL, &t, &c, &err), HEV_ERR_UNSUPPORTED);
  assert_null(c);
  CONTAINS(err.text, "this build has no CVODE");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(constant_power_discharge),
      cmocka_unit_test(warm_up_exponential),
      cmocka_unit_test(two_nodes_dense),
      cmocka_unit_test(many_nodes_sparse),
      cmocka_unit_test(network_refusals),
      cmocka_unit_test(arrhenius_by_hand),
      cmocka_unit_test(without_cvode),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
