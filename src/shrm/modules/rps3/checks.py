"""Argument checks of the 3-RPS functions: sizes L, l (m) and three legs (the shared checks:
:mod:`shrm.argcheck`)."""
import numpy as np

from ...argcheck import as_array, batch_shape
from ...errors import ShrmError
from ...tolerances import SIZE_RATIO_MAX
from ...numerics.units import place_text
from .tolerances import RPS3_LENGTH_MAX


def check_sizes(L, l, where):
    """Base and platform circumradii L, l (m) as positive finite float arrays."""
    return as_array(L, "L", where, positive=True), as_array(l, "l", where, positive=True)


def check_module_input(L, l, legs, where="3-RPS module"):
    """Sizes and leg lengths (m), checked; float arrays (L, l, legs) broadcast together."""
    L, l = check_sizes(L, l, where)
    legs = as_array(legs, "legs", where, tail=(3,), positive=True)
    shape = batch_shape(where, L=L.shape, l=l.shape, legs=legs.shape[:-1])
    L, l, legs = np.broadcast_to(L, shape), np.broadcast_to(l, shape), np.broadcast_to(legs, shape + (3,))
    check_proportions(L, l, legs, where)
    return L, l, legs


def check_proportions(L, l, legs, where):
    """A ShrmError naming the first module whose L, l or legs exceed RPS3_LENGTH_MAX, or whose l or
    legs are not within SIZE_RATIO_MAX**-1 .. SIZE_RATIO_MAX times L: checked before any
    arithmetic on them, so that no overflow warning comes first (comparisons and divisions
    under errstate only)."""
    if L.size == 0:
        return
    lo = 1.0 / SIZE_RATIO_MAX
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        big = (L > RPS3_LENGTH_MAX) | (l > RPS3_LENGTH_MAX) | (legs > RPS3_LENGTH_MAX).any(-1)
        rl, rr = l / L, legs / L[..., None]
        bad_l = ~((rl >= lo) & (rl <= SIZE_RATIO_MAX))
        bad_r = ~((rr >= lo) & (rr <= SIZE_RATIO_MAX)).all(-1)
    bad = big | bad_l | bad_r
    if not bad.any():
        return
    i = int(np.flatnonzero(bad.ravel())[0])
    Li, li, ri = L.ravel()[i], l.ravel()[i], legs.reshape(-1, 3)[i]
    sizes = f"L = {Li:.6g} m, l = {li:.6g} m, legs = [{', '.join(f'{r:.6g}' for r in ri)}] m"
    why = (f"lengths must be at most {RPS3_LENGTH_MAX:.3g} m" if big.ravel()[i] else
           f"l and every leg must lie within {lo:g} .. {SIZE_RATIO_MAX:g} times L")
    raise ShrmError(f"{where}{place_text(np.unravel_index(i, L.shape)) if L.shape != () else ''}: the 3-RPS module {sizes} is out of range: {why}")
