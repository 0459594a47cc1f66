# hevsim fleet: a fleet row's figures are those of `hevsim run --json` for
# the same vehicle; progress lines without a terminal, nothing with
# --quiet; a run killed (SIGKILL) in the middle and resumed gives the bytes
# of an uninterrupted run; --part and --merge; a malformed CSV line fails
# its row only; an output over the fleet file is refused; usage errors.
include(${CMAKE_CURRENT_LIST_DIR}/helpers/cli_common.cmake)

file(WRITE "${HEV_WORK}/fleet.csv"
  "id,base,mass_kg,lv.load_W\n"
  "conv,conventional,1620,\n"
  "mild,parallel-mild-hatchback,1300,350\n"
  "bad,conventional,-5,\n")

# --- figures equal hevsim run --json, key by key
hev_exec(f 3 fleet fleet.csv --out r.jsonl --format jsonl --cycle us06 --cs --procedure hwfet --quiet)
if(NOT f_err STREQUAL "")
  message(SEND_ERROR "--quiet: expected nothing on stderr, got:\n${f_err}")
endif()
file(STRINGS "${HEV_WORK}/r.jsonl" lines)
list(LENGTH lines n)
if(NOT n EQUAL 6)
  message(SEND_ERROR "expected 6 JSON lines (3 rows x 2 runs), got ${n}")
endif()
list(GET lines 3 cyc_line)  # a row's procedures come first, then its cycles
list(GET lines 2 proc_line)
hev_exec(rc 0 run --preset parallel-mild-hatchback --set mass_kg=1300 --set lv.load_W=350 --cycle us06 --cs --json)
hev_exec(rp 0 run --preset parallel-mild-hatchback --set mass_kg=1300 --set lv.load_W=350 --procedure hwfet --json)
foreach(pair "cyc_line;rc_out" "proc_line;rp_out")
  list(GET pair 0 fleet_var)
  list(GET pair 1 run_var)
  set(fl "${${fleet_var}}")
  set(rn "${${run_var}}")
  string(JSON status GET "${fl}" status)
  if(NOT status STREQUAL "ok")
    message(SEND_ERROR "fleet row: status ${status}: ${fl}")
  endif()
  string(JSON nkeys LENGTH "${fl}")
  math(EXPR last "${nkeys} - 1")
  set(compared 0)
  foreach(i RANGE ${last})
    string(JSON key MEMBER "${fl}" ${i})
    if(key MATCHES "^(row|id|base|procedure|cycle|status)$")
      continue()
    endif()
    string(JSON a GET "${fl}" ${key})
    string(JSON b ERROR_VARIABLE e GET "${rn}" ${key})
    if(e OR NOT a STREQUAL b)
      message(SEND_ERROR "${key}: fleet ${a}, hevsim run --json ${b} ${e}")
    endif()
    math(EXPR compared "${compared} + 1")
  endforeach()
  if(compared LESS 30)
    message(SEND_ERROR "only ${compared} figures compared in ${fl}")
  endif()
endforeach()
list(GET lines 4 bad_line)
hev_contains("bad row" "${bad_line}" "\"status\": \"range\""
             "row 3 (id 'bad'), column 'mass_kg' = '-5': mass_kg: must be >= 50, got -5")

# --- progress without a terminal: plain lines, the last at 100 %, then the summary
hev_exec(p 3 fleet fleet.csv --out r.csv --cycle us06 --jobs 2 --chunk 1)
hev_matches("progress" "${p_err}" "hevsim fleet: 3/3 rows \\(100.0%\\), [0-9.]+ rows/s, ETA 0m00s\n")
hev_contains("summary" "${p_err}" "hevsim: fleet: 3 results written, 1 failed (the first in row 3)")
string(FIND "${p_err}" "\r" cr)
if(NOT cr EQUAL -1)
  message(SEND_ERROR "progress without a terminal: no carriage returns expected:\n${p_err}")
endif()

# --- a malformed CSV line fails its row only, with the progress display's
# counting pass and without it (--quiet)
file(WRITE "${HEV_WORK}/malformed.csv"
  "id,base,mass_kg\n"
  "ok1,conventional,1600\n"
  "bad\"q,conventional,1600\n"
  "ok2,conventional,1700\n"
  "unterm,\"conventional,1600\n")
foreach(quiet "" "--quiet")
  hev_exec(mal 3 fleet malformed.csv --out mal.csv --cycle us06 ${quiet})
  if(quiet STREQUAL "")
    hev_contains("malformed: progress" "${mal_err}" "hevsim fleet: 4/4 rows (100.0%)"
                 "4 results written, 2 failed (the first in row 2)")
  endif()
  file(READ "${HEV_WORK}/mal.csv" mal)
  hev_contains("malformed rows ${quiet}" "${mal}"
    "\n1,ok1,conventional,,us06,ok,,"
    "\n2,,,,us06,parse,\"row 2, line 3: malformed CSV: a quote in unquoted field 1 (quote the field and double its quotes)\","
    "\n3,ok2,conventional,,us06,ok,,"
    "\n4,unterm,,,us06,parse,\"row 4 (id 'unterm'), line 5: malformed CSV: quoted field 2 is not closed by the end of the file\",")
endforeach()

# --- --out naming the fleet file by another spelling, through a link, or
# by its work file: refused as bad input (3), naming both, the input intact
file(WRITE "${HEV_WORK}/victim.csv" "id,base\nv1,conventional\n")
file(CREATE_LINK victim.csv "${HEV_WORK}/victim.link" SYMBOLIC)
file(WRITE "${HEV_WORK}/v.csv.partial" "id,base\nv1,conventional\n")
file(SHA256 "${HEV_WORK}/victim.csv" h_victim)
hev_exec(ov1 3 fleet victim.csv --out ./victim.csv --cycle us06 --quiet)
hev_contains("--out ./victim.csv" "${ov1_err}"
             "the output ./victim.csv is the fleet file victim.csv: writing it would destroy the input")
hev_exec(ov2 3 fleet victim.csv --out victim.link --cycle us06 --quiet)
hev_contains("--out a link" "${ov2_err}" "the output victim.link is the fleet file victim.csv")
hev_exec(ov3 3 fleet v.csv.partial --out v.csv --cycle us06 --quiet)
hev_contains("--out's work file" "${ov3_err}" "for the output v.csv, its work file v.csv.partial is the fleet file")
foreach(f victim.csv v.csv.partial)
  file(SHA256 "${HEV_WORK}/${f}" h)
  if(NOT h STREQUAL h_victim)
    message(SEND_ERROR "${f}: the fleet file was changed by a refused run")
  endif()
endforeach()

# --- killed mid-run (SIGKILL) and resumed: the bytes of an uninterrupted run
set(rows "id,base\n")
foreach(i RANGE 1 40)
  string(APPEND rows "m${i},parallel-mild-hatchback\n")
endforeach()
file(WRITE "${HEV_WORK}/long.csv" "${rows}")
hev_exec(ref 0 fleet long.csv --out ref.csv --cycle wltc1 --cs --jobs 2 --chunk 2 --quiet)
execute_process(
  COMMAND sh -c "\"$0\" fleet long.csv --out killed.csv --cycle wltc1 --cs --jobs 2 --chunk 2 --quiet & pid=$!
                 while ! grep -qs '^rows_done [1-9]' killed.csv.partial.journal; do sleep 0.02; done
                 kill -9 $pid; wait $pid; echo \"killed: $?\"" "${HEVSIM}"
  WORKING_DIRECTORY "${HEV_WORK}" RESULT_VARIABLE k_rc OUTPUT_VARIABLE k_out ERROR_VARIABLE k_err)
hev_contains("the run was killed" "${k_out}" "killed: 137")
file(READ "${HEV_WORK}/killed.csv.partial.journal" journal)
hev_matches("journal" "${journal}" "complete 0\n")
string(REGEX MATCH "rows_done ([0-9]+)" _ "${journal}")
if(NOT CMAKE_MATCH_1 LESS 40)
  message(SEND_ERROR "the kill came too late to test a resume: ${journal}")
endif()
if(EXISTS "${HEV_WORK}/killed.csv")
  message(SEND_ERROR "killed.csv exists before the run finished")
endif()
hev_exec(res 0 fleet long.csv --out killed.csv --cycle wltc1 --cs --jobs 1 --resume)
hev_contains("resume" "${res_err}" "rows were done before (resumed)")
file(SHA256 "${HEV_WORK}/ref.csv" h_ref)
file(SHA256 "${HEV_WORK}/killed.csv" h_res)
if(NOT h_ref STREQUAL h_res)
  message(SEND_ERROR "the resumed output differs from the uninterrupted one")
endif()
foreach(f killed.csv.partial killed.csv.partial.journal)
  if(EXISTS "${HEV_WORK}/${f}")
    message(SEND_ERROR "${f} left behind after the resumed run finished")
  endif()
endforeach()
# resume of another run is refused, naming the journal
hev_exec(stop 0 fleet long.csv --out other.csv --cycle us06 --quiet)
file(WRITE "${HEV_WORK}/other.csv.partial.journal"
  "hevsim-fleet-journal 1\nfingerprint 0000000000000001\nchunk_rows 256\nnext_chunk 0\nrows_done 0\noutput_bytes 0\ncomplete 0\n")
hev_exec(oth 3 fleet long.csv --out other.csv --cycle us06 --resume)
hev_contains("another run" "${oth_err}" "other.csv.partial.journal is the journal of another run")

# --- parts by hand, joined: the bytes of the single run
hev_exec(single 3 fleet fleet.csv --out single.csv --cycle us06 --quiet --chunk 1)
hev_exec(p0 3 fleet fleet.csv --out parts.csv --cycle us06 --quiet --chunk 1 --part 0/2)
hev_exec(p1 0 fleet fleet.csv --out parts.csv --cycle us06 --quiet --chunk 1 --part 1/2)  # row 3, the bad one, is part 0's
hev_exec(mg 0 fleet --merge 2 --out parts.csv)
hev_contains("merge" "${mg_err}" "joined 2 parts into parts.csv")
file(SHA256 "${HEV_WORK}/single.csv" h1)
file(SHA256 "${HEV_WORK}/parts.csv" h2)
if(NOT h1 STREQUAL h2)
  message(SEND_ERROR "--part 0/2 and 1/2 joined differ from the single run")
endif()

# --- usage errors (2) and bad input (3)
hev_exec(u1 2 fleet fleet.csv --cycle us06)
hev_contains("no --out" "${u1_err}" "--out FILE is needed")
hev_exec(u2 2 fleet fleet.csv --out x.csv)
hev_contains("no runs" "${u2_err}" "give at least one --procedure NAME or --cycle NAME|FILE")
hev_exec(u3 2 fleet fleet.csv --out x.csv --cycle us06 --format xml)
hev_contains("format" "${u3_err}" "--format needs csv or jsonl, got 'xml'")
hev_exec(u4 2 fleet fleet.csv --out x.csv --procedure wltp --cs)
hev_contains("--cs" "${u4_err}" "--cs applies to --cycle runs; none given")
hev_exec(u5 2 fleet fleet.csv --out x.csv --cycle us06 --jobs two)
hev_contains("--jobs" "${u5_err}" "--jobs needs a whole number, got 'two'")
hev_exec(u6 3 fleet fleet.csv --out x.csv --cycle us06 --jobs 0)
hev_contains("--jobs 0" "${u6_err}" "--jobs: must be within [1, 1024], got 0")
hev_exec(u7 2 fleet fleet.csv --out x.csv --cycle us06 --part 3)
hev_contains("--part" "${u7_err}" "--part needs R/K (part R of K, from 0), got '3'")
hev_exec(u8 3 fleet fleet.csv --out x.csv --cycle us06 --part 2/2)
hev_contains("--part 2/2" "${u8_err}" "K must be within [2, 4096] and R within [0, K-1]")
hev_exec(u9 2 fleet --merge 2 --out x.csv --cycle us06)
hev_contains("--merge" "${u9_err}" "--merge K joins the parts of --out")
hev_exec(u10 2 fleet a.csv b.csv --out x.csv --cycle us06)
hev_contains("two files" "${u10_err}" "unexpected argument 'b.csv'")
hev_exec(u11 3 fleet --merge 2 --out nothing.csv)
hev_contains("merge nothing" "${u11_err}" "part 0 of 2: no journal")
hev_exec(u12 3 fleet fleet.csv --out x.csv --procedure wltp5)
hev_contains("procedure" "${u12_err}" "procedure 'wltp5': not one of wltp")
hev_exec(u13 3 fleet missing.csv --out x.csv --cycle us06)
hev_contains("missing fleet" "${u13_err}" "missing.csv: cannot open")
hev_exec(h 0 fleet --help)
hev_contains("help" "${h_out}" "usage: hevsim fleet FLEET.csv --out FILE")

# --out never replaces a cycle file the runs read
file(COPY "${FIX}/cycle_ok.csv" DESTINATION "${HEV_WORK}")
file(WRITE "${HEV_WORK}/one.csv" "id,base\nr1,conventional\n")
file(SHA256 "${HEV_WORK}/cycle_ok.csv" cycle_before)
hev_exec(oc 2 fleet one.csv --cycle ./cycle_ok.csv --out cycle_ok.csv --quiet)
hev_contains("fleet --out over its cycle" "${oc_err}" "--out cycle_ok.csv would overwrite the cycle file ./cycle_ok.csv")
file(SHA256 "${HEV_WORK}/cycle_ok.csv" cycle_after)
if(NOT cycle_before STREQUAL cycle_after)
  message(SEND_ERROR "fleet --out changed its cycle file")
endif()
