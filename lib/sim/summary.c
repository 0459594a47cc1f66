/* The summary of a run and its energy audit (docs/outputs.md):
 *   fuel energy = wheel energy + engine, clutch, gearbox, final-drive and
 *                 brake losses + auxiliary energy + storage change,
 * with the engine loss taken as fuel energy minus ICE brake work, so the
 * residual checks that the power flows of every step connect, component to
 * component, from the ICE shaft to the wheels.
 * SPDX-License-Identifier: BSD-3-Clause */
#include <math.h>
#include <string.h>

#include "sim/vehicle.h"

#define KWH 3.6e6
#define MIN_DISTANCE_M 1.0

void hev__vehicle_phase(const struct hev_vehicle *v, const hev__totals *from, const hev__totals *to,
                        hev_phase_result *out) {
  uint32_t size = out->struct_size;
  hev_phase_result p;
  memset(&p, 0, sizeof p);
  p.struct_size = size;
  p.t_start_s = from->time_s;
  p.t_end_s = to->time_s;
  double d_m = to->distance_m - from->distance_m;
  p.distance_km = d_m / 1000.0;
  p.fuel_g = to->fuel_g - from->fuel_g;
  p.co2_g = p.fuel_g * v->fuel->co2_g_per_g;
  int moved = d_m >= MIN_DISTANCE_M;
  p.co2_g_per_km = moved ? p.co2_g / p.distance_km : 0.0;
  p.fuel_l_per_100km = moved ? hev__fuel_l_per_100km(v->fuel, p.co2_g_per_km, v->fuel_density_kg_per_l) : 0.0;
  p.fuel_energy_J = to->fuel_energy_J - from->fuel_energy_J;
  p.delta_e_reess_Wh = (to->storage_J - from->storage_J) / 3600.0;
  p.ice_on_time_s = to->ice_on_s - from->ice_on_s;
  p.wheel_energy_pos_kWh = (to->wheel_pos_J - from->wheel_pos_J) / KWH;
  memcpy(out, &p, size < sizeof p ? size : sizeof p);
}

void hev__vehicle_summary(const struct hev_vehicle *v, hev_summary *out) {
  const hev__totals *t = &v->tot;
  hev_summary s;
  memset(&s, 0, sizeof s);
  s.struct_size = out->struct_size;
  s.n_steps = t->steps;
  s.trace_deficit_steps = t->deficit_steps;
  s.gear_shifts = t->gear_shifts;
  s.duration_s = t->time_s;
  s.distance_km = t->distance_m / 1000.0;
  s.fuel_g = t->fuel_g;
  s.co2_g = t->fuel_g * v->fuel->co2_g_per_g;
  /* Per-km figures need a distance: below 1 m they are reported as 0. */
  int moved = t->distance_m >= MIN_DISTANCE_M;
  s.co2_g_per_km = moved ? s.co2_g / s.distance_km : 0.0;
  s.fuel_l_per_100km = moved ? hev__fuel_l_per_100km(v->fuel, s.co2_g_per_km, v->fuel_density_kg_per_l) : 0.0;
  /* Fuel mass at the test-fuel density: the same litres as the GTR 15
   * Annex 7 l/100 km times the distance, because the fuel's CO2 per gram
   * is taken from that equation (docs/model/fuel.md). */
  s.fuel_l = t->fuel_g / (1000.0 * v->fuel_density_kg_per_l);
  s.fuel_energy_J = t->fuel_energy_J;
  s.wheel_energy_pos_kWh = t->wheel_pos_J / KWH;
  s.wheel_energy_neg_kWh = t->wheel_neg_J / KWH;
  s.deficit_energy_kWh = t->deficit_J / KWH;
  s.ice_on_time_s = t->ice_on_s;
  s.ice_mean_power_kW = t->ice_on_s > 0.0 ? t->ice_work_on_J / t->ice_on_s / 1000.0 : 0.0;
  s.ice_energy_kWh = t->ice_pos_J / KWH;
  double engine_J = t->fuel_energy_J - t->ice_work_J;
  s.loss_engine_kWh = engine_J / KWH;
  s.loss_clutch_kWh = t->clutch_J / KWH;
  s.loss_gearbox_kWh = t->gearbox_J / KWH;
  s.loss_final_drive_kWh = t->fd_J / KWH;
  s.loss_brakes_kWh = t->brake_J / KWH;
  s.aux_energy_kWh = t->aux_J / KWH;
  s.storage_change_kWh = t->storage_J / KWH;
  double out_J = t->wheel_net_J + engine_J + t->clutch_J + t->gearbox_J + t->fd_J + t->brake_J + t->aux_J +
                 t->em_J + t->battery_J + t->dcdc_J + t->storage_J;
  /* relative to the fuel energy; a run without fuel (all-electric): to the
   * energy that flows, the terms' magnitudes (a residual in joules would
   * read as relative) */
  double flow_J = fabs(t->wheel_net_J) + fabs(engine_J) + fabs(t->clutch_J) + fabs(t->gearbox_J) + fabs(t->fd_J) +
                  fabs(t->brake_J) + fabs(t->aux_J) + fabs(t->em_J) + fabs(t->battery_J) + fabs(t->dcdc_J) +
                  fabs(t->storage_J);
  double scale = fabs(t->fuel_energy_J) > 0.0 ? fabs(t->fuel_energy_J) : flow_J > 0.0 ? flow_J : 1.0;
  s.audit_residual_rel = (t->fuel_energy_J - out_J) / scale;
  s.soc_start = v->pt.hybrid ? v->soc0 : 0.0;
  s.soc_end = v->state.soc;
  s.delta_soc = s.soc_end - s.soc_start;
  s.delta_e_reess_Wh = t->storage_J / 3600.0;
  s.loss_em_kWh = t->em_J / KWH;
  s.loss_battery_kWh = t->battery_J / KWH;
  s.loss_dcdc_kWh = t->dcdc_J / KWH;
  s.s_const = v->pt.hybrid ? v->s_const : 0.0;
  s.ice_starts = t->ice_starts;
  s.cs_runs = v->cs_runs;
  s.cs_balanced = v->cs_balanced;
  s.control_overrides = t->control_overrides;
  _Static_assert(HEV__MODE_COUNT == sizeof s.time_mode_s / sizeof s.time_mode_s[0], "one time per enum hev_mode");
  for (int i = 0; i < HEV__MODE_COUNT; i++) s.time_mode_s[i] = t->time_mode_s[i];
  s.candidates = t->candidates;
  _Static_assert(sizeof s.time_supervisor_s == sizeof t->time_supervisor_s, "one time per supervisor state");
  _Static_assert(sizeof s.time_propulsion_s == sizeof t->time_propulsion_s, "one time per propulsion mode");
  memcpy(s.time_supervisor_s, t->time_supervisor_s, sizeof s.time_supervisor_s);
  memcpy(s.time_propulsion_s, t->time_propulsion_s, sizeof s.time_propulsion_s);
  s.repeats = v->repeats;
  if (v->charge_depleting) {
    /* the depleting part: up to the step that reached the CS level, or all */
    const hev__totals *cd = v->cd_active ? t : &v->cd_tot;
    double g_co2 = v->fuel->co2_g_per_g;
    s.cd_reached_cs_level = !v->cd_active;
    s.cd_range_km = cd->distance_m / 1000.0;
    s.cd_fuel_g = cd->fuel_g;
    s.cd_co2_g = cd->fuel_g * g_co2;
    s.cd_delta_e_reess_Wh = cd->storage_J / 3600.0;
    s.cs_part_distance_km = (t->distance_m - cd->distance_m) / 1000.0;
    s.cs_part_fuel_g = t->fuel_g - cd->fuel_g;
    s.cs_part_co2_g = s.cs_part_fuel_g * g_co2;
    s.cs_part_delta_e_reess_Wh = (t->storage_J - cd->storage_J) / 3600.0;
  }
  s.n_phases = v->drives * v->phases_per_drive;
  s.ice_start = v->ice_start;
  s.ice_start_temperature_C = v->ice_t0_C;
  s.integrator = v->integrator;
  s.ambient_C = v->pt.thermal.ambient_C;
  s.substeps = v->substeps;
  s.cs_status = v->cs_status;
  s.cs_s_lo = v->cs_s_lo;
  s.cs_delta_soc_lo = v->cs_g_lo;
  s.cs_s_hi = v->cs_s_hi;
  s.cs_delta_soc_hi = v->cs_g_hi;
  memcpy(out, &s, out->struct_size < sizeof s ? out->struct_size : sizeof s);
}
