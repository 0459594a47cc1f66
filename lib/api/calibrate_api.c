/* Public entry points of the calibration: argument checks, then
 * lib/calibrate; the fitted values go into the spec's keys.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <string.h>

#include "calibrate/battery_fit.h"
#include "calibrate/ice_map.h"
#include "model/fuel.h"
#include "spec/keys.h"
#include "spec/params.h"
#include "spec/spec.h"

/* Both fits scale the penalty to the data alike, so one bound serves both.
 * <= 0 (-inf included) is the documented default; NaN is neither that nor
 * a value. */
static int check_smoothness(double smoothness, hev__err *err) {
  if (smoothness <= 0.0 || smoothness < HEV__FIT_MAX_SMOOTHNESS) return HEV_OK;
  return hev__fail(err, HEV_ERR_RANGE, "smoothness: must be below %s, or <= 0 for %g, got %g",
                   HEV__FIT_MAX_SMOOTHNESS_TEXT, HEV__FIT_DEFAULT_SMOOTHNESS, smoothness);
}

int hev_calibrate_ice_map(hev_spec *spec, int64_t n, const double *speed_rpm, const double *torque_Nm,
                          const double *fuel_g_per_s, const hev_ice_fit_options *options, hev_fit_report *report) {
  if (!spec) return HEV_ERR_ARG;
  hev__err *err = &spec->err;
  hev__err_clear(err);
  if (!speed_rpm || !torque_Nm || !fuel_g_per_s)
    return hev__fail(err, HEV_ERR_ARG, "hev_calibrate_ice_map: %s must not be NULL",
                     !speed_rpm ? "speed_rpm" : !torque_Nm ? "torque_Nm" : "fuel_g_per_s");
  if (n <= 0) return hev__fail(err, HEV_ERR_ARG, "hev_calibrate_ice_map: n must be > 0, got %lld", (long long)n);
  if (options && hev__check_struct_size(options->struct_size, HEV__ICE_FIT_OPTIONS_V0_SIZE))
    return hev__fail(err, HEV_ERR_ARG, "hev_ice_fit_options: struct_size %u is smaller than %zu", options->struct_size,
                     (size_t)HEV__ICE_FIT_OPTIONS_V0_SIZE);
  if (report && hev__check_struct_size(report->struct_size, HEV__FIT_REPORT_V0_SIZE))
    return hev__fail(err, HEV_ERR_ARG, "hev_fit_report: struct_size %u is smaller than %zu", report->struct_size,
                     (size_t)HEV__FIT_REPORT_V0_SIZE);
  int32_t ns = options && options->n_speed ? options->n_speed : HEV__FIT_DEFAULT_NODES;
  int32_t nt = options && options->n_torque ? options->n_torque : HEV__FIT_DEFAULT_NODES;
  if (ns < 2 || ns > HEV__FIT_MAX_NODES || nt < 2 || nt > HEV__FIT_MAX_NODES)
    return hev__fail(err, HEV_ERR_RANGE, "%s: must be within [2, %d], or 0 for %d, got %d",
                     ns < 2 || ns > HEV__FIT_MAX_NODES ? "n_speed" : "n_torque", HEV__FIT_MAX_NODES,
                     HEV__FIT_DEFAULT_NODES, (int)(ns < 2 || ns > HEV__FIT_MAX_NODES ? ns : nt));
  if (options && options->reserved != 0)
    return hev__fail(err, HEV_ERR_ARG, "reserved: must be 0 (HEV_ICE_FIT_OPTIONS_INIT), got %d", (int)options->reserved);
  int st = options ? check_smoothness(options->smoothness, err) : HEV_OK;
  if (st) return st;
  double smooth = options && options->smoothness > 0.0 ? options->smoothness : HEV__FIT_DEFAULT_SMOOTHNESS;
  const hev__fuel *fuel = hev__fuel_find(hev__spec_str(spec, HEV__K_FUEL));
  if (!fuel) return hev__fail(err, HEV_ERR_INCONSISTENT, "fuel.type: no fuel data for the unit check");
  hev__fitted_map map;
  hev_fit_report r;
  memset(&r, 0, sizeof r);
  st = hev__fit_ice_map(&spec->alloc, n, speed_rpm, torque_Nm, fuel_g_per_s, ns, nt, smooth, fuel->lhv_J_per_g,
                        &map, &r, err);
  if (st) return st;
  /* Checked against the keys' ranges before any is set, so that a refusal
   * leaves the spec as it was (its map included). */
  const struct {
    int32_t id;
    const double *x;
    int32_t n;
  } set[3] = {{HEV__K_ICE_MAP_SPEED, map.speed_rpm, ns},
              {HEV__K_ICE_MAP_TORQUE, map.torque_Nm, nt},
              {HEV__K_ICE_MAP_FUEL, map.fuel_g_per_s, ns * nt}};
  for (int k = 0; k < 3; k++)
    for (int32_t i = 0; i < set[k].n; i++) {
      const hev__key *key = &hev__keys[set[k].id];
      if (!(set[k].x[i] >= key->min && set[k].x[i] <= key->max)) { /* the message first: it quotes the fit */
        st = hev__fail(err, HEV_ERR_RANGE,
                       "the fitted %s[%d] = %g is outside the key's range [%g, %g]: are the samples in the units "
                       "the columns name?",
                       key->name, (int)i, set[k].x[i], key->min, key->max);
        hev__fitted_map_free(&spec->alloc, &map);
        return st;
      }
    }
  for (int k = 0; k < 3 && !st; k++) st = hev__spec_set_arr(spec, set[k].id, set[k].x, set[k].n, err);
  hev__fitted_map_free(&spec->alloc, &map);
  if (st) { /* only out of memory is left: none of the three stays set, the message is kept */
    hev__err refused = *err;
    for (int k = 0; k < 3; k++) hev_spec_unset(spec, hev__keys[set[k].id].name);
    *err = refused;
    return st;
  }
  if (report) {
    r.struct_size = report->struct_size;
    memcpy(report, &r, report->struct_size < sizeof r ? report->struct_size : sizeof r);
  }
  return HEV_OK;
}

int hev_calibrate_battery(hev_spec *spec, int64_t n, const double *time_s, const double *current_A,
                          const double *voltage_V, const double *soc, const hev_battery_fit_options *options,
                          hev_fit_report *report) {
  if (!spec) return HEV_ERR_ARG;
  hev__err *err = &spec->err;
  hev__err_clear(err);
  if (!time_s || !current_A || !voltage_V)
    return hev__fail(err, HEV_ERR_ARG, "hev_calibrate_battery: %s must not be NULL",
                     !time_s ? "time_s" : !current_A ? "current_A" : "voltage_V");
  if (n <= 0) return hev__fail(err, HEV_ERR_ARG, "hev_calibrate_battery: n must be > 0, got %lld", (long long)n);
  if (options && hev__check_struct_size(options->struct_size, HEV__BATTERY_FIT_OPTIONS_V0_SIZE))
    return hev__fail(err, HEV_ERR_ARG, "hev_battery_fit_options: struct_size %u is smaller than %zu",
                     options->struct_size, (size_t)HEV__BATTERY_FIT_OPTIONS_V0_SIZE);
  if (report && hev__check_struct_size(report->struct_size, HEV__FIT_REPORT_V0_SIZE))
    return hev__fail(err, HEV_ERR_ARG, "hev_fit_report: struct_size %u is smaller than %zu", report->struct_size,
                     (size_t)HEV__FIT_REPORT_V0_SIZE);
  /* Without a pack the capacity is 0 (an integrated SoC runs off to inf) and
   * the curves would be keys the spec's validation refuses: said up front. */
  if (!hev__spec_has_battery(spec))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "the vehicle has no traction battery (battery.energy_kWh is 0): there is no pack whose curves "
                     "to fit");
  int32_t ns = options && options->n_soc ? options->n_soc : HEV__BFIT_DEFAULT_NODES;
  if (ns < 2 || ns > HEV__BFIT_MAX_NODES)
    return hev__fail(err, HEV_ERR_RANGE, "n_soc: must be within [2, %d], or 0 for %d, got %d", HEV__BFIT_MAX_NODES,
                     HEV__BFIT_DEFAULT_NODES, (int)ns);
  /* NaN is neither an SoC nor the default's "< 0": refused even where a measured SoC leaves it unused */
  if (options && isnan(options->initial_soc))
    return hev__fail(err, HEV_ERR_RANGE, "initial_soc: must be within [0, 1], or < 0 for battery.initial_soc, got %g",
                     options->initial_soc);
  double soc0 = options && options->initial_soc >= 0.0 ? options->initial_soc : hev__spec_num(spec, HEV__K_BAT_SOC0);
  if (!soc && !(soc0 >= 0.0 && soc0 <= 1.0))
    return hev__fail(err, HEV_ERR_RANGE, "initial_soc: must be within [0, 1], or < 0 for battery.initial_soc, got %g",
                     soc0);
  int st = options ? check_smoothness(options->smoothness, err) : HEV_OK;
  if (st) return st;
  double smooth = options && options->smoothness > 0.0 ? options->smoothness : HEV__FIT_DEFAULT_SMOOTHNESS;
  double n_s = hev__spec_num(spec, HEV__K_BAT_SERIES), n_p = hev__spec_num(spec, HEV__K_BAT_PARALLEL);
  double q_As = n_p * hev__spec_num(spec, HEV__K_BAT_CELL_AH) * 3600.0;
  double r_factor = hev__spec_num(spec, HEV__K_BAT_R0_FACTOR);
  hev__fitted_battery b;
  hev_fit_report r;
  memset(&r, 0, sizeof r);
  st = hev__fit_battery(&spec->alloc, n, time_s, current_A, voltage_V, soc, soc0, q_As,
                        hev__spec_num(spec, HEV__K_BAT_COULOMB), ns, smooth, &b, &r, err);
  if (st) return st;
  /* the keys hold cell values: pack OCV / n_s, pack R0 n_p / (n_s r0_factor) */
  for (int32_t j = 0; j < ns; j++) {
    b.ocv_V[j] /= n_s;
    b.r0_dis_ohm[j] *= n_p / (n_s * r_factor);
    b.r0_chg_ohm[j] *= n_p / (n_s * r_factor);
  }
  static const char *const keys[5] = {"battery.ocv.soc", "battery.ocv.voltage_V", "battery.r0.soc",
                                      "battery.r0.discharge_ohm", "battery.r0.charge_ohm"};
  const double *vals[5] = {b.soc, b.ocv_V, b.soc, b.r0_dis_ohm, b.r0_chg_ohm};
  /* checked before any key is set: a refusal leaves the spec as it was */
  for (int k = 0; k < 5; k++)
    for (int32_t j = 0; j < ns; j++) {
      const hev__key *key = &hev__keys[hev__key_find(keys[k])];
      int ok = vals[k][j] >= key->min && vals[k][j] <= key->max && (k != 1 || vals[k][j] > 0.0);
      if (!ok) { /* the message first: it quotes the fit, which is freed after */
        st = hev__fail(err, HEV_ERR_RANGE,
                       "the fitted %s[%d] = %g (per cell, at SoC %g) is outside the key's range%s [%g, %g]: are "
                       "current and voltage the pack's, in A and V?",
                       keys[k], (int)j, vals[k][j], b.soc[j], k == 1 ? " (and > 0)" : "", key->min, key->max);
        hev__fitted_battery_free(&spec->alloc, &b);
        return st;
      }
    }
  for (int k = 0; k < 5 && !st; k++) {
    if (k == 4 && b.n_charge_samples == 0) { /* nothing decided it: charging uses the discharge R0 */
      hev_spec_unset(spec, keys[4]);
      break;
    }
    st = hev__spec_set_arr(spec, hev__key_find(keys[k]), vals[k], ns, err);
  }
  if (st) { /* all or none; the refusal's message is kept */
    hev__err refused = *err;
    for (int k = 0; k < 5; k++) hev_spec_unset(spec, keys[k]);
    *err = refused;
  }
  hev__fitted_battery_free(&spec->alloc, &b);
  if (st) return st;
  if (report) {
    r.struct_size = report->struct_size;
    memcpy(report, &r, report->struct_size < sizeof r ? report->struct_size : sizeof r);
  }
  return HEV_OK;
}
