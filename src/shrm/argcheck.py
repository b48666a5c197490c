"""Argument checks shared by the public functions: one place that validates and converts
(spatialmath's argcheck habit), so every entry point checks its input the same way."""
import numpy as np

from .errors import ShrmError


def check_module_input(L, l, legs, where="module"):
    """Validate sizes and leg lengths; return float arrays (L, l, legs) broadcast together."""
    L = np.asarray(L, dtype=float)
    l = np.asarray(l, dtype=float)
    legs = np.asarray(legs, dtype=float)
    if legs.shape[-1:] != (3,):
        raise ShrmError(f"{where}: legs must have shape (..., 3), got {legs.shape}")
    for name, x in (("L", L), ("l", l), ("legs", legs)):
        if not np.all(np.isfinite(x)):
            raise ShrmError(f"{where}: {name} must be finite")
        if np.any(x <= 0):
            raise ShrmError(f"{where}: {name} must be positive")
    shape = np.broadcast_shapes(L.shape, l.shape, legs.shape[:-1])
    return (np.broadcast_to(L, shape), np.broadcast_to(l, shape),
            np.broadcast_to(legs, shape + (3,)))
