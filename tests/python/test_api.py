"""The Pythonic layer: specs by key, the parameter table, cycles, vehicles, results."""

import json

import pytest

import hevsim
from hevsim import simulate


def test_numbers_strings_and_arrays_by_key():
    with hevsim.Spec.from_json("{}") as spec:  # every key at its default
        assert spec["mass_kg"] == 1500.0 and not spec.is_set("mass_kg")
        spec["mass_kg"] = 1620
        assert spec["mass_kg"] == 1620.0 and spec.is_set("mass_kg")
        spec["fuel.type"] = "diesel_b7"
        assert spec["fuel.type"] == "diesel_b7"
        spec["name"] = "my car, 2024"
        assert spec["name"] == "my car, 2024"
        spec["gearbox.ratios"] = [3.5, 2.0, 1.3, 1.0, 0.8]
        assert spec["gearbox.ratios"] == [3.5, 2.0, 1.3, 1.0, 0.8]
        spec["roadload.f0_N"] = "130.5"  # text, as --set does
        assert spec["roadload.f0_N"] == 130.5
        spec["gearbox.ratios"] = "[4, 2, 1]"
        assert spec["gearbox.ratios"] == [4.0, 2.0, 1.0]
        del spec["mass_kg"]
        assert spec["mass_kg"] == 1500.0 and not spec.is_set("mass_kg")
        spec.update({"mass_kg": 1555}, **{"lv.load_W": 350})
        assert (spec["mass_kg"], spec["lv.load_W"]) == (1555.0, 350.0)


def test_derived_values_read_back():
    with hevsim.Spec.from_json({}) as spec:
        # docs: ice.max_speed_rpm defaults to 1.1 x ice.rated_speed_rpm
        assert spec["ice.max_speed_rpm"] == pytest.approx(1.1 * spec["ice.rated_speed_rpm"])
        spec["ice.rated_speed_rpm"] = 6000
        assert spec["ice.max_speed_rpm"] == pytest.approx(6600)


def test_numpy_values_are_accepted():
    np = pytest.importorskip("numpy")
    with hevsim.Spec.from_preset("conventional") as spec:
        spec["mass_kg"] = np.float64(1490.5)
        spec["gearbox.ratios"] = np.array([3.0, 1.5, 1.0])
        assert spec["mass_kg"] == 1490.5 and spec["gearbox.ratios"] == [3.0, 1.5, 1.0]


def test_copy_is_independent():
    a = hevsim.Spec.from_preset("conventional")
    b = a.copy()
    b["mass_kg"] = 1700
    assert (a["mass_kg"], b["mass_kg"]) == (1500.0, 1700.0)
    a.close()
    assert b["mass_kg"] == 1700.0  # the copy lives on


def test_params_table_is_the_clis(cli):
    table = hevsim.Spec.params()
    expected = json.loads(cli("params", "--json").stdout)
    assert [p.key for p in table] == [e["name"] for e in expected]
    for p, e in zip(table, expected):
        assert (p.type, p.unit, p.description, p.default) == (e["type"], e["unit"], e["description"], e["default"])
        assert list(p.choices) == e["choices"] and p.min == e["min"] and p.max == e["max"]
        assert (p.array_min_length, p.array_max_length) == (e["array_min_length"], e["array_max_length"])
    mass = hevsim.param("mass_kg")
    assert (mass.type, mass.unit, mass.default_value, mass.min) == ("number", "kg", 1500.0, 50.0)
    assert "fuel.type" in [p.key for p in hevsim.params()] and list(hevsim.Spec.from_preset("conventional"))


def test_builtin_cycle_info_and_phases():
    with hevsim.Cycle.builtin("wltc3b") as c:
        info = c.info()
        assert (info["name"], info["n_samples"], info["n_phases"]) == ("wltc3b", 1801, 4)
        assert info["distance_m"] == pytest.approx(23266, abs=0.5) and len(c) == 1801
        assert [p["name"] for p in c.phases()] == ["low", "medium", "high", "extra_high"]
        assert c.phases()[0]["t_end_s"] == 589.0
        t, v, slope = c.samples()
        assert len(t) == 1801 and max(v) * 3.6 == pytest.approx(131.3, abs=0.05) and max(slope) == 0


def test_cycle_from_arrays_and_csv(tmp_path):
    # 60 s at 20 m/s after a 10 s ramp from rest, and back: distance by the trapezoid rule
    t = [0, 10, 70, 80]
    v = [0, 20, 20, 0]
    with hevsim.Cycle.from_arrays(t, v) as c:
        assert c.info()["distance_m"] == pytest.approx(100 + 1200 + 100)
        r = hevsim.run("conventional", c)
    assert r.summary["distance_km"] == pytest.approx(1.4) and r.summary["n_steps"] == 3
    assert r.cycle == "custom" and len(r.phases) == 1  # the library's name of such a cycle
    with hevsim.Cycle.from_arrays(t, v, name="mytrip") as c:  # a name of one's own: the cycle's and the result's
        assert c.name == "mytrip" and hevsim.run("conventional", c).cycle == "mytrip"
    with pytest.raises(hevsim.WrongType, match="name is a str"):
        hevsim.Cycle.from_arrays(t, v, name=5)
    path = tmp_path / "ramp.csv"
    path.write_text("time_s,speed_kmh,slope_percent\n" + "".join(
        f"{a},{b * 3.6},{2.0}\n" for a, b in zip(t, v)))
    with hevsim.Cycle.from_csv(path) as c:
        _, _, slope = c.samples()
        assert list(slope) == [2.0] * 4 and c.info()["distance_m"] == pytest.approx(1400)
    uphill = hevsim.run("conventional", str(path))
    assert uphill.cycle == str(path)
    assert uphill.summary["fuel_g"] > r.summary["fuel_g"] * 1.2  # a 2 % climb costs fuel


def test_run_accepts_a_spec_a_preset_name_a_cycle_or_a_name():
    with hevsim.Spec.from_preset("conventional") as spec, hevsim.Cycle.builtin("hwfet") as cycle:
        a = hevsim.run(spec, cycle).summary
        b = hevsim.run("conventional", "hwfet").summary
    assert a == b and a["distance_km"] == pytest.approx(16.507, abs=5e-4)


def test_vehicle_step_by_step_is_a_run():
    with hevsim.Cycle.builtin("nedc") as c:
        t, v, slope = c.samples()
        with hevsim.Vehicle("conventional") as car:
            whole = car.run(c, trace=False)
            assert whole.trace is None
            car.reset()
            for k in range(len(t) - 1):
                dt = t[k + 1] - t[k]
                state = car.step(dt, (v[k] + v[k + 1]) / 2, (v[k + 1] - v[k]) / dt, slope[k])
            assert state == car.state() and state["step"] == 1180
            stepped = car.summary()
    assert stepped["fuel_g"] == pytest.approx(whole.summary["fuel_g"], rel=1e-12)
    assert stepped["distance_km"] == pytest.approx(whole.summary["distance_km"], rel=1e-12)


def test_options_reach_the_library():
    cold = hevsim.run("conventional", "wltc3b", ice_start="cold").summary
    hot = hevsim.run("conventional", "wltc3b", ice_start="hot").summary
    given = hevsim.run("conventional", "wltc3b", ice_start=40.0).summary
    assert (cold["ice_start"], hot["ice_start"], given["ice_start"]) == (1, 2, 3)
    assert given["ice_start_temperature_C"] == 40.0
    assert cold["co2_g_per_km"] > given["co2_g_per_km"] > hot["co2_g_per_km"]  # docs: the cold start costs CO2
    sub = hevsim.run("conventional", "nedc", substeps=4, ambient_C=-7).summary
    assert (sub["substeps"], sub["ambient_C"]) == (4, -7.0)
    soc = hevsim.run("powersplit-full-hatchback", "nedc", initial_soc=0.55).summary
    assert soc["soc_start"] == pytest.approx(0.55)


def test_cvode_integrator_when_built_in():
    if not hevsim.integrator_available("cvode"):
        with pytest.raises(hevsim.Unsupported, match="(?i)cvode"):
            hevsim.run("conventional", "nedc", integrator="cvode")
        return
    r = hevsim.run("conventional", "nedc", integrator="cvode").summary
    explicit = hevsim.run("conventional", "nedc").summary
    assert r["integrator"] == 1 and r["co2_g_per_km"] == pytest.approx(explicit["co2_g_per_km"], rel=0.01)


def test_trace_without_numpy_is_lists(monkeypatch):
    np = pytest.importorskip("numpy")
    with_numpy = hevsim.run("parallel-full-suv", "nedc").trace
    assert isinstance(with_numpy["speed_mps"], np.ndarray)
    monkeypatch.setattr(simulate, "_np", None)
    r = hevsim.run("parallel-full-suv", "nedc")
    assert isinstance(r.trace["speed_mps"], list) and len(r.trace["speed_mps"]) == 1180
    assert r.trace.columns == with_numpy.columns
    for name in r.trace:
        assert r.trace[name] == with_numpy[name].tolist(), name


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = hevsim.run("parallel-full-suv", "wltc3b")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and df.shape == (1800, 68)
    assert df["fuel_g"].iloc[-1] == pytest.approx(r.summary["fuel_g"], rel=1e-12)
    phases = r.to_pandas("phases")
    assert list(phases["name"]) == ["low", "medium", "high", "extra_high"]
    assert phases["distance_km"].sum() == pytest.approx(r.summary["distance_km"], rel=1e-12)
    summary = r.to_pandas("summary")
    assert summary.loc["co2_g_per_km", "unit"] == "g/km"
    with pytest.raises(hevsim.InvalidArgument, match="to_pandas: what must be"):
        r.to_pandas("nope")


def test_lists_and_version(cli):
    assert hevsim.version() == cli("--version").stdout.split()[1] == hevsim.__version__
    assert hevsim.procedures() == ["wltp", "phev-wltp", "ftp75", "hwfet", "us06"]
    assert hevsim.library_path


def _bilinear_samples():
    """An engine whose fuel rate is 0.15 g/s plus its power at 32 % efficiency on 43 MJ/kg:
    bilinear in speed and torque, so the fitted map must reproduce it."""
    import math
    speed, torque, fuel = [], [], []
    for rpm in range(1000, 5001, 250):
        for t in range(10, 141, 10):
            speed.append(rpm)
            torque.append(t)
            fuel.append(0.15 + t * rpm * 2 * math.pi / 60 / (0.32 * 43000))
    return speed, torque, fuel


def test_calibrate_ice_map():
    speed, torque, fuel = _bilinear_samples()
    with hevsim.Spec.from_preset("conventional") as spec:
        if not _has_klu(spec, speed, torque, fuel):
            return
        report = spec.calibrate_ice_map(speed, torque, fuel, n_speed=8, n_torque=8)
        assert (report["n_samples"], report["n_nodes"], report["n_clamped"]) == (238, 64, 0)
        assert report["r_squared"] == pytest.approx(1.0, abs=1e-9) and report["rms_residual"] < 1e-9
        assert spec["ice.fuel_map.speed_rpm"][0] == 1000 and spec["ice.fuel_map.speed_rpm"][-1] == 5000
        assert len(spec["ice.fuel_map.fuel_g_per_s"]) == 64
        with pytest.raises(hevsim.InvalidArgument, match="differ in length"):
            spec.calibrate_ice_map(speed, torque[:-1], fuel)


def _has_klu(spec, speed, torque, fuel):
    """False (after checking the refusal) in a build without SuiteSparse KLU."""
    try:
        with spec.copy() as scratch:
            scratch.calibrate_ice_map(speed, torque, fuel)
    except hevsim.Unsupported as e:
        assert "KLU" in str(e)
        return False
    return True
