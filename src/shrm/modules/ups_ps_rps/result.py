"""Result types of module forward kinematics (all modes, tracking)."""
from dataclasses import dataclass

import numpy as np

from ..result import ModesResult, TrackResult


@dataclass(frozen=True)
class ModuleFKResult(ModesResult):
    """All assembly modes of modules (batched).

    Attributes
    ----------
    roots : ndarray, complex, shape (..., 24)
        Roots Z (m) of the FK polynomial, sorted (real first, increasing).
    poses : ndarray, shape (..., 24, 3)
        poses[..., k, :] is the assembly mode (Z, beta, lambda) belonging to root k, NaN where
        root k gives no real mode.
    valid : ndarray, bool, shape (..., 24)
    residual : ndarray, shape (..., 24)
        max_j |r_j(pose) - r_j| (m) of each mode, NaN where not valid.
    engine : str
        The engine that made it, ``"numba"`` or ``"numpy"`` (:mod:`shrm.engine`); not part of
        the tuple it unpacks as.
    count_certain : ndarray, bool, shape (...)
        False where the count of real modes may be off because roots nearly meet at the real
        axis (a near-singular module; :mod:`shrm.modules.ups_ps_rps.count`, bound
        ``shrm.modules.ups_ps_rps.tolerances.COUNT_MARGIN``); None when not computed.  Not unpacked.
    near_singular : ndarray, bool, shape (..., 24)
        The valid modes whose root is one of such a cluster; None when not computed.  Not unpacked.
    """

    roots: np.ndarray
    poses: np.ndarray
    valid: np.ndarray
    residual: np.ndarray
    engine: str = "numpy"
    count_certain: np.ndarray = None
    near_singular: np.ndarray = None


class ModuleTrackResult(TrackResult):
    """Result of :func:`module_fk_track`: ``poses`` (..., 3), ``converged`` (...,) bool,
    ``residual`` (...,) m, ``sigma_min`` (...,) smallest singular value of the 3x3 leg
    Jacobian d r / d(Z, beta, lambda) at the result (dimensionless, lengths over L), and
    ``engine``, the engine that made it (``"numba"`` or ``"numpy"``, not unpacked)."""
