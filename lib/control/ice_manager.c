/* The ICE manager (paper section 2.6.2, fig. 7), the ICE's on/off state and
 * its cold-start fuel factor (docs/model/control.md); the warm-up model is
 * integrated by the thermal network (lib/model/thermal.c).
 * SPDX-License-Identifier: BSD-3-Clause */
#include "control/supervisor.h"

#include <math.h>

void hev__ice_manage(const hev__ice_manager_params *p, const hev__sup_decision *sup, const hev__ice_state *ice,
                     double vehicle_speed_mps, double dt_s, hev__ice_decision *d) {
  int32_t on = ice->on != 0;
  /* Every test is written so that a NaN keeps the ICE on (the safe side). */
  int32_t cold = !(ice->temperature_C >= p->warm_temperature_C);
  d->warming_up = cold && (on || !p->warm_up_only_when_on);
  int32_t force = d->warming_up                                 /* fig. 7: warm-up */
                  || !sup->allow_ice_off                        /* a supervisor choice */
                  || !(vehicle_speed_mps <= p->ep_max_speed_mps); /* speed limit of electric drive */
  if (on)
    force = force || !(ice->time_in_state_s >= p->min_on_time_s) /* minimum activation time */
            || !(ice->speed_rpm <= p->off_max_ice_speed_rpm);    /* spinning too fast to be switched off */
  d->keep_ice_active = force;
  d->consider_switching_off_ice = !force;
  /* The symmetric rule: an ICE just stopped stays off for min_off_time_s,
   * unless one of the reasons above forces it on. */
  d->keep_ice_off = !on && !force && !(ice->time_in_state_s >= p->min_off_time_s);
  d->allow_ice_off = !force;
  d->allow_ice_on = force || (sup->allow_ice_on && !d->keep_ice_off && (on || !p->start_only_when_forced));
  /* No unphysical jump of ICE power: it rises at most by the rate over the
   * step from the last step's power (from 0 when it was off: a start begins
   * at zero). It may fall at once (the throttle closes, the fuel is cut). A
   * limit or a step that is not finite and > 0 restricts nothing. */
  double step = p->max_power_rate_W_per_s * dt_s;
  double last = on && isfinite(ice->power_W) && ice->power_W > 0.0 ? ice->power_W : 0.0;
  int limited = p->max_power_rate_W_per_s > 0.0 && isfinite(step) && step > 0.0;
  d->power_max_W = limited ? last + step : INFINITY;
  /* the warm-up demand (docs/model/control.md section 2) */
  d->power_min_W = d->warming_up && p->warm_up_min_power_W > 0.0 ? hev__fmin(p->warm_up_min_power_W, d->power_max_W)
                                                                 : -INFINITY;
}

void hev__ice_state_advance(hev__ice_state *ice, int32_t on, double dt_s, double speed_rpm, int32_t *starts) {
  on = on != 0;
  double step = dt_s > 0.0 && isfinite(dt_s) ? dt_s : 0.0;
  if (on != (ice->on != 0)) {
    if (on && starts) (*starts)++;
    ice->on = on;
    ice->time_in_state_s = step;
  } else {
    ice->on = on;
    ice->time_in_state_s += step;
  }
  ice->speed_rpm = speed_rpm;
}

static double finite_or(double x, double fallback) { return isfinite(x) ? x : fallback; }

/* eta(T) of the cold-start model, in (0, 1]. */
static double cold_efficiency(const hev__ice_thermal *t, double T) {
  double eta = 1.0 - exp(-(T - t->eff_offset_C) / t->eff_lag_K);
  double lo = t->eff_min > 0.0 && t->eff_min <= 1.0 ? t->eff_min : 1.0;
  return eta > lo ? (eta < 1.0 ? eta : 1.0) : lo;
}

double hev__ice_cold_fuel_factor(const hev__ice_thermal *t, double temperature_C) {
  double thermostat = finite_or(t->thermostat_C, HEV__ICE_THERMAL_THERMOSTAT_C);
  if (!(t->eff_lag_K > 0.0) || !isfinite(t->eff_lag_K) || !isfinite(t->eff_offset_C)) return 1.0;
  double T = isnan(temperature_C) ? finite_or(t->ambient_C, HEV__ICE_THERMAL_AMBIENT_C) : temperature_C;
  if (T >= thermostat) return 1.0; /* the warm map */
  return cold_efficiency(t, thermostat) / cold_efficiency(t, T);
}
