"""hevsim.fleet over the library's fleet engine: the figures of hevsim.run,
the same output as `hevsim fleet`, threads that change nothing, bad rows
reported by row and still every good row run."""

import csv

import pytest

import hevsim

ROWS = [
    {"id": "a", "base": "powersplit-full-hatchback"},
    {"id": "b, heavier", "base": "powersplit-full-hatchback", "mass_kg": 1800},
    {"id": "c", "base": "parallel-mild-hatchback", "battery.initial_soc": 0.55},
]


def test_figures_are_hevsim_run():
    out = hevsim.fleet(ROWS, cycles=["wltc3b"], jobs=1)
    assert [r["id"] for r in out] == ["a", "b, heavier", "c"]  # input order, a comma kept by the quoting
    assert all(r["status"] == "ok" and r["error"] == "" for r in out)
    spec = hevsim.Spec.from_preset("powersplit-full-hatchback")
    spec["mass_kg"] = 1800
    ref = hevsim.run(spec, "wltc3b", trace=False).summary
    assert out[1]["co2_g_per_km"] == ref["co2_g_per_km"]
    assert out[1]["fuel_g"] == ref["fuel_g"]
    assert out[0]["co2_g_per_km"] < out[1]["co2_g_per_km"]  # the heavier car burns more


def test_threads_change_nothing():
    one = hevsim.fleet(ROWS * 3, cycles=["udds"], jobs=1, chunk_rows=2)
    two = hevsim.fleet(ROWS * 3, cycles=["udds"], jobs=2)
    assert one == two
    assert hevsim.max_jobs() >= 1


def test_procedures_and_the_cli(cli, tmp_path):
    rows = ROWS[:2]
    out = hevsim.fleet(rows, procedures=["wltp"])
    assert [r["procedure"] for r in out] == ["wltp", "wltp"]
    fleet_csv = tmp_path / "fleet.csv"
    with open(fleet_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["id", "base", "mass_kg"])
        for r in rows:
            w.writerow([r["id"], r["base"], r.get("mass_kg", "")])
    cli("fleet", str(fleet_csv), "--out", str(tmp_path / "out.csv"), "--procedure", "wltp", "--quiet")
    with open(tmp_path / "out.csv", newline="") as f:
        theirs = list(csv.DictReader(f))
    assert [float(r["co2_g_per_km"]) for r in theirs] == [r["co2_g_per_km"] for r in out]


def test_bad_rows_are_reported_and_the_rest_runs():
    rows = [
        {"id": "good", "base": "powersplit-full-hatchback"},
        {"id": "neg", "base": "powersplit-full-hatchback", "mass_kg": -5},
        {"id": "key", "base": "powersplit-full-hatchback", "bogus.key": 3},
        {"id": "file", "base": "no-such-vehicle.json"},
        {"id": "good2", "base": "parallel-full-suv"},
    ]
    out = hevsim.fleet(rows, cycles=["hwfet"])
    status = {r["id"]: r["status"] for r in out}
    assert status["good"] == "ok" and status["good2"] == "ok"
    errors = {r["id"]: r["error"] for r in out}
    assert "row 2 (id 'neg'), column 'mass_kg'" in errors["neg"] and "must be >= 50, got -5" in errors["neg"]
    assert "unknown parameter key" in errors["key"]
    assert "no-such-vehicle.json" in errors["file"]


def test_arguments_checked():
    with pytest.raises(hevsim.WrongType, match="at least one procedure or cycle"):
        hevsim.fleet(ROWS)
    with pytest.raises(hevsim.WrongType, match="'id' and 'base'"):
        hevsim.fleet([{"base": "powersplit-full-hatchback"}], cycles=["udds"])
    with pytest.raises(hevsim.FileError, match="no-such-cycle: cannot open"):
        hevsim.fleet(ROWS, cycles=["no-such-cycle"])  # not a built-in: read as a cycle file


def test_array_keys_from_any_sequence_and_counts_checked():
    with pytest.raises(hevsim.WrongType, match=r"rows\[0\]\['gearbox.ratios'\]: a number, a word or a sequence"):
        hevsim.fleet([{"id": "b", "base": "conventional", "gearbox.ratios": bytearray(b"\x04\x03")}], cycles=["hwfet"])
    ratios = (3.5, 2.0, 1.3, 1.0, 0.8, 0.6)
    rows = [{"id": "list", "base": "conventional", "gearbox.ratios": list(ratios)},
            {"id": "tuple", "base": "conventional", "gearbox.ratios": ratios}]
    try:
        import numpy
        rows.append({"id": "numpy", "base": "conventional", "gearbox.ratios": numpy.array(ratios)})
    except ImportError:
        pass
    out = hevsim.fleet(rows, cycles=["hwfet"])
    assert all(r["status"] == "ok" for r in out), out
    assert len({r["co2_g_per_km"] for r in out}) == 1  # the same ratios every way
    with pytest.raises(hevsim.OutOfRange, match=r"^jobs: must be within \[0, 1024\] \(0: the default\), got 1099511627776$"):
        hevsim.fleet(ROWS, cycles=["hwfet"], jobs=2**40)
    with pytest.raises(hevsim.WrongType, match=r"^chunk_rows: must be an int, got 2\.5 \(a float\)$"):
        hevsim.fleet(ROWS, cycles=["hwfet"], chunk_rows=2.5)


def test_ctrl_c_stops_the_fleet():
    import os
    import signal
    import threading
    import time
    rows = [{"id": f"r{i}", "base": "parallel-full-suv", "mass_kg": 1500 + i} for i in range(120)]
    t0 = time.monotonic()
    hevsim.fleet(rows, cycles=["wltc3b"], cs=True, jobs=1, chunk_rows=1)  # the whole fleet, for scale
    whole = time.monotonic() - t0
    timer = threading.Timer(0.1 * whole, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            hevsim.fleet(rows, cycles=["wltc3b"], cs=True, jobs=1, chunk_rows=1)
    finally:
        timer.cancel()
    # at the next chunk (a row), not when every search is done: the interrupt comes at a tenth of
    # the whole run, and Python's own handler alone would raise only at its end
    assert time.monotonic() - t0 < 0.6 * whole
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # the handler given back


def test_arguments_of_the_wrong_kind_are_wrong_type():
    cases = [
        (lambda: hevsim.fleet(5, cycles=["udds"]), r"^rows: a sequence of dicts with 'id' and 'base', got 5$"),
        (lambda: hevsim.fleet(None, cycles=["udds"]), r"^rows: a sequence of dicts with 'id' and 'base', got None$"),
        (lambda: hevsim.fleet(ROWS, cycles=5), r"^cycles: a list of str, got 5$"),
        (lambda: hevsim.fleet(ROWS, procedures=None, cycles=["udds"]), r"^procedures: a list of str, got None$"),
    ]
    for call, message in cases:
        with pytest.raises(hevsim.WrongType, match=message) as e:
            call()
        assert isinstance(e.value, TypeError)
    with pytest.raises(hevsim.OutOfRange, match=r"^jobs: must be within \[0, 1024\] \(0: the default\), "
                                                r"got an integer of 5001 digits$"):
        hevsim.fleet(ROWS, cycles=["udds"], jobs=10**5000)


def test_rows_from_a_generator_are_all_run():
    # the rows are read twice (the columns, then the cells): a one-shot iterator once gave a fleet of no rows
    out = hevsim.fleet((dict(r) for r in ROWS[:2]), cycles=["hwfet"])
    assert [r["id"] for r in out] == ["a", "b, heavier"] and all(r["status"] == "ok" for r in out)


def test_figures_a_run_does_not_have_are_none():
    rows = [{"id": "good", "base": "conventional"}, {"id": "neg", "base": "conventional", "mass_kg": -5}]
    out = hevsim.fleet(rows, procedures=["hwfet"], cycles=["hwfet"])
    by = {(r["id"], r["procedure"] or r["cycle"], bool(r["procedure"])): r for r in out}
    proc, cyc = by[("good", "hwfet", True)], by[("good", "hwfet", False)]
    failed = [r for r in out if r["id"] == "neg"]
    assert len(failed) == 2 and all(r["status"] == "range" for r in failed)
    text = ("id", "base", "procedure", "cycle", "status", "error")
    for r in failed:  # every figure of a failed run
        assert all(v is None for k, v in r.items() if k not in text + ("row",)), r
    assert isinstance(proc["co2_g_per_km"], float) and isinstance(cyc["fuel_g"], float)
    assert cyc["co2_weighted_g_per_km"] is None and proc["fuel_g"] is None  # the other kind's figures
    assert (proc["cycle"], cyc["procedure"], proc["error"]) == ("", "", "")  # text columns stay str


def test_gear_selection_rule_as_a_column():
    """gearbox.selection = rule as a fleet column is the spec's key: the same figures as
    hevsim.run with it set, and fewer gear changes than the default's candidates."""
    rows = [{"id": "cand", "base": "parallel-full-suv"},
            {"id": "rule", "base": "parallel-full-suv", "gearbox.selection": "rule"}]
    out = hevsim.fleet(rows, cycles=["wltc3b"], jobs=1)
    assert [r["status"] for r in out] == ["ok", "ok"]
    spec = hevsim.Spec.from_preset("parallel-full-suv")
    spec["gearbox.selection"] = "rule"
    ref = hevsim.run(spec, "wltc3b", trace=False).summary
    assert out[1]["co2_g_per_km"] == ref["co2_g_per_km"]
    assert out[1]["gear_shifts"] == ref["gear_shifts"]
    assert out[1]["gear_shifts"] < out[0]["gear_shifts"]
    bad = hevsim.fleet([{"id": "split", "base": "powersplit-full-hatchback", "gearbox.selection": "rule"}],
                       cycles=["wltc3b"], jobs=1)
    assert bad[0]["status"] != "ok" and "gearbox.selection: given, but the ICE never drives" in bad[0]["error"]
