"""Argument checks shared by the public functions: one place that validates and converts
(spatialmath's argcheck habit), so every entry point checks its input the same way.

Every check raises :class:`~shrm.errors.ShrmError` with one line naming the function (``where``),
the argument and what is wrong.
"""
import math

import numpy as np

from .errors import ShrmError

#: the largest integer option (an iteration cap): far beyond any useful value, inside int64
INT_OPTION_MAX = 10**9
#: arrays of at most this many entries are checked for finite entries by np.isfinite (a
#: temporary of their size); larger ones by their sum first
SMALL_ARRAY = 4096


def _shape_text(tail):
    return "(" + ", ".join(["..."] + [str(t) for t in tail]) + ")"


def as_array(x, name, where, *, tail=(), finite=True, positive=False):
    """``x`` as a float ndarray of shape (..., *tail), checked.

    Parameters
    ----------
    x : array-like
    name, where : str          the argument's name and the function, for messages
    tail : tuple of int        required trailing shape
    finite, positive : bool    require every entry finite / > 0

    Returns
    -------
    ndarray, float64
    """
    if isinstance(x, bool):
        kind = "b"
    elif isinstance(x, (int, float)) or (isinstance(x, np.ndarray) and x.dtype.kind == "f"):
        kind = "f"
    else:  # (converted once here; the float cast below is then an array cast)
        try:
            x = np.asarray(x)
        except (TypeError, ValueError, OverflowError):  # ragged nesting and the like
            raise ShrmError(f"{where}: {name} must be an array of real numbers") from None
        kind = x.dtype.kind
    if kind != "f":
        if kind in "bUSVcmM":  # bools, text, bytes, complex, dates: not silently converted
            what = {"b": "booleans", "c": "complex numbers"}.get(kind, "text or other non-numbers")
            raise ShrmError(f"{where}: {name} must be real numbers, got {what}")
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ShrmError(f"{where}: {name} must be an array of real numbers (in the double range)") from None
    if tail and (a.ndim < len(tail) or a.shape[a.ndim - len(tail):] != tail):
        raise ShrmError(f"{where}: {name} must have shape {_shape_text(tail)}, got {a.shape}")
    # (cheap on the small arrays of one call: a number by math, a small array by one isfinite
    # pass (an errstate block costs more than that); a large one by its sum, finite unless an
    # entry is not or it overflows, then entry by entry, with no temporary of its size)
    if a.ndim == 0:
        v = float(a)
        bad_finite, bad_positive = not math.isfinite(v), not v > 0
    else:
        if not finite:
            bad_finite = False
        elif a.size <= SMALL_ARRAY:
            bad_finite = not np.isfinite(a).all()
        else:
            with np.errstate(over="ignore", invalid="ignore"):
                bad_finite = not math.isfinite(a.sum()) and not np.isfinite(a).all()
        bad_positive = positive and a.size and not a.min() > 0
    if finite and bad_finite:
        raise ShrmError(f"{where}: {name} must be finite{_first_bad(a, ~np.isfinite(a), len(tail))}")
    if positive and bad_positive:
        raise ShrmError(f"{where}: {name} must be positive{_first_bad(a, ~(a > 0), len(tail))}")
    return a


def _first_bad(a, bad, n_tail):
    """" (row i holds x)" for the first bad entry of a batch array (row: the index on the
    batch axes, without the ``n_tail`` trailing axes); "" for a number or a single row."""
    if a.ndim <= n_tail:
        return f" (got {float(a.ravel()[np.flatnonzero(bad.ravel())[0]])!r})"
    idx = tuple(int(i) for i in np.argwhere(bad)[0])
    row = idx[:a.ndim - n_tail]
    return f" (row {row[0] if len(row) == 1 else row} holds {float(a[idx])!r})"


def as_arm_array(x, name, where, width, *, finite=True, positive=False):
    """``x`` as a float array of shape (..., n, width), n >= 1 modules, checked as :func:`as_array`."""
    a = as_array(x, name, where, tail=(width,), finite=finite, positive=positive)
    if a.ndim < 2:
        raise ShrmError(f"{where}: {name} must have shape (..., n, {width}), got {a.shape}")
    if a.shape[-2] == 0:
        raise ShrmError(f"{where}: an arm needs at least one module ({name} has shape {a.shape})")
    return a


def as_scalar(x, name, where, *, finite=True):
    """``x`` as a float (a number or a 0-d array), finite unless ``finite`` is False."""
    if isinstance(x, float) and math.isfinite(x):  # the common cases, without numpy's overhead
        return float(x)
    if type(x) is int and abs(x) <= 2**53:  # (exactly a float; not a bool)
        return float(x)
    a = as_array(x, name, where, finite=finite)
    if a.ndim:
        raise ShrmError(f"{where}: {name} must be a number, got shape {a.shape}")
    return float(a)


def batch_shape(where, **shapes):
    """The broadcast (numpy's rule) of the named batch shapes, or a ShrmError naming them."""
    out = []
    for shape in shapes.values():
        for k in range(1, len(shape) + 1):
            s = shape[-k]
            if k > len(out):
                out.insert(0, s)
            elif out[-k] == 1:
                out[-k] = s
            elif s != 1 and s != out[-k]:
                got = ", ".join(f"{name} {v}" for name, v in shapes.items())
                raise ShrmError(f"{where}: batch shapes do not broadcast: {got}")
    return tuple(out)


def check_option(value, name, where, *, integer=False, minimum=None, positive=False, finite=True):
    """A scalar keyword option (a tolerance, an iteration cap) as a float or int, checked
    (:func:`as_scalar`): not NaN, finite unless ``finite`` is False (+inf then allowed), > 0
    when ``positive``, >= ``minimum`` when given, integral when ``integer``; otherwise a
    ShrmError naming the option and the function."""
    v = as_scalar(value, name, where, finite=finite)
    if math.isnan(v):
        raise ShrmError(f"{where}: {name} must be finite, got {value!r}")
    if integer:
        if v != int(v):
            raise ShrmError(f"{where}: {name} must be an integer, got {value!r}")
        if abs(v) > INT_OPTION_MAX:
            raise ShrmError(f"{where}: {name} must be at most {INT_OPTION_MAX}, got {value!r}")
        v = int(v)
    if positive and not v > 0:
        raise ShrmError(f"{where}: {name} must be positive, got {value!r}")
    if minimum is not None and v < minimum:
        raise ShrmError(f"{where}: {name} must be at least {minimum}, got {value!r}")
    return v


def config_length(table, key, where):
    """A config table's ``key``: a positive finite length (m) up to the config's largest
    (:data:`shrm.io.config.LENGTH_MAX_M`), or a ShrmError naming ``where.key``."""
    from .io.config import _length

    if key not in table:
        raise ShrmError(f"{where}: missing key {key!r}")
    return _length(table[key], f"{where}.{key}")
