"""The proportions of a module's sizes, for any type whose module has a size L, a second size l
and legs (e.g. base and platform circumradii): l and every leg within SIZE_RATIO_MAX**-1 ..
SIZE_RATIO_MAX times L, and, where a type asks, every length at most a bound (m) beyond which
its arithmetic would overflow.  Checked before any arithmetic on the sizes, so that no numpy
warning comes before the one-line error."""
import numpy as np

from ..errors import ShrmError
from ..numerics.units import row_text
from ..tolerances import SIZE_RATIO_MAX


def check_proportions(L, l, legs, where, *, length_max=None):
    """A ShrmError naming the first row whose L, l or legs exceed ``length_max`` (m; None: no
    bound), or whose l or legs are not within SIZE_RATIO_MAX**-1 .. SIZE_RATIO_MAX times L (L
    (...,), l (...,), legs (..., 3), broadcast together, m)."""
    if L.size == 0:
        return
    lo = 1.0 / SIZE_RATIO_MAX
    # (a batch whose extremes are in proportion is: four reductions instead of a row test)
    Lmin, Lmax = L.min(), L.max()
    small, large = min(l.min(), legs.min()), max(l.max(), legs.max())
    with np.errstate(over="ignore", under="ignore"):
        if small >= Lmax * lo and large <= Lmin * SIZE_RATIO_MAX and (length_max is None or max(Lmax, large) <=
                                                                      length_max):
            return
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        rl = l / L
        rr = legs / L[..., None]
    big = np.zeros(L.shape, bool) if length_max is None else \
        (L > length_max) | (l > length_max) | (legs > length_max).any(-1)
    bad_l = ~((rl >= lo) & (rl <= SIZE_RATIO_MAX))
    bad_r = ~((rr >= lo) & (rr <= SIZE_RATIO_MAX)).all(-1)
    bad = big | bad_l | bad_r
    if not bad.any():
        return
    i = int(np.flatnonzero(bad.ravel())[0])
    row = row_text(L.shape, i)
    Li, li, ri = L.ravel()[i], l.ravel()[i], legs.reshape(-1, 3)[i]
    if big.ravel()[i]:
        raise ShrmError(f"{where}{row}: L = {Li:.6g} m, l = {li:.6g} m, legs = [{', '.join(f'{r:.6g}' for r in ri)}] "
                        f"m: every length must be at most {length_max:.3g} m")
    what = f"l = {li:.6g} m" if bad_l.ravel()[i] else f"legs = [{', '.join(f'{r:.6g}' for r in ri)}] m"
    raise ShrmError(f"{where}{row}: {what} against L = {Li:.6g} m is out of proportion: l and every leg "
                    f"must lie within {lo:g} .. {SIZE_RATIO_MAX:g} times L")
