"""Angles: wrapping to (-pi, pi] (numpy arrays).  The compiled twin is
:mod:`shrm.numerics._kernels.angles`."""
import numpy as np


def _wrap(a):
    """Wrap angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - a, 2 * np.pi)
