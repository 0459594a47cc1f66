"""Driving cycles (hev_cycle)."""

import ctypes
import os

from . import _lib
from ._handle import Owned
from .errors import InvalidArgument, WrongType, check

try:
    import numpy as _np
except ImportError:  # numpy is optional
    _np = None


def cycles():
    """The names of the built-in cycles ("wltc1", ..., "wltc3b", "nedc", ...)."""
    return [_lib.text(_lib.lib.hev_cycle_builtin_name(i)) for i in range(_lib.lib.hev_cycle_builtin_count())]


def _doubles(values, what, optional=False):
    if values is None and optional:
        return None, None
    if values is None or isinstance(values, (str, bytes, bytearray)):  # characters or codes, never samples
        raise WrongType(f"Cycle.from_arrays: {what} must be a sequence of numbers, got {values!r}")
    try:
        seq = [float(v) for v in values]
    except (TypeError, ValueError, OverflowError) as e:
        raise WrongType(f"Cycle.from_arrays: {what} must be a sequence of numbers ({e})") from None
    return (ctypes.c_double * len(seq))(*seq), len(seq)


class Cycle(Owned):
    """A driving cycle: samples of time (s), speed (m/s) and slope (%).

        Cycle.builtin("wltc3b")
        Cycle.from_csv("trip.csv")            # time_s, speed_kmh or speed_mps, [slope_percent | altitude_m]
        Cycle.from_arrays(t, v, slope=None)   # t in s, v in m/s, slope in percent (100 * rise / run)
    """

    _destroy = "hev_cycle_destroy"

    def __init__(self, *_args, **_kwargs):
        raise TypeError("use Cycle.builtin(name), Cycle.from_csv(path) or Cycle.from_arrays(t, v, slope=None)")

    @classmethod
    def builtin(cls, name):
        """A built-in cycle (hevsim.cycles()); NotFound for an unknown name."""
        return cls._from_name("cycle", name, _lib.lib.hev_cycle_builtin)

    @classmethod
    def from_csv(cls, path):
        """A cycle from a CSV file with a header row (docs/cycles.md); FileError, ParseError or
        CycleError name the file, line and column."""
        return cls._from_path("Cycle.from_csv", path, _lib.lib.hev_cycle_from_csv)

    @classmethod
    def from_arrays(cls, t, v, slope=None, name=None):
        """A cycle from samples: t (s, strictly increasing), v (m/s, >= 0), slope (%, or None for flat).
        The arrays are copied. CycleError names the sample that breaks a rule."""
        tb, nt = _doubles(t, "t")
        vb, nv = _doubles(v, "v")
        sb, ns = _doubles(slope, "slope", optional=True)
        if nt != nv or (ns is not None and ns != nt):
            lengths = f"t has {nt}, v has {nv}" + (f", slope has {ns}" if ns is not None else "")
            raise InvalidArgument(f"Cycle.from_arrays: the arrays differ in length ({lengths} samples)")
        if name is not None and not isinstance(name, str):
            raise WrongType(f"Cycle.from_arrays: name is a str, got {name!r}")
        # the library names such a cycle "custom"; name labels it here (Cycle.name, Result.cycle)
        c = cls._make(name or "custom", _lib.lib.hev_cycle_from_arrays, nt, tb, vb, sb)
        c._given_name = name
        return c

    @classmethod
    def of(cls, cycle):
        """cycle itself, or the built-in cycle of that name, or a CSV file (a path)."""
        if isinstance(cycle, Cycle):
            return cycle
        if isinstance(cycle, str) and cycle in cycles():
            return cls.builtin(cycle)
        if isinstance(cycle, (str, os.PathLike)):
            # as the CLI: a built-in name first; a word that is no file is taken for a (wrong) name
            if isinstance(cycle, str) and not os.path.exists(cycle) and not any(c in cycle for c in "./\\"):
                return cls.builtin(cycle)  # NotFound, naming it
            return cls.from_csv(cycle)
        raise WrongType(f"a cycle is a hevsim.Cycle, a built-in name or a CSV path, got {cycle!r}")

    # -- what it holds -------------------------------------------------------

    def info(self):
        """hev_cycle_info as a dict: name, n_samples, n_phases, duration_s, distance_m, max_speed_mps,
        mean_speed_mps."""
        i = _lib.new(_lib.hev_cycle_info)
        check(_lib.lib.hev_cycle_get_info(self._handle(), ctypes.byref(i)), lambda: "hev_cycle_get_info failed")
        d = {name: getattr(i, name) for name, _ in i._fields_ if name != "struct_size"}
        d["name"] = _lib.text(i.name)
        return d

    @property
    def name(self):
        """The library's name of the cycle (a built-in's, a file's), or the name from_arrays was given."""
        return self._given_name or self.info()["name"]

    _given_name = None

    def __len__(self):
        """Number of samples (the cycle has len - 1 steps)."""
        return self.info()["n_samples"]

    def phases(self):
        """The named phases: a list of dicts (name, first_sample, last_sample, t_start_s, t_end_s,
        distance_m); empty for a cycle without phases."""
        out = []
        for k in range(self.info()["n_phases"]):
            p = _lib.new(_lib.hev_phase_info)
            check(_lib.lib.hev_cycle_get_phase(self._handle(), k, ctypes.byref(p)),
                  lambda: "hev_cycle_get_phase failed")
            d = {name: getattr(p, name) for name, _ in p._fields_ if name != "struct_size"}
            d["name"] = _lib.text(p.name)
            out.append(d)
        return out

    def samples(self):
        """(time_s, speed_mps, slope_percent): numpy arrays when numpy is installed, else lists."""
        n = len(self)
        t, v, s = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
        cols = ([], [], [])
        for k in range(n):
            check(_lib.lib.hev_cycle_get_sample(self._handle(), k, ctypes.byref(t), ctypes.byref(v),
                                                ctypes.byref(s)), lambda: "hev_cycle_get_sample failed")
            for col, x in zip(cols, (t, v, s)):
                col.append(x.value)
        if _np is not None:
            return tuple(_np.array(c) for c in cols)
        return cols

    def __repr__(self):
        if self.closed:
            return "<hevsim.Cycle closed>"
        i = self.info()
        return f"<hevsim.Cycle {i['name']}: {i['n_samples']} samples, {i['distance_m'] / 1000:.3f} km>"
