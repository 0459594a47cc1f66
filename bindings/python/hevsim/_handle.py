"""Ownership of library handles: each Python object owns its own context and
the handle made in it, and frees both, handle first, exactly once: on
close(), at the end of a `with` block, or when it is garbage-collected.
"""

import ctypes
import os

from . import _lib
from .errors import InvalidArgument, WrongType, c_path, c_text, check


class Owned:
    """Base of the objects that own a library handle (self._h) made in their own context (self._ctx)."""

    _destroy = None  # name of the library's *_destroy function
    _h = None
    _ctx = None

    @classmethod
    def _make(cls, label, fn, *args):
        """A new object (label: how the CLI would name it) from the constructor fn(ctx, args..., &out)."""
        self = cls.__new__(cls)
        self.label = label
        self._construct(fn, *args)
        return self

    @classmethod
    def _from_name(cls, what, name, fn):
        """_make from a built-in's name (a str)."""
        if not isinstance(name, str):
            raise WrongType(f"a {what} name is a str, got {name!r}")
        return cls._make(name, fn, c_text(f"the {what} name", name))

    @classmethod
    def _from_path(cls, what, path, fn):
        """_make from a file's path (str, bytes or os.PathLike); what: the method, as messages name it."""
        try:
            path = os.fspath(path)
        except TypeError:
            raise WrongType(f"{what}: a path is a str or os.PathLike, got {path!r}") from None
        return cls._make(str(path), fn, c_path(path))

    def _new_context(self):
        ctx = ctypes.POINTER(_lib.hev_context)()
        check(_lib.lib.hev_context_create(None, ctypes.byref(ctx)), lambda: "hev_context_create failed")
        self._ctx = ctx

    def _construct(self, fn, *args):
        """Call a constructor hev_X(ctx, args..., &out) in a new context; raise with hev_last_error on failure."""
        self._new_context()
        out = fn.argtypes[-1]._type_()
        try:
            st = fn(self._ctx, *args, ctypes.byref(out))
            check(st, lambda: _lib.text(_lib.lib.hev_last_error(self._ctx)))
        except BaseException:
            self.close()
            raise
        self._h = out

    def _handle(self):
        if not self._h:
            raise InvalidArgument(f"{type(self).__name__} is closed")  # a ValueError too
        return self._h

    def close(self):
        """Free the library's memory now (the object cannot be used afterwards). Safe to call twice."""
        h, ctx = self._h, self._ctx
        self._h = self._ctx = None
        if h and _lib is not None:
            getattr(_lib.lib, self._destroy)(h)
        if ctx and _lib is not None:
            _lib.lib.hev_context_destroy(ctx)

    @property
    def closed(self):
        return not self._h

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        try:
            self.close()
        except Exception:  # interpreter shutdown: nothing left to report to
            pass
