/* ICE model: the default maps' peak efficiency is the parameter and nothing
 * else, the full-load curve against the CO2MPAS table by hand, a tiny user
 * map bilinear by hand, the Willans segment down to the drag torque, no
 * NaN or negative fuel anywhere, every validation message, and memory.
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

#include "model/ice.h"
#include "support/build_ok.h"
#include "support/contains.h"
#include "support/counting_alloc.h"
#include "support/near.h"

#define PI 3.14159265358979323846
#define RPM (PI / 30.0)

/* A mid-size engine of each family; the numbers are illustrative. */
static hev__ice_params engine(int32_t family) {
  hev__ice_params p;
  memset(&p, 0, sizeof p);
  p.family = family;
  p.rated_power_W = family == HEV__ICE_ATKINSON ? 72e3 : 100e3;
  p.rated_speed_rpm = family == HEV__ICE_DIESEL ? 4000.0 : family == HEV__ICE_ATKINSON ? 5200.0 : 6000.0;
  p.idle_speed_rpm = family == HEV__ICE_ATKINSON ? 1000.0 : 800.0;
  p.max_speed_rpm = family == HEV__ICE_DIESEL ? 4500.0 : family == HEV__ICE_ATKINSON ? 5200.0 : 6500.0;
  p.peak_efficiency = 0.40;
  p.lhv_J_per_g = family == HEV__ICE_DIESEL ? 42700.0 : 41500.0;
  return p;
}

static void build_ok(hev__ice *ice, const hev__ice_params *p) { BUILD_OK(hev__ice_build, ice, p); }

static void release(hev__ice *ice) { FREE_DEFAULT(hev__ice_free, ice); }

static double node_w(const hev__ice *ice, int32_t i) { return ice->speed0_radps + i * ice->dspeed_radps; }
static double node_T(const hev__ice *ice, int32_t j) { return ice->torque0_Nm + j * ice->dtorque_Nm; }
static double node_F(const hev__ice *ice, int32_t i, int32_t j) {
  return ice->fuel_g_per_s[(size_t)i * (size_t)ice->n_torque + (size_t)j];
}

/* Peak brake efficiency recomputed from the struct's arrays: every grid
 * node with 0 < T <= T_max(1 + 1e-9) at a speed up to the maximum. */
static double peak_from_arrays(const hev__ice *ice) {
  double best = 0.0;
  for (int32_t i = 0; i < ice->n_speed; i++) {
    double w = node_w(ice, i);
    if (w > ice->max_speed_radps * (1.0 + 1e-9)) break;
    for (int32_t j = 0; j < ice->n_torque; j++) {
      double T = node_T(ice, j);
      if (T > 0.0 && T <= ice->full_load_Nm[i] * (1.0 + 1e-9))
        best = fmax(best, T * w / (node_F(ice, i, j) * ice->lhv_J_per_g));
    }
  }
  return best;
}

static const int32_t k_families[] = {HEV__ICE_SI, HEV__ICE_ATKINSON, HEV__ICE_DIESEL};

/* --------------------------------------------- peak efficiency of defaults */

static void test_peak_equals_parameter(void **state) {
  (void)state;
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice ice;
    build_ok(&ice, &p);
    assert_double_near(peak_from_arrays(&ice), 0.400, 1e-9);
    assert_double_near(ice.peak_efficiency, 0.400, 1e-9);
    release(&ice);
  }
}

/* hev__ice_row_floor against every node, for each family's rows and
 * slopes from 0 to beyond the map's steepest: the hull's least is the
 * nodes' least (to a few units of the last place). */
static void test_row_floor_is_the_least(void **state) {
  (void)state;
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice ice;
    build_ok(&ice, &p);
    double steep = 0.0;
    for (int32_t i = 0; i < ice.n_speed; i++)
      steep = fmax(steep, (node_F(&ice, i, ice.n_torque - 1) - node_F(&ice, i, 0)) /
                             (node_T(&ice, ice.n_torque - 1) - node_T(&ice, 0)));
    for (int32_t i = 0; i < ice.n_speed; i++)
      for (int k = 0; k <= 40; k++) {
        double m = 3.0 * steep * k / 40.0, least = INFINITY, scale = 0.0;
        for (int32_t j = 0; j < ice.n_torque; j++) {
          least = fmin(least, node_F(&ice, i, j) - m * node_T(&ice, j));
          scale = fmax(scale, node_F(&ice, i, j) + fabs(m * node_T(&ice, j)));
        }
        double got = hev__ice_row_floor(&ice, i, m);
        if (!(fabs(got - least) <= 1e-14 * scale))
          fail_msg("family %d row %d m %g: floor %.17g, least of the nodes %.17g", (int)k_families[f], (int)i, m, got,
                   least);
      }
    release(&ice);
  }
}

/* The shipped maps peak at 0.29..0.42 by themselves (lib/data/engines/
 * README.md); the built map must follow only the parameter: 0.25 and 0.55
 * are reached exactly, and the map scales as 1 / eta_pk node by node. */
static void test_peak_only_from_parameter(void **state) {
  (void)state;
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice lo, hi;
    p.peak_efficiency = 0.25;
    build_ok(&lo, &p);
    p.peak_efficiency = 0.55;
    build_ok(&hi, &p);
    assert_double_near(peak_from_arrays(&lo), 0.25, 1e-9);
    assert_double_near(peak_from_arrays(&hi), 0.55, 1e-9);
    assert_int_equal(lo.n_speed, hi.n_speed);
    assert_int_equal(lo.n_torque, hi.n_torque);
    for (int32_t i = 0; i < lo.n_speed; i++)
      for (int32_t j = 0; j < lo.n_torque; j++)
        assert_double_near(node_F(&lo, i, j), node_F(&hi, i, j) * 0.55 / 0.25, 1e-12 * (1.0 + node_F(&lo, i, j)));
    release(&lo);
    release(&hi);
  }
}

/* Between nodes, bilinear interpolation may exceed the node peak only by a
 * second-order amount: below 0.1 % anywhere under full load. */
static void test_dense_efficiency_bounded(void **state) {
  (void)state;
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice ice;
    build_ok(&ice, &p);
    double best = 0.0;
    for (int i = 0; i <= 700; i++) {
      double w = ice.idle_speed_radps + (ice.max_speed_radps - ice.idle_speed_radps) * i / 700.0;
      double tm = hev__ice_max_torque(&ice, w);
      for (int j = 1; j <= 700; j++) {
        double T = tm * j / 700.0;
        best = fmax(best, T * w / (hev__ice_fuel_rate(&ice, w, T) * p.lhv_J_per_g));
      }
    }
    assert_true(best <= 0.40 * 1.001);
    assert_true(best >= 0.40 * 0.99);
    release(&ice);
  }
}

/* Fuel rises with torque at every speed (Willans: more work, more fuel). */
static void test_fuel_monotonic_in_torque(void **state) {
  (void)state;
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice ice;
    build_ok(&ice, &p);
    for (int i = 0; i <= 300; i++) {
      double w = ice.idle_speed_radps + (ice.max_speed_radps - ice.idle_speed_radps) * i / 300.0;
      double d = hev__ice_drag_torque(&ice, w), tm = hev__ice_max_torque(&ice, w), prev = 0.0;
      for (int j = 0; j <= 600; j++) {
        double F = hev__ice_fuel_rate(&ice, w, 1.5 * d + (1.3 * tm - 1.5 * d) * j / 600.0);
        assert_true(F >= prev - 1e-12);
        prev = F;
      }
    }
    release(&ice);
  }
}

/* ------------------------------------------------------ full-load curve */

static void test_rated_power_at_rated_speed(void **state) {
  (void)state;
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice ice;
    build_ok(&ice, &p);
    double wr = p.rated_speed_rpm * RPM;
    assert_double_near(hev__ice_max_torque(&ice, wr) * wr, p.rated_power_W, 0.005 * p.rated_power_W);
    double best = 0.0, w_best = 0.0;
    for (int i = 0; i <= 5000; i++) {
      double w = ice.idle_speed_radps + (ice.max_speed_radps - ice.idle_speed_radps) * i / 5000.0;
      double pw = hev__ice_max_torque(&ice, w) * w;
      if (pw > best) {
        best = pw;
        w_best = w;
      }
    }
    assert_double_near(best, p.rated_power_W, 0.005 * p.rated_power_W);
    assert_true(fabs(w_best - wr) <= 2.0 * ice.dspeed_radps);
    release(&ice);
  }
}

/* CO2MPAS table values by hand (lib/data/engines/co2mpas_normalized_full_
 * load_curve.csv): positive ignition 0.1 at n_norm 0, 0.621300767 at 0.5,
 * maximum 0.995867804 at 1; compression ignition 0.1, 0.772776746, 1. */
static void test_full_load_co2mpas_points(void **state) {
  (void)state;
  static const double at0[] = {0.1 / 0.995867804, 0.1 / 0.995867804, 0.1};
  static const double at05[] = {0.621300767 / 0.995867804, 0.621300767 / 0.995867804, 0.772776746};
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice ice;
    build_ok(&ice, &p);
    double wi = p.idle_speed_rpm * RPM, wr = p.rated_speed_rpm * RPM, wm = 0.5 * (wi + wr);
    assert_double_near(hev__ice_max_torque(&ice, wi) * wi, at0[f] * p.rated_power_W, 1e-9 * p.rated_power_W);
    assert_double_near(hev__ice_max_torque(&ice, wm) * wm, at05[f] * p.rated_power_W, 0.005 * p.rated_power_W);
    /* Clamped outside [idle, max]. */
    assert_double_near(hev__ice_max_torque(&ice, 0.5 * wi), hev__ice_max_torque(&ice, wi), 1e-12);
    assert_double_near(hev__ice_max_torque(&ice, 3.0 * wr), hev__ice_max_torque(&ice, ice.max_speed_radps), 1e-12);
    release(&ice);
  }
}

/* ------------------------------------------------------------ user maps */

static const double k_us[] = {1000.0, 2000.0, 3000.0};
static const double k_ut[] = {0.0, 50.0, 100.0};
static const double k_uf[] = {0.2, 0.6, 1.0, /* 1000 rpm */
                              0.4, 1.3, 2.0, /* 2000 rpm */
                              0.7, 1.6, 2.5}; /* 3000 rpm */
static const double k_fls[] = {1000.0, 3000.0};
static const double k_flt[] = {100.0, 100.0};

static hev__ice_params user_engine(void) {
  hev__ice_params p;
  memset(&p, 0, sizeof p);
  p.family = HEV__ICE_SI;
  p.rated_power_W = 100.0 * 3000.0 * RPM; /* the full-load curve's maximum */
  p.rated_speed_rpm = 3000.0;
  p.idle_speed_rpm = 1000.0;
  p.max_speed_rpm = 3000.0;
  p.peak_efficiency = 0.37; /* ignored with a user map */
  p.lhv_J_per_g = 43000.0;
  p.n_speed = 3;
  p.n_torque = 3;
  p.map_speed_rpm = k_us;
  p.map_torque_Nm = k_ut;
  p.map_fuel_g_per_s = k_uf;
  p.n_full_load = 2;
  p.full_load_speed_rpm = k_fls;
  p.full_load_torque_Nm = k_flt;
  return p;
}

static void test_user_map_bilinear_by_hand(void **state) {
  (void)state;
  hev__ice_params p = user_engine();
  hev__ice ice;
  build_ok(&ice, &p);
  assert_int_equal(ice.user_map, 1);
  assert_int_equal(ice.user_full_load, 1);
  /* 1730 rpm, 37.3 N*m in the cell 1000..2000 rpm x 0..50 N*m:
   * a = 0.73, b = 0.746;
   * F = 0.27*0.254*0.2 + 0.27*0.746*0.6 + 0.73*0.254*0.4 + 0.73*0.746*1.3
   *   = 0.013716 + 0.120852 + 0.074168 + 0.707954 = 0.91669 g/s. */
  assert_double_near(hev__ice_fuel_rate(&ice, 1730.0 * RPM, 37.3), 0.91669, 1e-9);
  /* Centre of the cell 2000..3000 x 50..100: (1.3 + 2.0 + 1.6 + 2.5) / 4. */
  assert_double_near(hev__ice_fuel_rate(&ice, 2500.0 * RPM, 75.0), 1.85, 1e-9);
  /* A map node. */
  assert_double_near(hev__ice_fuel_rate(&ice, 2000.0 * RPM, 50.0), 1.3, 1e-12);
  /* Full load: flat 100 N*m. */
  assert_double_near(hev__ice_max_torque(&ice, 2222.0 * RPM), 100.0, 1e-12);
  /* Peak: 100 N*m at 3000 rpm, 31415.93 W / (2.5 g/s * 43000 J/g). */
  assert_double_near(ice.peak_efficiency, 100.0 * 3000.0 * RPM / (2.5 * 43000.0), 1e-12);
  /* Speeds outside [idle, max] are clamped. */
  assert_double_near(hev__ice_fuel_rate(&ice, 500.0 * RPM, 50.0), 0.6, 1e-12);
  assert_double_near(hev__ice_fuel_rate(&ice, 4000.0 * RPM, 50.0), 1.6, 1e-12);
  /* Above the map: its last cell extended linearly, 150 N*m at 2000 rpm:
   * 2.0 + (2.0 - 1.3) = 2.7 g/s. */
  assert_double_near(hev__ice_fuel_rate(&ice, 2000.0 * RPM, 150.0), 2.7, 1e-9);
  release(&ice);
}

/* Drag and Willans segment of the user map by hand: at 1500 rpm the map's
 * lowest segment is F = 0.3 + 0.013 T (g/s, T in N*m; rows 1000 and 2000
 * averaged), zero at T = -0.3 / 0.013 = -23.0769 N*m. */
static void test_user_map_willans_by_hand(void **state) {
  (void)state;
  hev__ice_params p = user_engine();
  hev__ice ice;
  build_ok(&ice, &p);
  double w = 1500.0 * RPM;
  assert_double_near(hev__ice_drag_torque(&ice, w), -0.3 / 0.013, 1e-9);
  assert_double_near(hev__ice_drag_torque(&ice, 1000.0 * RPM), -0.2 / 0.008, 1e-9);
  assert_double_near(hev__ice_drag_torque(&ice, 2000.0 * RPM), -0.4 / 0.018, 1e-9);
  assert_double_near(hev__ice_fuel_rate(&ice, w, -10.0), 0.3 - 0.013 * 10.0, 1e-12);
  assert_double_near(hev__ice_fuel_rate(&ice, w, -0.3 / 0.013), 0.0, 0.0);
  assert_double_near(hev__ice_fuel_rate(&ice, w, -30.0), 0.0, 0.0);
  assert_double_near(hev__ice_fuel_rate(&ice, w, 0.0), 0.3, 1e-12);
  release(&ice);
}

/* A user map that starts above idle: fuel per revolution is held, so at
 * 1000 rpm the 2000 rpm row is scaled by 1000 / 2000. */
static void test_user_map_speed_clamp_per_revolution(void **state) {
  (void)state;
  static const double s[] = {2000.0, 3000.0};
  hev__ice_params p = user_engine();
  p.n_speed = 2;
  p.map_speed_rpm = s;
  p.map_fuel_g_per_s = k_uf + 3; /* the 2000 and 3000 rpm rows */
  hev__ice ice;
  build_ok(&ice, &p);
  assert_double_near(hev__ice_fuel_rate(&ice, 1000.0 * RPM, 50.0), 1.3 * 1000.0 / 2000.0, 1e-12);
  release(&ice);
}

/* ------------------------------------------------------ Willans, drag */

static void test_default_willans_to_drag(void **state) {
  (void)state;
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice ice;
    build_ok(&ice, &p);
    double T_r = p.rated_power_W / (p.rated_speed_rpm * RPM);
    assert_double_near(ice.torque0_Nm, 0.0, 0.0);
    for (int k = 0; k <= 10; k++) {
      double w = ice.idle_speed_radps + (ice.max_speed_radps - ice.idle_speed_radps) * k / 10.0 + 0.37;
      double d = hev__ice_drag_torque(&ice, w), f0 = hev__ice_fuel_rate(&ice, w, 0.0);
      assert_true(d < 0.0 && d >= -T_r);
      assert_true(f0 > 0.0);
      assert_double_near(hev__ice_fuel_rate(&ice, w, d), 0.0, 0.0);
      assert_double_near(hev__ice_fuel_rate(&ice, w, d - 5.0), 0.0, 0.0);
      assert_double_near(hev__ice_fuel_rate(&ice, w, 0.5 * d), 0.5 * f0, 1e-12);
      assert_double_near(hev__ice_fuel_rate(&ice, w, 0.25 * d), 0.75 * f0, 1e-12);
      /* Continuous into the map above 0. */
      assert_double_near(hev__ice_fuel_rate(&ice, w, 1e-9), f0, 1e-9);
    }
    release(&ice);
  }
}

/* The row interface gives exactly the point look-up. */
static void test_row_equals_point(void **state) {
  (void)state;
  hev__ice_params p = engine(HEV__ICE_SI);
  hev__ice ice;
  build_ok(&ice, &p);
  for (int k = 0; k <= 40; k++) {
    double w = 50.0 + 20.0 * k;
    hev__ice_row r;
    hev__ice_row_at(&ice, w, &r);
    for (int j = -50; j <= 300; j += 7)
      assert_true(hev__ice_row_fuel(&ice, &r, (double)j) == hev__ice_fuel_rate(&ice, w, (double)j));
  }
  release(&ice);
}

/* ------------------------------------------------------------- no NaN */

static void sweep_finite(const hev__ice *ice) {
  const double wm = ice->max_speed_radps;
  const double ws[] = {-1e300, -1e9, -1.0, 0.0, 0.3 * ice->idle_speed_radps, ice->idle_speed_radps,
                       0.5 * wm, wm, 1.0001 * wm, 2.0 * wm, 1e9, 1e300, NAN, INFINITY, -INFINITY};
  const double ts[] = {-1e300, -1e12, -1e3, -100.0, -10.0, 0.0, 1e-300, 10.0, 100.0, 300.0, 1e3, 1e12, 1e300,
                       NAN, INFINITY, -INFINITY};
  for (size_t a = 0; a < sizeof ws / sizeof ws[0]; a++) {
    double tm = hev__ice_max_torque(ice, ws[a]), d = hev__ice_drag_torque(ice, ws[a]);
    assert_true(isfinite(tm) && tm > 0.0);
    assert_true(isfinite(d) && d <= 0.0);
    for (size_t b = 0; b < sizeof ts / sizeof ts[0]; b++) {
      double F = hev__ice_fuel_rate(ice, ws[a], ts[b]);
      assert_true(isfinite(F) && F >= 0.0);
    }
  }
  for (int i = 0; i <= 400; i++) {
    double w = -100.0 + (2.5 * wm + 100.0) * i / 400.0;
    for (int j = 0; j <= 400; j++) {
      double F = hev__ice_fuel_rate(ice, w, -2000.0 + 6000.0 * j / 400.0);
      assert_true(isfinite(F) && F >= 0.0);
    }
  }
}

static void test_never_nan_or_negative(void **state) {
  (void)state;
  for (size_t f = 0; f < 3; f++) {
    hev__ice_params p = engine(k_families[f]);
    hev__ice ice;
    build_ok(&ice, &p);
    sweep_finite(&ice);
    release(&ice);
  }
  hev__ice_params p = user_engine();
  hev__ice ice;
  build_ok(&ice, &p);
  sweep_finite(&ice);
  release(&ice);
}

/* ----------------------------------------------------------- validation */

typedef struct bad_case {
  const char *what;
  int status;
  const char *key, *value;
} bad_case;

static void expect_fail(const hev__ice_params *p, int status, const char *key, const char *value) {
  hev__alloc a = hev__alloc_default();
  hev__err err;
  err.text[0] = '\0';
  hev__ice ice;
  int st = hev__ice_build(&ice, p, &a, &err);
  if (st != status) fail_msg("status %d, expected %d (%s)", st, status, err.text);
  CONTAINS(err.text, key);
  CONTAINS(err.text, value);
  assert_null(ice.full_load_Nm);
  assert_null(ice.fuel_g_per_s);
}

static void test_validation_scalars(void **state) {
  (void)state;
  hev__ice_params p;
  p = engine(HEV__ICE_SI), p.rated_power_W = -3000.0;
  expect_fail(&p, HEV_ERR_RANGE, "ice.rated_power_kW", "-3");
  p = engine(HEV__ICE_SI), p.rated_power_W = NAN;
  expect_fail(&p, HEV_ERR_RANGE, "ice.rated_power_kW", "nan");
  p = engine(HEV__ICE_SI), p.rated_speed_rpm = 0.0;
  expect_fail(&p, HEV_ERR_RANGE, "ice.rated_speed_rpm", "got 0");
  p = engine(HEV__ICE_SI), p.idle_speed_rpm = -5.0;
  expect_fail(&p, HEV_ERR_RANGE, "ice.idle_speed_rpm", "-5");
  p = engine(HEV__ICE_SI), p.idle_speed_rpm = 6200.0;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "ice.idle_speed_rpm", "6200");
  p = engine(HEV__ICE_SI), p.idle_speed_rpm = 6000.0; /* equal is not below */
  expect_fail(&p, HEV_ERR_INCONSISTENT, "ice.idle_speed_rpm", "6000");
  p = engine(HEV__ICE_SI), p.max_speed_rpm = 5000.0;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "ice.max_speed_rpm", "5000");
  p = engine(HEV__ICE_SI), p.max_speed_rpm = INFINITY;
  expect_fail(&p, HEV_ERR_RANGE, "ice.max_speed_rpm", "inf");
  p = engine(HEV__ICE_SI), p.peak_efficiency = 0.7;
  expect_fail(&p, HEV_ERR_RANGE, "ice.peak_efficiency", "0.7");
  p = engine(HEV__ICE_SI), p.peak_efficiency = 0.04;
  expect_fail(&p, HEV_ERR_RANGE, "ice.peak_efficiency", "0.04");
  p = engine(HEV__ICE_SI), p.lhv_J_per_g = 0.0;
  expect_fail(&p, HEV_ERR_RANGE, "fuel.type (its lower heating value)", "got 0");
  p = engine(HEV__ICE_SI), p.family = 7;
  expect_fail(&p, HEV_ERR_RANGE, "ice.family", "7");
  /* The bounds themselves are allowed. */
  hev__ice ice;
  p = engine(HEV__ICE_DIESEL), p.peak_efficiency = 0.05;
  build_ok(&ice, &p);
  release(&ice);
  p = engine(HEV__ICE_DIESEL), p.peak_efficiency = 0.6, p.max_speed_rpm = p.rated_speed_rpm;
  build_ok(&ice, &p);
  assert_double_near(ice.peak_efficiency, 0.6, 1e-9);
  release(&ice);
}

static void test_validation_user_map(void **state) {
  (void)state;
  hev__ice_params p;
  static const double s_dup[] = {1000.0, 1000.0, 3000.0}, s_neg[] = {-1.0, 2000.0, 3000.0};
  static const double t_dec[] = {0.0, 100.0, 50.0}, t_nan[] = {0.0, NAN, 100.0};
  double f_bad[9];

  p = user_engine(), p.map_speed_rpm = s_dup;
  expect_fail(&p, HEV_ERR_RANGE, "ice.fuel_map.speed_rpm", "1000");
  p = user_engine(), p.map_speed_rpm = s_neg;
  expect_fail(&p, HEV_ERR_RANGE, "ice.fuel_map.speed_rpm", "-1");
  p = user_engine(), p.map_torque_Nm = t_dec;
  expect_fail(&p, HEV_ERR_RANGE, "ice.fuel_map.torque_Nm", "50");
  p = user_engine(), p.map_torque_Nm = t_nan;
  expect_fail(&p, HEV_ERR_RANGE, "ice.fuel_map.torque_Nm", "nan");
  p = user_engine(), p.n_speed = 1;
  expect_fail(&p, HEV_ERR_RANGE, "ice.fuel_map.speed_rpm", "got 1");
  memcpy(f_bad, k_uf, sizeof f_bad), f_bad[4] = -0.5;
  p = user_engine(), p.map_fuel_g_per_s = f_bad;
  expect_fail(&p, HEV_ERR_RANGE, "ice.fuel_map.fuel_g_per_s", "-0.5");
  memcpy(f_bad, k_uf, sizeof f_bad), f_bad[8] = INFINITY;
  p = user_engine(), p.map_fuel_g_per_s = f_bad;
  expect_fail(&p, HEV_ERR_RANGE, "ice.fuel_map.fuel_g_per_s", "inf");
  p = user_engine(), p.map_torque_Nm = NULL;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "ice.fuel_map.torque_Nm", "together");
  /* 0.01 g/s for 20.9 kW at 2000 rpm, 100 N*m: efficiency 48.7 (g/h given as g/s, say). */
  memcpy(f_bad, k_uf, sizeof f_bad), f_bad[5] = 0.01;
  p = user_engine(), p.map_fuel_g_per_s = f_bad;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "ice.fuel_map.fuel_g_per_s", "0.01");
}

static void test_validation_full_load(void **state) {
  (void)state;
  hev__ice_params p;
  static const double s_dec[] = {3000.0, 1000.0}, t_neg[] = {100.0, -10.0}, t_twice[] = {200.0, 200.0};
  p = user_engine(), p.full_load_speed_rpm = s_dec;
  expect_fail(&p, HEV_ERR_RANGE, "ice.full_load.speed_rpm", "1000");
  p = user_engine(), p.full_load_torque_Nm = t_neg;
  expect_fail(&p, HEV_ERR_RANGE, "ice.full_load.torque_Nm", "-10");
  p = user_engine(), p.full_load_torque_Nm = NULL;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "ice.full_load.torque_Nm", "together");
  p = user_engine(), p.n_full_load = 1;
  expect_fail(&p, HEV_ERR_RANGE, "ice.full_load.speed_rpm", "got 1");
  /* Twice the torque: 200 N*m at 3000 rpm = 62.83 kW for a 31.42 kW engine. */
  p = user_engine(), p.full_load_torque_Nm = t_twice;
  expect_fail(&p, HEV_ERR_INCONSISTENT, "ice.full_load.torque_Nm", "62.83");
}

/* --------------------------------------------------------------- memory */

static void test_free_releases_everything(void **state) {
  (void)state;
  counter c = {0, 0, 0, 0};
  hev__alloc a = {count_alloc, count_free, &c};
  hev__ice_params ps[4] = {engine(HEV__ICE_SI), engine(HEV__ICE_ATKINSON), engine(HEV__ICE_DIESEL), user_engine()};
  for (int k = 0; k < 4; k++) {
    hev__ice ice;
    assert_int_equal(hev__ice_build(&ice, &ps[k], &a, NULL), HEV_OK);
    assert_true(c.live_blocks > 0 && c.live_bytes > 0);
    hev__ice_free(&ice, &a);
    assert_int_equal(c.live_blocks, 0);
    assert_int_equal(c.live_bytes, 0);
    assert_null(ice.fuel_g_per_s);
    hev__ice_free(&ice, &a); /* twice is harmless */
  }
  hev__ice_free(NULL, &a);
  /* Every allocation failing in turn: HEV_ERR_NOMEM, nothing left behind. */
  long n = c.allocations / 4;
  for (long k = 1; k <= n; k++) {
    counter f = {0, 0, 0, k};
    hev__alloc fa = {count_alloc, count_free, &f};
    hev__err err;
    err.text[0] = '\0';
    hev__ice ice;
    assert_int_equal(hev__ice_build(&ice, &ps[0], &fa, &err), HEV_ERR_NOMEM);
    assert_true(err.text[0] != '\0');
    assert_int_equal(f.live_blocks, 0);
  }
  /* A failed validation allocates nothing. */
  counter z = {0, 0, 0, 0};
  hev__alloc za = {count_alloc, count_free, &z};
  hev__ice ice;
  ps[0].peak_efficiency = 2.0;
  assert_int_equal(hev__ice_build(&ice, &ps[0], &za, NULL), HEV_ERR_RANGE);
  assert_int_equal(z.allocations, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_peak_equals_parameter),
      cmocka_unit_test(test_peak_only_from_parameter),
      cmocka_unit_test(test_dense_efficiency_bounded),
      cmocka_unit_test(test_fuel_monotonic_in_torque),
      cmocka_unit_test(test_rated_power_at_rated_speed),
      cmocka_unit_test(test_full_load_co2mpas_points),
      cmocka_unit_test(test_user_map_bilinear_by_hand),
      cmocka_unit_test(test_user_map_willans_by_hand),
      cmocka_unit_test(test_user_map_speed_clamp_per_revolution),
      cmocka_unit_test(test_default_willans_to_drag),
      cmocka_unit_test(test_row_equals_point),
      cmocka_unit_test(test_never_nan_or_negative),
      cmocka_unit_test(test_validation_scalars),
      cmocka_unit_test(test_validation_user_map),
      cmocka_unit_test(test_validation_full_load),
      cmocka_unit_test(test_free_releases_everything),
      cmocka_unit_test(test_row_floor_is_the_least),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
