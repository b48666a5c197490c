"""The leg limits of an arm: stroke limits (m), leg rate limits (m/s) and the nominal leg
lengths (m), checked for :class:`shrm.arm.model.Arm`.

Arrays are indexed (module k, leg j) in module order, bottom to top, and the module's leg
order (its type's ``leg_names``); a stroke is the closed interval
[r_min, r_max] of a leg's length.  Each check returns a read-only float64 copy, or None for
None, and raises a one-line :class:`~shrm.errors.ShrmError` naming the module and the leg.

On an arm mixing dofs (``mask``: :attr:`shrm.Arm.leg_mask`, (n, D) bool) the arrays are padded
(n, D[, 2]) (:mod:`shrm.arm.model`'s layout): a per-module list of rows of each module's own
length is padded, only the modules' own entries are checked, and the padding is NaN.
"""
import numpy as np

from ..argcheck import as_array
from ..errors import ShrmError


def _frozen(a):
    """A read-only float64 copy of ``a``."""
    out = np.array(a, dtype=float)
    out.flags.writeable = False
    return out


def _first(bad):
    """(module k, leg j), 1-based, of the first True entry of a (n, dof) mask."""
    k, j = np.argwhere(bad)[0]
    return int(k) + 1, int(j) + 1


def _padded(x, mask, tail):
    """Per-module rows ``x`` (module k: mask[k].sum() entries, each of shape ``tail``) as one float
    array (n, D) + tail, NaN beyond a module's own entries; an array as it is."""
    if isinstance(x, np.ndarray) or len(x) != mask.shape[0]:
        return x
    rows = [np.asarray(r, dtype=float) for r in x]
    if any(r.shape != (int(m.sum()),) + tail for r, m in zip(rows, mask)):
        return x  # (a malformed input: _checked names its shape)
    out = np.full(mask.shape + tail, np.nan)
    for k, r in enumerate(rows):
        out[k, :len(r)] = r
    return out


def _checked(x, name, shape, what, where, mask=None):
    """``x`` as a float array of exactly ``shape``, every entry finite (``mask``: the modules'
    own entries, the rest made NaN)."""
    if mask is not None:
        x = _padded(x, mask, shape[2:])
    a = as_array(x, name, where, finite=False)
    if a.shape != shape:
        pad = "" if mask is None else "; NaN beyond a module's dof"
        raise ShrmError(f"{where}: {name} must have shape {shape} ({what}{pad}), got {a.shape}")
    if mask is not None:
        pad = ~mask.reshape(mask.shape + (1,) * (a.ndim - 2))
        a = np.where(pad, np.nan, a)
        ok = np.where(pad, 1.0, a)  # (checked: the modules' own entries)
        bad = ~np.isfinite(ok)
        if bad.any():
            k, j = _first(bad.reshape(shape[0], shape[1], -1).any(-1))
            raise ShrmError(f"{where}: {name} must be finite; module {k} leg r{j} has {a[k - 1, j - 1].tolist()}")
        return a
    bad = ~np.isfinite(a)
    if bad.any():
        k, j = _first(bad.reshape(shape[0], shape[1], -1).any(-1))
        raise ShrmError(f"{where}: {name} must be finite; module {k} leg r{j} has {a[k - 1, j - 1].tolist()}")
    return a


def check_strokes(strokes, n, dof, where="Arm", mask=None):
    """Stroke limits of every leg.

    Parameters
    ----------
    strokes : array-like, shape (n, dof, 2), or None
        [r_min, r_max] (m) of leg j of module k; finite, 0 < r_min < r_max.
    n, dof : int
        Modules and legs per module.
    where : str
        The caller, for messages.
    mask : ndarray, shape (n, dof), bool, optional
        An arm mixing dofs: the modules' own legs (the module doc).

    Returns
    -------
    ndarray, shape (n, dof, 2), read-only, or None
    """
    if strokes is None:
        return None
    a = _checked(strokes, "strokes", (n, dof, 2), "module, leg, [r_min, r_max] in m", where, mask)
    own = np.ones((n, dof), bool) if mask is None else mask
    for bad, rule in ((own & ~(a[..., 0] > 0), "r_min > 0"), (own & ~(a[..., 0] < a[..., 1]), "r_min < r_max")):
        if bad.any():
            k, j = _first(bad)
            raise ShrmError(f"{where}: strokes must have {rule}; module {k} leg r{j} has "
                            f"{a[k - 1, j - 1].tolist()} m")
    return _frozen(a)


def check_per_leg(x, name, unit, n, dof, where="Arm", mask=None):
    """One positive finite number per leg: rate limits (m/s) or leg lengths (m).

    Parameters
    ----------
    x : array-like, shape (n, dof), or None
        The values (``unit``).
    name, unit : str
        The argument's name and unit, for messages.
    n, dof : int
        Modules and legs per module.
    where : str
        The caller, for messages.
    mask : ndarray, shape (n, dof), bool, optional
        An arm mixing dofs: the modules' own legs (the module doc).

    Returns
    -------
    ndarray, shape (n, dof), read-only, or None
    """
    if x is None:
        return None
    a = _checked(x, name, (n, dof), f"module, leg in {unit}", where, mask)
    bad = ~(a > 0) if mask is None else mask & ~(a > 0)
    if bad.any():
        k, j = _first(bad)
        raise ShrmError(f"{where}: {name} must be positive; module {k} leg r{j} has {a[k - 1, j - 1]} {unit}")
    return _frozen(a)


def check_legs_in_strokes(legs, strokes, where="Arm"):
    """ShrmError unless r_min <= leg <= r_max for every leg (either None: nothing to check).

    Parameters
    ----------
    legs : ndarray, shape (n, dof), or None
        Leg lengths (m).
    strokes : ndarray, shape (n, dof, 2), or None
        Stroke limits (m).
    where : str
        The caller, for messages.

    Returns
    -------
    None
    """
    if legs is None or strokes is None:
        return
    bad = ~((strokes[..., 0] <= legs) & (legs <= strokes[..., 1])) & ~np.isnan(legs)  # (NaN: the padding)
    if bad.any():
        k, j = _first(bad)
        lo, hi = strokes[k - 1, j - 1]
        raise ShrmError(f"{where}: legs must lie inside the strokes; module {k} leg r{j} = {legs[k - 1, j - 1]} m "
                        f"is outside [{lo}, {hi}] m")


def leg_bounds(strokes, n, dof):
    """The bounds of every leg: the strokes, or [0, inf) where none are given.

    Parameters
    ----------
    strokes : ndarray, shape (n, dof, 2), or None
        Stroke limits (m).
    n, dof : int
        Modules and legs per module.

    Returns
    -------
    ndarray, shape (n, dof, 2), read-only
        [lower, upper] (m) of leg j of module k.
    """
    if strokes is not None:
        return strokes
    return _frozen(np.broadcast_to([0.0, np.inf], (n, dof, 2)))
