"""Exceptions: one class per status code of enum hev_status.

Every exception carries ``.status`` (the C status code) and ``.message`` (the
library's detail text, e.g. ``"mass_kg: must be >= 50, got -5"``, or the
status text when the library gave none). The classes also derive from the
built-in exception that fits (ValueError, KeyError, OSError, ...), so
``except ValueError`` works as a Python user expects.

    Error
    +-- InvalidArgument     HEV_ERR_ARG           (ValueError)
    +-- OutOfMemory         HEV_ERR_NOMEM         (MemoryError)
    +-- BadInput            the statuses the CLI exits with 3 for
    |   +-- FileError       HEV_ERR_IO            (OSError)
    |   +-- ParseError      HEV_ERR_PARSE         (ValueError)
    |   +-- UnknownKey      HEV_ERR_KEY           (KeyError)
    |   +-- WrongType       HEV_ERR_TYPE          (TypeError)
    |   +-- OutOfRange      HEV_ERR_RANGE         (ValueError)
    |   +-- NotFound        HEV_ERR_NOT_FOUND     (LookupError)
    |   +-- Unsupported     HEV_ERR_UNSUPPORTED
    |   +-- Inconsistent    HEV_ERR_INCONSISTENT  (ValueError)
    |   +-- CycleError      HEV_ERR_CYCLE         (ValueError)
    +-- SimulationError     HEV_ERR_SIMULATION    (RuntimeError)
    +-- Aborted             HEV_ERR_ABORTED
"""

from . import _lib


class Error(Exception):
    """A failure reported by libhevsim (or found by this package before calling it)."""

    #: the enum hev_status value of this class
    status = None

    def __init__(self, message, status=None):
        if status is not None:
            self.status = status
        if not message:
            message = _lib.text(_lib.lib.hev_status_string(self.status or 0))
        self.message = message
        super().__init__(message)

    def __str__(self):  # KeyError would quote the message
        return self.message


class InvalidArgument(Error, ValueError):
    status = _lib.HEV_ERR_ARG


class OutOfMemory(Error, MemoryError):
    status = _lib.HEV_ERR_NOMEM


class BadInput(Error):
    """A vehicle description, parameter value or cycle was rejected (the CLI's exit status 3)."""


class FileError(BadInput, OSError):
    status = _lib.HEV_ERR_IO


class ParseError(BadInput, ValueError):
    status = _lib.HEV_ERR_PARSE


class UnknownKey(BadInput, KeyError):
    status = _lib.HEV_ERR_KEY


class WrongType(BadInput, TypeError):
    status = _lib.HEV_ERR_TYPE


class OutOfRange(BadInput, ValueError):
    status = _lib.HEV_ERR_RANGE


class NotFound(BadInput, LookupError):
    status = _lib.HEV_ERR_NOT_FOUND


class Unsupported(BadInput):
    status = _lib.HEV_ERR_UNSUPPORTED


class Inconsistent(BadInput, ValueError):
    status = _lib.HEV_ERR_INCONSISTENT


class CycleError(BadInput, ValueError):
    status = _lib.HEV_ERR_CYCLE


class SimulationError(Error, RuntimeError):
    status = _lib.HEV_ERR_SIMULATION


class Aborted(Error):
    status = _lib.HEV_ERR_ABORTED


#: status code -> exception class
BY_STATUS = {cls.status: cls for cls in (
    InvalidArgument, OutOfMemory, FileError, ParseError, UnknownKey, WrongType, OutOfRange, NotFound,
    Unsupported, Inconsistent, SimulationError, Aborted, CycleError)}


def error_for(status, message):
    """The exception for a status code and the library's message."""
    cls = BY_STATUS.get(status)
    if cls is None:  # a status newer than this package
        return Error(message or f"status {status}", status)
    return cls(message)


def check(status, message_fn):
    """Raise the exception for status unless it is HEV_OK; message_fn() gives the library's detail."""
    if status != _lib.HEV_OK:
        raise error_for(status, message_fn())


def c_text(what, text):
    """text (str) as the C string the library reads; a NUL would end it there, so that the library
    would read less than was given: refused."""
    if "\0" in text:
        raise InvalidArgument(f"{what}: holds a NUL character, got {text!r}")
    return text.encode("utf-8")


def c_path(path):
    """A file's path (str or os.PathLike) as the C string the library reads, NUL refused."""
    import os
    b = os.fsencode(os.fspath(path))
    if b"\0" in b:
        raise InvalidArgument(f"path: holds a NUL character, got {path!r}")
    return b
