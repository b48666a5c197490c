"""Distance between module poses (Z, beta, lambda): max(|dZ|/L, wrapped angle differences)."""
import numpy as np

from ...numerics.angles import _wrap


def _pose_distance(a, b, L):
    """Distance between poses (Z/L and angles wrapped), broadcast."""
    dz = (a[..., 0] - b[..., 0]) / L
    da = np.abs(_wrap(a[..., 1:] - b[..., 1:])).max(-1)
    return np.maximum(np.abs(dz), da)
