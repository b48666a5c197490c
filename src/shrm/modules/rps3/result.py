"""Result types of 3-RPS forward kinematics (all modes, tracking)."""
from dataclasses import dataclass

import numpy as np

from ..result import ModesResult, TrackResult


@dataclass(frozen=True)
class Rps3FKResult(ModesResult):
    """All assembly modes of 3-RPS modules (batched), in 16 slots (:data:`Rps3.max_modes`).

    Attributes
    ----------
    roots : ndarray, complex, shape (..., 16)
        Roots t1 = tan(theta_1 / 2) (pure number) of the univariate (:mod:`.polynomial`): the
        pairs +/- sqrt(w) of its 8 roots w.
    poses : ndarray, shape (..., 16, 3)
        The upright mode (Z, beta, lambda) of slot k, NaN where it has none.
    valid : ndarray, bool, shape (..., 16)
        The slots holding an upright mode (one of the pose chart, :mod:`.geometry`).
    residual : ndarray, shape (..., 16)
        max_j |r_j(pose) - r_j| (m) of each mode (upright or twisted), NaN where none.
    engine : str
        ``"numpy"`` (not part of the tuple it unpacks as).
    count_certain : ndarray, bool, shape (...)
        False where the float count of real modes may be off: roots t1 nearly meeting at the
        real axis (``shrm.modules.rps3.tolerances.RPS3_COUNT_MARGIN``), a near-singular module.
    near_singular : ndarray, bool, shape (..., 16)
        The modes (upright or twisted) whose root is one of such a cluster.
    twisted : ndarray, bool, shape (..., 16)
        The slots holding a real mode of the twisted family (the platform turned by pi about z
        relative to the chart's: a mode of the pose chart of the module with l -> -l); the
        module has ``valid.sum(-1) + twisted.sum(-1)`` real assembly modes in all.
    twisted_poses : ndarray, shape (..., 16, 3)
        Their poses in the chart of l -> -l (:func:`.geometry.ik` with -l reproduces the legs).
    """

    roots: np.ndarray
    poses: np.ndarray
    valid: np.ndarray
    residual: np.ndarray
    engine: str = "numpy"
    count_certain: np.ndarray = None
    near_singular: np.ndarray = None
    twisted: np.ndarray = None
    twisted_poses: np.ndarray = None

    @property
    def count(self):
        """(...) int: the number of real assembly modes, upright and twisted."""
        return self.valid.sum(-1) + self.twisted.sum(-1)


class Rps3TrackResult(TrackResult):
    """Result of tracking: ``poses`` (..., 3), ``converged`` (...) bool, ``residual`` (...) m,
    ``sigma_min`` (...) (:func:`.jacobian.leg_sigma_min`), ``engine``; unpacks as (poses, converged)."""
