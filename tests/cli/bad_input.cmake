# Rejected input exits with status 3 and a message naming the problem.
include(${CMAKE_CURRENT_LIST_DIR}/helpers/cli_common.cmake)

# hev_bad(<args> ... NAMES <text>...): exit 3, stderr names every text.
function(hev_bad)
  cmake_parse_arguments(A "" "" "ARGS;NAMES;REGEX" ${ARGN})
  string(REPLACE ";" " " what "${A_ARGS}")
  hev_exec(b 3 ${A_ARGS})
  hev_error_message("${what}" "${b_err}")
  hev_contains("${what}" "${b_err}" ${A_NAMES})
  foreach(re IN LISTS A_REGEX)
    hev_matches("${what}" "${b_err}" "${re}")
  endforeach()
  if(NOT b_out STREQUAL "")
    message(SEND_ERROR "${what}: unexpected stdout:\n${b_out}")
  endif()
endfunction()

# Vehicle files.
hev_bad(ARGS run --vehicle "${FIX}/vehicle_malformed.json"
        NAMES vehicle_malformed.json REGEX "vehicle_malformed\\.json:4:")
hev_bad(ARGS run --vehicle "${FIX}/vehicle_unknown_key.json" NAMES vehicle_unknown_key.json mass_kgg)
hev_bad(ARGS run --vehicle "${FIX}/vehicle_negative_mass.json"
        NAMES vehicle_negative_mass.json mass_kg -5)
hev_bad(ARGS run --vehicle "${HEV_WORK}/missing.json" NAMES missing.json)
hev_bad(ARGS run --preset no_such_preset NAMES no_such_preset)

# --set values.
hev_bad(ARGS run --set no_such_key=1 NAMES no_such_key)
hev_bad(ARGS run --set mass_kg=-5 NAMES mass_kg -5)
hev_bad(ARGS run --set mass_kg=nan NAMES mass_kg)
hev_bad(ARGS run --set mass_kg=inf NAMES mass_kg)
hev_bad(ARGS run --set mass_kg=heavy NAMES mass_kg heavy)
hev_bad(ARGS run --set mass_kg= NAMES mass_kg)
hev_bad(ARGS run --set mass_kg=-5 --set mass_kg=1500 NAMES mass_kg -5)
hev_bad(ARGS run --vehicle "${FIX}/vehicle_ok.json" --set mass_kg=0 NAMES mass_kg)

# Cycles.
hev_bad(ARGS run --cycle "${FIX}/cycle_decreasing_time.csv"
        NAMES cycle_decreasing_time.csv REGEX "cycle_decreasing_time\\.csv:5[^0-9]")
hev_bad(ARGS run --cycle "${HEV_WORK}/missing.csv" NAMES missing.csv)
hev_bad(ARGS run --cycle wltc4 NAMES wltc4 "hevsim cycles")
file(WRITE "${HEV_WORK}/header_only.csv" "time_s,speed_kmh\n")
hev_bad(ARGS run --cycle "${HEV_WORK}/header_only.csv" NAMES header_only.csv)
file(WRITE "${HEV_WORK}/no_time.csv" "t,speed_kmh\n0,0\n1,1\n")
hev_bad(ARGS run --cycle "${HEV_WORK}/no_time.csv" NAMES no_time.csv time_s)

# Run options.
hev_bad(ARGS run --initial-soc 1.5 NAMES --initial-soc 1.5)
hev_bad(ARGS run --initial-soc -0.1 NAMES --initial-soc)
# below the smallest normal double: refused, not read as 0 (core/decimal.h)
hev_exec(u 2 run --initial-soc 1e-400)
hev_contains("run --initial-soc 1e-400" "${u_err}" "--initial-soc needs a number, got '1e-400'")
# numbers of options: the range with the value as typed (not the library's
# clamped value or its sentinel)
hev_bad(ARGS run --cycle hwfet --substeps 0 NAMES "--substeps: must be within [1, 1000], got 0")
hev_bad(ARGS run --cycle hwfet --substeps 99999999999 NAMES "--substeps: must be within [1, 1000], got 99999999999")
hev_bad(ARGS run --cycle hwfet --ambient -100 NAMES "--ambient: must be within [-40, 60] degC, got -100")
