"""Vehicles (hev_vehicle), runs, test procedures and their results."""

import ctypes

from . import _fields, _lib
from ._handle import Owned
from .cycle import Cycle
from ._numbers import Range, number, option
from .errors import InvalidArgument, UnknownKey, c_text, check
from .spec import Spec

try:
    import numpy as _np
except ImportError:  # numpy is optional: the trace is then lists
    _np = None

_ICE_STARTS = {"vehicle": _lib.HEV_ICE_START_VEHICLE, "cold": _lib.HEV_ICE_START_COLD,
               "hot": _lib.HEV_ICE_START_HOT}
_INTEGRATORS = {"explicit": _lib.HEV_INTEGRATOR_EXPLICIT, "cvode": _lib.HEV_INTEGRATOR_CVODE}

#: the keyword options of Vehicle.run / hevsim.run (besides cs, cd, trace)
RUN_OPTIONS = ("initial_soc", "repeat", "ice_start", "ice_temperature_C", "integrator", "ambient_C", "substeps",
               "s_const", "cs_tolerance")
#: the keyword options of a procedure (docs/procedures.md)
PROCEDURE_OPTIONS = ("rcb_efficiency", "rcb_soc_step", "cs_tolerance", "max_cd_cycles")


def _choice(name, value, table):
    if value not in table:
        raise InvalidArgument(f"{name}: must be one of {', '.join(table)}, got {value!r}")
    return table[value]


def _unknown_options(options, allowed, what):
    bad = sorted(set(options) - set(allowed))
    if bad:
        raise InvalidArgument(f"{what}: unknown option{'s' if len(bad) > 1 else ''} {', '.join(bad)} "
                              f"(allowed: {', '.join(allowed)})")


_VEHICLES = "the vehicle's"
#: the ranges of run options given as numbers; the C library reads a value
#: outside some of them as "the vehicle's" or its default (its
#: HEV_RUN_OPTIONS_INIT sentinels), while here leaving the option out (or
#: None) says that. Each range is the whole of the library's, so that its
#: messages, which offer those sentinels ("or <= 0 for the vehicle's"), are
#: never the ones a Python caller reads (a vehicle's own bounds, such as
#: ecms.s_min..s_max for s_const, are the library's to check).
_RUN_RANGES = {"initial_soc": Range(0.0, 1.0, "[0, 1]", _VEHICLES),
               "ambient_C": Range(-40.0, 60.0, "[-40, 60] degC", _VEHICLES),
               "repeat": Range(1, 1000, "[1, 1000]", "1"), "substeps": Range(1, 1000, "[1, 1000]", "1"),
               "s_const": Range(0.0, 1000.0, "(0, 1000]", _VEHICLES, lo_open=True),
               "cs_tolerance": Range(0.0, 0.5, "(0, 0.5)", "0.0005", lo_open=True, hi_open=True)}
_RUN_INTEGERS = ("repeat", "substeps")


def _run_number(name, value):
    if name in _RUN_RANGES:
        return option(name, value, _RUN_RANGES[name], integer=name in _RUN_INTEGERS)
    return number(name, value)


#: the ranges of procedure options (hev_procedure_options): the C library reads 0 or below as its
#: default, which here is leaving the option out (or None)
_PROCEDURE_RANGES = {"rcb_efficiency": Range(0.1, 1.0, "[0.1, 1]", "0.67"),
                     "rcb_soc_step": Range(0.0, 0.5, "(0, 0.5]", "0.05", lo_open=True),
                     "cs_tolerance": Range(0.0, 0.5, "(0, 0.5)", "0.0005", lo_open=True, hi_open=True),
                     "max_cd_cycles": Range(1, 1000, "[1, 1000]", "64")}


def _procedure_options(options):
    o = _lib.procedure_options_init()
    for name, value in options.items():
        if value is not None:
            setattr(o, name, option(name, value, _PROCEDURE_RANGES[name], integer=name == "max_cd_cycles"))
    return o


def _run_options(cs, cd, options):
    _unknown_options(options, RUN_OPTIONS, "run")
    if cs and cd:
        raise InvalidArgument("run: cs and cd exclude each other (a charge-sustaining or a charge-depleting run)")
    o = _lib.run_options_init()
    o.charge_sustaining, o.charge_depleting = int(bool(cs)), int(bool(cd))
    given = {k: v for k, v in options.items() if v is not None}
    ice_start = given.pop("ice_start", None)
    if isinstance(ice_start, str):
        o.ice_start = _choice("ice_start", ice_start, _ICE_STARTS)
    elif ice_start is not None:  # a temperature
        o.ice_start, o.ice_temperature_C = _lib.HEV_ICE_START_GIVEN, number("ice_start", ice_start)
    if "integrator" in given:
        o.integrator = _choice("integrator", given.pop("integrator"), _INTEGRATORS)
    if "ice_temperature_C" in given:
        if ice_start is not None:
            raise InvalidArgument(f"run: ice_start {ice_start!r} and ice_temperature_C {given['ice_temperature_C']!r} "
                                  "exclude each other (a temperature is ice_start's too)")
        o.ice_start = _lib.HEV_ICE_START_GIVEN
    for name, value in given.items():
        setattr(o, name, _run_number(name, value))
    return o


def _phase_dicts(buf, n):
    out = []
    for k in range(n):
        d = {"name": _lib.text(buf[k].name)}
        d.update(_fields.as_dict(buf[k], _fields.PHASE))
        out.append(d)
    return out


def _phase_buffer(n):
    buf = (_lib.hev_phase_result * max(n, 1))()
    buf[0].struct_size = ctypes.sizeof(_lib.hev_phase_result)
    return buf


def _state_row(s):
    """One hev_state as a dict of trace columns."""
    row = {name: getattr(s, name) for name, _ in _fields.TRACE_SCALARS}
    for array, _ in _fields.TRACE_ARRAYS:
        values = getattr(s, array)
        for k, p in enumerate(_lib.EM_POSITIONS):
            row[f"{array}_{p}"] = values[k]
    return row


def _state_dtype():
    """hev_state as a numpy dtype, field offsets from ctypes (the C layout)."""
    kinds = {ctypes.c_int32: "<i4", ctypes.c_uint32: "<u4", ctypes.c_double: "<f8"}
    names, formats, offsets = [], [], []
    for name, ctype in _lib.hev_state._fields_:
        names.append(name)
        offsets.append(getattr(_lib.hev_state, name).offset)
        if issubclass(ctype, ctypes.Array):
            formats.append((kinds[ctype._type_], ctype._length_))
        else:
            formats.append(kinds[ctype])
    return _np.dtype({"names": names, "formats": formats, "offsets": offsets,
                      "itemsize": ctypes.sizeof(_lib.hev_state)})


class Trace:
    """The per-step trace of a run: one column per field of hev_state, named (and ordered) as
    the columns of `hevsim run --trace FILE.csv`, each a numpy array (a list without numpy)
    with one value per step. trace.units gives each column's unit ("" for counts, flags and
    fractions)."""

    def __init__(self, columns):
        self._columns = columns
        self.units = dict(_fields.TRACE_COLUMNS)

    @classmethod
    def _from_buffer(cls, buf, n):
        if _np is not None:
            a = _np.frombuffer(buf, dtype=_state_dtype(), count=n)
            cols = {name: a[name].copy() for name, _ in _fields.TRACE_SCALARS}
            for array, _ in _fields.TRACE_ARRAYS:
                for k, p in enumerate(_lib.EM_POSITIONS):
                    cols[f"{array}_{p}"] = a[array][:, k].copy()
            return cls(cols)
        rows = [_state_row(buf[i]) for i in range(n)]
        return cls({name: [r[name] for r in rows] for name, _ in _fields.TRACE_COLUMNS})

    @property
    def columns(self):
        return list(self._columns)

    def __getitem__(self, name):
        try:
            return self._columns[name]
        except KeyError:
            raise UnknownKey(f"{name}: no such trace column (see Trace.columns)") from None

    def __contains__(self, name):
        return name in self._columns

    def __iter__(self):
        return iter(self._columns)

    def __len__(self):
        """Number of steps (rows)."""
        return len(self._columns["time_s"])

    def items(self):
        return self._columns.items()

    def to_pandas(self):
        """A pandas DataFrame with one row per step (needs pandas)."""
        import pandas
        return pandas.DataFrame(self._columns)

    def __repr__(self):
        return f"<hevsim.Trace {len(self)} steps x {len(self._columns)} columns>"


class Result:
    """The result of a run or of a test procedure.

    summary  dict: every figure under the member name of `hevsim run --json` (a procedure's:
             those of `hevsim run --procedure X --json`), in the same order; units in .units
    phases   list of dicts, one per phase driven (name, cycle_index, ..., as --json's "phases")
    trace    Trace of the run (None for a procedure or a run with trace=False)
    procedure the procedure's name ("wltp", ...) or None for a run
    vehicle, cycle  the labels --json prints (preset name or file, cycle name or file)
    """

    def __init__(self, summary, units, phases, trace, procedure, vehicle, cycle):
        self.summary = summary
        self.units = units
        self.phases = phases
        self.trace = trace
        self.procedure = procedure
        self.vehicle = vehicle
        self.cycle = cycle
        self.version = version_string()

    def __getitem__(self, name):
        try:
            return self.summary[name]
        except KeyError:
            raise UnknownKey(f"{name}: no such figure in the summary (see Result.summary)") from None

    def to_dict(self):
        """The object `hevsim run --json` (or `--procedure X --json`) prints, as a dict."""
        d = {"hevsim_version": self.version, "vehicle": self.vehicle}
        if self.procedure:
            d["procedure"] = self.procedure
        d["cycle"] = self.cycle
        d.update(self.summary)
        d["phases"] = [dict(p) for p in self.phases]
        return d

    def to_pandas(self, what="trace"):
        """A pandas DataFrame of the trace (what="trace"), the phases ("phases") or the summary
        ("summary": one row per figure with its unit). Needs pandas."""
        import pandas
        if what == "trace":
            return self._need_trace().to_pandas()
        if what == "phases":
            return pandas.DataFrame(self.phases)
        if what == "summary":
            return pandas.DataFrame({"value": list(self.summary.values()),
                                     "unit": [self.units[k] for k in self.summary]}, index=list(self.summary))
        raise InvalidArgument(f"to_pandas: what must be 'trace', 'phases' or 'summary', got {what!r}")

    def _need_trace(self):
        if self.trace is None:
            raise InvalidArgument("this result has no trace (a procedure, or a run with trace=False)")
        return self.trace

    def plot(self, path=None, title=None):
        """Speed, power by machine, SoC, ICE state and mode against time (needs matplotlib; no display:
        the Agg renderer). Writes the figure to path (PNG, SVG, PDF by the suffix) when given, and
        returns the matplotlib Figure."""
        from .plot import plot_result
        return plot_result(self, path, title)

    def __repr__(self):
        what = f"procedure {self.procedure}" if self.procedure else "run"
        return (f"<hevsim.Result {what}: {self.vehicle} on {self.cycle}, "
                f"{self.summary['co2_g_per_km']:.2f} g CO2/km>")


def version_string():
    return _lib.text(_lib.lib.hev_version_string())


def _vehicle_label(spec):
    if spec.label:
        return spec.label
    name = spec["name"]
    return name or "(JSON)"


class Vehicle(Owned):
    """A simulation instance made from a Spec (hev_vehicle_create): run whole cycles, run a test
    procedure, or step it yourself. The spec may be changed or closed afterwards."""

    _destroy = "hev_vehicle_destroy"

    def __init__(self, spec):
        owned = isinstance(spec, str)
        spec = Spec.from_preset(spec) if owned else spec
        if not isinstance(spec, Spec):
            raise InvalidArgument(f"Vehicle needs a hevsim.Spec or a preset name, got {spec!r}")
        try:
            self.label = _vehicle_label(spec)
            self._construct(_lib.lib.hev_vehicle_create, spec._handle())
        finally:
            if owned:
                spec.close()

    def _error(self):
        return _lib.text(_lib.lib.hev_vehicle_error(self._handle()))

    def run(self, cycle="wltc3b", cs=False, cd=False, trace=True, **options):
        """Simulate the cycle (hev_run): options initial_soc, repeat, ice_start ("vehicle", "cold", "hot",
        or a temperature in degC), ice_temperature_C, integrator ("explicit", "cvode"), ambient_C,
        substeps, s_const, cs_tolerance. Returns a Result."""
        opts = _run_options(cs, cd, options)
        owned = not isinstance(cycle, Cycle)
        cyc = Cycle.of(cycle)
        try:
            info = cyc.info()
            # buffers for the run's phases and steps; for a repeat outside 1..1000 none are made: the
            # library refuses it before it looks at them
            repeats = opts.repeat if 0 < opts.repeat <= 1000 else 1
            n_phases = max(info["n_phases"], 1) * repeats
            phases = _phase_buffer(n_phases)
            opts.phases, opts.phase_capacity = phases, n_phases
            steps = (info["n_samples"] - 1) * repeats
            buf = None
            if trace and steps > 0:
                buf = (_lib.hev_state * steps)()
                buf[0].struct_size = ctypes.sizeof(_lib.hev_state)
                opts.trace, opts.trace_capacity = buf, steps
            s = _lib.new(_lib.hev_summary)
            check(_lib.lib.hev_run(self._handle(), cyc._handle(), ctypes.byref(opts), ctypes.byref(s),
                                   _lib.hev_trace_fn(), None), self._error)
            ph = _phase_dicts(phases, min(s.n_phases, n_phases))
            tr = Trace._from_buffer(buf, s.n_steps) if buf is not None else None
            label = cycle if isinstance(cycle, str) else cyc.label
        finally:
            if owned:
                cyc.close()
        summary = _fields.as_dict(s, _fields.SUMMARY)
        return Result(summary, dict(_fields.SUMMARY), ph, tr, None, self.label, label)

    def procedure(self, name, cycle=None, **options):
        """Run a test procedure (hev_procedure_run): "wltp", "phev-wltp", "ftp75", "hwfet", "us06";
        cycle None is the procedure's own. Options rcb_efficiency, rcb_soc_step, cs_tolerance,
        max_cd_cycles (docs/procedures.md). Returns a Result whose summary holds the procedure's
        figures."""
        _unknown_options(options, PROCEDURE_OPTIONS, f"procedure {name}")
        p = ctypes.c_int32()
        st = _lib.lib.hev_procedure_from_name(c_text("procedure", str(name)), ctypes.byref(p))
        if st != _lib.HEV_OK:
            raise InvalidArgument(f"procedure: must be one of {', '.join(procedures())}, got {name!r}")
        o = _procedure_options(options)
        o.procedure = p.value
        owned = cycle is not None and not isinstance(cycle, Cycle)
        cyc = Cycle.of(cycle) if cycle is not None else None
        try:
            o.cycle = ctypes.cast(cyc._handle(), ctypes.c_void_p) if cyc is not None else None
            capacity = (o.max_cd_cycles or 64) * 8
            while True:
                phases = _phase_buffer(capacity)
                o.phases, o.phase_capacity = phases, capacity
                r = _lib.new(_lib.hev_procedure_result)
                check(_lib.lib.hev_procedure_run(self._handle(), ctypes.byref(o), ctypes.byref(r)), self._error)
                if r.n_phases <= capacity:
                    break
                capacity = r.n_phases  # the run is deterministic: again with room for every phase
            ph = _phase_dicts(phases, r.n_phases)
            if cyc is None:
                label = "(the procedure's)"
            else:
                label = cycle if isinstance(cycle, str) else cyc.label
        finally:
            if owned:
                cyc.close()
        summary = _fields.as_dict(r, _fields.PROCEDURE)
        return Result(summary, dict(_fields.PROCEDURE), ph, None, _lib.text(_lib.lib.hev_procedure_name(r.procedure)),
                      self.label, label)

    # -- stepping ------------------------------------------------------------

    def reset(self, initial_soc=None):
        """Back to time 0 with cumulative figures 0 (hev_vehicle_reset)."""
        o = _lib.run_options_init()
        if initial_soc is not None:
            o.initial_soc = _run_number("initial_soc", initial_soc)
        check(_lib.lib.hev_vehicle_reset(self._handle(), ctypes.byref(o)), self._error)

    def step(self, dt_s, speed_mps, accel_mps2=0.0, slope_percent=0.0):
        """Simulate one step (hev_step); returns the state after it as a dict of trace columns."""
        values = dict(dt_s=dt_s, speed_mps=speed_mps, accel_mps2=accel_mps2, slope_percent=slope_percent)
        inp = _lib.new(_lib.hev_step_input, **{k: number(k, v) for k, v in values.items()})
        s = _lib.new(_lib.hev_state)
        check(_lib.lib.hev_step(self._handle(), ctypes.byref(inp), ctypes.byref(s)), self._error)
        return _state_row(s)

    def state(self):
        """The state after the last step (hev_get_state), as a dict of trace columns."""
        s = _lib.new(_lib.hev_state)
        check(_lib.lib.hev_get_state(self._handle(), ctypes.byref(s)), self._error)
        return _state_row(s)

    def summary(self):
        """The summary of what was stepped since the last reset (hev_get_summary), as Result.summary."""
        s = _lib.new(_lib.hev_summary)
        check(_lib.lib.hev_get_summary(self._handle(), ctypes.byref(s)), self._error)
        return _fields.as_dict(s, _fields.SUMMARY)

    def __repr__(self):
        return f"<hevsim.Vehicle {'closed' if self.closed else self.label}>"


def procedures():
    """The names of the test procedures ("wltp", "phev-wltp", "ftp75", "hwfet", "us06")."""
    out = []
    while _lib.lib.hev_procedure_name(len(out)) is not None:
        out.append(_lib.text(_lib.lib.hev_procedure_name(len(out))))
    return out


def integrator_available(name):
    """Whether this build of the library has the integrator ("explicit", "cvode")."""
    return bool(_lib.lib.hev_integrator_available(_choice("integrator", name, _INTEGRATORS)))


def run(spec, cycle=None, cs=False, cd=False, procedure=None, **options):
    """Simulate a vehicle over a cycle, as `hevsim run` does, and return a Result.

    spec       a hevsim.Spec, or the name of a preset
    cycle      a hevsim.Cycle, a built-in cycle's name or a CSV path; None: "wltc3b" for a run,
               the procedure's own cycle for a procedure
    cs, cd     a charge-sustaining (--cs) or charge-depleting (--cd) run
    procedure  None for one run, or "wltp", "phev-wltp", "ftp75", "hwfet", "us06" (--procedure)
    options    a run's: initial_soc, repeat, ice_start, ice_temperature_C, integrator, ambient_C,
               substeps, s_const, cs_tolerance, trace (default True);
               a procedure's: rcb_efficiency, rcb_soc_step, cs_tolerance, max_cd_cycles
    """
    with Vehicle(spec) as vehicle:
        if procedure is None:
            return vehicle.run("wltc3b" if cycle is None else cycle, cs=cs, cd=cd, **options)
        if cs or cd:
            raise InvalidArgument(f"procedure {procedure}: a procedure sets its runs itself: it excludes cs and cd")
        if "trace" in options:
            raise InvalidArgument(f"procedure {procedure}: a procedure has no trace (it is several runs)")
        return vehicle.procedure(procedure, cycle, **options)

