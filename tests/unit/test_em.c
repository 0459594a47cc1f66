/* Electric machine model: eq. 1 with the sign of power in all four
 * quadrants, the full-load curve against the reference test vectors and
 * the ADVISOR MC_AC75 curve, asymmetric motoring / generating limits, the
 * default map's peak equal to the parameter and its loss scaling, the
 * default peak-efficiency rule by hand, user maps bilinear by hand and
 * mirrored, every validation message, a random power-balance property,
 * the shaft coupling, no NaN anywhere, and memory.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "data/tables.h"
#include "model/em.h"
#include "support/build_ok.h"
#include "support/contains.h"
#include "support/counting_alloc.h"
#include "support/near.h"

#define PI 3.14159265358979323846
#define RPM (PI / 30.0)

/* A machine with symmetric power limits at rated power; illustrative. */
static hev__em_params machine(double kW, double T_max, double max_rpm, double peak) {
  hev__em_params p;
  memset(&p, 0, sizeof p);
  p.key_prefix = "em.p2";
  p.rated_power_W = kW * 1000.0;
  p.max_torque_Nm = T_max;
  p.max_speed_rpm = max_rpm;
  p.reduction = 1.0;
  p.coupling_efficiency = 1.0;
  p.max_motor_power_W = p.rated_power_W;
  p.max_generator_power_W = p.rated_power_W;
  p.peak_efficiency = peak;
  return p;
}

static void build_ok(hev__em *em, const hev__em_params *p) { BUILD_OK(hev__em_build, em, p); }

static void release(hev__em *em) { FREE_DEFAULT(hev__em_free, em); }

static double node(const hev__em *em, int32_t i, int32_t j) {
  return em->efficiency[(size_t)i * (size_t)em->n_torque + (size_t)j];
}

/* A tiny deterministic generator (no global state). */
static double uniform(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0; /* [0, 1) */
}

/* User map of a constant 0.9 (torques >= 0, mirrored for generating). */
static const double k_flat_speed[] = {0.0, 20000.0};
static const double k_flat_torque[] = {0.0, 500.0};
static const double k_flat_eff[] = {0.9, 0.9, 0.9, 0.9};

static hev__em_params flat_machine(void) {
  hev__em_params p = machine(50.0, 200.0, 12000.0, 0.95);
  p.n_speed = 2;
  p.n_torque = 2;
  p.map_speed_rpm = k_flat_speed;
  p.map_torque_Nm = k_flat_torque;
  p.map_efficiency = k_flat_eff;
  p.n_efficiency = 4;
  return p;
}

/* ------------------------------------------------------------- eq. 1 */

/* Source: control-and-physics reference notes, section 7.2 (EM):
 * P_mech = +20 kW at eta 0.9 -> P_el = 22 222.222 W; -20 kW -> -18 000 W;
 * P_mech = 0 -> P_el = 0 (eta rule). */
static void test_eq1_vectors(void **state) {
  (void)state;
  hev__em_params p = flat_machine();
  hev__em em;
  build_ok(&em, &p);
  assert_double_near(hev__em_efficiency(&em, 200.0, 100.0), 0.9, 0.0);
  assert_rel(hev__em_electric_power(&em, 200.0, 100.0), 22222.222222222222, 1e-9);
  assert_rel(hev__em_electric_power(&em, 200.0, -100.0), -18000.0, 1e-9);
  assert_double_near(hev__em_electric_power(&em, 200.0, 0.0), 0.0, 0.0);
  assert_double_near(hev__em_electric_power(&em, 0.0, 150.0), 0.0, 0.0);
  assert_double_near(hev__em_electric_power(&em, 0.0, 0.0), 0.0, 0.0);
  release(&em);
}

/* The sign of POWER decides, not the sign of torque (paper eq. 1; reference
 * notes section 4: for MG1 in a power split at w = -600 rpm, T = -27.8 N*m
 * the machine is motoring, +1745 W, and the torque-sign rule is wrong). */
static void test_eq1_four_quadrants(void **state) {
  (void)state;
  hev__em_params p = flat_machine();
  hev__em em;
  build_ok(&em, &p);
  const double w = 300.0, T = 50.0, P = w * T;
  assert_rel(hev__em_electric_power(&em, w, T), P / 0.9, 1e-12);     /* motoring forwards */
  assert_rel(hev__em_electric_power(&em, w, -T), -P * 0.9, 1e-12);   /* generating forwards */
  assert_rel(hev__em_electric_power(&em, -w, -T), P / 0.9, 1e-12);   /* motoring backwards */
  assert_rel(hev__em_electric_power(&em, -w, T), -P * 0.9, 1e-12);   /* generating backwards */
  /* The reference case, with the flat map and with the default map. */
  double wm = -600.0 * RPM, Tm = -27.78, Pm = wm * Tm;
  assert_double_near(Pm, 1745.0, 1.0);
  double Pel = hev__em_electric_power(&em, wm, Tm);
  assert_rel(Pel, Pm / 0.9, 1e-12);
  assert_true(Pel > Pm && Pm > 0.0);
  assert_true(fabs(Pel - Pm * 0.9) > 100.0); /* what the torque-sign rule would give */
  release(&em);

  hev__em_params d = machine(50.0, 200.0, 12000.0, 0.95);
  build_ok(&em, &d);
  Pel = hev__em_electric_power(&em, wm, Tm);
  assert_true(Pel > Pm && Pm > 0.0);
  double Pg = hev__em_electric_power(&em, wm, -Tm); /* generating backwards */
  assert_true(Pg < 0.0 && Pg > -Pm);
  release(&em);
}

/* ------------------------------------------------------ full-load curve */

/* Source: reference notes section 7.2: P_rated 50 kW, T_rated 200 N*m ->
 * w_base = 250 rad/s = 2387.3 rpm; T_max = 200 N*m at 1000 rpm (P =
 * 20.944 kW), 95.493 N*m at 5000 rpm (P = 50.000 kW), 47.746 N*m at
 * 10000 rpm. Exact values: 7500/pi rpm, 300/pi and 150/pi N*m. */
static void test_full_load_vectors(void **state) {
  (void)state;
  hev__em_params p = machine(50.0, 200.0, 10000.0, 0.95);
  hev__em em;
  build_ok(&em, &p);
  assert_rel(em.base_speed_radps, 250.0, 1e-12);
  assert_rel(em.base_speed_radps / RPM, 7500.0 / PI, 1e-9);
  assert_double_near(em.base_speed_radps / RPM, 2387.3, 0.05);
  assert_rel(hev__em_max_motor_torque(&em, 1000.0 * RPM), 200.0, 1e-9);
  assert_rel(1000.0 * RPM * hev__em_max_motor_torque(&em, 1000.0 * RPM), 20943.951023931954, 1e-9);
  assert_rel(hev__em_max_motor_torque(&em, 5000.0 * RPM), 300.0 / PI, 1e-9);
  assert_double_near(hev__em_max_motor_torque(&em, 5000.0 * RPM), 95.493, 5e-4);
  assert_rel(5000.0 * RPM * hev__em_max_motor_torque(&em, 5000.0 * RPM), 50000.0, 1e-9);
  assert_rel(hev__em_max_motor_torque(&em, 10000.0 * RPM), 150.0 / PI, 1e-9);
  assert_double_near(hev__em_max_motor_torque(&em, 10000.0 * RPM), 47.746, 5e-4);
  /* Generating side, same power limit here; and at standstill. */
  assert_rel(hev__em_max_generator_torque(&em, 5000.0 * RPM), -300.0 / PI, 1e-9);
  assert_rel(hev__em_max_motor_torque(&em, 0.0), 200.0, 0.0);
  assert_rel(hev__em_max_generator_torque(&em, 0.0), -200.0, 0.0);
  /* The constant-torque region ends exactly at the base speed. */
  assert_rel(hev__em_max_motor_torque(&em, 250.0), 200.0, 1e-12);
  assert_rel(hev__em_max_motor_torque(&em, 250.0 * 1.01), 200.0 / 1.01, 1e-12);
  /* The maximum speed is feasible, beyond it nothing is. */
  assert_true(hev__em_feasible(&em, 10000.0 * RPM, 150.0 / PI));
  assert_false(hev__em_feasible(&em, 10001.0 * RPM, 0.0));
  /* Turning without torque: the same answer as feasible at 0 N*m, speed by speed, either way round */
  for (double rpm = -10050.0; rpm <= 10050.0; rpm += 0.5)
    assert_int_equal(hev__em_turns(&em, rpm * RPM), hev__em_feasible(&em, rpm * RPM, 0.0));
  assert_true(hev__em_turns(&em, 10000.0 * RPM * (1.0 + 0.9e-9)));
  assert_false(hev__em_turns(&em, 10001.0 * RPM));
  assert_false(hev__em_turns(&em, NAN));
  assert_false(hev__em_turns(&em, -INFINITY));
  assert_double_near(hev__em_max_motor_torque(&em, 10001.0 * RPM), 0.0, 0.0);
  assert_double_near(hev__em_max_generator_torque(&em, -10001.0 * RPM), 0.0, 0.0);
  release(&em);
}

/* Source: reference notes sections 4 and 7.2: ADVISOR MC_AC75 (Westinghouse
 * 75 kW) as embedded in DynaProg hev_data.m, T_max = [200 200 200 175.2
 * 131.4 105.1 87.6 75.1 65.7 58.4 52.5] lbf*ft at 0..10000 rpm, T*n =
 * 525 600 lbf*ft*rpm from 3000 rpm up -> 74.6 kW with 4.448/3.281 N*m per
 * lbf*ft. The constant-torque / constant-power curve reproduces the
 * public curve to its rounding (0.1 lbf*ft). */
static void test_full_load_advisor_ac75(void **state) {
  (void)state;
  static const double lbfft[] = {200, 200, 200, 175.2, 131.4, 105.1, 87.6, 75.1, 65.7, 58.4, 52.5};
  const double nm_per_lbfft = 4.448 / 3.281;
  double P = 525600.0 * nm_per_lbfft * RPM;
  assert_double_near(P / 1000.0, 74.6, 0.05);
  hev__em_params p = machine(P / 1000.0, 200.0 * nm_per_lbfft, 10000.0, 0.92);
  hev__em em;
  build_ok(&em, &p);
  for (int k = 0; k <= 10; k++)
    assert_double_near(hev__em_max_motor_torque(&em, 1000.0 * k * RPM) / nm_per_lbfft, lbfft[k], 0.1);
  release(&em);
}

/* Motoring and generating power limits (paper section 3.3.2: a mild-hybrid
 * P0 reaches its maximum power when generating, about a quarter of it when
 * motoring): 12 kW, 60 N*m (base 200 rad/s), motoring 3 kW. */
static void test_asymmetric_limits(void **state) {
  (void)state;
  hev__em_params p = machine(12.0, 60.0, 16000.0, 0.93);
  p.max_motor_power_W = 3000.0;
  hev__em em;
  build_ok(&em, &p);
  assert_rel(hev__em_max_motor_torque(&em, 0.0), 60.0, 0.0);
  assert_rel(hev__em_max_generator_torque(&em, 0.0), -60.0, 0.0);
  assert_rel(hev__em_max_motor_torque(&em, 40.0), 60.0, 1e-12); /* 3000 / 40 = 75 > 60 */
  assert_rel(hev__em_max_motor_torque(&em, 100.0), 30.0, 1e-12);
  assert_rel(hev__em_max_generator_torque(&em, 100.0), -60.0, 1e-12);
  assert_rel(hev__em_max_motor_torque(&em, 400.0), 7.5, 1e-12);
  assert_rel(hev__em_max_generator_torque(&em, 400.0), -30.0, 1e-12);
  /* Same magnitudes by |w|. */
  assert_rel(hev__em_max_motor_torque(&em, -400.0), 7.5, 1e-12);
  assert_rel(hev__em_max_generator_torque(&em, -400.0), -30.0, 1e-12);
  /* Feasibility at the limits, forwards ... */
  assert_true(hev__em_feasible(&em, 400.0, 7.5));
  assert_false(hev__em_feasible(&em, 400.0, 7.5 * (1.0 + 1e-6)));
  assert_true(hev__em_feasible(&em, 400.0, -30.0));
  assert_false(hev__em_feasible(&em, 400.0, -30.0 * (1.0 + 1e-6)));
  /* ... and backwards, where motoring torque is negative. */
  double lo, hi;
  hev__em_torque_range(&em, -400.0, &lo, &hi);
  assert_rel(lo, -7.5, 1e-12);
  assert_rel(hi, 30.0, 1e-12);
  hev__em_torque_range(&em, 400.0, &lo, &hi);
  assert_rel(lo, -30.0, 1e-12);
  assert_rel(hi, 7.5, 1e-12);
  assert_true(hev__em_feasible(&em, -400.0, -7.5));
  assert_false(hev__em_feasible(&em, -400.0, -7.6));
  assert_true(hev__em_feasible(&em, -400.0, 30.0));
  assert_false(hev__em_feasible(&em, -400.0, 30.1));
  /* The powers at the limits over the whole speed range. */
  for (int k = 1; k <= 200; k++) {
    double w = em.max_speed_radps * k / 200.0;
    assert_true(w * hev__em_max_motor_torque(&em, w) <= 3000.0 * (1.0 + 1e-12));
    assert_true(-w * hev__em_max_generator_torque(&em, w) <= 12000.0 * (1.0 + 1e-12));
    assert_true(hev__em_feasible(&em, w, hev__em_max_motor_torque(&em, w)));
    assert_true(hev__em_feasible(&em, -w, -hev__em_max_motor_torque(&em, w)));
    assert_true(hev__em_feasible(&em, w, hev__em_max_generator_torque(&em, w)));
  }
  /* Over-speed and non-finite inputs. */
  assert_false(hev__em_feasible(&em, em.max_speed_radps * 1.001, 0.0));
  assert_double_near(hev__em_max_motor_torque(&em, NAN), 0.0, 0.0);
  assert_double_near(hev__em_max_generator_torque(&em, INFINITY), 0.0, 0.0);
  assert_false(hev__em_feasible(&em, NAN, 0.0));
  assert_false(hev__em_feasible(&em, 0.0, NAN));
  assert_false(hev__em_feasible(&em, INFINITY, 0.0));
  assert_false(hev__em_feasible(&em, 0.0, -INFINITY));
  hev__em_torque_range(&em, NAN, &lo, &hi);
  assert_double_near(lo, 0.0, 0.0);
  assert_double_near(hi, 0.0, 0.0);
  release(&em);
}

/* --------------------------------------------------------- default map */

static hev__em_params reference_machine(int k, double peak) {
  switch (k) {
  case 0: return machine(50.0, 200.0, 12000.0, peak);  /* ratio 5.0 */
  case 1: return machine(12.0, 60.0, 16000.0, peak);   /* P0, ratio 8.4 */
  case 2: return machine(100.0, 300.0, 14000.0, peak); /* ratio 4.4 */
  case 3: return machine(50.0, 200.0, 2400.0, peak);   /* ratio 1.005 */
  default: return machine(15.0, 55.0, 5500.0, peak);   /* MG1-like, ratio 2.1 */
  }
}

/* The built default map peaks exactly at peak_efficiency, at a node inside
 * the full-load envelope, and nothing (node or interpolated) exceeds it. */
static void test_default_peak_is_parameter(void **state) {
  (void)state;
  static const double peaks[] = {0.80, 0.93, 0.95, 0.99};
  for (int k = 0; k < 5; k++)
    for (int q = 0; q < 4; q++) {
      hev__em_params p = reference_machine(k, peaks[q]);
      hev__em em;
      build_ok(&em, &p);
      double best = 0.0;
      for (int32_t i = 0; i < em.n_speed; i++)
        for (int32_t j = 0; j < em.n_torque; j++) best = fmax(best, node(&em, i, j));
      assert_double_near(best, peaks[q], 1e-9);
      assert_double_near(em.peak_efficiency, peaks[q], 1e-9);
      assert_true(em.peak_torque_Nm > 0.0);
      assert_true(hev__em_feasible(&em, em.peak_speed_radps, em.peak_torque_Nm));
      assert_double_near(hev__em_efficiency(&em, em.peak_speed_radps, em.peak_torque_Nm), peaks[q], 1e-9);
      for (int a = 0; a <= 120; a++)
        for (int b = 0; b <= 120; b++) {
          double w = em.max_speed_radps * (a / 100.0 - 0.1), T = em.max_torque_Nm * (b / 50.0 - 1.2);
          assert_true(hev__em_efficiency(&em, w, T) <= peaks[q] + 1e-15);
        }
      release(&em);
    }
}

/* The level is set by scaling the LOSS (docs/model/em.md eq. 6): at every
 * node, lambda = 1/eta - 1 = loss / output power of two builds that differ
 * only in peak_efficiency have the ratio of their peak lambdas. */
/* Node values of the default map of a 50 kW / 200 N m / 12 000 rpm machine
 * with peak 0.95, against an independent re-implementation of
 * docs/model/em.md section 3 (written outside the library, from the five
 * ADVISOR CSVs of lib/data/motors/): speed node i = i * 120 rpm, torque
 * 2 j N m. */
static void test_default_map_independent_nodes(void **state) {
  (void)state;
  hev__em_params p = machine(50.0, 200.0, 12000.0, 0.95);
  hev__em em;
  build_ok(&em, &p);
  const struct {
    int i, j;
    double eta;
  } ref[] = {{25, 50, 0.9351143250160517}, {50, 20, 0.9393175513621608},
             {10, 90, 0.8290523322376326}, {80, 30, 0.9363239599848924}};
  const double rpm = 3.14159265358979323846 / 30.0;
  for (int k = 0; k < 4; k++)
    assert_double_near(hev__em_efficiency(&em, ref[k].i * 120.0 * rpm, 2.0 * ref[k].j), ref[k].eta, 1e-12);
  release(&em);
}

static void test_default_loss_scaling(void **state) {
  (void)state;
  hev__em_params p = reference_machine(0, 0.90);
  hev__em lo, hi;
  build_ok(&lo, &p);
  p.peak_efficiency = 0.97;
  build_ok(&hi, &p);
  assert_int_equal(lo.n_speed, hi.n_speed);
  double k = (1.0 / 0.97 - 1.0) / (1.0 / 0.90 - 1.0);
  for (int32_t i = 0; i < lo.n_speed; i++)
    for (int32_t j = 0; j < lo.n_torque; j++) {
      double l_lo = 1.0 / node(&lo, i, j) - 1.0, l_hi = 1.0 / node(&hi, i, j) - 1.0;
      if (node(&lo, i, j) > 1e-3 && node(&hi, i, j) > 1e-3) assert_rel(l_hi, k * l_lo, 1e-9);
    }
  release(&lo);
  release(&hi);
}

/* Normalisation (paper section 2.4.1): the default map is a function of
 * (w / w_base, T / T_max) only; two machines with the same max / base
 * speed ratio and peak give the same efficiencies at the same normalised
 * points. Its shape: even in torque and in the sign of speed, lowest at
 * low speed and high torque, best in the constant-power region at part load. */
static void test_default_normalised_shape(void **state) {
  (void)state;
  hev__em_params p1 = machine(50.0, 200.0, 12000.0, 0.95);   /* base 250 rad/s */
  hev__em_params p2 = machine(100.0, 100.0, 48000.0, 0.95);  /* base 1000 rad/s */
  hev__em e1, e2;
  build_ok(&e1, &p1);
  build_ok(&e2, &p2);
  uint64_t s = 7;
  for (int k = 0; k < 2000; k++) {
    double n = 5.0 * uniform(&s), t = 2.0 * uniform(&s) - 1.0;
    assert_double_near(hev__em_efficiency(&e1, n * 250.0, t * 200.0), hev__em_efficiency(&e2, n * 1000.0, t * 100.0), 1e-12);
    assert_double_near(hev__em_efficiency(&e1, n * 250.0, t * 200.0), hev__em_efficiency(&e1, n * 250.0, -t * 200.0), 1e-15);
    assert_double_near(hev__em_efficiency(&e1, -n * 250.0, t * 200.0), hev__em_efficiency(&e1, n * 250.0, t * 200.0), 1e-15);
  }
  double n_pk = e1.peak_speed_radps / e1.base_speed_radps, t_pk = e1.peak_torque_Nm / e1.max_torque_Nm;
  assert_true(n_pk > 1.5 && n_pk < 3.0);
  assert_true(t_pk > 0.2 && t_pk < 0.6);
  assert_true(hev__em_efficiency(&e1, 0.1 * 250.0, 200.0) < 0.6);
  assert_true(hev__em_efficiency(&e1, 250.0, 200.0) > 0.85);
  release(&e1);
  release(&e2);
}

/* Efficiency in (0, 1] and finite electrical power over a dense sweep that
 * goes beyond every limit, and for non-finite inputs. */
static void check_sweep(const hev__em *em) {
  static const double special[] = {NAN, INFINITY, -INFINITY, DBL_MAX, -DBL_MAX, 0.0, -0.0, 1e-300, -1e-300};
  for (int a = 0; a <= 300; a++)
    for (int b = 0; b <= 300; b++) {
      double w = em->max_speed_radps * (a / 100.0 - 1.5), T = em->max_torque_Nm * (b / 75.0 - 2.0);
      double e = hev__em_efficiency(em, w, T), P = hev__em_electric_power(em, w, T);
      assert_true(e > 0.0 && e <= 1.0);
      assert_true(isfinite(P));
    }
  const size_t ns = sizeof special / sizeof special[0];
  for (size_t a = 0; a < ns + 2; a++)
    for (size_t b = 0; b < ns + 2; b++) {
      double w = a < ns ? special[a] : (a == ns ? 300.0 : -300.0);
      double T = b < ns ? special[b] : (b == ns ? 50.0 : -50.0);
      double e = hev__em_efficiency(em, w, T), P = hev__em_electric_power(em, w, T);
      assert_true(e > 0.0 && e <= 1.0);
      assert_true(isfinite(P));
      if (!isfinite(w) || !isfinite(T)) {
        assert_false(hev__em_feasible(em, w, T));
        assert_double_near(P, 0.0, 0.0);
      }
      double lo, hi;
      hev__em_torque_range(em, w, &lo, &hi);
      assert_true(isfinite(lo) && isfinite(hi) && lo <= 0.0 && hi >= 0.0);
    }
}

static void test_efficiency_bounded(void **state) {
  (void)state;
  for (int k = 0; k < 5; k++) {
    hev__em_params p = reference_machine(k, 0.95);
    hev__em em;
    build_ok(&em, &p);
    check_sweep(&em);
    release(&em);
  }
  hev__em_params p = flat_machine();
  hev__em em;
  build_ok(&em, &p);
  check_sweep(&em);
  release(&em);
}

/* ------------------------------------------------ default peak efficiency */

/* FASTSim sizing rule (NREL/fastsim, restated in the shared component data
 * README): eff(x) = f (large(x) + 0.95 - max(large)) + (1 - f) small(x),
 * f = clip((P_kW - 7.5) / (75 - 7.5), 0, 1). By hand from the tables
 * (large + 0.01, small at power fractions 0.4 / 0.6 / 0.8: 0.95 / 0.95 /
 * 0.94 and 0.92 / 0.93 / 0.93) the maximum is at 0.6: 0.95 f + 0.93 (1 - f)
 * = 0.93 + 0.02 f. */
static void test_default_peak_rule(void **state) {
  (void)state;
  assert_non_null(hev__table_find("motors/fastsim_mc_eff_vs_power_fraction"));
  assert_double_near(hev__em_default_peak_efficiency(0.0), 0.93, 1e-12);
  assert_double_near(hev__em_default_peak_efficiency(5e3), 0.93, 1e-12);
  assert_double_near(hev__em_default_peak_efficiency(7.5e3), 0.93, 1e-12);
  assert_double_near(hev__em_default_peak_efficiency(20e3), 0.93 + 0.02 * 12.5 / 67.5, 1e-12); /* 0.933703... */
  assert_double_near(hev__em_default_peak_efficiency(20e3), 0.9337037037, 1e-10);
  assert_double_near(hev__em_default_peak_efficiency(41.25e3), 0.94, 1e-12);
  assert_double_near(hev__em_default_peak_efficiency(60e3), 0.9455555556, 1e-10);
  assert_double_near(hev__em_default_peak_efficiency(75e3), 0.95, 1e-12);
  assert_double_near(hev__em_default_peak_efficiency(150e3), 0.95, 1e-12);
  assert_double_near(hev__em_default_peak_efficiency(NAN), 0.93, 1e-12);
  assert_double_near(hev__em_default_peak_efficiency(-1.0), 0.93, 1e-12);
  /* The same rule recomputed here from FASTSim's arrays (parameters.py). */
  static const double large[] = {0.83, 0.85, 0.87, 0.89, 0.90, 0.91, 0.93, 0.94, 0.94, 0.93, 0.92};
  static const double small[] = {0.12, 0.16, 0.21, 0.29, 0.35, 0.42, 0.75, 0.92, 0.93, 0.93, 0.92};
  for (int k = 0; k <= 100; k++) {
    double kw = 1.0 * k, f = fmin(fmax((kw - 7.5) / 67.5, 0.0), 1.0), best = 0.0;
    for (int m = 0; m < 11; m++) best = fmax(best, f * (large[m] + 0.95 - 0.94) + (1.0 - f) * small[m]);
    assert_double_near(hev__em_default_peak_efficiency(kw * 1000.0), best, 1e-12);
  }
}

/* -------------------------------------------------------------- user maps */

/* A globally bilinear map is reproduced exactly by the bilinear grid:
 * eta(rpm, T) = bilinear of {0.70, 0.80; 0.90, 0.96} on 0..12000 rpm x
 * 0..200 N*m, mirrored for generating (torques >= 0 only). */
static double hand_bilinear(double rpm, double T) {
  double a = fmin(fmax(rpm / 12000.0, 0.0), 1.0), b = fmin(fmax(fabs(T) / 200.0, 0.0), 1.0);
  return (1 - a) * ((1 - b) * 0.70 + b * 0.80) + a * ((1 - b) * 0.90 + b * 0.96);
}

static void test_user_map_bilinear_mirrored(void **state) {
  (void)state;
  static const double s[] = {0.0, 12000.0}, t[] = {0.0, 200.0}, e[] = {0.70, 0.80, 0.90, 0.96};
  hev__em_params p = machine(50.0, 200.0, 12000.0, 0.5); /* peak_efficiency is ignored */
  p.n_speed = 2, p.n_torque = 2, p.map_speed_rpm = s, p.map_torque_Nm = t, p.map_efficiency = e;
  hev__em em;
  build_ok(&em, &p);
  assert_int_equal(em.user_map, 1);
  assert_int_equal(em.mirrored, 1);
  uint64_t r = 11;
  for (int k = 0; k < 5000; k++) {
    double rpm = 12000.0 * uniform(&r), T = 400.0 * uniform(&r) - 200.0;
    assert_double_near(hev__em_efficiency(&em, rpm * RPM, T), hand_bilinear(rpm, T), 1e-12);
    assert_double_near(hev__em_efficiency(&em, -rpm * RPM, -T), hand_bilinear(rpm, T), 1e-12);
  }
  /* Clamped beyond the maximum speed and torque. */
  assert_double_near(hev__em_efficiency(&em, 15000.0 * RPM, 300.0), hand_bilinear(12000.0, 200.0), 1e-12);
  /* Peak: the best node inside the envelope (at 12000 rpm the envelope is
   * 50 kW / 1256.6 rad/s = 39.8 N*m, so not the corner 0.96). */
  double best = 0.0;
  for (int32_t i = 0; i < em.n_speed; i++)
    for (int32_t j = 0; j < em.n_torque; j++)
      if (hev__em_feasible(&em, i * em.dspeed_radps, (j - 100) * em.dtorque_Nm))
        best = fmax(best, node(&em, i, j));
  assert_double_near(em.peak_efficiency, best, 1e-15);
  assert_true(em.peak_efficiency < 0.96 && em.peak_efficiency > 0.9);
  release(&em);
}

/* Both quadrants given: torques -200, 0, 200 N*m with a generating half
 * different from the motoring half. The map is read at (|w|, T sign(w)):
 * motoring backwards reads the motoring half. */
static void test_user_map_both_quadrants(void **state) {
  (void)state;
  static const double s[] = {0.0, 12000.0}, t[] = {-200.0, 0.0, 200.0};
  static const double e[] = {0.60, 0.70, 0.80, 0.85, 0.90, 0.96};
  hev__em_params p = machine(50.0, 200.0, 12000.0, 0.95);
  p.n_speed = 2, p.n_torque = 3, p.map_speed_rpm = s, p.map_torque_Nm = t, p.map_efficiency = e;
  p.n_efficiency = 6;
  hev__em em;
  build_ok(&em, &p);
  assert_int_equal(em.mirrored, 0);
  /* at 6000 rpm: T = -100 -> mean of (0.60, 0.70) and (0.85, 0.90) rows ... */
  double gen = 0.5 * (0.5 * (0.60 + 0.70) + 0.5 * (0.85 + 0.90));
  double mot = 0.5 * (0.5 * (0.70 + 0.80) + 0.5 * (0.90 + 0.96));
  assert_double_near(hev__em_efficiency(&em, 6000.0 * RPM, -100.0), gen, 1e-12);
  assert_double_near(hev__em_efficiency(&em, 6000.0 * RPM, 100.0), mot, 1e-12);
  assert_double_near(hev__em_efficiency(&em, -6000.0 * RPM, -100.0), mot, 1e-12); /* motoring backwards */
  assert_double_near(hev__em_efficiency(&em, -6000.0 * RPM, 100.0), gen, 1e-12);
  double w = -6000.0 * RPM, P = w * -100.0;
  assert_rel(hev__em_electric_power(&em, w, -100.0), P / mot, 1e-12);
  release(&em);
}

/* The build fails with status, the message names the key and the value,
 * hev__em_check says the same, and nothing is allocated. */
static void expect_fail(const hev__em_params *p, int status, const char *key, const char *value) {
  counter c = {0, 0, 0, 0};
  hev__alloc a = {count_alloc, count_free, &c};
  hev__err err, err2;
  err.text[0] = '\0';
  err2.text[0] = '\0';
  hev__em em;
  int st = hev__em_build(&em, p, &a, &err);
  if (st != status) fail_msg("status %d, expected %d (%s)", st, status, err.text);
  CONTAINS(err.text, key);
  CONTAINS(err.text, value);
  assert_null(em.efficiency);
  assert_int_equal(c.allocations, 0);
  assert_int_equal(hev__em_check(p, &err2), status);
  assert_string_equal(err.text, err2.text);
}

static void test_validation_scalars(void **state) {
  (void)state;
  hev__em_params p;
  p = machine(50, 200, 12000, 0.95), p.rated_power_W = -3000.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.rated_power_kW", "got -3");
  p = machine(50, 200, 12000, 0.95), p.rated_power_W = NAN;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.rated_power_kW", "nan");
  p = machine(50, 200, 12000, 0.95), p.max_torque_Nm = 0.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.max_torque_Nm", "got 0");
  p = machine(50, 200, 12000, 0.95), p.max_speed_rpm = INFINITY;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.max_speed_rpm", "inf");
  p = machine(50, 200, 12000, 0.95), p.max_speed_rpm = -1.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.max_speed_rpm", "got -1");
  p = machine(50, 200, 12000, 0.95), p.reduction = 0.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.reduction", "got 0");
  p = machine(50, 200, 12000, 0.95), p.coupling_efficiency = 1.5;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.coupling_efficiency", "got 1.5");
  p = machine(50, 200, 12000, 0.95), p.coupling_efficiency = 0.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.coupling_efficiency", "got 0");
  p = machine(50, 200, 12000, 0.95), p.max_motor_power_W = -1000.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.max_motor_power_kW", "got -1");
  p = machine(50, 200, 12000, 0.95), p.max_motor_power_W = 60000.0;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "em.p2.max_motor_power_kW", "got 60");
  p = machine(50, 200, 12000, 0.95), p.max_generator_power_W = 0.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.max_generator_power_kW", "got 0");
  p = machine(50, 200, 12000, 0.95), p.max_generator_power_W = 70000.0;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "em.p2.max_generator_power_kW", "got 70");
  p = machine(50, 200, 12000, 0.95), p.peak_efficiency = 1.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.peak_efficiency", "got 1");
  p = machine(50, 200, 12000, 0.95), p.peak_efficiency = 0.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.peak_efficiency", "got 0");
  p = machine(50, 200, 12000, 0.95), p.peak_efficiency = NAN;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.peak_efficiency", "nan");
  /* Base speed 2387.3 rpm: the maximum speed must be above it, and at most
   * 100 times it (50 kW with 20 000 N*m: base 23.87 rpm). */
  p = machine(50, 200, 2000, 0.95);
  expect_fail(&p, HEV_ERR_INCONSISTENT, "em.p2.max_speed_rpm", "got 2000");
  p = machine(50, 200, 2387.0, 0.95);
  expect_fail(&p, HEV_ERR_INCONSISTENT, "em.p2.max_speed_rpm", "2387.324146");
  p = machine(50, 20000, 3000, 0.95);
  expect_fail(&p, HEV_ERR_INCONSISTENT, "em.p2.max_speed_rpm", "got 3000");
  /* Without a prefix the keys read "em.". */
  p = machine(50, 200, 12000, 0.95), p.key_prefix = NULL, p.max_torque_Nm = -5.0;
  expect_fail(&p, HEV_ERR_RANGE, "em.max_torque_Nm", "got -5");
  assert_int_equal(hev__em_check(NULL, NULL), HEV_ERR_ARG);
  /* Valid parameters: check passes and writes nothing. */
  hev__err err;
  strcpy(err.text, "untouched");
  p = machine(50, 200, 12000, 0.95);
  assert_int_equal(hev__em_check(&p, &err), HEV_OK);
  assert_string_equal(err.text, "untouched");
  p = flat_machine();
  assert_int_equal(hev__em_check(&p, &err), HEV_OK);
}

static void test_validation_user_map(void **state) {
  (void)state;
  static const double s_ok[] = {0.0, 5000.0, 12000.0}, t_ok[] = {0.0, 100.0, 200.0};
  static const double e_ok[] = {0.8, 0.85, 0.86, 0.88, 0.93, 0.94, 0.86, 0.92, 0.95};
  static const double s_dup[] = {0.0, 5000.0, 5000.0}, s_dec[] = {0.0, 6000.0, 3000.0}, s_neg[] = {-10.0, 0.0, 12000.0};
  static const double t_dec[] = {0.0, 150.0, 100.0}, t_nan[] = {0.0, NAN, 200.0}, t_neg[] = {-200.0, -100.0, 0.0};
  hev__em_params base = machine(50, 200, 12000, 0.95);
  base.n_speed = 3, base.n_torque = 3, base.map_speed_rpm = s_ok, base.map_torque_Nm = t_ok, base.map_efficiency = e_ok;
  base.n_efficiency = 9;
  hev__em em;
  build_ok(&em, &base);
  release(&em);
  hev__em_params p;
  double e_bad[9];

  p = base, p.map_speed_rpm = s_dup;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.speed_rpm", "strictly increasing, got 5000 after 5000");
  p = base, p.map_speed_rpm = s_dec;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.speed_rpm", "got 3000 after 6000");
  p = base, p.map_speed_rpm = s_neg;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.speed_rpm", "got -10");
  p = base, p.map_torque_Nm = t_dec;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.torque_Nm", "got 100 after 150");
  p = base, p.map_torque_Nm = t_nan;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.torque_Nm", "nan");
  p = base, p.map_torque_Nm = t_neg;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.torque_Nm", "got 0 at most");
  static const double bad_values[] = {0.0, -0.2, 1.2, NAN, INFINITY};
  static const char *const bad_text[] = {"got 0", "got -0.2", "got 1.2", "got nan", "got inf"};
  for (int k = 0; k < 5; k++) {
    memcpy(e_bad, e_ok, sizeof e_bad);
    e_bad[4] = bad_values[k];
    p = base, p.map_efficiency = e_bad;
    expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.efficiency", bad_text[k]);
    expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.efficiency", "value 4 (5000 rpm, 100 N*m)");
  }
  /* Wrong sizes. */
  p = base, p.n_speed = 1;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.speed_rpm", "got 1");
  p = base, p.n_torque = 5000;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.torque_Nm", "got 5000");
  p = base, p.n_efficiency = 8;
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.efficiency", "3 x 3 = 9 values");
  expect_fail(&p, HEV_ERR_RANGE, "em.p2.map.efficiency", "got 8");
  /* All three keys or none. */
  p = base, p.map_torque_Nm = NULL;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "missing em.p2.map.torque_Nm", "together");
  p = base, p.map_efficiency = NULL;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "missing em.p2.map.efficiency", "together");
}

/* ------------------------------------------------------------ properties */

/* Random valid operating points in both directions: the power balance
 * P_mech + loss = P_el closes with loss = P_el - P_mech >= 0 (electrical in
 * >= mechanical out when motoring, mechanical in >= electrical out when
 * generating), nothing is NaN, and the default map never beats its peak. */
static void test_property_power_balance(void **state) {
  (void)state;
  uint64_t s = 2023;
  for (int k = 0; k < 6; k++) {
    hev__em_params p = k < 5 ? reference_machine(k, 0.93 + 0.01 * k) : flat_machine();
    if (k == 1) p.max_motor_power_W = 0.25 * p.rated_power_W;
    hev__em em;
    build_ok(&em, &p);
    for (int n = 0; n < 20000; n++) {
      double w = em.max_speed_radps * (2.0 * uniform(&s) - 1.0), lo, hi;
      hev__em_torque_range(&em, w, &lo, &hi);
      double T = lo + (hi - lo) * uniform(&s);
      assert_true(hev__em_feasible(&em, w, T));
      double Pm = w * T, Pe = hev__em_electric_power(&em, w, T), loss = Pe - Pm;
      assert_true(isfinite(Pe) && isfinite(loss));
      assert_true(loss >= 0.0);
      assert_double_near(Pm + loss, Pe, 1e-12 * fabs(Pe) + 1e-300);
      if (Pm > 0.0) assert_true(Pe >= Pm);
      if (Pm < 0.0) assert_true(Pe <= 0.0 && Pe >= Pm);
      if (Pm == 0.0) assert_double_near(Pe, 0.0, 0.0);
      if (!em.user_map) assert_true(hev__em_efficiency(&em, w, T) <= em.peak_efficiency + 1e-15);
    }
    release(&em);
  }
}

/* Shaft coupling (issue 3 item 1): w_machine = reduction * w_shaft, and the
 * coupling loses coupling_efficiency in the direction of power flow:
 * P_shaft / P_machine = eta when motoring, P_machine / P_shaft = eta when
 * generating. */
static void test_from_shaft(void **state) {
  (void)state;
  hev__em_params p = machine(15, 50, 16000, 0.93);
  p.reduction = 2.5;
  p.coupling_efficiency = 0.97;
  hev__em em;
  build_ok(&em, &p);
  double wm, Tm;
  hev__em_from_shaft(&em, 100.0, 50.0, &wm, &Tm); /* motoring forwards */
  assert_rel(wm, 250.0, 1e-15);
  assert_rel(Tm, 50.0 / (2.5 * 0.97), 1e-15);
  assert_rel(100.0 * 50.0 / (wm * Tm), 0.97, 1e-12);
  hev__em_from_shaft(&em, 100.0, -50.0, &wm, &Tm); /* generating forwards */
  assert_rel(Tm, -50.0 * 0.97 / 2.5, 1e-15);
  assert_rel(wm * Tm / (100.0 * -50.0), 0.97, 1e-12);
  hev__em_from_shaft(&em, -100.0, -50.0, &wm, &Tm); /* motoring backwards */
  assert_rel(wm, -250.0, 1e-15);
  assert_rel(5000.0 / (wm * Tm), 0.97, 1e-12);
  hev__em_from_shaft(&em, -100.0, 50.0, &wm, &Tm); /* generating backwards */
  assert_rel(wm * Tm / -5000.0, 0.97, 1e-12);
  hev__em_from_shaft(&em, 0.0, 50.0, &wm, &Tm); /* standstill, about to drive */
  assert_rel(Tm, 50.0 / (2.5 * 0.97), 1e-15);
  assert_double_near(wm, 0.0, 0.0);
  hev__em_from_shaft(&em, 0.0, -50.0, &wm, &Tm);
  assert_rel(Tm, -50.0 * 0.97 / 2.5, 1e-15);
  hev__em_from_shaft(&em, 100.0, 0.0, NULL, &Tm);
  assert_double_near(Tm, 0.0, 0.0);
  hev__em_from_shaft(&em, 100.0, 10.0, &wm, NULL);
  assert_rel(wm, 250.0, 1e-15);
  uint64_t s = 5;
  for (int k = 0; k < 10000; k++) {
    double ws = 1000.0 * (2.0 * uniform(&s) - 1.0), Ts = 500.0 * (2.0 * uniform(&s) - 1.0), Ps = ws * Ts;
    hev__em_from_shaft(&em, ws, Ts, &wm, &Tm);
    double Pm = wm * Tm;
    assert_rel(wm, 2.5 * ws, 1e-15);
    if (Ps > 0.0) assert_rel(Ps, 0.97 * Pm, 1e-12); /* machine gives more than the shaft gets */
    if (Ps < 0.0) assert_rel(Pm, 0.97 * Ps, 1e-12); /* machine gets less than the shaft gives */
  }
  release(&em);
  /* Identity coupling. */
  p.reduction = 1.0, p.coupling_efficiency = 1.0;
  build_ok(&em, &p);
  hev__em_from_shaft(&em, -300.0, 20.0, &wm, &Tm);
  assert_double_near(wm, -300.0, 0.0);
  assert_double_near(Tm, 20.0, 0.0);
  release(&em);
}

/* --------------------------------------------------------------- memory */

static void test_free_releases_everything(void **state) {
  (void)state;
  counter c = {0, 0, 0, 0};
  hev__alloc a = {count_alloc, count_free, &c};
  hev__em_params ps[3] = {machine(50, 200, 12000, 0.95), machine(12, 60, 16000, 0.93), flat_machine()};
  for (int k = 0; k < 3; k++) {
    hev__em em;
    long before = c.allocations;
    assert_int_equal(hev__em_build(&em, &ps[k], &a, NULL), HEV_OK);
    assert_true(c.live_blocks > 0 && c.live_bytes > 0);
    long n = c.allocations - before;
    hev__em_free(&em, &a);
    assert_int_equal(c.live_blocks, 0);
    assert_int_equal(c.live_bytes, 0);
    assert_null(em.efficiency);
    hev__em_free(&em, &a); /* twice is harmless */
    /* Every allocation of this build failing in turn. */
    for (long f = 1; f <= n; f++) {
      counter fc = {0, 0, 0, f};
      hev__alloc fa = {count_alloc, count_free, &fc};
      hev__err err;
      err.text[0] = '\0';
      assert_int_equal(hev__em_build(&em, &ps[k], &fa, &err), HEV_ERR_NOMEM);
      CONTAINS(err.text, "em.p2");
      assert_int_equal(fc.live_blocks, 0);
      assert_null(em.efficiency);
    }
  }
  hev__em_free(NULL, &a);
  /* Look-ups never allocate: a full sweep with the counting allocator's
   * machine leaves the count where it was. */
  hev__em em;
  assert_int_equal(hev__em_build(&em, &ps[0], &a, NULL), HEV_OK);
  long n0 = c.allocations;
  check_sweep(&em);
  assert_int_equal(c.allocations, n0);
  hev__em_free(&em, &a);
  assert_int_equal(c.live_blocks, 0);
  /* NULL arguments. */
  assert_int_equal(hev__em_build(NULL, &ps[0], &a, NULL), HEV_ERR_ARG);
  assert_int_equal(hev__em_build(&em, NULL, &a, NULL), HEV_ERR_ARG);
  assert_int_equal(hev__em_build(&em, &ps[0], NULL, NULL), HEV_ERR_ARG);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_eq1_vectors),
      cmocka_unit_test(test_eq1_four_quadrants),
      cmocka_unit_test(test_full_load_vectors),
      cmocka_unit_test(test_full_load_advisor_ac75),
      cmocka_unit_test(test_asymmetric_limits),
      cmocka_unit_test(test_default_peak_is_parameter),
    cmocka_unit_test(test_default_map_independent_nodes),
      cmocka_unit_test(test_default_loss_scaling),
      cmocka_unit_test(test_default_normalised_shape),
      cmocka_unit_test(test_efficiency_bounded),
      cmocka_unit_test(test_default_peak_rule),
      cmocka_unit_test(test_user_map_bilinear_mirrored),
      cmocka_unit_test(test_user_map_both_quadrants),
      cmocka_unit_test(test_validation_scalars),
      cmocka_unit_test(test_validation_user_map),
      cmocka_unit_test(test_property_power_balance),
      cmocka_unit_test(test_from_shaft),
      cmocka_unit_test(test_free_releases_everything),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
