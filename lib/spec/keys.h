/* The one table of parameter keys. It serves the JSON reader, the
 * hev_spec_set* setters, the CLI's --set, hev_param_info (and so the
 * Python binding and `hevsim params`). docs/vehicle-file.md documents
 * every key; a test checks that it names each one.
 *
 * Each row is one of
 *   NUM(id, name, unit, default, min, max, flags, text)      a number
 *   CHO(id, name, choices, default, text)                    a word from choices
 *   STR(id, name, default, text)                             free text
 *   ARR(id, name, unit, min, max, minlen, maxlen, default, text)  numbers
 * A NUM default of HEV__DERIVED means "derived from other keys"; the text
 * says how and lib/spec/defaults.c computes it.
 * flags: HEV__MINX / HEV__MAXX make the bound exclusive; HEV__INT asks for
 * a whole number.
 * SPDX-License-Identifier: BSD-3-Clause */
#ifndef HEV_SPEC_KEYS_H
#define HEV_SPEC_KEYS_H

#include "core/core.h"

#define HEV__DERIVED (-1.0e300)
#define HEV__MINX 1
#define HEV__MAXX 2
#define HEV__INT 4 /* a whole number */

/* clang-format off */
/* The keys of one electric machine position (paper section 2.4.1). */
#define HEV__EM_KEYS(NUM, ARR, P, pos) \
  NUM(EM_##P##_POWER, "em." pos ".rated_power_kW", "kW", 0.0, 0.0, 1000.0, 0, \
      "Rated (peak) mechanical power of the electric machine at position " pos " (for p4f/p4r: the wheel machines of the axle together); 0: no machine there.") \
  NUM(EM_##P##_TORQUE, "em." pos ".max_torque_Nm", "N*m", HEV__DERIVED, 0.0, 10000.0, HEV__MINX, \
      "Maximum torque of the machine at " pos " (machine side); base speed = rated power / max torque. Default (an estimate: a 4:1 constant-power speed range, typical of traction PM machines): rated power over a base speed of a quarter of the maximum speed.") \
  NUM(EM_##P##_SPEED, "em." pos ".max_speed_rpm", "rpm", 12000.0, 100.0, 50000.0, 0, \
      "Maximum speed of the machine at " pos " (machine side).") \
  NUM(EM_##P##_REDUCTION, "em." pos ".reduction", "1", 1.0, 0.05, 50.0, 0, \
      "Speed ratio machine / shaft of the machine at " pos " (belt or gear between the machine and its shaft; a P0 belt is typically 2.5 to 3, give it: the default 1 assumes none).") \
  NUM(EM_##P##_COUPLING, "em." pos ".coupling_efficiency", "1", 1.0, 0.5, 1.0, 0, \
      "Efficiency of the belt or gear between the machine at " pos " and its shaft, both directions (1: included in the map).") \
  NUM(EM_##P##_MOTOR_POWER, "em." pos ".max_motor_power_kW", "kW", HEV__DERIVED, 0.0, 1000.0, HEV__MINX, \
      "Motoring power limit of the machine at " pos " (paper section 3.3.2: a mild hybrid assists with about a quarter of its regenerating power). Default: the rated power.") \
  NUM(EM_##P##_GEN_POWER, "em." pos ".max_generator_power_kW", "kW", HEV__DERIVED, 0.0, 1000.0, HEV__MINX, \
      "Generating power limit (magnitude) of the machine at " pos ". Default: the rated power.") \
  NUM(EM_##P##_PEAK_EFF, "em." pos ".peak_efficiency", "1", HEV__DERIVED, 0.5, 0.999, 0, \
      "Peak efficiency (inverter included) the default map of the machine at " pos " is scaled to. Default: from the rated power by the public rule of docs/model/em.md.") \
  ARR(EM_##P##_MAP_SPEED, "em." pos ".map.speed_rpm", "rpm", 0.0, 50000.0, 2, 256, "default map", \
      "Speed axis of a user efficiency map of the machine at " pos " (strictly increasing). Give all three map keys, or none.") \
  ARR(EM_##P##_MAP_TORQUE, "em." pos ".map.torque_Nm", "N*m", -10000.0, 10000.0, 2, 256, "default map", \
      "Torque axis of the user map at " pos " (strictly increasing; torques >= 0 only are mirrored for generating).") \
  ARR(EM_##P##_MAP_EFF, "em." pos ".map.efficiency", "1", 0.0, 1.0, 4, 65536, "default map", \
      "Efficiency of the user map at " pos " (inverter included), row by row: speed i, torque j at index i * n_torque + j; each in (0, 1].")

#define HEV__EM_ALL(NUM, ARR) \
  HEV__EM_KEYS(NUM, ARR, P0, "p0") HEV__EM_KEYS(NUM, ARR, P1, "p1") HEV__EM_KEYS(NUM, ARR, P2, "p2") \
  HEV__EM_KEYS(NUM, ARR, P2_PLA, "p2_pla") HEV__EM_KEYS(NUM, ARR, P3F, "p3f") HEV__EM_KEYS(NUM, ARR, P3R, "p3r") \
  HEV__EM_KEYS(NUM, ARR, P4F, "p4f") HEV__EM_KEYS(NUM, ARR, P4R, "p4r")

#define HEV__KEYS(NUM, CHO, STR, ARR) \
  STR(NAME, "name", "", \
      "Free text naming the vehicle; reported, never interpreted.") \
  STR(DESCRIPTION, "description", "", \
      "One line describing the vehicle and the sources of its data.") \
  CHO(ARCHITECTURE, "architecture", "conventional|parallel|series|series_parallel|power_split", "conventional", \
      "Powertrain architecture (paper section 2.3).") \
  NUM(MASS, "mass_kg", "kg", 1500.0, 50.0, 60000.0, 0, \
      "Test mass of the vehicle (WLTP TM_L/TM_H or the EPA equivalent test weight), m_v of eqs. A3-A4.") \
  NUM(ROTATING_MASS_FRACTION, "rotating_mass_fraction", "1", 0.03, 0.0, 0.5, 0, \
      "Inertia of the rotating parts as a fraction of mass_kg (I_r of eq. A3): 0.03 in normal operation, 0.015 on a 2WD chassis dynamometer (Regulation (EU) 2017/1151; GTR 15 Annex 4).") \
  NUM(F0, "roadload.f0_N", "N", 120.0, 0.0, 5000.0, 0, \
      "Road-load coefficient F0 of eq. A2 (WLTP f0).") \
  NUM(F1, "roadload.f1_N_per_kmh", "N/(km/h)", 0.30, -10.0, 10.0, 0, \
      "Road-load coefficient F1 of eq. A2 (WLTP f1), per km/h.") \
  NUM(F2, "roadload.f2_N_per_kmh2", "N/(km/h)^2", 0.035, 0.0, 2.0, 0, \
      "Road-load coefficient F2 of eq. A2 (WLTP f2), per (km/h)^2.") \
  NUM(WHEEL_RADIUS, "wheel.radius_m", "m", 0.31, 0.1, 1.5, 0, \
      "Dynamic rolling radius of the driven wheels.") \
  CHO(FUEL, "fuel.type", "petrol_e10|petrol_e5|petrol_e0|diesel_b7|diesel_b5|diesel_b0|lpg", "petrol_e10", \
      "Fuel: sets the lower heating value, the CO2 per gram of fuel and the GTR 15 Annex 7 fuel-consumption equation (docs/model/fuel.md).") \
  NUM(FUEL_DENSITY, "fuel.density_kg_per_l", "kg/l", HEV__DERIVED, 0.4, 1.2, 0, \
      "Test-fuel density used for l/100 km (GTR 15 Annex 7 para. 6). Default: the reference fuel's (docs/model/fuel.md).") \
  CHO(ICE_FAMILY, "ice.family", "si|atkinson|diesel", "derived", \
      "Family of the default normalised fuel map. Default: diesel for diesel fuels, else si.") \
  CHO(ICE_ASPIRATION, "ice.aspiration", "natural|charged", "natural", \
      "Natural aspiration or pressure charging: selects the Willans factor of the charge-balance correction (docs/procedures.md).") \
  NUM(ICE_POWER, "ice.rated_power_kW", "kW", 100.0, 1.0, 2000.0, 0, \
      "Rated (maximum) brake power of the ICE.") \
  NUM(ICE_RATED_SPEED, "ice.rated_speed_rpm", "rpm", 5500.0, 1000.0, 20000.0, 0, \
      "ICE speed at rated power.") \
  NUM(ICE_IDLE_SPEED, "ice.idle_speed_rpm", "rpm", 800.0, 300.0, 3000.0, 0, \
      "ICE idle speed; must be below ice.rated_speed_rpm.") \
  NUM(ICE_MAX_SPEED, "ice.max_speed_rpm", "rpm", HEV__DERIVED, 1000.0, 25000.0, 0, \
      "Highest ICE speed; at least ice.rated_speed_rpm. Default: 1.1 x ice.rated_speed_rpm.") \
  NUM(ICE_PEAK_EFF, "ice.peak_efficiency", "1", HEV__DERIVED, 0.05, 0.6, 0, \
      "Peak brake efficiency the default fuel map is scaled to. Default by ice.family: si 0.37, atkinson 0.40, diesel 0.41 (docs/model/ice.md gives the public figures behind them). Ignored with a user fuel map.") \
  NUM(ICE_CUTOFF_SPEED, "ice.fuel_cutoff_speed_rpm", "rpm", 1100.0, 0.0, 25000.0, 0, \
      "Lowest ICE speed at which fuel is cut off in overrun; below it the clutch opens and the ICE idles.") \
  ARR(ICE_MAP_SPEED, "ice.fuel_map.speed_rpm", "rpm", 0.0, 25000.0, 2, 256, "default map", \
      "Speed axis of a user fuel map (strictly increasing). Give all three ice.fuel_map keys, or none.") \
  ARR(ICE_MAP_TORQUE, "ice.fuel_map.torque_Nm", "N*m", -5000.0, 20000.0, 2, 256, "default map", \
      "Torque axis of a user fuel map (strictly increasing).") \
  ARR(ICE_MAP_FUEL, "ice.fuel_map.fuel_g_per_s", "g/s", 0.0, 1000.0, 4, 65536, "default map", \
      "Fuel rate of a user map, row by row: speed i, torque j at index i * n_torque + j.") \
  ARR(ICE_FL_SPEED, "ice.full_load.speed_rpm", "rpm", 0.0, 25000.0, 2, 256, "default curve", \
      "Speed points of a user full-load curve (strictly increasing). Give both ice.full_load keys, or none.") \
  ARR(ICE_FL_TORQUE, "ice.full_load.torque_Nm", "N*m", 0.0, 20000.0, 2, 256, "default curve", \
      "Maximum brake torque at each ice.full_load.speed_rpm point.") \
  ARR(GEAR_RATIOS, "gearbox.ratios", "1", 0.2, 25.0, 1, 16, "[3.62, 2.12, 1.39, 1.03, 0.81, 0.67]", \
      "Gear ratios (input speed / output speed), first gear first, strictly decreasing.") \
  NUM(GEAR_EFF, "gearbox.efficiency", "1", 0.96, 0.5, 1.0, 0, \
      "Gearbox efficiency, the same in both directions of power flow.") \
  NUM(GEAR_SHIFT_MIN, "gearbox.shift_min_speed_rpm", "rpm", 1150.0, 0.0, 25000.0, 0, \
      "Lowest ICE speed in an engaged gear while driving (gear-selection rule, docs/model/driveline.md).") \
  NUM(GEAR_RESERVE, "gearbox.torque_reserve", "1", 0.10, 0.0, 0.9, 0, \
      "Fraction of the full-load torque a gear must leave unused to be chosen while another gear can do with it (gear-selection rule).") \
  CHO(GEAR_SELECTION, "gearbox.selection", "candidates|rule", "candidates", \
      "How a step's gear is chosen: candidates, every admissible gear is a candidate and the optimiser chooses; rule, the gear-selection rule alone picks one before the optimiser (the paper's section 2.4.2; faster, docs/model/driveline.md). Only where the ICE drives through the gearbox (conventional, parallel, series_parallel).") \
  NUM(CLUTCH_LAUNCH, "clutch.launch_speed_rpm", "rpm", 1300.0, 0.0, 25000.0, 0, \
      "ICE speed while the launch clutch slips in first gear.") \
  CHO(CLUTCH_DISCONNECT, "clutch.disconnect", "yes|no", "yes", \
      "Whether a clutch can separate the ICE (with P0/P1) from P2 and the gearbox: without one a P2 machine cannot drive with the ICE stopped, and a series-parallel drive cannot run in series (docs/model/layout.md).") \
  NUM(FD_RATIO, "final_drive.ratio", "1", 3.94, 0.5, 25.0, 0, \
      "Final-drive ratio (input speed / wheel speed).") \
  NUM(FD_EFF, "final_drive.efficiency", "1", 0.98, 0.5, 1.0, 0, \
      "Final-drive efficiency, the same in both directions of power flow.") \
  NUM(LV_LOAD, "lv.load_W", "W", 300.0, 0.0, 10000.0, 0, \
      "Constant low-voltage electrical load (paper appendix B.2: 250-500 W observed).") \
  NUM(ALT_EFF, "alternator.efficiency", "1", 0.67, 0.2, 1.0, HEV__MINX, \
      "Efficiency from ICE shaft to the low-voltage bus of a conventional vehicle (0.67: the fixed WLTP value, GTR 15 Annex 6 App. 2 para. 4.5).") \
  NUM(DCDC_EFF, "eps.dcdc_efficiency", "1", 0.925, 0.5, 1.0, HEV__MINX, \
      "Efficiency of the DC/DC converter between the HV bus and the LV system of a hybrid (eq. A6; 92.5 %: paper appendix B.1).") \
  NUM(HV_AUX, "eps.hv_aux_W", "W", 0.0, 0.0, 50000.0, 0, \
      "Constant load of the HV auxiliaries (electric heater, A/C compressor) on the HV bus, P_HV_LOADS of eq. 7.") \
  NUM(PLA_RATIO, "planetary.ratio", "1", 2.6, 1.05, 10.0, 0, \
      "Fundamental ratio tau = Z_ring / Z_sun of the power-split planetary gear set (eqs. 5-6); 2.6 = 78/30.") \
  NUM(PLA_SUN_RED, "planetary.sun_reduction", "1", 1.0, 0.05, 20.0, 0, \
      "Speed ratio w_machine / w_sun between the P2_pla machine and the sun gear. The paper's r_gear of eq. 5 is a torque factor: this key is 1 / r_gear, so that speed and torque stay power-consistent.") \
  CHO(BAT_CHEM, "battery.chemistry", "nmc|lfp|nimh", "nmc", \
      "Cell chemistry of the traction battery: sets the default OCV and R0 curves and the cell limits (docs/model/battery.md).") \
  NUM(BAT_ENERGY, "battery.energy_kWh", "kWh", 0.0, 0.0, 500.0, 0, \
      "Nominal energy of the traction battery; 0: no traction battery. With battery.nominal_voltage_V it sizes the cells when they are not given.") \
  NUM(BAT_VOLTAGE, "battery.nominal_voltage_V", "V", 300.0, 6.0, 1500.0, 0, \
      "Nominal pack voltage; sets battery.cells_series when it is not given.") \
  NUM(BAT_SERIES, "battery.cells_series", "1", HEV__DERIVED, 1.0, 2000.0, HEV__INT, \
      "Cells in series (eq. A7-A9). Default: battery.nominal_voltage_V over the chemistry's nominal cell voltage (NMC 3.68 V, LFP 3.2 V, NiMH 1.2 V), rounded.") \
  NUM(BAT_PARALLEL, "battery.cells_parallel", "1", 1.0, 1.0, 1000.0, HEV__INT, \
      "Cells (strings) in parallel (eq. A7, A10).") \
  NUM(BAT_CELL_AH, "battery.cell_capacity_Ah", "Ah", HEV__DERIVED, 0.001, 2000.0, 0, \
      "Capacity of one cell, Q_bat of eq. 8 per cell. Default: battery.energy_kWh over (cells in series x parallel x nominal cell voltage).") \
  NUM(BAT_SOC0, "battery.initial_soc", "1", 0.6, 0.0, 1.0, 0, \
      "State of charge at the start of a run.") \
  NUM(BAT_SOC_MIN, "battery.soc_min", "1", 0.2, 0.0, 1.0, 0, \
      "Lowest state of charge the battery may reach.") \
  NUM(BAT_SOC_MAX, "battery.soc_max", "1", 0.9, 0.0, 1.0, 0, \
      "Highest state of charge the battery may reach.") \
  NUM(BAT_COULOMB, "battery.coulombic_efficiency", "1", HEV__DERIVED, 0.5, 1.0, 0, \
      "Coulombic (charging) efficiency eta_c of eq. 8. Default: the chemistry's source value (NMC and LFP 1, as the paper says it is often assumed; NiMH 0.905).") \
  NUM(BAT_VMIN, "battery.cell_voltage_min_V", "V", HEV__DERIVED, 0.1, 2000.0, 0, \
      "Lowest cell terminal voltage. Default: the chemistry's (docs/model/battery.md).") \
  NUM(BAT_VMAX, "battery.cell_voltage_max_V", "V", HEV__DERIVED, 0.1, 2000.0, 0, \
      "Highest cell terminal voltage. Default: the chemistry's.") \
  NUM(BAT_IMAX_DIS, "battery.cell_current_max_discharge_A", "A", HEV__DERIVED, 0.0, 10000.0, HEV__MINX, \
      "Largest cell discharge current. Default: the chemistry's C-rate times the cell capacity.") \
  NUM(BAT_IMAX_CHG, "battery.cell_current_max_charge_A", "A", HEV__DERIVED, 0.0, 10000.0, HEV__MINX, \
      "Largest cell charge current (magnitude). Default: the chemistry's C-rate times the cell capacity.") \
  NUM(BAT_PMAX_DIS, "battery.power_max_discharge_kW", "kW", 0.0, 0.0, 5000.0, 0, \
      "Pack discharge power limit (a BMS limit); 0: none beyond voltage and current.") \
  NUM(BAT_PMAX_CHG, "battery.power_max_charge_kW", "kW", 0.0, 0.0, 5000.0, 0, \
      "Pack charge power limit (magnitude); 0: none beyond voltage and current.") \
  NUM(BAT_R0_FACTOR, "battery.r0_factor", "1", 1.0, 0.01, 100.0, 0, \
      "Factor on the R0 curves in force, default or user (for calibration to a measured pack; HEV power cells have lower R0 than the energy cells behind the NMC and LFP defaults, docs/model/battery.md).") \
  ARR(BAT_OCV_SOC, "battery.ocv.soc", "1", 0.0, 1.0, 2, 1024, "chemistry default", \
      "SoC points of a user OCV curve per cell (strictly increasing). Give both battery.ocv keys, or none.") \
  ARR(BAT_OCV_V, "battery.ocv.voltage_V", "V", 0.0, 2000.0, 2, 1024, "chemistry default", \
      "Cell open-circuit voltage at each battery.ocv.soc point (> 0, non-decreasing with SoC).") \
  ARR(BAT_R0_SOC, "battery.r0.soc", "1", 0.0, 1.0, 2, 1024, "chemistry default", \
      "SoC points of user R0 curves per cell (strictly increasing). Give it with battery.r0.discharge_ohm (battery.r0.charge_ohm is optional: without it charging uses the discharge resistance).") \
  ARR(BAT_R0_DIS, "battery.r0.discharge_ohm", "ohm", 0.0, 100.0, 2, 1024, "chemistry default", \
      "Cell internal resistance when discharging at each battery.r0.soc point (> 0).") \
  ARR(BAT_R0_CHG, "battery.r0.charge_ohm", "ohm", 0.0, 100.0, 2, 1024, "chemistry default", \
      "Cell internal resistance when charging at each battery.r0.soc point (> 0).") \
  CHO(BAT_OVC, "battery.off_vehicle_charging", "yes|no", "no", \
      "Whether the traction battery is charged from the mains (an off-vehicle charging, plug-in hybrid): the phev-wltp procedure weights its charge-depleting test by the utility factor, which the regulation gives such vehicles only (GTR 15 Annex 8 para. 4.2.1; docs/procedures.md).") \
  NUM(ECMS_S, "ecms.s_const", "1", 2.5, 0.05, 50.0, 0, \
      "Constant equivalence factor s_const of eq. 11; a charge-sustaining run (hevsim run --cs) searches it.") \
  NUM(ECMS_SOC_TARGET, "ecms.soc_target", "1", HEV__DERIVED, 0.0, 1.0, 0, \
      "SoC_target of eq. 12. Default: battery.initial_soc.") \
  NUM(ECMS_DSOC, "ecms.delta_soc", "1", 0.1, 0.001, 1.0, 0, \
      "dSoC of eq. 12: the SoC deviation at which s has changed by delta_p.") \
  NUM(ECMS_K, "ecms.k", "1", 3.0, 1.0, 9.0, 0, \
      "Exponent k of eq. 12 (applied sign-preserving, docs/model/ecms.md).") \
  NUM(ECMS_DP, "ecms.delta_p", "1", 1.0, 0.0, 10.0, 0, \
      "delta_p of eq. 12: relative change of s at a deviation of delta_soc.") \
  NUM(ECMS_SMIN, "ecms.s_min", "1", 0.1, 0.001, 50.0, 0, \
      "Lowest s (clamp of eqs. 11-12).") \
  NUM(ECMS_SMAX, "ecms.s_max", "1", 20.0, 0.001, 1000.0, 0, \
      "Highest s (clamp of eqs. 11-12).") \
  NUM(CTRL_ICE_POWERS, "control.ice_power_levels", "1", 41.0, 3.0, 201.0, HEV__INT, \
      "ICE power (or torque) levels from 0 to full load per ICE speed or gear in the candidate grid (paper section 2.4.2: the resolution is a compromise of accuracy and computation).") \
  NUM(CTRL_ICE_SPEEDS, "control.ice_speeds", "1", HEV__DERIVED, 2.0, 64.0, HEV__INT, \
      "ICE speeds from idle to rated speed in the candidate grid of series and power-split modes. Default: 25 for a power split, 12 otherwise (the grid-convergence study of docs/model/hybrid.md).") \
  NUM(CTRL_CS_MEMO, "control.cs_memo_MiB", "MiB", 64.0, 0.0, 2048.0, HEV__INT, \
      "Most memory a charge-sustaining search, or a test procedure, keeps of its candidates for its later runs (docs/model/hybrid.md, the search's memo): address space, of which a cycle uses what it needs (2 to 19 MiB for the presets on US06, WLTC and the WLTP procedure); the steps beyond it are costed in full. 0: no memo. The results do not depend on it.") \
  NUM(SUP_MAX_EP, "supervisor.max_ep_kW", "kW", HEV__DERIVED, 0.0, 5000.0, 0, \
      "MAX_EP of fig. 6: highest motive power for electric propulsion. Default: the rated power of the machines that drive in electric mode.") \
  NUM(SUP_MAX_NO_EA, "supervisor.max_no_ea_kW", "kW", HEV__DERIVED, 0.0, 5000.0, 0, \
      "MAX_NO_EA of fig. 6: highest motive power without electric assist. Default: ice.rated_power_kW.") \
  NUM(SUP_MAX_EA, "supervisor.max_ea_kW", "kW", HEV__DERIVED, 0.0, 10000.0, 0, \
      "MAX_EA of fig. 6: highest motive power with electric assist. Default: ice.rated_power_kW plus the rated power of every propulsion machine.") \
  NUM(SUP_SOC_INF, "supervisor.soc_inf", "1", HEV__DERIVED, 0.0, 1.0, 0, \
      "SoC_INF of fig. 6 (below it: aggressive recovery). Default: ecms.soc_target - 2 ecms.delta_soc, within the battery window.") \
  NUM(SUP_SOC_MIN, "supervisor.soc_min", "1", HEV__DERIVED, 0.0, 1.0, 0, \
      "SoC_MIN of fig. 6 (lower end of the normal swing). Default: ecms.soc_target - ecms.delta_soc, within the battery window.") \
  NUM(SUP_SOC_MAX, "supervisor.soc_max", "1", HEV__DERIVED, 0.0, 1.0, 0, \
      "SoC_MAX of fig. 6 (upper end of the normal swing). Default: ecms.soc_target + ecms.delta_soc, within the battery window.") \
  NUM(SUP_SOC_SUP, "supervisor.soc_sup", "1", HEV__DERIVED, 0.0, 1.0, 0, \
      "SoC_SUP of fig. 6 (above it: no charging). Default: ecms.soc_target + 2 ecms.delta_soc, within the battery window.") \
  NUM(SUP_EA_SOC, "supervisor.ea_min_soc", "1", 0.0, 0.0, 1.0, 0, \
      "Mild hybrids (paper section 3.3.2): electric assist only at or above this SoC; 0: no such rule.") \
  NUM(SUP_EA_POWER, "supervisor.ea_min_power_kW", "kW", 0.0, 0.0, 5000.0, 0, \
      "Mild hybrids: electric assist only at or above this motive power; 0: no such rule.") \
  NUM(ICEM_WARM, "ice_manager.warm_temperature_C", "degC", 70.0, -50.0, 150.0, 0, \
      "Below this ICE temperature the ICE must run to warm up (fig. 7; 70 degC: the EU RDE cold-start end, docs/model/control.md).") \
  NUM(ICEM_MIN_ON, "ice_manager.min_on_time_s", "s", 4.0, 0.0, 600.0, 0, \
      "Once started the ICE runs at least this long (4 s: CO2MPAS, docs/model/control.md).") \
  NUM(ICEM_MIN_OFF, "ice_manager.min_off_time_s", "s", 2.0, 0.0, 600.0, 0, \
      "Once stopped the ICE stays off at least this long unless something forces it on (estimate).") \
  NUM(ICEM_EP_SPEED, "ice_manager.ep_max_speed_kmh", "km/h", 130.0, 0.0, 400.0, 0, \
      "Above this vehicle speed the ICE must run (electric-drive speed limit; estimate).") \
  NUM(ICEM_OFF_RPM, "ice_manager.off_max_ice_speed_rpm", "rpm", 3000.0, 0.0, 25000.0, 0, \
      "The ICE may only be switched off at or below this speed (fig. 7; estimate).") \
  NUM(ICEM_RATE, "ice_manager.max_power_rate_per_s", "1/s", 0.5, 0.0, 100.0, 0, \
      "Largest rise of ICE brake power from one step to the next, per second of the step, as a fraction of ice.rated_power_kW (from 0 at a start; it may fall at once): candidates beyond it are not admitted, so the optimiser makes no unphysical jump unless nothing else is feasible (counted in control_overrides). 0: no limit. 0.5 (full load in 2 s) is an estimate.") \
  NUM(ICEM_WARM_POWER, "ice_manager.warm_up_min_power_fraction", "1", 0.1, 0.0, 1.0, 0, \
      "The warm-up demand: while the ICE warms up (fig. 7) it runs at a brake power of at least this fraction of ice.rated_power_kW (within the power rate limit), so that it warms under load instead of idling (docs/model/control.md section 2; 0.1 is an estimate). 0: none.") \
  NUM(AMBIENT, "ambient_C", "degC", 23.0, -40.0, 60.0, 0, \
      "Ambient temperature (23 degC: the WLTP test temperature), at most ice.thermal.thermostat_C.") \
  NUM(ICE_T0, "ice.initial_temperature_C", "degC", HEV__DERIVED, -40.0, 150.0, 0, \
      "ICE temperature at the start of a run, at most ice.thermal.thermostat_C. Default: the run's ambient (ambient_C, unless the run gives its own: hev_run_options.ambient_C, --ambient; a cold start, the WLTP type 1 test).") \
  NUM(ICE_HEATCAP, "ice.thermal.heat_capacity_kJ_per_K", "kJ/K", 30.0, 1.0, 1000.0, 0, \
      "Heat capacity of the lumped warm-up model of the ICE (docs/model/control.md).") \
  NUM(ICE_HEATFRAC, "ice.thermal.heat_fraction", "1", 0.35, 0.0, 1.0, 0, \
      "Share of the ICE's losses (fuel minus brake power) that heats the lumped model.") \
  NUM(ICE_COND, "ice.thermal.conductance_W_per_K", "W/K", 10.0, 0.0, 10000.0, 0, \
      "Heat conductance from the ICE to ambient.") \
  NUM(ICE_THERMOSTAT, "ice.thermal.thermostat_C", "degC", 90.0, 20.0, 150.0, 0, \
      "Temperature the thermostat holds the warm ICE at.") \
  NUM(ICE_EFF_LAG, "ice.thermal.efficiency_lag_K", "K", 25.0, 0.0, 200.0, 0, \
      "Cold-start efficiency: the ICE's efficiency is its map's times eta(T) / eta(thermostat), eta(T) = max(efficiency_min, 1 - exp(-(T - efficiency_offset_C) / efficiency_lag_K)); the exponential form and its defaults are FASTSim-hot's (docs/model/control.md). 0: no cold-start penalty.") \
  NUM(ICE_EFF_OFFSET, "ice.thermal.efficiency_offset_C", "degC", 0.0, -50.0, 100.0, 0, \
      "Temperature at which the cold-start model's eta(T) reaches efficiency_min (its offset).") \
  NUM(ICE_EFF_MIN, "ice.thermal.efficiency_min", "1", 0.2, 0.05, 1.0, 0, \
      "Least eta(T) of the cold-start model.") \
  NUM(BAT_HEATCAP, "battery.thermal.heat_capacity_kJ_per_K", "kJ/K", HEV__DERIVED, 0.01, 10000.0, 0, \
      "Heat capacity of the traction battery's lumped thermal node (docs/model/thermal.md). Default (an estimate): 1 kJ/(kg K) times a pack mass of 15 kg + 10 kg per kWh of battery.energy_kWh.") \
  NUM(BAT_COND, "battery.thermal.conductance_W_per_K", "W/K", 15.0, 0.0, 10000.0, 0, \
      "Heat conductance from the battery to what cools it (battery.thermal.cooling); 15 W/K, forced air, is an estimate.") \
  CHO(BAT_COOLING, "battery.thermal.cooling", "ambient|coolant", "ambient", \
      "What cools the battery: ambient air at the run's ambient temperature, or a coolant loop held at battery.thermal.coolant_C.") \
  NUM(BAT_COOLANT, "battery.thermal.coolant_C", "degC", 25.0, -40.0, 80.0, 0, \
      "Temperature of the battery's coolant loop (battery.thermal.cooling coolant).") \
  NUM(BAT_EA, "battery.thermal.activation_energy_kJ_per_mol", "kJ/mol", 20.0, 0.0, 100.0, 0, \
      "R0's temperature dependence: R0(SoC, T) = R0(SoC) exp(Ea / R_gas (1/T - 1/T_ref)) (Arrhenius). 20 kJ/mol lies between the 13 to 17 kJ/mol of the Sony LFP cell behind the lfp default and the 28 kJ/mol of the Saft Li-ion cell of ADVISOR (docs/model/thermal.md). 0: R0 does not depend on temperature.") \
  NUM(BAT_TREF, "battery.thermal.reference_C", "degC", 25.0, -40.0, 80.0, 0, \
      "Temperature T_ref at which the R0 curves hold (the default curves: 25 degC).") \
  NUM(BAT_T0, "battery.initial_temperature_C", "degC", HEV__DERIVED, -40.0, 80.0, 0, \
      "Battery temperature at the start of a run. Default: the run's ambient (a soaked vehicle).") \
  ARR(TH_NODE_CAP, "thermal.nodes.heat_capacity_kJ_per_K", "kJ/K", 0.01, 100000.0, 1, 32, "no user nodes", \
      "Heat capacities of the user's thermal nodes (docs/model/thermal.md: a cabin, a coolant loop, ...). The network's node numbers: 1 the ICE, 2 the battery, 3 onwards these, in order.") \
  ARR(TH_NODE_G, "thermal.nodes.ambient_conductance_W_per_K", "W/K", 0.0, 100000.0, 1, 32, "0 for each", \
      "Conductance from each user node to ambient (as many as thermal.nodes.heat_capacity_kJ_per_K).") \
  ARR(TH_NODE_T0, "thermal.nodes.initial_C", "degC", -40.0, 150.0, 1, 32, "the run's ambient", \
      "Temperature of each user node at the start of a run (as many as thermal.nodes.heat_capacity_kJ_per_K).") \
  ARR(TH_LINK_FROM, "thermal.links.from", "1", 1.0, 34.0, 1, 64, "no links", \
      "Node number at one end of each link of the thermal network (1 the ICE, 2 the battery, 3 onwards the user nodes).") \
  ARR(TH_LINK_TO, "thermal.links.to", "1", 1.0, 34.0, 1, 64, "no links", \
      "Node number at the other end of each link (as many as thermal.links.from; a link joins two different nodes).") \
  ARR(TH_LINK_G, "thermal.links.conductance_W_per_K", "W/K", 0.0, 100000.0, 1, 64, "no links", \
      "Conductance of each link (as many as thermal.links.from).") \
  NUM(TH_MACHINES_NODE, "thermal.machines_node", "1", 0.0, 0.0, 34.0, HEV__INT, \
      "Node number that the electric machines' and the DC/DC converter's losses heat; 0: none (they leave to ambient, unmodelled).") \
  HEV__EM_ALL(NUM, ARR)
/* clang-format on */

#define HEV__KEY_ID_NUM(id, ...) HEV__K_##id,
#define HEV__KEY_ID_CHO(id, ...) HEV__K_##id,
#define HEV__KEY_ID_STR(id, ...) HEV__K_##id,
#define HEV__KEY_ID_ARR(id, ...) HEV__K_##id,
enum hev__key_id {
  HEV__KEYS(HEV__KEY_ID_NUM, HEV__KEY_ID_CHO, HEV__KEY_ID_STR, HEV__KEY_ID_ARR) HEV__KEY_COUNT
};

typedef struct hev__key {
  const char *name;
  int32_t type; /* enum hev_param_type */
  const char *unit;
  const char *choices;
  const char *default_text;
  double default_value; /* HEV__DERIVED, or the NUM default */
  double min, max;
  int32_t flags;
  int32_t min_len, max_len;
  const char *text;
} hev__key;

extern const hev__key hev__keys[HEV__KEY_COUNT];

/* Index of a key by name, -1 if unknown. */
int32_t hev__key_find(const char *name);
/* Index of word in a key's choices ("a|b|c"), -1 if not one of them. */
int32_t hev__key_choice(const hev__key *k, const char *word);
/* Check a number against a key's bounds; on failure the message names the
 * key, the value and the rule. Works for NUM keys and ARR elements. */
int hev__key_check_number(const hev__key *k, double v, hev__err *err);

#endif /* HEV_SPEC_KEYS_H */
