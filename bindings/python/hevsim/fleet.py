"""Fleet runs: hevsim.fleet(...) over the library's fleet engine (docs/fleet.md).

The rows go to a fleet CSV (id, base, then one column per parameter key),
hev_fleet_run runs them on the library's threads, and the output CSV comes
back as one dict per vehicle and run, in input order: the same file
`hevsim fleet` writes, with the same figures as `hevsim run --json`.
"""

import csv
import ctypes
import json
import os
import signal
import tempfile
import threading

from . import _lib
from ._numbers import shown, whole
from .errors import OutOfRange, WrongType, c_path, c_text, check


def max_jobs():
    """Threads a fleet run can use: the cores, or 1 in a build without OpenMP."""
    return int(_lib.lib.hev_fleet_max_jobs())


def _value(text):
    """A figure of the output as int or float; None for an empty cell (a figure a run does not have,
    every figure of a failed run); other text as it is."""
    if text == "":
        return None
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return text


def _strings(name, values):
    if isinstance(values, str):
        values = [values]
    try:
        values = list(values)
    except TypeError:  # not iterable (None, a number)
        raise WrongType(f"{name}: a list of str, got {values!r}") from None
    if not all(isinstance(v, str) for v in values):
        raise WrongType(f"{name}: a list of str, got {values!r}")
    return values


def _cell(value, where):
    """A row's value as its CSV cell: a sequence of numbers (list, tuple, numpy array) as the JSON
    array an array key takes, anything else as its text."""
    if isinstance(value, (bytes, bytearray, dict)):  # codes or keys, never the numbers of an array
        raise WrongType(f"{where}: a number, a word or a sequence of numbers, got {value!r}")
    if isinstance(value, str) or not hasattr(value, "__iter__"):
        return value
    try:
        return json.dumps([float(x) for x in value])
    except (TypeError, ValueError, OverflowError) as e:
        raise WrongType(f"{where}: a sequence of numbers ({e})") from None


def _count(name, value, hi):
    n = whole(name, value)
    if not 0 <= n <= hi:
        raise OutOfRange(f"{name}: must be within [0, {hi}] (0: the default), got {shown(value)}")
    return n


def _write_rows(path, rows):
    """The fleet CSV of rows (dicts with 'id', 'base' and parameter keys), quoted by the csv module."""
    if isinstance(rows, (str, bytes, bytearray, dict)) or not hasattr(rows, "__iter__"):
        raise WrongType(f"rows: a sequence of dicts with 'id' and 'base', got {rows!r}")
    rows = list(rows)  # read twice below (the keys, then the cells): a generator gives no rows the second time
    keys = []
    for i, row in enumerate(rows):
        if not isinstance(row, dict) or "id" not in row or "base" not in row:
            raise WrongType(f"rows[{i}]: a dict with 'id' and 'base' (a preset name or vehicle file), got {row!r}")
        keys += [k for k in row if k not in ("id", "base") and k not in keys]
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["id", "base"] + keys)
        for i, row in enumerate(rows):
            w.writerow([row["id"], row["base"]] + ["" if row.get(k) is None else _cell(row[k], f"rows[{i}][{k!r}]")
                                                   for k in keys])


def fleet(rows, procedures=(), cycles=(), cs=False, jobs=0, chunk_rows=0):
    """Run every vehicle of rows over the procedures and cycles on `jobs` threads (0: every core).

    rows: an iterable (a list, a generator) of dicts {"id": ..., "base": preset name or vehicle file,
    "<key>": value, ...} (a key missing from a row keeps the base's value). Returns one dict per vehicle and run, in
    input order, with `row`, `id`, `base`, `procedure`, `cycle`, `status` ("ok" or the error code),
    `error` (the message naming the row and column; "" for "ok") and the figures (None where the run has
    none: every figure of a failed run). A bad row never stops the run.
    Ctrl-C (SIGINT, when called from the main thread) stops it after the chunk of rows being run
    and raises KeyboardInterrupt.
    """
    jobs = _count("jobs", jobs, 1024)
    chunk_rows = _count("chunk_rows", chunk_rows, 1000000)
    procedures = _strings("procedures", procedures)
    cycles = _strings("cycles", cycles)
    if not procedures and not cycles:
        raise WrongType("fleet: give at least one procedure or cycle")
    with tempfile.TemporaryDirectory(prefix="hevsim-fleet-") as tmp:
        fleet_path = os.path.join(tmp, "fleet.csv")
        out_path = os.path.join(tmp, "results.csv")
        _write_rows(fleet_path, rows)
        proc = (ctypes.c_char_p * max(1, len(procedures)))(*[c_text("procedures", p) for p in procedures])
        cyc = (ctypes.c_char_p * max(1, len(cycles)))(*[c_path(c) for c in cycles])
        o = _lib.new(_lib.hev_fleet_options, format=0, n_procedures=len(procedures), n_cycles=len(cycles),
                     charge_sustaining=1 if cs else 0, jobs=jobs, chunk_rows=chunk_rows)
        o.procedures = ctypes.cast(proc, ctypes.POINTER(ctypes.c_char_p))
        o.cycles = ctypes.cast(cyc, ctypes.POINTER(ctypes.c_char_p))
        o.base_dir = os.fsencode(os.getcwd())  # relative vehicle files as the caller sees them
        report = _lib.new(_lib.hev_fleet_report)
        ctx = ctypes.POINTER(_lib.hev_context)()
        check(_lib.lib.hev_context_create(None, ctypes.byref(ctx)), lambda: "hev_context_create failed")
        # Ctrl-C: the library calls progress between chunks on this thread, where Python then runs
        # the handler (signals are only handled in the main thread, between bytecodes)
        interrupted = []
        # a handler installed from C (embedded Python: getsignal gives None) cannot be put back
        main = threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGINT) is not None
        progress = _lib.hev_fleet_progress_fn(lambda user, done, total: 1 if interrupted else 0)
        if main:
            o.progress = progress
            previous = signal.signal(signal.SIGINT, lambda sig, frame: interrupted.append(sig))
        try:
            st = _lib.lib.hev_fleet_run(ctx, os.fsencode(fleet_path), os.fsencode(out_path), ctypes.byref(o),
                                        ctypes.byref(report))
            if interrupted:
                raise KeyboardInterrupt
            check(st, lambda: _lib.text(_lib.lib.hev_last_error(ctx)))
        finally:
            if main:
                signal.signal(signal.SIGINT, previous)
            _lib.lib.hev_context_destroy(ctx)
        with open(out_path, newline="", encoding="utf-8") as f:
            return [{k: (v if k in ("id", "base", "procedure", "cycle", "status", "error") else _value(v))
                     for k, v in r.items()} for r in csv.DictReader(f)]
