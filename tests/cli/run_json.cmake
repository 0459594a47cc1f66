# hevsim run --json: one JSON object with every hev_summary field as a number.
include(${CMAKE_CURRENT_LIST_DIR}/helpers/cli_common.cmake)

set(fields n_steps trace_deficit_steps gear_shifts duration_s distance_km fuel_g fuel_l
    fuel_l_per_100km co2_g co2_g_per_km fuel_energy_J wheel_energy_pos_kWh
    wheel_energy_neg_kWh deficit_energy_kWh ice_on_time_s ice_mean_power_kW ice_energy_kWh
    loss_engine_kWh loss_clutch_kWh loss_gearbox_kWh loss_final_drive_kWh loss_brakes_kWh
    aux_energy_kWh storage_change_kWh audit_residual_rel soc_start soc_end
    delta_soc delta_e_reess_Wh loss_em_kWh loss_battery_kWh loss_dcdc_kWh s_const ice_starts cs_runs
    cs_balanced control_overrides time_standstill_s time_ice_s time_brake_s time_ep_s time_rb_s time_ch_s time_ea_s time_hy_s candidates
    cs_status cs_s_lo cs_delta_soc_lo cs_s_hi cs_delta_soc_hi repeats cd_reached_cs_level cd_range_km
    cd_fuel_g cd_co2_g cd_delta_e_reess_Wh cs_part_distance_km cs_part_fuel_g cs_part_co2_g
    cs_part_delta_e_reess_Wh time_sup_ep_s time_sup_rb_s time_sup_ch_s time_sup_ea_s time_sup_hy_s
    time_sup_ice_s time_parallel_s time_electric_s time_series_s time_split_s n_phases ice_start
    ice_start_temperature_C integrator ambient_C substeps)
# and the phases: one object per phase with these numbers (and its name)
set(phase_fields cycle_index phase_index t_start_s t_end_s distance_km fuel_g co2_g co2_g_per_km
    fuel_l_per_100km fuel_energy_J delta_e_reess_Wh ice_on_time_s wheel_energy_pos_kWh)

hev_exec(r 0 run --cycle wltc3b --json)
string(JSON type ERROR_VARIABLE e TYPE "${r_out}")
if(e OR NOT type STREQUAL "OBJECT")
  message(FATAL_ERROR "run --json: stdout is not one JSON object (${e}):\n${r_out}")
endif()
foreach(f IN LISTS fields)
  hev_json_number(v "${r_out}" ${f})
endforeach()
string(JSON n LENGTH "${r_out}")
list(LENGTH fields n_fields)
math(EXPR n_expected "${n_fields} + 4")
if(NOT n EQUAL n_expected)
  message(SEND_ERROR "run --json: ${n} members, expected ${n_expected}:\n${r_out}")
endif()
hev_contains("run --json" "${r_out}" "\"hevsim_version\"")
string(JSON n_ph LENGTH "${r_out}" phases)
if(NOT n_ph EQUAL 4)
  message(SEND_ERROR "run --json: ${n_ph} phases for wltc3b, expected 4")
endif()
string(JSON ph_name GET "${r_out}" phases 3 name)
if(NOT ph_name STREQUAL "extra_high")
  message(SEND_ERROR "run --json: the last phase is '${ph_name}', expected extra_high")
endif()
set(ph_dist 0)
foreach(k 0 1 2 3)
  string(JSON ph GET "${r_out}" phases ${k})
  string(JSON m LENGTH "${ph}")
  list(LENGTH phase_fields n_pf)
  math(EXPR n_pf "${n_pf} + 1")
  if(NOT m EQUAL n_pf)
    message(SEND_ERROR "run --json: phase ${k} has ${m} members, expected ${n_pf}: ${ph}")
  endif()
  foreach(f IN LISTS phase_fields)
    hev_json_number(v "${ph}" ${f})
  endforeach()
endforeach()
string(JSON vehicle GET "${r_out}" vehicle)
string(JSON cycle GET "${r_out}" cycle)
if(NOT vehicle STREQUAL "powersplit-full-hatchback" OR NOT cycle STREQUAL "wltc3b")
  message(SEND_ERROR "run --json: vehicle '${vehicle}', cycle '${cycle}'")
endif()

hev_json_number(dist "${r_out}" distance_km)
hev_between("distance_km" "${dist}" 23.265 23.267)
hev_json_number(co2 "${r_out}" co2_g_per_km)
hev_between("co2_g_per_km" "${co2}" 80 250)
hev_json_number(steps "${r_out}" n_steps)
hev_json_number(dur "${r_out}" duration_s)
if(NOT steps EQUAL 1800 OR NOT dur EQUAL 1800)
  message(SEND_ERROR "wltc3b: n_steps ${steps}, duration_s ${dur}; expected 1800 each")
endif()
foreach(bad nan inf NaN Infinity)
  string(FIND "${r_out}" ": ${bad}" pos)
  if(NOT pos EQUAL -1)
    message(SEND_ERROR "run --json prints a non-finite number:\n${r_out}")
  endif()
endforeach()
hev_json_number(fuel_default "${r_out}" fuel_g)

# The defaults are the powersplit-full-hatchback preset on wltc3b.
hev_exec(d 0 run --json)
if(NOT d_out STREQUAL r_out)
  message(SEND_ERROR "run --json differs from run --cycle wltc3b --json")
endif()

# --set applies after the vehicle is loaded, in order: the last one wins
# (on the conventional preset, whose mass is 1500 kg).
hev_exec(c0 0 run --json --preset conventional)
hev_json_number(fuel_default "${c0_out}" fuel_g)
hev_exec(h 0 run --json --preset conventional --set mass_kg=1800)
hev_json_number(fuel_heavy "${h_out}" fuel_g)
if(NOT fuel_heavy GREATER fuel_default)
  message(SEND_ERROR "--set mass_kg=1800: fuel_g ${fuel_heavy} not above the default ${fuel_default}")
endif()
hev_exec(o 0 run --json --preset conventional --set mass_kg=1800 --set=mass_kg=1500)
hev_json_number(fuel_back "${o_out}" fuel_g)
if(NOT fuel_back STREQUAL fuel_default)
  message(SEND_ERROR "--set applied out of order: fuel_g ${fuel_back}, expected ${fuel_default}")
endif()

# A vehicle file and a CSV cycle are named by their path.
hev_exec(v 0 run --vehicle "${FIX}/vehicle_ok.json" --cycle "${FIX}/cycle_ok.csv" --json)
string(JSON vehicle GET "${v_out}" vehicle)
string(JSON cycle GET "${v_out}" cycle)
if(NOT vehicle STREQUAL "${FIX}/vehicle_ok.json" OR NOT cycle STREQUAL "${FIX}/cycle_ok.csv")
  message(SEND_ERROR "run --vehicle/--cycle FILE: vehicle '${vehicle}', cycle '${cycle}'")
endif()
hev_json_number(dist "${v_out}" distance_km)
hev_between("cycle_ok.csv distance_km" "${dist}" 0.1999999 0.2000001)
hev_json_number(steps "${v_out}" n_steps)
if(NOT steps EQUAL 40)
  message(SEND_ERROR "cycle_ok.csv: n_steps ${steps}, expected 40")
endif()
