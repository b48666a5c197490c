"""Argument checks of the 3-RPS functions: sizes L, l (m) and three legs (the shared checks:
:mod:`shrm.argcheck`)."""
import numpy as np

from ...argcheck import as_array, batch_shape
from ..proportions import check_proportions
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
    check_proportions(L, l, legs, where, length_max=RPS3_LENGTH_MAX)
    return L, l, legs
