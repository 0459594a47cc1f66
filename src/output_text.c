/* Human-readable run summary: aligned "label  value unit" lines.
 * SPDX-License-Identifier: BSD-3-Clause */
#include "cli.h"

#define LABEL_WIDTH 20
#define VALUE_WIDTH 12

static void line_text(FILE *out, const char *label, const char *value) {
  fmt_pad(out, label, LABEL_WIDTH);
  fprintf(out, "  %s\n", value);
}

/* digits < 0: %g with -digits significant digits, else %f with digits decimals. */
static void line(FILE *out, const char *label, double value, int digits, const char *unit) {
  fmt_pad(out, label, LABEL_WIDTH);
  if (digits < 0)
    fprintf(out, "  %*.*g", VALUE_WIDTH, -digits, value);
  else
    fprintf(out, "  %*.*f", VALUE_WIDTH, digits, value);
  if (unit[0]) fprintf(out, " %s", unit);
  fputc('\n', out);
}

static const char *cs_status_text(int32_t status) {
  switch (status) {
  case HEV_CS_BALANCED: return "balanced";
  case HEV_CS_ALWAYS_CHARGES: return "not balanced: charges at every s";
  case HEV_CS_ALWAYS_DISCHARGES: return "not balanced: discharges at every s";
  case HEV_CS_JUMP: return "not balanced: delta SOC jumps across the tolerance";
  case HEV_CS_UNCONVERGED: return "not balanced: out of runs";
  default: return "off";
  }
}

void write_summary_text(FILE *out, const hev_summary *s, const char *vehicle, const char *cycle,
                        int charge_depleting) {
  line_text(out, "vehicle", vehicle);
  line_text(out, "cycle", cycle);
  line(out, "distance", s->distance_km, 3, "km");
  line(out, "duration", s->duration_s, 0, "s");
  line(out, "fuel", s->fuel_g, 1, "g");
  line(out, "fuel", s->fuel_l, 3, "l");
  line(out, "fuel consumption", s->fuel_l_per_100km, 3, "l/100 km");
  line(out, "CO2", s->co2_g, 1, "g");
  line(out, "CO2", s->co2_g_per_km, 2, "g/km");
  line(out, "wheel energy +", s->wheel_energy_pos_kWh, 3, "kWh");
  line(out, "wheel energy -", s->wheel_energy_neg_kWh, 3, "kWh");
  line(out, "ICE on time", s->ice_on_time_s, 0, "s");
  line(out, "ICE mean power", s->ice_mean_power_kW, 2, "kW");
  line(out, "ICE energy", s->ice_energy_kWh, 3, "kWh");
  line(out, "brake losses", s->loss_brakes_kWh, 3, "kWh");
  if (s->soc_start != 0.0 || s->soc_end != 0.0) {
    line(out, "SOC start", s->soc_start, 4, "");
    line(out, "SOC end", s->soc_end, 4, "");
    line(out, "battery change", s->storage_change_kWh, 3, "kWh");
  }
  line(out, "gear shifts", s->gear_shifts, 0, "");
  line(out, "deficit steps", s->trace_deficit_steps, 0, "");
  line(out, "audit residual", s->audit_residual_rel, -3, "");
  if (s->cs_runs > 0) { /* --cs: the search's outcome (its warnings say why when it did not balance) */
    line(out, "s_const", s->s_const, -6, "");
    line(out, "delta SOC", s->delta_soc, 5, "");
    line(out, "CS search runs", s->cs_runs, 0, "");
    line_text(out, "CS status", cs_status_text(s->cs_status));
  }
  if (charge_depleting) { /* --cd: the run split where the SoC reached the CS level */
    line(out, "CD range", s->cd_range_km, 3, s->cd_reached_cs_level ? "km (to the CS level)" : "km (CS level not reached)");
    line(out, "CD CO2", s->cd_co2_g, 1, "g");
    line(out, "CD battery dE", s->cd_delta_e_reess_Wh, 1, "Wh");
    if (s->cd_reached_cs_level) {
      line(out, "CS part distance", s->cs_part_distance_km, 3, "km");
      line(out, "CS part CO2", s->cs_part_co2_g, 1, "g");
      line(out, "CS part battery dE", s->cs_part_delta_e_reess_Wh, 1, "Wh");
    }
  }
}

void write_phases_text(FILE *out, const hev_phase_result *ph, int32_t n) {
  if (n <= 0) return;
  fprintf(out, "\n%-12s %5s %9s %9s %9s %10s %9s\n", "phase", "cycle", "km", "g/km", "l/100km", "dE Wh", "ICE on s");
  for (int32_t k = 0; k < n; k++)
    fprintf(out, "%-12s %5d %9.3f %9.2f %9.3f %10.1f %9.0f\n", ph[k].name, (int)ph[k].cycle_index + 1,
            ph[k].distance_km, ph[k].co2_g_per_km, ph[k].fuel_l_per_100km, ph[k].delta_e_reess_Wh, ph[k].ice_on_time_s);
}

static const char *regression_text(int32_t status) {
  switch (status) {
  case HEV_RCB_REGRESSION_OK: return "fitted";
  case HEV_RCB_REGRESSION_TOO_FEW: return "not possible: fewer than two runs in the SoC window";
  case HEV_RCB_REGRESSION_ONE_SIDED: return "not possible: the runs do not both charge and discharge";
  case HEV_RCB_REGRESSION_DEGENERATE: return "not possible: the runs' delta E do not spread";
  default: return "not run (no traction battery)";
  }
}

void write_procedure_text(FILE *out, const hev_procedure_result *r, const hev_phase_result *ph, int32_t n,
                          const char *vehicle, const char *cycle) {
  line_text(out, "vehicle", vehicle);
  line_text(out, "procedure", hev_procedure_name(r->procedure));
  line_text(out, "cycle", cycle);
  line(out, "CO2", r->co2_g_per_km, 2, "g/km");
  line(out, "fuel consumption", r->fuel_l_per_100km, 3, "l/100 km");
  line(out, "CO2", r->co2_g_per_mi, 1, "g/mi");
  line(out, "fuel economy", r->fuel_mpg, 1, "mpg (US)");
  if (r->procedure == HEV_PROCEDURE_PHEV_WLTP) {
    line(out, "CD cycles", r->cd_cycles, 0, "(confirmation included)");
    line(out, "CD range R_CDC", r->cd_range_km, 2, "km");
    line(out, "electric range", r->cd_electric_range_km, 2, "km (to the CS level)");
    line(out, "utility factor", r->uf_sum, 4, "");
    line(out, "CO2 CD", r->co2_cd_g_per_km, 2, "g/km");
    line(out, "CO2 CS", r->co2_cs_g_per_km, 2, "g/km (as weighted)");
    line(out, "EC weighted", r->ec_weighted_Wh_per_km, 1, "Wh/km (battery)");
    if (!r->cd_break_off_reached) line_text(out, "break-off", "not reached within max_cd_cycles");
  }
  line(out, "CS CO2 uncorrected", r->cs_co2_g_per_km, 2, "g/km");
  if (r->cs_hot_co2_g_per_km != r->cs_co2_g_per_km)
    line(out, "CS CO2 hot start", r->cs_hot_co2_g_per_km, 2, "g/km (the cold start costs the difference)");
  line(out, "CS battery dE", r->cs_delta_e_reess_Wh, 1, "Wh");
  line(out, "RCB criterion", r->rcb_criterion_percent, 3, "% of fuel energy");
  line(out, "RCB threshold", r->rcb_threshold_percent, 2, "%");
  line_text(out, "RCB correction", r->rcb_applies ? "applies (discharged beyond the threshold)" : "does not apply");
  line_text(out, "RCB regression", regression_text(r->rcb_regression_status));
  if (r->rcb_regression_status == HEV_RCB_REGRESSION_OK) {
    line(out, "K_CO2", r->rcb_k_co2_g_per_km_per_Wh, -4, "g/km/Wh");
    line(out, "CO2 regression", r->co2_rcb_regression_g_per_km, 2, "g/km");
  }
  line(out, "CO2 Willans", r->co2_rcb_willans_g_per_km, 2, "g/km");
  line(out, "CO2 balanced", r->co2_balanced_g_per_km, 2, "g/km");
  write_phases_text(out, ph, n);
}
