"""Solving a module in its own units: lengths scaled by a power of two, exactly.

The leg equations are homogeneous in the lengths: the module (s L, s l, s legs) has the modes
of (L, l, legs) with Z scaled by s, the angles unchanged.  shrm's numerical rules were tuned
on modules with L in 0.3-2 m, some compare lengths with fixed metres (the residual bound
``tol``, LENGTH_FLOOR), and the polynomial's powers of the lengths overflow from about 1e12 m
on.  So a module whose L lies outside [UNIT_BAND_LOW, UNIT_BAND_HIGH] (shrm.tolerances) is
solved as its copy scaled by 2**-k, with k from frexp(L) (L 2**-k in [0.5, 1)); scaling by a
power of two is exact, so that copy is the module, to the bit.  Lengths of the answer (Z, the
roots, residuals) are scaled back by 2**k, exactly again.  Tolerances the caller gives in
metres are scaled by 2**-k with the module; the defaults are the default values in the
module's own units (RESIDUAL_TOL_DEFAULT 2**k m).  Modules in the band have k = 0: solved
as given, at no cost.

The module's proportions must stay in range: l and the legs within SIZE_RATIO_MAX**-1 ..
SIZE_RATIO_MAX times L (:func:`check_proportions`).  Every such module is solved: legs long
compared with L (up to SIZE_RATIO_MAX L) take their roots from the FK polynomial in a shifted
variable (:mod:`.polynomial`), and the residual and dedupe tolerances of module_fk_all are
raised to the legs' rounding level where that exceeds them (:func:`.fk_all.rounding_floors`).
"""
import numpy as np

from ...errors import ShrmError
from ...numerics.units import place_text, row_text, size_exponents  # noqa: F401 (the type's names of them)
from ..proportions import check_proportions  # noqa: F401 (the type's name of it)
from ...tolerances import SIZE_RATIO_MAX


def scaled(x, k):
    """x 2**k (exact), k broadcast against x's leading axes (x may have one trailing axis more)."""
    x = np.asarray(x, dtype=float)
    k = np.asarray(k)
    if x.ndim > k.ndim:
        k = k[..., None]
    return np.ldexp(x, k)


def unit_tolerance(tol, default, k):
    """A tolerance (m) in the units of rows solved at the scale 2**-k: ``tol`` 2**-k when the
    caller gave one (None: not given), else ``default`` (the default value in the module's
    own units).  A float array of k's shape."""
    if tol is None:
        return np.full(np.shape(k), float(default))
    return np.ldexp(float(tol), -np.asarray(k))


def groups(values):
    """(value, flat row indices) for each distinct value of a float array (the kernels take one
    tolerance per call)."""
    flat = np.asarray(values).ravel()
    u, inv = np.unique(flat, return_inverse=True)
    return [(float(v), np.flatnonzero(inv == j)) for j, v in enumerate(u)]


def scale_roots(roots, k):
    """Complex roots (..., 24) times 2**k (k of shape (...)), real and imaginary parts exactly."""
    out = np.empty_like(roots)
    out.real = scaled(roots.real, k)
    out.imag = scaled(roots.imag, k)
    return out


def scale_poses(poses, k):
    """Poses (..., d, 3) or (..., 3) with Z times 2**k (k of the leading shape), angles as they are."""
    out = np.array(poses, dtype=float, copy=True)
    kk = np.asarray(k).reshape(np.shape(k) + (1,) * (out.ndim - 1 - np.ndim(k)))
    out[..., 0] = np.ldexp(out[..., 0], kk)
    return out


def check_pose_proportions(L, l, poses, where, *, arm=False):
    """A ShrmError naming the first row whose l or pose Z is out of proportion with L (l within
    SIZE_RATIO_MAX**-1 .. SIZE_RATIO_MAX L, |Z| at most SIZE_RATIO_MAX L); arrays broadcast
    together, poses (..., 3)."""
    if L.size == 0:
        return
    lo = 1.0 / SIZE_RATIO_MAX
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        rl = l / L
        rz = np.abs(poses[..., 0]) / L
    bad = ~((rl >= lo) & (rl <= SIZE_RATIO_MAX) & (rz <= SIZE_RATIO_MAX))
    if not bad.any():
        return
    i = int(np.flatnonzero(bad.ravel())[0])
    Li, li, Zi = L.ravel()[i], l.ravel()[i], poses.reshape(-1, 3)[i, 0]
    what = f"l = {li:.6g} m" if not (lo <= rl.ravel()[i] <= SIZE_RATIO_MAX) else f"Z = {Zi:.6g} m"
    place = place_text(np.unravel_index(i, L.shape), arm=arm)
    raise ShrmError(f"{where}{place}: {what} against L = {Li:.6g} m is out of proportion: l "
                    f"must lie within {lo:g} .. {SIZE_RATIO_MAX:g} times L and |Z| at most {SIZE_RATIO_MAX:g} L")
