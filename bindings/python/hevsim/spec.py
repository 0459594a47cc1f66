"""Vehicle descriptions (hev_spec) and the parameter table."""

import ctypes
import math
from collections import namedtuple

from . import _lib
from ._handle import Owned
from ._numbers import Range, option, too_large
from .errors import InvalidArgument, OutOfRange, UnknownKey, WrongType, c_text, check

_TYPES = {_lib.HEV_PARAM_NUMBER: "number", _lib.HEV_PARAM_CHOICE: "choice", _lib.HEV_PARAM_STRING: "string",
          _lib.HEV_PARAM_ARRAY: "array"}

Param = namedtuple("Param", "key type unit description choices default default_value min max min_exclusive "
                            "max_exclusive array_min_length array_max_length")
Param.__doc__ = """One parameter key (hev_param_desc), as `hevsim params --json` lists it.

key: the dotted key ("roadload.f0_N"); type: "number", "choice", "string" or "array";
unit: "kg", "1" for fractions, "" for text; description: one sentence;
choices: the allowed words of a choice (a tuple, else empty); default: the default as text
("1500.0", "derived (see description)"); default_value: a number's default (None when derived);
min, max: the bounds of a number or of an array's elements (None when unbounded or not
applicable), min_exclusive, max_exclusive: whether the bound itself is refused;
array_min_length, array_max_length: an array's allowed length (None otherwise)."""


def _param(index):
    d = _lib.new(_lib.hev_param_desc)
    check(_lib.lib.hev_param_info(index, ctypes.byref(d)), lambda: f"hev_param_info({index}) failed")
    kind = _TYPES.get(d.type, str(d.type))
    numeric = kind in ("number", "array")

    def bound(x):
        return x if numeric and math.isfinite(x) else None

    return Param(key=_lib.text(d.name), type=kind, unit=_lib.text(d.unit), description=_lib.text(d.description),
                 choices=tuple(_lib.text(d.choices).split("|")) if kind == "choice" else (),
                 default=_lib.text(d.default_text),
                 default_value=d.default_value if kind == "number" and math.isfinite(d.default_value) else None,
                 min=bound(d.min_value), max=bound(d.max_value), min_exclusive=bool(d.min_exclusive),
                 max_exclusive=bool(d.max_exclusive),
                 array_min_length=d.array_min_length if kind == "array" else None,
                 array_max_length=d.array_max_length if kind == "array" else None)


def params():
    """The parameter table: a list of Param (key, type, unit, description, ...), in the library's order."""
    return [_param(i) for i in range(_lib.lib.hev_param_count())]


def param(key):
    """The Param of one key; UnknownKey names it when the library has no such key."""
    index = ctypes.c_int32()
    st = _lib.lib.hev_param_find(_key(key), ctypes.byref(index))
    if st == _lib.HEV_ERR_KEY:
        raise UnknownKey(f"unknown key '{key}' (hevsim.params() lists the keys)")
    check(st, lambda: f"{key}: hev_param_find failed")
    return _param(index.value)


def presets():
    """The built-in vehicles: a list of (name, description)."""
    return [(_lib.text(_lib.lib.hev_preset_name(i)), _lib.text(_lib.lib.hev_preset_description(i)))
            for i in range(_lib.lib.hev_preset_count())]


def _key(key):
    if not isinstance(key, str):
        raise WrongType(f"a parameter key is a str such as 'mass_kg', got {key!r}")
    return c_text("a parameter key", key)


def _doubles(values, what):
    # bytes and str are sequences too, of codes and characters: never numbers
    if values is None or isinstance(values, (str, bytes, bytearray)) or not hasattr(values, "__iter__"):
        raise WrongType(f"{what}: must be a number or a sequence of numbers, got {values!r}")
    try:
        seq = [float(v) for v in values]
    except (TypeError, ValueError, OverflowError) as e:
        raise WrongType(f"{what}: expected a sequence of numbers ({e})") from None
    return (ctypes.c_double * len(seq))(*seq), len(seq)


class Spec(Owned):
    """A vehicle description (hev_spec): a preset, a file or JSON text, changed key by key.

        spec = hevsim.Spec.from_preset("conventional")
        spec["mass_kg"] = 1620                 # numbers
        spec["fuel.type"] = "diesel_b7"        # choices and strings
        spec["gearbox.ratios"] = [3.5, 2.0, 1.3, 1.0, 0.8]   # arrays
        spec["ice.rated_power_kW"]             # the value in force (set, default or derived)
        del spec["mass_kg"]                    # back to the default

    Errors are the library's (hevsim.UnknownKey, OutOfRange, WrongType, ...), with its
    message naming the key, the value and the rule.
    """

    _destroy = "hev_spec_destroy"

    def __init__(self, *_args, **_kwargs):
        raise TypeError("use Spec.from_preset(name), Spec.from_file(path) or Spec.from_json(text)")

    @classmethod
    def from_preset(cls, name):
        """A built-in vehicle (hevsim.presets()); NotFound for an unknown name."""
        return cls._from_name("preset", name, _lib.lib.hev_spec_from_preset)

    @classmethod
    def from_file(cls, path):
        """A vehicle file (JSON, docs/vehicle-file.md); FileError, ParseError (line and column), ..."""
        return cls._from_path("Spec.from_file", path, _lib.lib.hev_spec_from_file)

    @classmethod
    def from_json(cls, text):
        """A vehicle description from JSON text (str, or a dict that is serialised first)."""
        if isinstance(text, dict):
            import json
            text = json.dumps(text)
        if not isinstance(text, str):
            raise WrongType(f"Spec.from_json needs JSON text (str) or a dict, got {type(text).__name__}")
        return cls._make(None, _lib.lib.hev_spec_from_json, c_text("Spec.from_json's text", text))

    def copy(self):
        """An independent deep copy (hev_spec_clone)."""
        return type(self)._make(self.label, _lib.lib.hev_spec_clone, self._handle())

    # -- keys --------------------------------------------------------------

    params = staticmethod(params)
    param = staticmethod(param)

    def _error(self):
        return _lib.text(_lib.lib.hev_spec_error(self._handle()))

    def _check(self, st):
        check(st, self._error)

    def __getitem__(self, key):
        p = param(key)
        h, k = self._handle(), _key(key)
        if p.type == "number":
            v = ctypes.c_double()
            self._check(_lib.lib.hev_spec_get(h, k, ctypes.byref(v)))
            return v.value
        if p.type == "array":
            ptr, n = ctypes.POINTER(ctypes.c_double)(), ctypes.c_int32()
            self._check(_lib.lib.hev_spec_get_array(h, k, ctypes.byref(ptr), ctypes.byref(n)))
            return [ptr[i] for i in range(n.value)]
        s = ctypes.c_char_p()
        self._check(_lib.lib.hev_spec_get_string(h, k, ctypes.byref(s)))
        return _lib.text(s.value)

    def __setitem__(self, key, value):
        """Set a key: a number (hev_spec_set), a str (a word, text, or a number or JSON array as text:
        hev_spec_set_string / hev_spec_set_text) or a sequence of numbers (hev_spec_set_array)."""
        h, k = self._handle(), _key(key)
        if isinstance(value, bool):
            raise WrongType(f"{key}: a bool is not a parameter value; choices such as 'yes'/'no' are words")
        if isinstance(value, str):
            # words go in as they are (hev_spec_set_string); numbers and arrays as text, as --set reads them;
            # an unknown key is the library's to report
            index = ctypes.c_int32()
            textual = (_lib.lib.hev_param_find(k, ctypes.byref(index)) != _lib.HEV_OK
                       or _param(index.value).type in ("number", "array"))
            setter = _lib.lib.hev_spec_set_text if textual else _lib.lib.hev_spec_set_string
            self._check(setter(h, k, c_text(key, value)))
        elif isinstance(value, (int, float)) or _is_scalar(value):
            try:
                x = float(value)
            except OverflowError:
                raise too_large(key, value) from None
            self._check(_lib.lib.hev_spec_set(h, k, x))
        else:
            buf, n = _doubles(value, key)
            self._check(_lib.lib.hev_spec_set_array(h, k, buf, n))

    def set_text(self, key, text):
        """Set any key from text, as the CLI's --set key=value does (hev_spec_set_text)."""
        self._check(_lib.lib.hev_spec_set_text(self._handle(), _key(key), c_text(key, str(text))))

    def __delitem__(self, key):
        """Return a key to its default (hev_spec_unset)."""
        self._check(_lib.lib.hev_spec_unset(self._handle(), _key(key)))

    def __contains__(self, key):
        """Whether key is a parameter key (any spec has every key)."""
        if not isinstance(key, str):
            return False
        return _lib.lib.hev_param_find(key.encode("utf-8"), ctypes.byref(ctypes.c_int32())) == _lib.HEV_OK

    def __iter__(self):
        return iter([p.key for p in params()])

    def keys(self):
        return [p.key for p in params()]

    def is_set(self, key):
        """True if key was given explicitly (file or setter), False if it holds its default."""
        r = _lib.lib.hev_spec_is_set(self._handle(), _key(key))
        if r < 0:
            self._check(-r)
        return bool(r)

    def validate(self):
        """Check the rules between keys (hev_spec_validate); raises Inconsistent naming the rule."""
        self._check(_lib.lib.hev_spec_validate(self._handle()))

    def update(self, values=(), **kwargs):
        """Set several keys: spec.update({"mass_kg": 1600, "roadload.f0_N": 130})."""
        try:
            items = dict(values, **kwargs)
        except (TypeError, ValueError):  # neither a mapping nor (key, value) pairs
            raise WrongType(f"Spec.update: values must be a mapping or (key, value) pairs, got {values!r}") from None
        for k, v in items.items():
            self[k] = v

    # -- calibration -------------------------------------------------------

    def calibrate_ice_map(self, speed_rpm, torque_Nm, fuel_g_per_s, n_speed=None, n_torque=None, smoothness=None):
        """Fit the fuel map to measured samples (hev_calibrate_ice_map); sets ice.fuel_map.*.
        n_speed, n_torque: grid nodes, 2..64 (None: 10); smoothness: > 0 and below 1e6 (None: 0.001).
        Returns the fit report as a dict (n_samples, rms_residual, r_squared, ...)."""
        opts = _lib.new(_lib.hev_ice_fit_options)
        _fit_options(opts, n_speed=n_speed, n_torque=n_torque, smoothness=smoothness)
        cols = [_doubles(c, name) for c, name in ((speed_rpm, "speed_rpm"), (torque_Nm, "torque_Nm"),
                                                  (fuel_g_per_s, "fuel_g_per_s"))]
        n = _same_length(cols)
        report = _lib.new(_lib.hev_fit_report)
        self._check(_lib.lib.hev_calibrate_ice_map(self._handle(), n, cols[0][0], cols[1][0], cols[2][0],
                                                   ctypes.byref(opts), ctypes.byref(report)))
        return _report(report)

    def calibrate_battery(self, time_s, current_A, voltage_V, soc=None, n_soc=None, initial_soc=None,
                          smoothness=None):
        """Fit the battery's OCV and R0 curves to a time series (hev_calibrate_battery).
        n_soc: SoC nodes, 2..101 (None: 11); initial_soc: the SoC at the first sample without a measured
        soc, 0..1 (None: battery.initial_soc); smoothness: > 0 and below 1e6 (None: 0.001).
        Returns the fit report as a dict."""
        opts = _lib.battery_fit_options_init()
        _fit_options(opts, n_soc=n_soc, initial_soc=initial_soc, smoothness=smoothness)
        cols = [_doubles(c, name) for c, name in ((time_s, "time_s"), (current_A, "current_A"),
                                                  (voltage_V, "voltage_V"))]
        if soc is not None:
            cols.append(_doubles(soc, "soc"))
        n = _same_length(cols)
        report = _lib.new(_lib.hev_fit_report)
        soc_buf = cols[3][0] if soc is not None else None
        self._check(_lib.lib.hev_calibrate_battery(self._handle(), n, cols[0][0], cols[1][0], cols[2][0], soc_buf,
                                                   ctypes.byref(opts), ctypes.byref(report)))
        return _report(report)

    def __repr__(self):
        state = "closed" if self.closed else (self.label or "from JSON")
        return f"<hevsim.Spec {state}>"


#: the ranges of the fits' options (hev_ice_fit_options, hev_battery_fit_options): the C library reads
#: 0 (the node counts) or below 0 (initial_soc, smoothness) as its default, which here is leaving the
#: option out (or None)
_FIT_RANGES = {"n_speed": Range(2, 64, "[2, 64]", "10"), "n_torque": Range(2, 64, "[2, 64]", "10"),
               "n_soc": Range(2, 101, "[2, 101]", "11"),
               "initial_soc": Range(0.0, 1.0, "[0, 1]", "battery.initial_soc"),
               "smoothness": Range(0.0, 1e6, "(0, 1e6)", "0.001", lo_open=True, hi_open=True)}


def _fit_options(opts, **options):
    for name, value in options.items():
        if value is not None:
            setattr(opts, name, option(name, value, _FIT_RANGES[name], integer=name.startswith("n_")))


def _is_scalar(value):
    """numpy scalars and other number-likes that are not sequences."""
    return hasattr(value, "__float__") and not hasattr(value, "__len__")


def _same_length(cols):
    lengths = {n for _, n in cols}
    if len(lengths) != 1:
        raise InvalidArgument(f"the sample columns differ in length: {[n for _, n in cols]}")
    return lengths.pop()


def _report(r):
    return {name: getattr(r, name) for name, _ in r._fields_ if name not in ("struct_size", "reserved")}
