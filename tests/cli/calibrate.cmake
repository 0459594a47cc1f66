# hevsim calibrate ice FILE.csv: a vehicle-file fragment with the fitted map on
# stdout that `hevsim check` accepts once merged into a vehicle file, the
# report on stderr, and the refusals.
include(${CMAKE_CURRENT_LIST_DIR}/helpers/cli_common.cmake)

# A build without KLU has no fit: it says so, and there is nothing more to check.
execute_process(COMMAND "${HEVSIM}" calibrate ice "${FIX}/ice_samples.csv" WORKING_DIRECTORY "${HEV_WORK}"
                RESULT_VARIABLE probe_rc OUTPUT_QUIET ERROR_VARIABLE probe_err)
if(probe_err MATCHES "no KLU")
  message(STATUS "skipped: this build has no KLU")
  return()
endif()

hev_exec(c 0 calibrate ice "${FIX}/ice_samples.csv" --grid 8x6)
string(JSON n_w LENGTH "${c_out}" ice fuel_map speed_rpm)
string(JSON n_t LENGTH "${c_out}" ice fuel_map torque_Nm)
string(JSON n_f LENGTH "${c_out}" ice fuel_map fuel_g_per_s)
if(NOT n_w EQUAL 8 OR NOT n_t EQUAL 6 OR NOT n_f EQUAL 48)
  message(SEND_ERROR "calibrate --grid 8x6: axes ${n_w} x ${n_t}, ${n_f} values")
endif()
hev_matches("calibrate report" "${c_err}" "^hevsim: fit: 300 samples, 8 x 6 nodes, rms residual [0-9.e+-]+ g/s")

# The fragment in a vehicle file: valid, and it runs.
file(READ "${FIX}/vehicle_ok.json" veh)
string(JSON map GET "${c_out}" ice fuel_map)
string(JSON veh SET "${veh}" ice "{}")
string(JSON veh SET "${veh}" ice fuel_map "${map}")
file(WRITE "${HEV_WORK}/calibrated.json" "${veh}")
hev_exec(k 0 check calibrated.json)
hev_exec(r 0 run --vehicle calibrated.json --json)

# hev_samples_refused(WHAT FILE CONTENT TEXT): FILE written with CONTENT,
# `hevsim calibrate WHAT FILE` exits 3 and its message contains TEXT.
function(hev_samples_refused what file content text)
  file(WRITE "${HEV_WORK}/${file}" "${content}")
  hev_exec(sr 3 calibrate ${what} ${file})
  hev_contains("calibrate ${what} ${file}" "${sr_err}" "${text}")
endfunction()

hev_exec(m 3 calibrate ice "${HEV_WORK}/missing.csv")
hev_contains("calibrate missing file" "${m_err}" "missing.csv" "cannot open")
hev_samples_refused(ice no_fuel.csv "speed_rpm,torque_Nm\n1000,50\n"
                    "no_fuel.csv:1: the header has no column fuel_g_per_s")
hev_samples_refused(ice bad_number.csv "speed_rpm,torque_Nm,fuel_g_per_s\n1000,50,1.2\n1200,abc,1.3\n"
                    "bad_number.csv:3:2 (torque_Nm): not a number: 'abc'")
hev_samples_refused(ice tiny.csv "speed_rpm,torque_Nm,fuel_g_per_s\n1000,50,1.2\n1200,1e-400,1.3\n"
                    "tiny.csv:3:2 (torque_Nm): 1e-400 is below the smallest nonzero number read (2.2250738585072014e-308)")
hev_samples_refused(ice hex.csv "speed_rpm,torque_Nm,fuel_g_per_s\n1000,50,1.2\n0x10,60,1.3\n"
                    "hex.csv:3:1 (speed_rpm): not a decimal number: '0x10'")
hev_samples_refused(ice nofuel.csv "speed_rpm,torque_Nm,fuel_g_per_s\n1000,50,0\n1200,60,1.3\n"
                    "nofuel.csv: sample 1: brake power 5.23599 kW (torque_Nm x speed_rpm) with no fuel")
hev_samples_refused(ice few.csv "speed_rpm,torque_Nm,fuel_g_per_s\n1000,50,1.2\n2000,80,2.0\n"
                    "2 samples are too few for a 10 x 10 grid")
hev_exec(u 2 calibrate motor x.csv)
hev_contains("calibrate unknown" "${u_err}" "what to calibrate: 'ice' (the fuel map) or 'battery'")
hev_exec(g 2 calibrate ice "${FIX}/ice_samples.csv" --grid 1)
hev_contains("calibrate grid" "${g_err}" "--grid needs N or NxM nodes, each 2..64, got '1'")

# hevsim calibrate battery FILE.csv: the OCV and R0 curves, per cell.
hev_exec(bt 0 calibrate battery "${FIX}/battery_samples.csv" --grid 5)
string(JSON n_s LENGTH "${bt_out}" battery ocv soc)
string(JSON n_v LENGTH "${bt_out}" battery ocv voltage_V)
string(JSON n_r LENGTH "${bt_out}" battery r0 discharge_ohm)
if(NOT n_s EQUAL 5 OR NOT n_v EQUAL 5 OR NOT n_r EQUAL 5)
  message(SEND_ERROR "calibrate battery --grid 5: ${n_s} SoC nodes, ${n_v} voltages, ${n_r} resistances")
endif()
hev_matches("calibrate battery report" "${bt_err}" "^hevsim: fit: 899 samples, 15 unknowns, rms residual [0-9.e+-]+ V")
hev_samples_refused(battery no_voltage.csv "time_s,current_A\n0,1\n"
                    "the header has no column voltage_V (it needs time_s, current_A, voltage_V)")
hev_exec(bs 2 calibrate ice "${FIX}/ice_samples.csv" --initial-soc 0.5)
hev_contains("calibrate ice --initial-soc" "${bs_err}" "--initial-soc needs a number within [0, 1] (battery only)")

# --smoothness: a number > 0 below the library's 1e6, for either fit; inf
# would pass "> 0" and end in a failed solve.
foreach(v inf 1e300 1e6 nan 0 0x10)
  hev_exec(sm 2 calibrate battery "${FIX}/battery_samples.csv" --smoothness ${v})
  hev_contains("calibrate battery --smoothness ${v}" "${sm_err}" "--smoothness needs a number > 0 and below 1e6, got '${v}'")
endforeach()
hev_exec(smi 2 calibrate ice "${FIX}/ice_samples.csv" --smoothness inf)
hev_contains("calibrate ice --smoothness inf" "${smi_err}" "--smoothness needs a number > 0 and below 1e6, got 'inf'")
hev_exec(smk 0 calibrate battery "${FIX}/battery_samples.csv" --smoothness 9.9e5 --grid 5)

# A battery fit on a vehicle without a traction battery: refused before the
# samples are read, naming the vehicle and the key (with or without a soc
# column: not a sign hint, not a fragment the vehicle would refuse).
file(WRITE "${HEV_WORK}/bat_soc.csv" "time_s,current_A,voltage_V,soc\n0,10,260,0.6\n1,-10,262,0.6\n")
foreach(f "${FIX}/battery_samples.csv" bat_soc.csv)
  hev_exec(nb 3 calibrate battery "${f}" --preset conventional)
  hev_contains("calibrate battery --preset conventional" "${nb_err}"
               "preset conventional: the vehicle has no traction battery (battery.energy_kWh is 0)")
  if(NOT nb_out STREQUAL "")
    message(SEND_ERROR "calibrate battery --preset conventional printed a fragment:\n${nb_out}")
  endif()
endforeach()
hev_exec(nv 3 calibrate battery "${FIX}/battery_samples.csv" --vehicle "${FIX}/vehicle_ok.json")
hev_contains("calibrate battery --vehicle (conventional)" "${nv_err}"
             "vehicle_ok.json: the vehicle has no traction battery (battery.energy_kWh is 0)")

# The samples' CSV is read as strictly as a cycle or fleet file, with
# messages "FILE:LINE[:FIELD (column)]: rule" on physical lines.
set(ice_hdr "speed_rpm,torque_Nm,fuel_g_per_s")
# a UTF-8 byte-order mark before the first column's name
hev_exec(bom 0 calibrate ice "${FIX}/ice_samples_bom.csv" --grid 3)
hev_matches("calibrate BOM" "${bom_err}" "^hevsim: fit: 12 samples, 3 x 3 nodes")
# a column given twice: the later would silently win
hev_samples_refused(ice dup.csv "${ice_hdr},speed_rpm\n1000,50,1.2,0\n"
                    "dup.csv:1:4 (speed_rpm): duplicate column, also field 1")
# what strtod reads beyond decimal notation
hev_samples_refused(ice hex.csv "${ice_hdr}\n1000,50,1.2\n0x10,50,1.2\n"
                    "hex.csv:3:1 (speed_rpm): not a decimal number: '0x10'")
hev_samples_refused(battery inf.csv "time_s,current_A,voltage_V\n0,1,260\n1,inf,260\n"
                    "inf.csv:3:2 (current_A): value must be a finite number, got inf")
# a row of more or fewer fields than the header
hev_samples_refused(ice extra.csv "${ice_hdr}\n1000,50,1.2\n1100,50,1.3,99,99\n"
                    "extra.csv:3:4: expected 3 fields (as the header on line 1), got 5")
hev_samples_refused(ice short.csv "time_s,${ice_hdr}\n0,1000,50,1.2\n1,1000,50\n"
                    "short.csv:3:4: missing field; expected 4 fields (as the header on line 1), got 3")
# physical lines: blank lines, and a quoted field over two lines, counted
hev_samples_refused(ice lines.csv "${ice_hdr},note\n\n1000,50,1.2,\"two\nlines\"\n\n1200,abc,1.3,x\n"
                    "lines.csv:6:2 (torque_Nm): not a number: 'abc'")
hev_samples_refused(ice unterminated.csv "${ice_hdr}\n1000,50,1.2\n\"1000\n"
                    "unterminated.csv:3: unterminated quoted field")
hev_samples_refused(ice empty.csv ""
                    "empty.csv:1: empty file, expected a header row naming the columns")
# lines end at CR, LF or CRLF: a CR-only file has its lines numbered too
string(ASCII 13 cr)
hev_samples_refused(ice cr.csv "${ice_hdr}${cr}1000,50,1.2${cr}1100,abc,1.3${cr}"
                    "cr.csv:3:2 (torque_Nm): not a number: 'abc'")
hev_samples_refused(ice crlf.csv "${ice_hdr}${cr}\n1000,50,1.2${cr}\n1100,abc,1.3${cr}\n"
                    "crlf.csv:3:2 (torque_Nm): not a number: 'abc'")
# --grid in decimal digits only
foreach(g " 8" "+8" "8x+6" "8x" "x8")
  hev_exec(gr 2 calibrate ice "${FIX}/ice_samples.csv" --grid "${g}")
  hev_contains("calibrate --grid '${g}'" "${gr_err}" "--grid needs N or NxM nodes, each 2..64, got '${g}'")
endforeach()
