"""Failures raise the hevsim.Error subclass of their status, with the library's message."""

import os
import subprocess
import sys

import pytest

import hevsim
from hevsim import _lib


@pytest.fixture
def spec():
    with hevsim.Spec.from_preset("conventional") as s:
        yield s


def test_one_class_per_status_of_the_header(root):
    text = (root / "include" / "hevsim" / "hevsim.h").read_text()
    body = text[text.index("enum hev_status {"):]
    body = body[:body.index("};")]
    codes = {}
    for line in body.splitlines():
        line = line.split("/*")[0].strip().rstrip(",")
        if "=" in line:
            name, value = (x.strip() for x in line.split("="))
            codes[name] = int(value)
    assert codes["HEV_ERR_CYCLE"] == 13
    for name, value in codes.items():
        assert getattr(_lib, name) == value, name
        if value:
            cls = hevsim.errors.BY_STATUS[value]
            assert cls.status == value and issubclass(cls, hevsim.Error)
    assert len(hevsim.errors.BY_STATUS) == len(codes) - 1  # every failure status, not HEV_OK


def test_unknown_key_on_set(spec):
    with pytest.raises(hevsim.UnknownKey) as e:
        spec["mass_kgg"] = 1500
    assert e.value.status == _lib.HEV_ERR_KEY
    assert str(e.value) == "unknown key 'mass_kgg' (hevsim params lists the keys)"
    assert isinstance(e.value, KeyError) and isinstance(e.value, hevsim.BadInput)


def test_unknown_key_on_get(spec):
    with pytest.raises(hevsim.UnknownKey, match=r"^unknown key 'roadload\.f9_N' \(hevsim\.params\(\) lists"):
        spec["roadload.f9_N"]
    assert "roadload.f9_N" not in spec and "roadload.f0_N" in spec


def test_value_out_of_range(spec):
    with pytest.raises(hevsim.OutOfRange) as e:
        spec["mass_kg"] = -5
    assert str(e.value) == "mass_kg: must be >= 50, got -5"
    assert e.value.status == 7 and isinstance(e.value, ValueError)
    assert spec["mass_kg"] == 1500  # unchanged


def test_value_of_the_wrong_type(spec):
    with pytest.raises(hevsim.WrongType) as e:
        spec["mass_kg"] = "abc"
    assert str(e.value) == "mass_kg: must be a decimal number, got 'abc'"
    with pytest.raises(hevsim.WrongType, match="fuel.type"):
        spec["fuel.type"] = 3.0
    with pytest.raises(hevsim.WrongType, match="mass_kg: a bool"):
        spec["mass_kg"] = True


def test_choice_not_in_the_list(spec):
    with pytest.raises(hevsim.OutOfRange) as e:
        spec["fuel.type"] = "kerosene"
    assert str(e.value).startswith("fuel.type: must be one of petrol_e10|")
    assert str(e.value).endswith("got 'kerosene'")


def test_array_length(spec):
    with pytest.raises(hevsim.OutOfRange, match=r"^gearbox\.ratios: ") as e:
        spec["gearbox.ratios"] = [1.0] * 17
    assert e.value.status == _lib.HEV_ERR_RANGE


def test_rule_between_keys(spec):
    spec["ice.idle_speed_rpm"] = 2900  # one key at a time is fine ...
    with pytest.raises(hevsim.Inconsistent) as e:
        spec.validate()  # ... the rule between keys is checked on the whole
    assert "ice.idle_speed_rpm: must be at most ice.fuel_cutoff_speed_rpm (1100), got 2900" in str(e.value)
    with pytest.raises(hevsim.Inconsistent, match="ice.idle_speed_rpm"):
        hevsim.run(spec, "wltc3b")


def test_unknown_preset():
    with pytest.raises(hevsim.NotFound) as e:
        hevsim.Spec.from_preset("prius")
    assert str(e.value) == "no preset named 'prius' (hevsim presets lists them)"
    assert e.value.status == _lib.HEV_ERR_NOT_FOUND and isinstance(e.value, LookupError)


def test_unknown_cycle():
    with pytest.raises(hevsim.NotFound, match=r"^unknown built-in cycle 'wltc4' \(known: wltc1, "):
        hevsim.Cycle.builtin("wltc4")
    with pytest.raises(hevsim.NotFound, match="'wltc4'"):
        hevsim.run("conventional", "wltc4")  # a word that is no file: taken for a name


def test_missing_vehicle_file(tmp_path):
    path = tmp_path / "car.json"
    with pytest.raises(hevsim.FileError) as e:
        hevsim.Spec.from_file(path)
    assert str(e.value) == f"{path}: cannot open: No such file or directory"
    assert e.value.status == _lib.HEV_ERR_IO and isinstance(e.value, OSError)


def test_missing_cycle_file(tmp_path):
    path = tmp_path / "trip.csv"
    with pytest.raises(hevsim.FileError, match="trip.csv: cannot open: No such file or directory"):
        hevsim.Cycle.from_csv(path)
    with pytest.raises(hevsim.FileError, match="trip.csv: cannot open"):
        hevsim.run("conventional", str(path))


def test_parse_error_names_line_and_column(tmp_path):
    path = tmp_path / "car.json"
    path.write_text('{\n  "base": "conventional",\n  "mass_kg": \n}\n')
    with pytest.raises(hevsim.ParseError) as e:
        hevsim.Spec.from_file(path)
    assert str(e.value).startswith(f"{path}:4:1: ")
    with pytest.raises(hevsim.ParseError, match=r"^<json>:1:13: "):
        hevsim.Spec.from_json('{"mass_kg": }')


def test_bad_key_in_a_file(tmp_path):
    path = tmp_path / "car.json"
    path.write_text('{"base": "conventional", "mass_kg": 20}')
    with pytest.raises(hevsim.OutOfRange, match=r"mass_kg: must be >= 50, got 20"):
        hevsim.Spec.from_file(path)


def test_bad_cycle_csv(tmp_path):
    path = tmp_path / "trip.csv"
    path.write_text("time_s,speed_kmh\n0,0\n2,10\n1.5,20\n")
    with pytest.raises(hevsim.CycleError) as e:
        hevsim.Cycle.from_csv(path)
    assert "trip.csv:4" in str(e.value) and "time must increase strictly, got 1.5 after 2" in str(e.value)


def test_bad_cycle_arrays():
    with pytest.raises(hevsim.CycleError, match="1.5 after 2"):
        hevsim.Cycle.from_arrays([0, 2, 1.5], [0, 1, 2])
    with pytest.raises(hevsim.InvalidArgument, match=r"t has 3, v has 2"):
        hevsim.Cycle.from_arrays([0, 1, 2], [0, 1])
    with pytest.raises(hevsim.WrongType, match="v must be a sequence of numbers"):
        hevsim.Cycle.from_arrays([0, 1], ["a", "b"])


def test_run_options_are_checked():
    with pytest.raises(hevsim.InvalidArgument, match="cs and cd exclude each other"):
        hevsim.run("conventional", "wltc3b", cs=True, cd=True)
    with pytest.raises(hevsim.InvalidArgument, match=r"unknown option initial_sco \(allowed: initial_soc,"):
        hevsim.run("conventional", "wltc3b", initial_sco=0.5)
    with pytest.raises(hevsim.InvalidArgument, match=r"ice_start: must be one of vehicle, cold, hot, got 'warm'"):
        hevsim.run("conventional", "wltc3b", ice_start="warm")
    with pytest.raises(hevsim.InvalidArgument, match="procedure: must be one of wltp, phev-wltp, ftp75"):
        hevsim.run("conventional", procedure="nedc")
    with pytest.raises(hevsim.InvalidArgument, match="excludes cs and cd"):
        hevsim.run("conventional", procedure="wltp", cs=True)


def test_library_range_errors_of_a_run():
    with pytest.raises(hevsim.OutOfRange) as e:
        hevsim.run("powersplit-full-hatchback", "wltc3b", initial_soc=1.5)
    assert "initial_soc" in str(e.value) and "1.5" in str(e.value)
    with pytest.raises(hevsim.Error, match="repeat") as e:
        hevsim.run("conventional", "wltc3b", repeat=1001)
    assert e.value.status in (_lib.HEV_ERR_ARG, _lib.HEV_ERR_RANGE)


def test_phev_procedure_without_battery():
    with pytest.raises(hevsim.Unsupported) as e:
        hevsim.run("conventional", procedure="phev-wltp")
    assert e.value.status == _lib.HEV_ERR_UNSUPPORTED and "battery" in str(e.value)


def test_closed_objects_refuse_use():
    s = hevsim.Spec.from_preset("conventional")
    s.close()
    s.close()  # twice is fine
    assert s.closed
    with pytest.raises(ValueError, match="Spec is closed"):
        s["mass_kg"]


def test_library_not_found_names_the_path(tmp_path, root):
    env = dict(os.environ, HEVSIM_LIBRARY=str(tmp_path / "libnothing.so"),
               PYTHONPATH=str(root / "bindings" / "python"), PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run([sys.executable, "-c", "import hevsim"], env=env, capture_output=True, text=True)
    assert p.returncode == 1
    assert "hevsim._lib.LibraryNotFound: hevsim: cannot load libhevsim: HEVSIM_LIBRARY: " in p.stderr
    assert str(tmp_path / "libnothing.so") in p.stderr


def test_unknown_key_with_a_text_value_is_the_librarys_message(spec):
    with pytest.raises(hevsim.UnknownKey, match=r"^unknown key 'fuel\.typ' \(hevsim params lists the keys\)$"):
        spec["fuel.typ"] = "diesel_b7"
    with pytest.raises(hevsim.UnknownKey, match=r"^unknown key 'gearbox\.ratio' "):
        spec["gearbox.ratio"] = [3.0, 2.0]


def test_run_option_types_are_checked():
    with pytest.raises(hevsim.WrongType, match=r"^repeat: must be an int, got 1\.5 \(a float\)$"):
        hevsim.run("conventional", "nedc", repeat=1.5)
    with pytest.raises(hevsim.WrongType, match=r"^initial_soc: must be a number, got 'half'$"):
        hevsim.run("powersplit-full-hatchback", "nedc", initial_soc="half")
    with pytest.raises(hevsim.WrongType, match=r"^substeps: must be an int, got True \(a bool\)$"):
        hevsim.run("conventional", "nedc", substeps=True)
    # a whole number beyond int32 is not wrapped round: refused with the value given
    with pytest.raises(hevsim.OutOfRange, match=r"repeat: .* got 4294967297$"):
        hevsim.run("conventional", "nedc", repeat=2**32 + 1)


def test_procedure_options_are_checked():
    with pytest.raises(hevsim.InvalidArgument, match=r"procedure wltp: unknown option repeat \(allowed: rcb_"):
        hevsim.run("conventional", procedure="wltp", repeat=2)
    with pytest.raises(hevsim.WrongType, match=r"^max_cd_cycles: must be an int, got 'many' \(a str\)$"):
        hevsim.run("parallel-phev-suv", procedure="phev-wltp", max_cd_cycles="many")
    with pytest.raises(hevsim.Error, match="max_cd_cycles"):
        hevsim.run("parallel-phev-suv", procedure="phev-wltp", max_cd_cycles=5000)


def test_step_inputs_are_checked():
    with hevsim.Vehicle("conventional") as car:
        with pytest.raises(hevsim.WrongType, match=r"^speed_mps: must be a number, got 'fast'$"):
            car.step(1.0, "fast")
        with pytest.raises(hevsim.InvalidArgument, match=r"^step 1: dt_s must be > 0 and <= \S+, got -1$"):
            car.step(-1.0, 10.0)
        assert car.step(1.0, 10.0)["speed_mps"] == 10.0  # the vehicle goes on after a refused step


def test_run_options_out_of_range_are_refused():
    # the C sentinels ("the vehicle's") are not Python's: leaving an option out says that
    cases = {"ambient_C": (-300, "the vehicle's"), "initial_soc": (-0.5, "the vehicle's"), "repeat": (0, "1"),
             "substeps": (0, "1"), "s_const": (0.0, "the vehicle's"), "cs_tolerance": (-1.0, "0.0005")}
    for name, (value, default) in cases.items():
        with pytest.raises(hevsim.OutOfRange, match=rf"^{name}: must be .*\(leave it out for {default}\), "
                                                     rf"got {value}$"):
            hevsim.run("powersplit-full-hatchback", "nedc", **{name: value})
    with pytest.raises(hevsim.OutOfRange, match=r"got 1099511627776$"):  # the value given, not a clamped one
        hevsim.run("conventional", "nedc", repeat=2**40)
    assert hevsim.run("conventional", "nedc", ambient_C=-7).summary["ambient_C"] == -7.0
    with pytest.raises(hevsim.InvalidArgument, match="ice_start 'hot' and ice_temperature_C 20 exclude each other"):
        hevsim.run("conventional", "nedc", ice_start="hot", ice_temperature_C=20)


def test_a_closed_object_is_an_error_of_the_package():
    s = hevsim.Spec.from_preset("conventional")
    s.close()
    with pytest.raises(hevsim.InvalidArgument, match="^Spec is closed$"):
        s["mass_kg"]


def test_a_nul_in_text_is_refused():
    # the library's C strings end at a NUL: it would read less than was given
    s = hevsim.Spec.from_preset("conventional")
    with pytest.raises(hevsim.InvalidArgument, match="a parameter key: holds a NUL character"):
        s["mass_kg\0anything"] = 1234
    with pytest.raises(hevsim.InvalidArgument, match="name: holds a NUL character"):
        s["name"] = "abc\0def"
    with pytest.raises(hevsim.InvalidArgument, match="holds a NUL character"):
        hevsim.Spec.from_json('{"mass_kg": 1400}\0 garbage')
    with pytest.raises(hevsim.InvalidArgument, match="the preset name: holds a NUL character"):
        hevsim.Spec.from_preset("conv\0entional")
    assert s["mass_kg"] != 1234


def test_values_of_the_wrong_kind_are_named():
    s = hevsim.Spec.from_preset("conventional")
    with pytest.raises(hevsim.WrongType, match=r"^mass_kg: must be a number or a sequence of numbers, got None$"):
        s["mass_kg"] = None
    with pytest.raises(hevsim.WrongType, match=r"^mass_kg: must be a number or a sequence of numbers, got b'1600'$"):
        s["mass_kg"] = b"1600"
    with pytest.raises(hevsim.WrongType, match="gearbox.ratios: must be a number or a sequence of numbers"):
        s["gearbox.ratios"] = b"\x04\x03\x02\x01"  # not the codes 4, 3, 2, 1
    with pytest.raises(hevsim.OutOfRange, match=r"^mass_kg: too large for a number, got an integer of 401 digits$"):
        s["mass_kg"] = 10**400
    with pytest.raises(hevsim.WrongType, match="t must be a sequence of numbers, got '0123'"):
        hevsim.Cycle.from_arrays("0123", "0110")


def test_exact_numbers_of_any_kind_are_taken():
    from decimal import Decimal
    from fractions import Fraction
    a = hevsim.run("powersplit-full-hatchback", "nedc", initial_soc=Decimal("0.55")).summary
    b = hevsim.run("powersplit-full-hatchback", "nedc", initial_soc=Fraction(11, 20)).summary
    assert a["soc_start"] == b["soc_start"] == 0.55


def test_procedure_options_refuse_the_c_sentinels():
    # hev_procedure_options reads 0 or below as "the default": in Python leaving the option out says that
    cases = [("rcb_efficiency", -1, "0.67"), ("rcb_efficiency", 0.0, "0.67"), ("rcb_efficiency", 0.05, "0.67"),
             ("rcb_soc_step", 0.0, "0.05"), ("rcb_soc_step", -0.1, "0.05"), ("cs_tolerance", 0, "0.0005"),
             ("cs_tolerance", 0.5, "0.0005"), ("max_cd_cycles", 0, "64"), ("max_cd_cycles", -1, "64"),
             ("max_cd_cycles", 2**32 + 8, "64")]
    for name, value, default in cases:
        with pytest.raises(hevsim.OutOfRange, match=rf"^{name}: must be within \S+ \S+ \(leave it out for "
                                                     rf"{default}\), got {value}$"):
            hevsim.run("powersplit-full-hatchback", procedure="wltp", **{name: value})
    with pytest.raises(hevsim.OutOfRange, match=r"^rcb_efficiency: must be within \[0\.1, 1\] .*, got nan$"):
        hevsim.run("powersplit-full-hatchback", procedure="wltp", rcb_efficiency=float("nan"))
    with hevsim.Vehicle("parallel-phev-suv") as car:
        with pytest.raises(hevsim.OutOfRange, match=r"^max_cd_cycles: must be within \[1, 1000\] "):
            car.procedure("phev-wltp", max_cd_cycles=0)


def test_calibration_options_refuse_the_c_sentinels():
    # hev_ice_fit_options / hev_battery_fit_options read 0 (node counts) or below 0 as "the default"
    import math
    speed, torque, fuel = [], [], []
    for rpm in range(1000, 5001, 250):  # enough samples for the default grid: only the options are wrong
        for t in range(10, 141, 10):
            speed.append(rpm)
            torque.append(t)
            fuel.append(0.15 + t * rpm * 2 * math.pi / 60 / (0.32 * 43000))
    ice = [("n_speed", 0, r"\[2, 64\]", "10"), ("n_torque", -3, r"\[2, 64\]", "10"),
           ("n_speed", 2**32 + 8, r"\[2, 64\]", "10"), ("smoothness", -1, r"\(0, 1e6\)", "0.001"),
           ("smoothness", 0.0, r"\(0, 1e6\)", "0.001"), ("smoothness", 1e6, r"\(0, 1e6\)", "0.001")]
    with hevsim.Spec.from_preset("conventional") as spec:
        before = spec["ice.fuel_map.fuel_g_per_s"]
        for name, value, text, default in ice:
            with pytest.raises(hevsim.OutOfRange, match=rf"^{name}: must be within {text} \(leave it out for "
                                                         rf"{default}\), got {value}$"):
                spec.calibrate_ice_map(speed, torque, fuel, **{name: value})
        with pytest.raises(hevsim.WrongType, match=r"^n_speed: must be an int, got 'ten' \(a str\)$"):
            spec.calibrate_ice_map(speed, torque, fuel, n_speed="ten")
        assert spec["ice.fuel_map.fuel_g_per_s"] == before  # nothing fitted
    battery = [("n_soc", 0, r"\[2, 101\]", "11"), ("initial_soc", -1.0, r"\[0, 1\]", "battery.initial_soc"),
               ("initial_soc", 1.5, r"\[0, 1\]", "battery.initial_soc"), ("smoothness", 0, r"\(0, 1e6\)", "0.001")]
    t = [float(k) for k in range(50)]
    current = [20.0 if k % 10 < 5 else -10.0 for k in range(50)]
    voltage = [200.0 - 0.1 * c for c in current]
    with hevsim.Spec.from_preset("powersplit-full-hatchback") as spec:
        for name, value, text, default in battery:
            with pytest.raises(hevsim.OutOfRange, match=rf"^{name}: must be within {text} \(leave it out for "
                                                         rf"{default}\), got {value}$"):
                spec.calibrate_battery(t, current, voltage, **{name: value})


def test_arguments_of_the_wrong_kind_are_wrong_type_not_builtin_errors():
    # WrongType is a TypeError too: `except TypeError` still catches these
    cases = [
        (lambda: hevsim.Cycle.from_arrays(None, None),
         r"^Cycle\.from_arrays: t must be a sequence of numbers, got None$"),
        (lambda: hevsim.Cycle.from_arrays([0, 1], None),
         r"^Cycle\.from_arrays: v must be a sequence of numbers, got None$"),
        (lambda: hevsim.Spec.from_file(None), r"^Spec\.from_file: a path is a str or os\.PathLike, got None$"),
        (lambda: hevsim.Cycle.from_csv(5), r"^Cycle\.from_csv: a path is a str or os\.PathLike, got 5$"),
        (lambda: hevsim.Spec.from_preset("conventional").update(5),
         r"^Spec\.update: values must be a mapping or \(key, value\) pairs, got 5$"),
        (lambda: hevsim.Spec.from_preset("conventional").update([("mass_kg", 1, 2)]),
         r"^Spec\.update: values must be a mapping or \(key, value\) pairs, got \[\('mass_kg', 1, 2\)\]$"),
        (lambda: hevsim.run("conventional", "nedc", initial_soc=[0.5, 0.6]), r"^initial_soc: must be a number, got"),
    ]
    try:
        import numpy
        cases.append((lambda: hevsim.run("conventional", "nedc", initial_soc=numpy.array([0.5, 0.6])),
                      r"^initial_soc: must be a number, got array\(\[0\.5, 0\.6\]\) \("))
    except ImportError:
        pass
    for call, message in cases:
        with pytest.raises(hevsim.WrongType, match=message) as e:
            call()
        assert isinstance(e.value, TypeError) and e.value.status == _lib.HEV_ERR_TYPE
    assert hevsim.Cycle.from_arrays([0, 1, 2], [0, 1, 0], slope=None).info()["n_samples"] == 3  # slope may be None


def test_numbers_too_large_for_a_float_are_out_of_range_not_overflow_error():
    from fractions import Fraction
    huge = 10**400
    cases = [
        (lambda: hevsim.run("powersplit-full-hatchback", "nedc", initial_soc=huge),
         r"^initial_soc: too large for a number, got an integer of 401 digits$"),
        (lambda: hevsim.run("conventional", "nedc", ice_start=huge),
         r"^ice_start: too large for a number, got an integer of 401 digits$"),
        (lambda: hevsim.run("powersplit-full-hatchback", "nedc", initial_soc=Fraction(huge)),
         r"^initial_soc: too large for a number, got Fraction\(1000"),
        (lambda: hevsim.Vehicle("conventional").step(huge, 1),
         r"^dt_s: too large for a number, got an integer of 401 digits$"),
        (lambda: hevsim.Vehicle("conventional").step(1.0, -huge),
         r"^speed_mps: too large for a number, got an integer of 401 digits$"),
        (lambda: hevsim.Vehicle("powersplit-full-hatchback").reset(initial_soc=huge),
         r"^initial_soc: too large for a number, got an integer of 401 digits$"),
        # beyond the digits str() converts (sys.get_int_max_str_digits), the message still says how many
        (lambda: hevsim.Spec.from_preset("conventional").__setitem__("mass_kg", 10**5000),
         r"^mass_kg: too large for a number, got an integer of 5001 digits$"),
        (lambda: hevsim.run("conventional", "nedc", repeat=10**5000),
         r"^repeat: must be within \[1, 1000\] \(leave it out for 1\), got an integer of 5001 digits$"),
    ]
    for call, message in cases:
        with pytest.raises(hevsim.OutOfRange, match=message) as e:
            call()
        assert isinstance(e.value, ValueError)
    from hevsim._numbers import digits
    assert [digits(n) for n in (0, 9, 10, 99, 100, 10**400 - 1, 10**400)] == [1, 1, 2, 2, 3, 400, 401]


def test_run_option_messages_offer_no_c_sentinel():
    # the library's messages for these offer "or <= 0 for the vehicle's" (or "for 0.0005"), which Python refuses
    cases = [("s_const", float("inf"), r"\(0, 1000\]", "the vehicle's"),
             ("s_const", 1001.0, r"\(0, 1000\]", "the vehicle's"),
             ("s_const", float("nan"), r"\(0, 1000\]", "the vehicle's"),
             ("cs_tolerance", 0.5, r"\(0, 0\.5\)", "0.0005"),
             ("cs_tolerance", float("inf"), r"\(0, 0\.5\)", "0.0005")]
    for name, value, text, default in cases:
        with pytest.raises(hevsim.OutOfRange) as e:
            hevsim.run("powersplit-full-hatchback", "nedc", **{name: value})
        assert "<= 0" not in str(e.value)
        assert str(e.value).startswith(f"{name}: must be within ") and str(e.value).endswith(f"got {value!r}")
        assert f"(leave it out for {default})" in str(e.value)
    # within (0, 1000] the vehicle's own window is the library's to check, and its message says it
    with pytest.raises(hevsim.OutOfRange, match=r"^s_const: must be within \[ecms\.s_min, ecms\.s_max\] = "):
        hevsim.run("powersplit-full-hatchback", "nedc", s_const=100.0)
    r = hevsim.run("powersplit-full-hatchback", "nedc", s_const=2.5, trace=False)
    assert r.summary["s_const"] == 2.5


def test_integer_options_refuse_a_float_by_its_type():
    # 2.0 is a whole number: refused (as range(2.0) and --repeat 2.0 are) for its type, which the message names;
    # every integer option alike
    calls = {"repeat": lambda v: hevsim.run("conventional", "nedc", repeat=v),
             "substeps": lambda v: hevsim.run("conventional", "nedc", substeps=v),
             "max_cd_cycles": lambda v: hevsim.run("parallel-phev-suv", procedure="phev-wltp", max_cd_cycles=v),
             "n_speed": lambda v: hevsim.Spec.from_preset("conventional").calibrate_ice_map([1], [1], [1], n_speed=v),
             "jobs": lambda v: hevsim.fleet([{"id": "a", "base": "conventional"}], cycles=["nedc"], jobs=v)}
    for name, call in calls.items():
        with pytest.raises(hevsim.WrongType, match=rf"^{name}: must be an int, got 2\.0 \(a float\)$"):
            call(2.0)
    try:
        import numpy
    except ImportError:
        return
    assert hevsim.run("conventional", "nedc", repeat=numpy.int64(2), trace=False).summary["repeats"] == 2


def test_unknown_trace_column_and_figure_are_unknown_key():
    r = hevsim.run("conventional", "us06")
    with pytest.raises(hevsim.UnknownKey, match=r"^no_such: no such trace column \(see Trace\.columns\)$") as e:
        r.trace["no_such"]
    assert isinstance(e.value, KeyError)  # code catching KeyError keeps working
    with pytest.raises(hevsim.UnknownKey, match=r"^co2_g_per_kmm: no such figure in the summary"):
        r["co2_g_per_kmm"]
    assert r["co2_g_per_km"] == r.summary["co2_g_per_km"]
