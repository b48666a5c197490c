"""The values of a config file, checked one by one: numbers, lengths, lists, indices, tables.

Each checker takes the value and its key (for the message) and returns the value as plain
Python (floats, tuples) or raises a one-line :class:`~shrm.errors.ShrmError` naming the key.
Forms accepted (:mod:`shrm.io.config`): any mapping for a table; lists, tuples, ranges, other
sequences and 1-D numpy arrays for lists; int, float, numpy integer and floating scalars (and
0-d arrays), fractions and decimals for numbers; never bools, complex numbers, text, NaN or
infinities.
"""
import decimal
import math
import numbers
from collections.abc import Mapping, Sequence

import numpy as np

from ..errors import ShrmError

#: types that are sequences but not lists of numbers or tables
_NOT_A_LIST = (str, bytes, bytearray, memoryview)

#: the largest length of a config (m): 2**1020, 1.1e307, leaves room for the sums and differences
#: of a module's lengths (the mean of its legs, the distance of two poses), which overflow
#: past about 6e307 m -- numpy's RuntimeWarnings before a later error, instead of one line
LENGTH_MAX_M = 2.0 ** 1020


def _show(v, limit=60):
    """A bad value in one short line, for a message (an array by its shape, long text cut)."""
    if isinstance(v, np.ndarray) and v.ndim != 1:
        return f"an array of shape {v.shape}"
    text = " ".join(line.strip() for line in repr(v).splitlines())
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _length(v, key):
    """A length (m): a positive number, at most LENGTH_MAX_M."""
    x = _number(v, key, positive=True)
    if x > LENGTH_MAX_M:
        raise ShrmError(f"{key}: a length must be at most {LENGTH_MAX_M:.3g} m (beyond, sums of the module's "
                        f"lengths overflow), got {x:g} m")
    return x


def _lengths(v, key, n=3):
    """A list of ``n`` lengths (m), each as :func:`_length`."""
    return tuple(_length(x, f"{key}[{i}]") for i, x in enumerate(_vector(v, key, n, positive=True)))


def _number(v, key, positive=False):
    """A real number as a float: int, float, numpy integer or floating scalar (or 0-d array),
    Fraction, Decimal; not a bool, complex, string, NaN or infinity."""
    if isinstance(v, np.ndarray) and v.ndim == 0 and v.dtype.kind in "iuf":
        v = v[()]
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, decimal.Decimal)):
        raise ShrmError(f"{key}: expected a number, got {_show(v)}")
    try:
        x = float(v)
    except (OverflowError, ValueError):  # an int beyond the float range, Decimal('sNaN')
        raise ShrmError(f"{key}: must be finite (|x| < 1.8e308), got {_show(v)}") from None
    if not math.isfinite(x):
        raise ShrmError(f"{key}: must be finite, got {x}")
    if positive and x <= 0:
        raise ShrmError(f"{key}: must be positive, got {x}")
    return x


def _is_list(v):
    """Whether ``v`` is a list as a config holds one: a list, tuple, other sequence (not text or
    bytes) or a 1-D numpy array."""
    if isinstance(v, np.ndarray):
        return v.ndim == 1
    return isinstance(v, Sequence) and not isinstance(v, _NOT_A_LIST)


def _vector(v, key, n=3, positive=False):
    """A list of ``n`` numbers as a tuple of floats (each as :func:`_number`)."""
    if not _is_list(v) or len(v) != n:
        raise ShrmError(f"{key}: expected a list of {n} numbers, got {_show(v)}")
    return tuple(_number(x, f"{key}[{i}]", positive) for i, x in enumerate(v))


def _index(v, key):
    """A non-negative integer (int, numpy integer or 0-d integer array; not a bool or float)."""
    if isinstance(v, np.ndarray) and v.ndim == 0 and v.dtype.kind in "iu":
        v = v[()]
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, numbers.Integral) or v < 0:
        raise ShrmError(f"{key}: expected a non-negative integer index, got {_show(v)}")
    return int(v)


def _table(v, where):
    """``v`` when it is a table (a mapping), else a ShrmError naming ``where``."""
    if not isinstance(v, Mapping):
        raise ShrmError(f"{where}: expected a table, got {_show(v)}")
    return v


def _unknown(d, allowed, where):
    """A ShrmError naming the first key of ``d`` not in ``allowed`` (and the allowed keys)."""
    extra = sorted(set(d) - allowed, key=lambda k: (not isinstance(k, str), str(k)))
    if extra:
        raise ShrmError(f"{where}: unknown key {_show(extra[0])} (allowed: {', '.join(sorted(allowed))})")
