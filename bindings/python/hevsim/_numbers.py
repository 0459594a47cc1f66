"""Numbers given as arguments and options: their type and range checked here,
before the library sees them, so that a refused value is named as it was
given and none of the C library's sentinels (a value outside an option's
range that its *_INIT macro uses for "the default") is ever taken: leaving
an option out (or None) says "the default" in Python.
"""

from .errors import OutOfRange, WrongType


def digits(n):
    """The decimal digits of the int n, also beyond the digits str() converts (sys.get_int_max_str_digits)."""
    n = abs(int(n))
    d = max(1, int((n.bit_length() - 1) * 0.30102999566398120) + 1)  # 10 ** (d - 1) <= n, or n < 10
    while n >= 10 ** d:
        d += 1
    return d


def shown(value):
    """value as a message quotes it: its repr, an int too long for one by its number of digits."""
    try:
        return repr(value)
    except ValueError:  # an int beyond sys.get_int_max_str_digits
        return f"an integer of {digits(value)} digits"


def too_large(name, value):
    """The OutOfRange for a number float() cannot hold (an int or Fraction beyond 1.8e308)."""
    what = f"an integer of {digits(value)} digits" if hasattr(value, "__index__") else shown(value)
    return OutOfRange(f"{name}: too large for a number, got {what}")


def number(name, value):
    """value (an int, float, Decimal, Fraction, numpy scalar, ...) as a float; bools refused, an int
    too large for a float refused (OutOfRange), not made inf."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) and not hasattr(value, "__float__"):
        raise WrongType(f"{name}: must be a number, got {shown(value)}")
    try:
        return float(value)
    except OverflowError:
        raise too_large(name, value) from None
    except (TypeError, ValueError) as e:  # a __float__ that refuses (a numpy array of several elements)
        raise WrongType(f"{name}: must be a number, got {shown(value)} ({e})") from None


def whole(name, value):
    """value (an int, numpy integer, anything with __index__) as an int. Bools are refused, and so are
    floats, 2.0 too, as Python's range() and the CLI's --repeat 2.0 refuse them: the message names
    the type given, since the value may well be whole."""
    if isinstance(value, bool) or not isinstance(value, int) and not hasattr(value, "__index__"):
        raise WrongType(f"{name}: must be an int, got {shown(value)} (a {type(value).__name__})")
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
        raise OutOfRange(f"{name}: must be within {rng.text} (leave it out for {rng.default}), got {shown(value)}")
    return x
