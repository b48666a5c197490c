"""Checks of the inputs of :func:`.driver.certify_solutions` (one clear ShrmError line each)."""
import numpy as np

from ....errors import ShrmError


def _array(x, name, shape, dtype=float, finite=True):
    """x as an array of ``shape`` (-1: any) and dtype, finite (when ``finite``), or a ShrmError naming it."""
    try:
        a = np.asarray(x, dtype)
    except (TypeError, ValueError):
        raise ShrmError(f"certify_solutions: {name} must be numeric, shape {shape}") from None
    if a.ndim != len(shape) or any(s not in (-1, t) for s, t in zip(shape, a.shape)):
        raise ShrmError(f"certify_solutions: {name} must have shape {shape}, got {a.shape}")
    if finite and not np.all(np.isfinite(a)):
        raise ShrmError(f"certify_solutions: {name} must be finite")
    return a


def check_platform(base, platform, legs):
    """base (6, 3), platform (6, 3), legs (6,) as float arrays (m), legs > 0."""
    base, platform = _array(base, "base", (6, 3)), _array(platform, "platform", (6, 3))
    legs = _array(legs, "legs", (6,))
    if np.any(legs <= 0):
        raise ShrmError("certify_solutions: legs must be positive (m)")
    return base, platform, legs


def check_approx(approx):
    """(q (k, 4), p (k, 3)) complex of ``approx``: a pair (q, p) or a (k, 7) array [q, p]; rows
    with NaN or inf are kept (a solver's empty slots: they fail)."""
    if isinstance(approx, (tuple, list)) and len(approx) == 2:
        q = _array(approx[0], "approx q", (-1, 4), complex, finite=False)
        p = _array(approx[1], "approx p", (-1, 3), complex, finite=False)
        if len(q) != len(p):
            raise ShrmError(f"certify_solutions: approx q and p must have as many rows, got {len(q)} and {len(p)}")
    else:
        a = _array(approx, "approx", (-1, 7), complex, finite=False)
        q, p = a[:, :4], a[:, 4:]
    if np.any(np.linalg.norm(q, axis=1) == 0):
        raise ShrmError("certify_solutions: approx q must be nonzero quaternions")
    return q, p


def power_of_two_scale(base, platform, legs):
    """The power of two (m) nearest the platform's largest length (dividing by it is exact)."""
    size = max(np.max(np.abs(base)), np.max(np.abs(platform)), np.max(legs))
    return float(2.0 ** np.round(np.log2(size)))
