/* The regulatory formulas against independent numbers: the European
 * utility factor against the values of docs/reference (regulation section
 * 2.2), the FTP-75 weighting, the K_CO2 regression, the Willans correction
 * and the criterion on hand-computed numbers, US units against the common
 * 235.215 / (l/100 km) rule.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "procedure/regulation.h"
#include "support/near.h"

/* regulation.md section 2.2 gives the curve's values to 4 decimals. */
static void test_uf_values(void **state) {
  (void)state;
  assert_double_near(hev__uf_eu(23.2663), 0.5126, 5e-5);
  assert_double_near(hev__uf_eu(100.0), 0.9021, 5e-5);
  assert_double_near(hev__uf_eu(3.0945), 0.0960, 5e-5);
  assert_double_near(hev__uf_eu(46.5326), 0.7341, 5e-5);
  assert_double_near(hev__uf_eu(200.0), 0.9693, 5e-5);
  assert_double_near(hev__uf_eu(800.0), 0.9999, 5e-5);
  assert_double_near(hev__uf_eu(0.0), 0.0, 0.0);
  assert_double_near(hev__uf_eu(-5.0), 0.0, 0.0);
  assert_double_near(hev__uf_eu(NAN), 0.0, 0.0);
  /* beyond d_n the value at d_n, not the polynomial's */
  assert_double_near(hev__uf_eu(5000.0), hev__uf_eu(800.0), 0.0);
  /* increasing over the range it is read in */
  for (double d = 1.0; d < 800.0; d += 1.0) assert_true(hev__uf_eu(d + 1.0) >= hev__uf_eu(d));
}

/* Fractional UFs of the four WLTC 3b phases: differences of the curve at
 * the cumulative distances, summing to UF(total). */
static void test_uf_fractional(void **state) {
  (void)state;
  const double d[4] = {3.0945, 4.7561, 7.1623, 8.2534};
  double uf[4];
  double sum = hev__uf_fractional(d, 4, uf);
  assert_double_near(uf[0], hev__uf_eu(3.0945), 1e-15);
  assert_double_near(uf[0] + uf[1], hev__uf_eu(3.0945 + 4.7561), 1e-15);
  assert_double_near(sum, hev__uf_eu(23.2663), 1e-12);
  assert_double_near(uf[0] + uf[1] + uf[2] + uf[3], sum, 1e-15);
  /* weighting: sum uf_j x_j + (1 - sum uf_j) x_cs, by hand for x_j = 10 j, x_cs = 100 */
  const double x[4] = {10.0, 20.0, 30.0, 40.0};
  double by_hand = uf[0] * 10.0 + uf[1] * 20.0 + uf[2] * 30.0 + uf[3] * 40.0 + (1.0 - sum) * 100.0;
  assert_double_near(hev__uf_weighted(uf, x, 4, 100.0), by_hand, 1e-12);
  /* no charge-depleting phase: the CS value */
  assert_double_near(hev__uf_weighted(uf, x, 0, 100.0), 100.0, 0.0);
}

/* Bags of 300, 400, 250 g over 5.78, 6.21, 5.78 km: cold (300 + 400) /
 * 11.99 and hot (250 + 400) / 11.99, 0.43 * 700 + 0.57 * 650 = 671.5,
 * / 11.99 = 56.005004 g/km. */
static void test_ftp75_weighting(void **state) {
  (void)state;
  const double m[3] = {300.0, 400.0, 250.0}, d[3] = {5.78, 6.21, 5.78};
  assert_double_near(hev__ftp75_weighted(m, d), 56.00500417014178, 1e-12);
  /* equal bags: the weighting returns their common rate */
  const double m2[3] = {100.0, 100.0, 100.0}, d2[3] = {2.0, 2.0, 2.0};
  assert_double_near(hev__ftp75_weighted(m2, d2), 50.0, 1e-12);
  const double zero[3] = {0.0, 0.0, 0.0};
  assert_double_near(hev__ftp75_weighted(m, zero), 0.0, 0.0);
  /* four bags: cold (300 + 400) / 11.99, hot (250 + 380) / (5.78 + 6.21):
   * (0.43 * 700 + 0.57 * 630) / 11.99 = (301 + 359.1) / 11.99 = 55.054212 */
  const double m4[4] = {300.0, 400.0, 250.0, 380.0}, d4[4] = {5.78, 6.21, 5.78, 6.21};
  assert_double_near(hev__ftp_4bag_weighted(m4, d4), 660.1 / 11.99, 1e-12);
  const double z4[4] = {0.0, 0.0, 0.0, 0.0};
  assert_double_near(hev__ftp_4bag_weighted(m4, z4), 0.0, 0.0);
}

/* E = -300, 50, 250 Wh, M = 120, 108, 101 g/km: sum E = 0, sum M = 329,
 * sum EM = -36000 + 5400 + 25250 = -5350, sum E^2 = 155000;
 * K = 3 (-5350) / (3 * 155000) = -0.0345161..., 4 significant digits
 * -0.03452. */
static void test_rcb_regression(void **state) {
  (void)state;
  const double e[3] = {-300.0, 50.0, 250.0}, m[3] = {120.0, 108.0, 101.0};
  double k = 1.0;
  assert_int_equal(hev__rcb_regression(e, m, 3, &k), HEV__RCB_REGRESSION_OK);
  assert_double_near(k, -0.03452, 1e-15);
  /* an exact line */
  const double e5[5] = {-200, -100, 0, 100, 200}, m5[5] = {110, 105, 100, 95, 90};
  assert_int_equal(hev__rcb_regression(e5, m5, 5, &k), HEV__RCB_REGRESSION_OK);
  assert_double_near(k, -0.05, 1e-15);
  /* the regulation needs a run with E <= 0 and one with E > 0 */
  const double pos[3] = {10.0, 20.0, 30.0};
  assert_int_equal(hev__rcb_regression(pos, m, 3, &k), HEV__RCB_REGRESSION_ONE_SIDED);
  assert_double_near(k, 0.0, 0.0);
  assert_int_equal(hev__rcb_regression(e, m, 1, &k), HEV__RCB_REGRESSION_TOO_FEW);
  const double same[2] = {0.0, 1e-300}, mm[2] = {1.0, 2.0};
  assert_int_equal(hev__rcb_regression(same, mm, 2, &k), HEV__RCB_REGRESSION_DEGENERATE);
  const double bad[2] = {-1.0, NAN};
  assert_int_equal(hev__rcb_regression(bad, mm, 2, &k), HEV__RCB_REGRESSION_DEGENERATE);
}

static void test_round_significant(void **state) {
  (void)state;
  assert_double_near(hev__round_significant(0.034516129, 4), 0.03452, 1e-16);
  assert_double_near(hev__round_significant(-123456.0, 4), -123500.0, 1e-9);
  assert_double_near(hev__round_significant(0.0, 4), 0.0, 0.0);
  assert_true(isinf(hev__round_significant(INFINITY, 4)));
}

/* dE = -500 Wh over 23.2663 km, Willans 174 g/MJ, eta 0.67:
 * 0.0036 * -500 = -1.8 MJ; / 0.67 = -2.686567; * 174 = -467.4627 g;
 * / 23.2663 km = -20.091836 g/km (the corrected value adds it). */
static void test_willans(void **state) {
  (void)state;
  assert_double_near(hev__rcb_willans_delta(-500.0, 23.2663, 174.0, 0.67), -20.091836113484487, 1e-9);
  assert_double_near(hev__rcb_willans_delta(500.0, 23.2663, 174.0, 0.67), 20.091836113484487, 1e-9);
  assert_double_near(hev__rcb_willans_delta(-500.0, 0.0, 174.0, 0.67), 0.0, 0.0);
  assert_double_near(hev__rcb_willans_delta(-500.0, 10.0, 174.0, 0.0), 0.0, 0.0);
}

/* -100 Wh against 40 MJ of fuel: 0.36 MJ / 40 MJ = 0.9 %. */
static void test_criterion(void **state) {
  (void)state;
  assert_double_near(hev__rcb_criterion_percent(-100.0, 40e6), 0.9, 1e-12);
  assert_double_near(hev__rcb_criterion_percent(100.0, 40e6), 0.9, 1e-12);
  assert_double_near(hev__rcb_criterion_percent(-100.0, 0.0), 0.0, 0.0);
  assert_double_near(hev__rcb_threshold_percent(2), 1.5, 0.0);
  assert_double_near(hev__rcb_threshold_percent(3), 1.0, 0.0);
  assert_double_near(hev__rcb_threshold_percent(4), 0.5, 0.0);
  /* break-off: 120 Wh of a 3000 Wh cycle demand is 4 % */
  assert_double_near(hev__relative_energy_change_percent(-120.0, 3000.0), 4.0, 1e-12);
  assert_double_near(hev__relative_energy_change_percent(-120.0, 0.0), 0.0, 0.0);
}

/* mpg = 235.2145833 / (l/100 km); g/mi = 1.609344 g/km. */
static void test_us_units(void **state) {
  (void)state;
  assert_double_near(hev__mpg(4.0), 235.2145833 / 4.0, 1e-6);
  assert_double_near(hev__mpg(0.0), 0.0, 0.0);
  assert_double_near(hev__g_per_mile(100.0), 160.9344, 1e-12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_uf_values),       cmocka_unit_test(test_uf_fractional),
      cmocka_unit_test(test_ftp75_weighting), cmocka_unit_test(test_rcb_regression),
      cmocka_unit_test(test_round_significant), cmocka_unit_test(test_willans),
      cmocka_unit_test(test_criterion),       cmocka_unit_test(test_us_units),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
