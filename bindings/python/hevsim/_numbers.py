"""Numbers given as arguments and options: their type and range checked here,
before the library sees them, so that a refused value is named as it was
given and none of the C library's sentinels (a value outside an option's
range that its *_INIT macro uses for "the default") is ever taken: leaving
an option out (or None) says "the default" in Python.
"""

from .errors import OutOfRange, WrongType


def number(name, value):
    """value (an int, float, Decimal, Fraction, numpy scalar, ...) as a float; bools refused."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) and not hasattr(value, "__float__"):
        raise WrongType(f"{name}: must be a number, got {value!r}")
    return float(value)


def whole(name, value):
    """value (an int, numpy integer, anything with __index__) as an int; bools and floats refused."""
    if isinstance(value, bool) or not isinstance(value, int) and not hasattr(value, "__index__"):
        raise WrongType(f"{name}: must be a whole number, got {value!r}")
    return int(value)


class Range:
    """An option's allowed range: lo and hi, each included unless lo_open / hi_open; text as the
    message prints it ("[0, 1]", "(0, 0.5)"); default: what leaving the option out gives."""

    def __init__(self, lo, hi, text, default, lo_open=False, hi_open=False):
        self.lo, self.hi, self.text, self.default = lo, hi, text, default
        self.lo_open, self.hi_open = lo_open, hi_open

    def holds(self, x):
        above = self.lo < x if self.lo_open else self.lo <= x
        below = x < self.hi if self.hi_open else x <= self.hi
        return above and below  # NaN: neither


def option(name, value, rng, integer=False):
    """An option's value (a float, or an int when integer) within rng, else OutOfRange naming the
    option, the range, what leaving it out gives, and the value as it was given."""
    x = whole(name, value) if integer else number(name, value)
    if not rng.holds(x):
        raise OutOfRange(f"{name}: must be within {rng.text} (leave it out for {rng.default}), got {value!r}")
    return x
