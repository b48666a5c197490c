"""Checked types of the numeric command-line options (argparse ``type=``).

A bad value is one line from argparse (``shrm: error: argument --tol: ...``) and exit 2, never
a later NaN, overflow or misleading message.  Bounds a user may need to know are stated in the
message and in the option's help.
"""
import argparse
import math


def positive_float(maximum=None):
    """An argparse type: a finite number > 0 (and <= ``maximum`` when given)."""
    def parse(s):
        try:
            v = float(s)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {s!r}") from None
        if not (math.isfinite(v) and v > 0):
            raise argparse.ArgumentTypeError(f"must be a finite positive number, got {s}")
        if maximum is not None and v > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum:g}, got {s}")
        return v
    return parse


def finite_float(s):
    """An argparse type: a finite number (a coordinate, an angle)."""
    try:
        v = float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {s!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {s}")
    return v


def bounded_float(maximum, unit):
    """An argparse type: a finite number of magnitude at most ``maximum`` (in ``unit``)."""
    def parse(s):
        v = finite_float(s)
        if abs(v) > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum:g} {unit} in magnitude, got {s}")
        return v
    return parse


def _integer(s):
    """The integer of an option's text, or argparse's one-line error."""
    try:
        return int(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {s!r}") from None


def int_range(minimum, maximum):
    """An argparse type: an integer in [minimum, maximum]."""
    def parse(s):
        v = _integer(s)
        if not minimum <= v <= maximum:
            raise argparse.ArgumentTypeError(f"must be between {minimum} and {maximum}, got {s}")
        return v
    return parse


def positive_int(maximum=None):
    """An argparse type: an integer >= 1 (and <= ``maximum`` when given)."""
    def parse(s):
        v = _integer(s)
        if v < 1:
            raise argparse.ArgumentTypeError(f"must be a positive integer, got {s}")
        if maximum is not None and v > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum}, got {s}")
        return v
    return parse
