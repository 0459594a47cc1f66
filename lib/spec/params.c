/* SPDX-License-Identifier: BSD-3-Clause */
#include "spec/params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int hev__spec_has_em(const struct hev_spec *s, int32_t pos) {
  return hev__spec_num(s, HEV__EM_KEY(pos, POWER)) > 0.0;
}

int hev__spec_has_battery(const struct hev_spec *s) { return hev__spec_num(s, HEV__K_BAT_ENERGY) > 0.0; }

void hev__spec_ice_params(const struct hev_spec *s, double lhv, hev__ice_params *p) {
  memset(p, 0, sizeof *p);
  p->family = hev__spec_choice(s, HEV__K_ICE_FAMILY);
  p->rated_power_W = 1000.0 * hev__spec_num(s, HEV__K_ICE_POWER);
  p->rated_speed_rpm = hev__spec_num(s, HEV__K_ICE_RATED_SPEED);
  p->idle_speed_rpm = hev__spec_num(s, HEV__K_ICE_IDLE_SPEED);
  p->max_speed_rpm = hev__spec_num(s, HEV__K_ICE_MAX_SPEED);
  p->peak_efficiency = hev__spec_num(s, HEV__K_ICE_PEAK_EFF);
  p->lhv_J_per_g = lhv;
  if (s->slot[HEV__K_ICE_MAP_FUEL].set) {
    int32_t nf;
    p->map_speed_rpm = hev__spec_arr(s, HEV__K_ICE_MAP_SPEED, &p->n_speed);
    p->map_torque_Nm = hev__spec_arr(s, HEV__K_ICE_MAP_TORQUE, &p->n_torque);
    p->map_fuel_g_per_s = hev__spec_arr(s, HEV__K_ICE_MAP_FUEL, &nf);
  }
  if (s->slot[HEV__K_ICE_FL_SPEED].set) {
    p->full_load_speed_rpm = hev__spec_arr(s, HEV__K_ICE_FL_SPEED, &p->n_full_load);
    p->full_load_torque_Nm = hev__spec_arr(s, HEV__K_ICE_FL_TORQUE, &p->n_full_load);
  }
}

void hev__spec_em_params(const struct hev_spec *s, int32_t pos, hev__em_params *p) {
  memset(p, 0, sizeof *p);
  p->key_prefix = hev__em_key_prefix[pos];
  p->rated_power_W = 1000.0 * hev__spec_num(s, HEV__EM_KEY(pos, POWER));
  p->max_torque_Nm = hev__spec_num(s, HEV__EM_KEY(pos, TORQUE));
  p->max_speed_rpm = hev__spec_num(s, HEV__EM_KEY(pos, SPEED));
  p->reduction = hev__spec_num(s, HEV__EM_KEY(pos, REDUCTION));
  p->coupling_efficiency = hev__spec_num(s, HEV__EM_KEY(pos, COUPLING));
  p->max_motor_power_W = 1000.0 * hev__spec_num(s, HEV__EM_KEY(pos, MOTOR_POWER));
  p->max_generator_power_W = 1000.0 * hev__spec_num(s, HEV__EM_KEY(pos, GEN_POWER));
  p->peak_efficiency = hev__spec_num(s, HEV__EM_KEY(pos, PEAK_EFF));
  /* Any of the three map keys passes all three on, so that the machine's
   * "all three or none" rule names the missing one. */
  if (s->slot[HEV__EM_KEY(pos, MAP_SPEED)].set || s->slot[HEV__EM_KEY(pos, MAP_TORQUE)].set ||
      s->slot[HEV__EM_KEY(pos, MAP_EFF)].set) {
    p->map_speed_rpm = hev__spec_arr(s, HEV__EM_KEY(pos, MAP_SPEED), &p->n_speed);
    p->map_torque_Nm = hev__spec_arr(s, HEV__EM_KEY(pos, MAP_TORQUE), &p->n_torque);
    p->map_efficiency = hev__spec_arr(s, HEV__EM_KEY(pos, MAP_EFF), &p->n_efficiency);
  }
}

/* An array key's values if the user gave it, else NULL. */
static const double *given_arr(const struct hev_spec *s, int32_t id, int32_t *n) {
  *n = 0;
  return s->slot[id].set ? hev__spec_arr(s, id, n) : NULL;
}

/* Arrays of one table must be as long as its SoC axis. */
static int same_length(const struct hev_spec *s, int32_t axis, int32_t values, hev__err *err) {
  if (!s->slot[axis].set || !s->slot[values].set || s->slot[axis].n == s->slot[values].n) return HEV_OK;
  return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must have as many values as %s (%d), got %d", hev__keys[values].name,
                   hev__keys[axis].name, (int)s->slot[axis].n, (int)s->slot[values].n);
}

void hev__spec_battery_params(const struct hev_spec *s, hev__battery_params *p) {
  memset(p, 0, sizeof *p);
  p->key_prefix = "battery";
  p->chemistry = hev__spec_choice(s, HEV__K_BAT_CHEM);
  p->n_series = (int32_t)hev__spec_num(s, HEV__K_BAT_SERIES);
  p->n_parallel = (int32_t)hev__spec_num(s, HEV__K_BAT_PARALLEL);
  p->cell_capacity_Ah = hev__spec_num(s, HEV__K_BAT_CELL_AH);
  p->coulombic_efficiency = hev__spec_num(s, HEV__K_BAT_COULOMB);
  p->soc_min = hev__spec_num(s, HEV__K_BAT_SOC_MIN);
  p->soc_max = hev__spec_num(s, HEV__K_BAT_SOC_MAX);
  p->cell_voltage_min_V = hev__spec_num(s, HEV__K_BAT_VMIN);
  p->cell_voltage_max_V = hev__spec_num(s, HEV__K_BAT_VMAX);
  p->cell_current_max_discharge_A = hev__spec_num(s, HEV__K_BAT_IMAX_DIS);
  p->cell_current_max_charge_A = hev__spec_num(s, HEV__K_BAT_IMAX_CHG);
  double pd = hev__spec_num(s, HEV__K_BAT_PMAX_DIS), pc = hev__spec_num(s, HEV__K_BAT_PMAX_CHG);
  p->power_max_discharge_W = pd > 0.0 ? 1000.0 * pd : INFINITY; /* 0: no BMS power limit */
  p->power_max_charge_W = pc > 0.0 ? 1000.0 * pc : INFINITY;
  p->r0_factor = hev__spec_num(s, HEV__K_BAT_R0_FACTOR);
  /* Each table key that is given is passed on (NULL otherwise), so that the
   * model's "give these together" rules name what is missing; the lengths
   * are checked to agree by hev__spec_validate_components. */
  int32_t n;
  p->ocv_soc = given_arr(s, HEV__K_BAT_OCV_SOC, &n);
  p->n_ocv = p->ocv_soc ? n : 0;
  p->ocv_V = given_arr(s, HEV__K_BAT_OCV_V, &n);
  if (!p->ocv_soc) p->n_ocv = p->ocv_V ? n : 0;
  p->r0_soc = given_arr(s, HEV__K_BAT_R0_SOC, &n);
  p->n_r0 = p->r0_soc ? n : 0;
  p->r0_discharge_ohm = given_arr(s, HEV__K_BAT_R0_DIS, &n);
  if (!p->r0_soc) p->n_r0 = p->r0_discharge_ohm ? n : 0;
  p->r0_charge_ohm = given_arr(s, HEV__K_BAT_R0_CHG, &n);
}

/* The user's nodes and links, node numbers as given (1-based). */
static int thermal_user_part(const struct hev_spec *s, hev__thermal_params *p, hev__err *err) {
  int32_t n_cap = 0, n_g = 0, n_t0 = 0, n_from = 0, n_to = 0, n_lg = 0;
  const double *cap = given_arr(s, HEV__K_TH_NODE_CAP, &n_cap);
  const double *g = given_arr(s, HEV__K_TH_NODE_G, &n_g);
  given_arr(s, HEV__K_TH_NODE_T0, &n_t0);
  const double *from = given_arr(s, HEV__K_TH_LINK_FROM, &n_from);
  const double *to = given_arr(s, HEV__K_TH_LINK_TO, &n_to);
  const double *lg = given_arr(s, HEV__K_TH_LINK_G, &n_lg);
  if (g && n_g != n_cap)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must have as many values as %s (%d), got %d",
                     hev__keys[HEV__K_TH_NODE_G].name, hev__keys[HEV__K_TH_NODE_CAP].name, (int)n_cap, (int)n_g);
  if (n_t0 && n_t0 != n_cap)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must have as many values as %s (%d), got %d",
                     hev__keys[HEV__K_TH_NODE_T0].name, hev__keys[HEV__K_TH_NODE_CAP].name, (int)n_cap, (int)n_t0);
  if (n_to != n_from || n_lg != n_from)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: %s, %s and %s must have as many values each (%d, %d, %d)",
                     hev__keys[n_to != n_from ? HEV__K_TH_LINK_TO : HEV__K_TH_LINK_G].name,
                     hev__keys[HEV__K_TH_LINK_FROM].name, hev__keys[HEV__K_TH_LINK_TO].name,
                     hev__keys[HEV__K_TH_LINK_G].name, (int)n_from, (int)n_to, (int)n_lg);
  p->n_nodes = 2 + n_cap;
  for (int32_t i = 0; i < n_cap; i++) {
    p->capacity_J_per_K[2 + i] = 1000.0 * cap[i];
    p->sink_G_W_per_K[2 + i] = g ? g[i] : 0.0;
    p->sink_C[2 + i] = NAN; /* the run's ambient */
  }
  p->n_links = n_from;
  for (int32_t k = 0; k < n_from; k++) {
    const double ends[2] = {from[k], to[k]};
    for (int e = 0; e < 2; e++)
      if (ends[e] != floor(ends[e]) || ends[e] > p->n_nodes)
        return hev__fail(err, HEV_ERR_RANGE, "%s[%d]: must be a node number, 1 to %d (1 the ICE, 2 the battery, "
                         "3 onwards the %d user nodes), got %g",
                         hev__keys[e ? HEV__K_TH_LINK_TO : HEV__K_TH_LINK_FROM].name, (int)k, (int)p->n_nodes,
                         (int)n_cap, ends[e]);
    if (from[k] == to[k])
      return hev__fail(err, HEV_ERR_INCONSISTENT, "%s[%d]: links node %g with itself", hev__keys[HEV__K_TH_LINK_TO].name,
                       (int)k, to[k]);
    p->link_a[k] = (int32_t)from[k] - 1;
    p->link_b[k] = (int32_t)to[k] - 1;
    p->link_G_W_per_K[k] = lg[k];
  }
  int32_t mn = (int32_t)hev__spec_num(s, HEV__K_TH_MACHINES_NODE);
  if (mn > p->n_nodes)
    return hev__fail(err, HEV_ERR_RANGE, "%s: must be 0 (none) or a node number, 1 to %d, got %d",
                     hev__keys[HEV__K_TH_MACHINES_NODE].name, (int)p->n_nodes, (int)mn);
  p->machines_node = mn - 1;
  return HEV_OK;
}

int hev__spec_thermal_params(const struct hev_spec *s, hev__thermal_params *p, hev__err *err) {
  memset(p, 0, sizeof *p);
  p->capacity_J_per_K[HEV__THERMAL_ICE] = 1000.0 * hev__spec_num(s, HEV__K_ICE_HEATCAP);
  p->sink_G_W_per_K[HEV__THERMAL_ICE] = hev__spec_num(s, HEV__K_ICE_COND);
  p->sink_C[HEV__THERMAL_ICE] = NAN;
  p->ice_heat_fraction = hev__spec_num(s, HEV__K_ICE_HEATFRAC);
  p->thermostat_C = hev__spec_num(s, HEV__K_ICE_THERMOSTAT);
  p->capacity_J_per_K[HEV__THERMAL_BATTERY] = 1000.0 * hev__spec_num(s, HEV__K_BAT_HEATCAP);
  p->sink_G_W_per_K[HEV__THERMAL_BATTERY] = hev__spec_num(s, HEV__K_BAT_COND);
  p->sink_C[HEV__THERMAL_BATTERY] = hev__spec_choice(s, HEV__K_BAT_COOLING) == 1 ? hev__spec_num(s, HEV__K_BAT_COOLANT)
                                                                                 : NAN;
  return thermal_user_part(s, p, err);
}

void hev__spec_eps(const struct hev_spec *s, hev__eps *e) {
  e->dcdc_efficiency = hev__spec_num(s, HEV__K_DCDC_EFF);
  e->lv_load_W = hev__spec_num(s, HEV__K_LV_LOAD);
  e->hv_aux_W = hev__spec_num(s, HEV__K_HV_AUX);
}

void hev__spec_planetary(const struct hev_spec *s, hev__planetary *p) {
  p->ratio = hev__spec_num(s, HEV__K_PLA_RATIO);
  p->sun_reduction = hev__spec_num(s, HEV__K_PLA_SUN_RED);
}

int hev__spec_layout(const struct hev_spec *s, hev__layout *l, hev__err *err) {
  int32_t has[HEV_EM_COUNT];
  int32_t arch = hev__spec_choice(s, HEV__K_ARCHITECTURE);
  for (int32_t pos = 0; pos < HEV_EM_COUNT; pos++) {
    has[pos] = hev__spec_has_em(s, pos);
    if (has[pos] && arch == HEV__ARCH_CONVENTIONAL) /* named here, where the key's value is known */
      return hev__fail(err, HEV_ERR_INCONSISTENT,
                       "%s: a conventional vehicle has no electric machine, got %.10g (choose a hybrid architecture)",
                       hev__keys[HEV__EM_KEY(pos, POWER)].name, hev__spec_num(s, HEV__EM_KEY(pos, POWER)));
  }
  return hev__layout_init(l, arch, has,
                          hev__spec_choice(s, HEV__K_CLUTCH_DISCONNECT) == 0, err);
}

/* Keys of a component that is not there would be silently ignored: say so,
 * and why (`because`: what makes it absent, e.g. "battery.energy_kWh is 0"). */
/* A key a base preset gives is "given" too: how to take it back. */
#define UNSET_HINT "; if a base preset gives it, null in the vehicle file (or hev_spec_unset) takes it back"

static int unused_keys(const struct hev_spec *s, int32_t first, int32_t count, const char *what, const char *because,
                       hev__err *err) {
  for (int32_t id = first; id < first + count; id++)
    if (s->slot[id].set)
      return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: given, but %s (%s)" UNSET_HINT, hev__keys[id].name, what,
                       because);
  return HEV_OK;
}

/* The thermal network as the model will build it; without a battery, no
 * battery key and no link to its node. */
static int thermal_valid(const struct hev_spec *s, hev__err *err) {
  hev__thermal_params p;
  hev__thermal_net net;
  int st = hev__spec_thermal_params(s, &p, err);
  if (!st) st = hev__thermal_build(&net, &p, err);
  if (st) return st;
  /* the lumped ICE model holds the thermostat's temperature at most: a
   * start or an ambient above it would be clamped, so it is refused (as
   * hev_run_options' ambient_C and ice_temperature_C are) */
  double top = hev__spec_num(s, HEV__K_ICE_THERMOSTAT);
  if (hev__spec_num(s, HEV__K_AMBIENT) > top)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "ambient_C: %g is above ice.thermal.thermostat_C (%g)",
                     hev__spec_num(s, HEV__K_AMBIENT), top);
  if (s->slot[HEV__K_ICE_T0].set && hev__spec_num(s, HEV__K_ICE_T0) > top)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "ice.initial_temperature_C: %g is above ice.thermal.thermostat_C (%g)",
                     hev__spec_num(s, HEV__K_ICE_T0), top);
  if (hev__spec_has_battery(s)) return HEV_OK;
  for (int32_t k = 0; k < p.n_links; k++)
    if (p.link_a[k] == HEV__THERMAL_BATTERY || p.link_b[k] == HEV__THERMAL_BATTERY)
      return hev__fail(err, HEV_ERR_INCONSISTENT, "thermal.links.from/to[%d]: node 2 is the traction battery, but the "
                       "vehicle has none (battery.energy_kWh is 0)", (int)k);
  if (p.machines_node == HEV__THERMAL_BATTERY)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "thermal.machines_node: node 2 is the traction battery, but the vehicle "
                     "has none (battery.energy_kWh is 0)");
  return unused_keys(s, HEV__K_BAT_HEATCAP, HEV__K_BAT_T0 - HEV__K_BAT_HEATCAP + 1,
                     "the vehicle has no traction battery", "battery.energy_kWh is 0", err);
}

/* A derived default must obey its key's own rule as a given value would
 * (e.g. a torque derived from a very low maximum speed). */
static int derived_in_range(const struct hev_spec *s, int32_t id, hev__err *err) {
  if (s->slot[id].set || hev__keys[id].default_value != HEV__DERIVED) return HEV_OK;
  int st = hev__key_check_number(&hev__keys[id], hev__spec_num(s, id), err);
  if (!st) return HEV_OK;
  /* the user gave what it is derived from: the description's "Default: ..." says what that is */
  const char *how = strstr(hev__keys[id].text, "Default: ");
  if (how) {
    char text[2 * HEV__ERR_LEN]; /* cut to the error's length below: the front says the most */
    size_t n = strcspn(how + 9, ".(");
    snprintf(text, sizeof text, "%s (its default: %.*s; give the key, or change what it comes from)", err->text,
             (int)n, how + 9);
    memcpy(err->text, text, HEV__ERR_LEN - 1);
    err->text[HEV__ERR_LEN - 1] = '\0';
  }
  hev__err_prefix(err, "derived default");
  return st;
}

static int derived_keys_in_range(const struct hev_spec *s, int32_t first, int32_t last, hev__err *err) {
  int st;
  for (int32_t id = first; id <= last; id++)
    if (hev__keys[id].type == HEV_PARAM_NUMBER && (st = derived_in_range(s, id, err))) return st;
  return HEV_OK;
}

/* The controller's keys against each other and the battery's window: the
 * ECMS clamp [s_min, s_max] holds s_const (eq. 12 would otherwise clamp it
 * without a word), the SoC target is inside the window, and fig. 6's SoC
 * thresholds are in order (soc_inf <= soc_min <= soc_max <= soc_sup; their
 * derived defaults are). A derived value in a message says so. */
static int control_valid(const struct hev_spec *s, hev__err *err) {
#define VAL_OF(id) hev__spec_num(s, (id)), s->slot[id].set ? "" : hev__keys[id].default_value == HEV__DERIVED ? ", derived" : ", the default"
  double s_min = hev__spec_num(s, HEV__K_ECMS_SMIN), s_max = hev__spec_num(s, HEV__K_ECMS_SMAX);
  if (!(s_min <= s_max))
    return hev__fail(err, HEV_ERR_INCONSISTENT, "ecms.s_min: must not exceed ecms.s_max (%.10g), got %.10g", s_max,
                     s_min);
  double s0 = hev__spec_num(s, HEV__K_ECMS_S);
  if (!(s0 >= s_min && s0 <= s_max))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "ecms.s_const: must be within [ecms.s_min, ecms.s_max] = [%.10g, %.10g], got %.10g%s", s_min, s_max,
                     VAL_OF(HEV__K_ECMS_S));
  double lo = hev__spec_num(s, HEV__K_BAT_SOC_MIN), hi = hev__spec_num(s, HEV__K_BAT_SOC_MAX);
  double target = hev__spec_num(s, HEV__K_ECMS_SOC_TARGET);
  if (!(target >= lo && target <= hi))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "ecms.soc_target: must be within [battery.soc_min, battery.soc_max] = [%.10g, %.10g], got %.10g%s",
                     lo, hi, VAL_OF(HEV__K_ECMS_SOC_TARGET));
  for (int32_t id = HEV__K_SUP_SOC_INF; id < HEV__K_SUP_SOC_SUP; id++)
    if (!(hev__spec_num(s, id) <= hev__spec_num(s, id + 1)))
      return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: must not exceed %s (%.10g%s), got %.10g%s", hev__keys[id].name,
                       hev__keys[id + 1].name, VAL_OF(id + 1), VAL_OF(id));
#undef VAL_OF
  return HEV_OK;
}

int hev__spec_ice_geared(const struct hev_spec *s) {
  int32_t arch = hev__spec_choice(s, HEV__K_ARCHITECTURE);
  return arch == HEV__ARCH_CONVENTIONAL || arch == HEV__ARCH_PARALLEL || arch == HEV__ARCH_SERIES_PARALLEL;
}

int hev__spec_validate_components(const struct hev_spec *s, hev__err *err) {
  int st;
  hev__layout layout;
  if ((st = hev__spec_layout(s, &layout, err))) return st;
  int32_t arch = hev__spec_choice(s, HEV__K_ARCHITECTURE);
  if (arch != HEV__ARCH_POWER_SPLIT &&
      (st = unused_keys(s, HEV__K_PLA_RATIO, 2, "the vehicle has no planetary gear set",
                        "architecture is not power_split", err)))
    return st;
  /* The machine on the sun has one reduction, the planetary set's. */
  int32_t red = HEV__EM_KEY(HEV_EM_P2_PLA, REDUCTION), cpl = HEV__EM_KEY(HEV_EM_P2_PLA, COUPLING);
  if (s->slot[red].set || s->slot[cpl].set)
    return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: the machine on the sun gear is coupled by planetary.sun_reduction; "
                     "give that instead", hev__keys[s->slot[red].set ? red : cpl].name);
  if (arch == HEV__ARCH_CONVENTIONAL &&
      ((st = unused_keys(s, HEV__K_DCDC_EFF, 2, "a conventional vehicle has no HV bus", "architecture is conventional",
                         err)) ||
       (st = unused_keys(s, HEV__K_ECMS_S, HEV__K_ICEM_WARM_POWER - HEV__K_ECMS_S + 1,
                         "a conventional vehicle has no hybrid controller (ECMS, supervisor, ICE manager)",
                         "architecture is conventional", err))))
    return st;
  /* the clutch's keys, and the gear-selection rule (it picks the gear of
   * the ICE's path) */
  if (!hev__spec_ice_geared(s) &&
      ((st = unused_keys(s, HEV__K_CLUTCH_LAUNCH, 2, "the ICE never drives the wheels through a clutch and the gearbox",
                         "architecture is series or power_split", err)) ||
       (st = unused_keys(s, HEV__K_GEAR_SELECTION, 1, "the ICE never drives the wheels through the gearbox",
                         "architecture is series or power_split", err))))
    return st;
  for (int32_t pos = 0; pos < HEV_EM_COUNT; pos++) {
    if (!hev__spec_has_em(s, pos)) {
      char because[64];
      snprintf(because, sizeof because, "%s is 0", hev__keys[HEV__EM_KEY(pos, POWER)].name);
      if ((st = unused_keys(s, HEV__EM_KEY(pos, TORQUE), HEV__EM_KEYS_PER_POS - 1, "there is no machine there", because,
                            err)))
        return st;
      continue;
    }
    if (s->slot[HEV__EM_KEY(pos, MAP_EFF)].set && s->slot[HEV__EM_KEY(pos, PEAK_EFF)].set)
      return hev__fail(err, HEV_ERR_INCONSISTENT, "%s: given, but a user map (%s) sets the efficiency itself" UNSET_HINT,
                       hev__keys[HEV__EM_KEY(pos, PEAK_EFF)].name, hev__keys[HEV__EM_KEY(pos, MAP_EFF)].name);
    if ((st = derived_keys_in_range(s, HEV__EM_KEY(pos, POWER), HEV__EM_KEY(pos, PEAK_EFF), err))) return st;
    hev__em_params ep;
    hev__spec_em_params(s, pos, &ep);
    if ((st = hev__em_check(&ep, err))) return st;
    /* a machine on the crank turns with the ICE: at idle at least */
    double idle = hev__spec_num(s, HEV__K_ICE_IDLE_SPEED);
    if ((pos == HEV_EM_P0 || pos == HEV_EM_P1) && ep.max_speed_rpm / ep.reduction < idle)
      return hev__fail(err, HEV_ERR_INCONSISTENT,
                       "%s.max_speed_rpm: %.10g rpm over %s.reduction (%.10g) is %.6g rpm on the ICE's crank, below "
                       "ice.idle_speed_rpm (%.10g): the machine could not turn with the idling ICE",
                       hev__em_key_prefix[pos], ep.max_speed_rpm, hev__em_key_prefix[pos], ep.reduction,
                       ep.max_speed_rpm / ep.reduction, idle);
  }
  int hybrid = hev__spec_choice(s, HEV__K_ARCHITECTURE) != HEV__ARCH_CONVENTIONAL;
  if ((st = thermal_valid(s, err))) return st;
  if (!hev__spec_has_battery(s)) {
    if (s->slot[HEV__K_BAT_CHEM].set)
      return hev__fail(err, HEV_ERR_INCONSISTENT, "battery.chemistry: given, but the vehicle has no traction battery "
                       "(battery.energy_kWh is 0)" UNSET_HINT);
    if (hybrid)
      return hev__fail(err, HEV_ERR_INCONSISTENT,
                       "battery.energy_kWh: a %s hybrid needs a traction battery (give its nominal energy)",
                       hev__spec_str(s, HEV__K_ARCHITECTURE));
    return unused_keys(s, HEV__K_BAT_VOLTAGE, HEV__K_BAT_OVC - HEV__K_BAT_VOLTAGE + 1,
                       "the vehicle has no traction battery", "battery.energy_kWh is 0", err);
  }
  if (!hybrid)
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "battery.energy_kWh: a conventional vehicle has no traction battery (choose a hybrid architecture)");
  double soc0 = hev__spec_num(s, HEV__K_BAT_SOC0);
  if (!(hev__spec_num(s, HEV__K_BAT_SOC_MIN) < hev__spec_num(s, HEV__K_BAT_SOC_MAX)))
    return hev__fail(err, HEV_ERR_INCONSISTENT, "battery.soc_min: must be below battery.soc_max (%.10g), got %.10g",
                     hev__spec_num(s, HEV__K_BAT_SOC_MAX), hev__spec_num(s, HEV__K_BAT_SOC_MIN));
  if (soc0 < hev__spec_num(s, HEV__K_BAT_SOC_MIN) || soc0 > hev__spec_num(s, HEV__K_BAT_SOC_MAX))
    return hev__fail(err, HEV_ERR_INCONSISTENT,
                     "battery.initial_soc: must be within [battery.soc_min, battery.soc_max] = [%.10g, %.10g], got %.10g",
                     hev__spec_num(s, HEV__K_BAT_SOC_MIN), hev__spec_num(s, HEV__K_BAT_SOC_MAX), soc0);
  if ((st = control_valid(s, err))) return st;
  if ((st = derived_keys_in_range(s, HEV__K_BAT_CHEM, HEV__K_BAT_R0_CHG, err))) return st;
  if ((st = same_length(s, HEV__K_BAT_OCV_SOC, HEV__K_BAT_OCV_V, err)) ||
      (st = same_length(s, HEV__K_BAT_R0_SOC, HEV__K_BAT_R0_DIS, err)) ||
      (st = same_length(s, HEV__K_BAT_R0_SOC, HEV__K_BAT_R0_CHG, err)))
    return st;
  hev__battery_params bp;
  hev__spec_battery_params(s, &bp);
  return hev__battery_check(&bp, err);
}
