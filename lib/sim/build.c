/* From a vehicle description to the powertrain the simulation runs.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <string.h>

#include "control/memo.h"
#include "cycle/cycle.h"
#include "sim/integrator.h"
#include "sim/vehicle.h"
#include "spec/params.h"

#define RPM (3.14159265358979323846 / 30.0) /* rad/s per rpm */

static int build_hybrid(struct hev_vehicle *v, const struct hev_spec *s, hev__vehicle_parts *parts, hev__err *err);

int hev__vehicle_build(struct hev_vehicle *v, const struct hev_spec *s, hev__err *err) {
  return hev__vehicle_build_from(v, s, NULL, err);
}

/* Item i of a list of n items of `size` bytes moved to *out, the rest
 * closed up (oldest first stays oldest first). */
static void list_take(void *items, int32_t *n, size_t size, int32_t i, void *out) {
  char *at = (char *)items + (size_t)i * size;
  memcpy(out, at, size);
  memmove(at, at + size, (size_t)(*n - i - 1) * size);
  (*n)--;
}

void hev__vehicle_keep_parts(struct hev_vehicle *v, hev__vehicle_parts *parts) {
  const hev__alloc *a = &v->alloc;
  /* a part of a user map or curve is never taken again: not kept */
  if (v->pt.ice.full_load_Nm && !v->pt.ice.user_map && !v->pt.ice.user_full_load) {
    if (parts->n_ice == HEV__PARTS_ICE) { /* the oldest out */
      hev__ice old;
      list_take(parts->ice, &parts->n_ice, sizeof old, 0, &old);
      hev__ice_free(&old, a);
    }
    parts->ice[parts->n_ice++] = v->pt.ice;
    memset(&v->pt.ice, 0, sizeof v->pt.ice); /* moved; what is not stays for the release to free */
  }
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) {
    if (!v->pt.has_em[p]) continue;
    if (v->pt.em[p].efficiency && !v->pt.em[p].user_map) {
      if (parts->n_em == HEV__PARTS_EM) {
        hev__em old;
        list_take(parts->em, &parts->n_em, sizeof old, 0, &old);
        hev__em_free(&old, a);
      }
      parts->em[parts->n_em++] = v->pt.em[p];
      memset(&v->pt.em[p], 0, sizeof v->pt.em[p]);
    }
  }
}

void hev__vehicle_free_parts(const hev__alloc *a, hev__vehicle_parts *parts) {
  for (int32_t i = 0; i < parts->n_ice; i++) hev__ice_free(&parts->ice[i], a);
  for (int32_t i = 0; i < parts->n_em; i++) hev__em_free(&parts->em[i], a);
  parts->n_ice = parts->n_em = 0;
}

/* The ICE, or machine, of parameters p: taken out of the parts if one was
 * built from them (the same bits), else built. */
static int take_ice(hev__ice *ice, const hev__ice_params *p, hev__vehicle_parts *parts, const hev__alloc *a,
                    hev__err *err) {
  for (int32_t i = 0; parts && i < parts->n_ice; i++) {
    if (!hev__ice_built_from(&parts->ice[i], p)) continue;
    list_take(parts->ice, &parts->n_ice, sizeof *ice, i, ice);
    return HEV_OK;
  }
  return hev__ice_build(ice, p, a, err);
}

static int take_em(hev__em *em, const hev__em_params *p, hev__vehicle_parts *parts, const hev__alloc *a,
                   hev__err *err) {
  for (int32_t i = 0; parts && i < parts->n_em; i++) {
    if (!hev__em_built_from(&parts->em[i], p)) continue;
    list_take(parts->em, &parts->n_em, sizeof *em, i, em);
    return HEV_OK;
  }
  return hev__em_build(em, p, a, err);
}

int hev__vehicle_build_from(struct hev_vehicle *v, const struct hev_spec *s, hev__vehicle_parts *parts,
                            hev__err *err) {
  int st = hev__spec_validate(s, err);
  if (st) return st;
  v->fuel = hev__fuel_find(hev__spec_str(s, HEV__K_FUEL));
  if (!v->fuel)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "fuel.type: '%s' has no fuel data", hev__spec_str(s, HEV__K_FUEL));
  v->fuel_density_kg_per_l = hev__spec_num(s, HEV__K_FUEL_DENSITY);
  v->willans_g_per_MJ = strcmp(hev__spec_str(s, HEV__K_ICE_ASPIRATION), "charged") == 0
                            ? v->fuel->willans_charged_g_per_MJ
                            : v->fuel->willans_na_g_per_MJ;

  hev__powertrain *pt = &v->pt;
  hev__road_init(&pt->road, hev__spec_num(s, HEV__K_MASS), hev__spec_num(s, HEV__K_ROTATING_MASS_FRACTION),
                 hev__spec_num(s, HEV__K_F0), hev__spec_num(s, HEV__K_F1), hev__spec_num(s, HEV__K_F2));
  pt->wheel_radius_m = hev__spec_num(s, HEV__K_WHEEL_RADIUS);
  pt->fd.ratio = hev__spec_num(s, HEV__K_FD_RATIO);
  pt->fd.efficiency = hev__spec_num(s, HEV__K_FD_EFF);
  int32_t n;
  const double *ratios = hev__spec_arr(s, HEV__K_GEAR_RATIOS, &n);
  pt->gb.n_gears = n;
  memcpy(pt->gb.ratio, ratios, (size_t)n * sizeof *ratios);
  pt->gb.efficiency = hev__spec_num(s, HEV__K_GEAR_EFF);
  pt->aux_power_W = hev__spec_num(s, HEV__K_LV_LOAD) / hev__spec_num(s, HEV__K_ALT_EFF);
  pt->shift_min_radps = hev__spec_num(s, HEV__K_GEAR_SHIFT_MIN) * RPM;
  pt->launch_radps = hev__spec_num(s, HEV__K_CLUTCH_LAUNCH) * RPM;
  pt->cutoff_radps = hev__spec_num(s, HEV__K_ICE_CUTOFF_SPEED) * RPM;
  pt->torque_reserve = hev__spec_num(s, HEV__K_GEAR_RESERVE);
  pt->gear_rule = hev__spec_choice(s, HEV__K_GEAR_SELECTION) == 1;

  /* the ICE's lumped thermal model: every vehicle's (the cold start) */
  pt->thermal.heat_capacity_J_per_K = 1000.0 * hev__spec_num(s, HEV__K_ICE_HEATCAP);
  pt->thermal.heat_fraction = hev__spec_num(s, HEV__K_ICE_HEATFRAC);
  pt->thermal.conductance_W_per_K = hev__spec_num(s, HEV__K_ICE_COND);
  pt->thermal.eff_lag_K = hev__spec_num(s, HEV__K_ICE_EFF_LAG);
  pt->thermal.eff_offset_C = hev__spec_num(s, HEV__K_ICE_EFF_OFFSET);
  pt->thermal.eff_min = hev__spec_num(s, HEV__K_ICE_EFF_MIN);
  pt->thermal.thermostat_C = hev__spec_num(s, HEV__K_ICE_THERMOSTAT);
  pt->thermal.ambient_C = v->ambient_spec_C = hev__spec_num(s, HEV__K_AMBIENT);
  /* not given: the run's ambient (a cold start; hev_run_options.ambient_C moves it) */
  pt->ice_t0_C = s->slot[HEV__K_ICE_T0].set ? hev__spec_num(s, HEV__K_ICE_T0) : NAN;
  hev__thermal_params tp;
  if ((st = hev__spec_thermal_params(s, &tp, err)) || (st = hev__thermal_build(&pt->thermal_net, &tp, err))) return st;
  pt->battery_ea_J_per_mol = 1000.0 * hev__spec_num(s, HEV__K_BAT_EA);
  pt->battery_tref_C = hev__spec_num(s, HEV__K_BAT_TREF);
  for (int32_t i = 0; i < HEV__THERMAL_MAX_NODES; i++) pt->node_t0_C[i] = NAN;
  if (s->slot[HEV__K_BAT_T0].set) pt->node_t0_C[HEV__THERMAL_BATTERY] = hev__spec_num(s, HEV__K_BAT_T0);
  int32_t n_t0 = 0;
  const double *t0 = s->slot[HEV__K_TH_NODE_T0].set ? hev__spec_arr(s, HEV__K_TH_NODE_T0, &n_t0) : NULL;
  for (int32_t i = 0; i < n_t0; i++) pt->node_t0_C[2 + i] = t0[i];

  hev__ice_params ip;
  hev__spec_ice_params(s, v->fuel->lhv_J_per_g, &ip);
  if ((st = take_ice(&pt->ice, &ip, parts, &v->alloc, err))) return st;
  if (strcmp(hev__spec_str(s, HEV__K_ARCHITECTURE), "conventional") != 0) {
    if ((st = build_hybrid(v, s, parts, err))) {
      hev__vehicle_release(v);
      return st;
    }
    return HEV_OK;
  }
  double w_idle = pt->ice.idle_speed_radps;
  double p_idle_max = hev__ice_max_torque(&pt->ice, w_idle) * w_idle;
  if (pt->aux_power_W > p_idle_max) {
    hev__ice_free(&pt->ice, &v->alloc);
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "lv.load_W: %.10g W through the alternator (efficiency %.3g) needs %.6g W at the crank, more "
                     "than the ICE gives at idle (%.6g W)",
                     hev__spec_num(s, HEV__K_LV_LOAD), hev__spec_num(s, HEV__K_ALT_EFF), pt->aux_power_W, p_idle_max);
  }
  return HEV_OK;
}

void hev__vehicle_release(struct hev_vehicle *v) {
  hev__memo_destroy(&v->alloc, v->memo);
  v->memo = NULL;
  hev__ice_free(&v->pt.ice, &v->alloc);
  for (int32_t p = 0; p < HEV_EM_COUNT; p++)
    if (v->pt.has_em[p]) hev__em_free(&v->pt.em[p], &v->alloc);
  if (v->pt.hybrid) hev__battery_free(&v->pt.battery, &v->alloc);
  hev__free(&v->alloc, v->cols);
  if (v->hstep) hev__free(&v->alloc, v->hstep->nodes);
  hev__free(&v->alloc, v->hstep);
  hev__free(&v->alloc, v->cand_mem);
  hev__free(&v->alloc, v->cand.lanes);
  v->cand.lanes = NULL;
  hev__free(&v->alloc, v->grid_mem);
  v->grid_mem = NULL;
  v->pt.grid[0] = v->pt.grid[1] = NULL;
  hev__cycle_free(v->procedure_cycle);
  v->procedure_cycle = NULL;
  hev__cvode_free(v->cvode);
  v->cvode = NULL;
  v->cand_mem = NULL;
  v->cols = NULL;
  v->hstep = NULL;
}

/* The hybrid parts: machines, battery, bus, planetary set, controller
 * parameters and the candidate workspace. */
static int build_hybrid(struct hev_vehicle *v, const struct hev_spec *s, hev__vehicle_parts *parts, hev__err *err) {
  hev__powertrain *pt = &v->pt;
  int st;
  pt->hybrid = 1;
  pt->aux_power_W = 0.0; /* the DC/DC supplies the LV load, not an alternator */
  if ((st = hev__spec_layout(s, &pt->layout, err))) return st;
  for (int32_t p = 0; p < HEV_EM_COUNT; p++) {
    if (!hev__spec_has_em(s, p)) continue;
    hev__em_params ep;
    hev__spec_em_params(s, p, &ep);
    if ((st = take_em(&pt->em[p], &ep, parts, &v->alloc, err))) return st;
    pt->has_em[p] = 1;
  }
  hev__battery_params bp;
  hev__spec_battery_params(s, &bp);
  if ((st = hev__battery_build(&pt->battery, &bp, &v->alloc, err))) return st;
  hev__spec_eps(s, &pt->eps);
  hev__spec_planetary(s, &pt->planetary);
  pt->ecms.s_const = hev__spec_num(s, HEV__K_ECMS_S);
  pt->ecms.soc_target = hev__spec_num(s, HEV__K_ECMS_SOC_TARGET);
  pt->ecms.delta_soc = hev__spec_num(s, HEV__K_ECMS_DSOC);
  pt->ecms.k = hev__spec_num(s, HEV__K_ECMS_K);
  pt->ecms.delta_p = hev__spec_num(s, HEV__K_ECMS_DP);
  pt->ecms.s_min = hev__spec_num(s, HEV__K_ECMS_SMIN);
  pt->ecms.s_max = hev__spec_num(s, HEV__K_ECMS_SMAX);
  hev__supervisor_params *sp = &pt->supervisor;
  sp->max_ep_W = 1000.0 * hev__spec_num(s, HEV__K_SUP_MAX_EP);
  if (!hev__layout_has_mode(&pt->layout, HEV__PM_ELECTRIC)) sp->max_ep_W = 0.0; /* no electric drive */
  sp->max_no_ea_W = 1000.0 * hev__spec_num(s, HEV__K_SUP_MAX_NO_EA);
  sp->max_ea_W = 1000.0 * hev__spec_num(s, HEV__K_SUP_MAX_EA);
  sp->soc_inf = hev__spec_num(s, HEV__K_SUP_SOC_INF);
  sp->soc_min = hev__spec_num(s, HEV__K_SUP_SOC_MIN);
  sp->soc_max = hev__spec_num(s, HEV__K_SUP_SOC_MAX);
  sp->soc_sup = hev__spec_num(s, HEV__K_SUP_SOC_SUP);
  sp->ea_min_soc = hev__spec_num(s, HEV__K_SUP_EA_SOC);
  sp->ea_min_power_W = 1000.0 * hev__spec_num(s, HEV__K_SUP_EA_POWER);
  hev__ice_manager_params *im = &pt->ice_manager;
  im->warm_temperature_C = hev__spec_num(s, HEV__K_ICEM_WARM);
  im->min_on_time_s = hev__spec_num(s, HEV__K_ICEM_MIN_ON);
  im->min_off_time_s = hev__spec_num(s, HEV__K_ICEM_MIN_OFF);
  im->ep_max_speed_mps = hev__spec_num(s, HEV__K_ICEM_EP_SPEED) / 3.6;
  im->off_max_ice_speed_rpm = hev__spec_num(s, HEV__K_ICEM_OFF_RPM);
  im->max_power_rate_W_per_s = hev__spec_num(s, HEV__K_ICEM_RATE) * pt->ice.rated_power_W;
  im->warm_up_min_power_W = hev__spec_num(s, HEV__K_ICEM_WARM_POWER) * pt->ice.rated_power_W;
  im->warm_up_only_when_on = 0;
  im->start_only_when_forced = 0;
  pt->n_ice_power = (int32_t)hev__spec_num(s, HEV__K_CTRL_ICE_POWERS);
  pt->n_ice_speed = (int32_t)hev__spec_num(s, HEV__K_CTRL_ICE_SPEEDS);
  v->memo_bytes = (size_t)hev__spec_num(s, HEV__K_CTRL_CS_MEMO) << 20; /* <= 2 GiB: fits a 32-bit size_t */
  v->soc0 = v->soc0_spec = hev__spec_num(s, HEV__K_BAT_SOC0);
  v->off_vehicle_charging = hev__spec_choice(s, HEV__K_BAT_OVC) == 0; /* yes|no */
  v->s_const = v->s_const_spec = pt->ecms.s_const;
  for (int32_t m = 0; m < HEV__PM_COUNT; m++) hev__layout_availability(&pt->layout, m, &pt->avail[m]);
  int32_t n_cols = hev__hybrid_max_columns(pt);
  v->cols = hev__calloc(&v->alloc, (size_t)n_cols, sizeof *v->cols);
  v->hstep = hev__calloc(&v->alloc, 1, sizeof *v->hstep);
  if (v->hstep) {
    v->hstep->cap_nodes = hev__hybrid_max_nodes(pt);
    v->hstep->nodes = hev__calloc(&v->alloc, (size_t)v->hstep->cap_nodes, sizeof *v->hstep->nodes);
  }
  size_t n_lev = (size_t)hev__hybrid_max_levels(pt);
  n_lev = (n_lev + HEV__LEVEL_BLOCK - 1) / HEV__LEVEL_BLOCK * HEV__LEVEL_BLOCK; /* the search fills whole blocks */
  v->cand_mem = hev__calloc(&v->alloc, n_lev, 5 * sizeof(double) + 4 * sizeof(int32_t));
  pt->lanes = hev__hybrid_lanes_available();
  size_t lane_bytes = hev__hybrid_lane_bytes(pt);
  v->cand.lanes = lane_bytes ? hev__calloc(&v->alloc, 1, lane_bytes) : NULL;
  size_t grid = hev__hybrid_grid_bytes(pt);
  v->grid_mem = grid ? hev__calloc(&v->alloc, 1, grid) : NULL;
  if (!v->cols || !v->hstep || !v->hstep->nodes || !v->cand_mem || (lane_bytes && !v->cand.lanes) ||
      (grid && !v->grid_mem))
    return hev__fail(err, HEV_ERR_NOMEM, "out of memory for the candidate workspace (%d columns)", (int)n_cols);
  hev__hybrid_grid_fill(pt, v->grid_mem);
  double *dbl = v->cand_mem; /* the doubles first, so every array is aligned */
  v->cand.fuel_g_per_s = dbl;
  v->cand.battery_power_W = dbl + n_lev;
  v->cand.battery_chem_W = dbl + 2 * n_lev;
  v->cand.ice_power_W = dbl + 3 * n_lev;
  v->cand.fuel_map_g_per_s = dbl + 4 * n_lev;
  int32_t *i32 = (int32_t *)(void *)(dbl + 5 * n_lev);
  v->cand.feasible = i32;
  v->cand.preferred = i32 + n_lev;
  v->cand.gear = i32 + 2 * n_lev;
  v->cand.mech = i32 + 3 * n_lev;
  return HEV_OK;
}
