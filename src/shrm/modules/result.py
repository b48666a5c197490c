"""What every module type's forward kinematics returns shares: the unpacking, the real modes of
one module in order, and the tracking result (a type's result classes derive from these)."""
from dataclasses import dataclass

import numpy as np


class ModesResult:
    """Methods of an all-modes result with fields ``roots``, ``poses`` (..., slots, dof),
    ``valid`` (..., slots) bool, ``residual`` (..., slots) m and ``near_singular``; unpacks as
    (roots, poses, valid, residual).  The modes of one module are ordered by their pose
    coordinate number ``mode_order_coordinate`` (the first, unless the type's result says)."""

    #: the pose coordinate that orders the modes of one module
    mode_order_coordinate = 0

    def __iter__(self):
        return iter((self.roots, self.poses, self.valid, self.residual))

    def modes(self, index=()):
        """Real modes of one module, sorted by ``mode_order_coordinate``: (poses (m, dof), residuals (m,))."""
        v, order = self._mode_order(index)
        return self.poses[index][v][order], self.residual[index][v][order]

    def mode_flags(self, index=()):
        """near_singular of the real modes of one module, in the order of :meth:`modes` (m,) bool."""
        v, order = self._mode_order(index)
        return np.asarray(self.near_singular[index])[v][order]

    def _mode_order(self, index):
        """(valid slots, order of their modes by ``mode_order_coordinate``) of one module."""
        v = self.valid[index]
        return v, np.argsort(self.poses[index][v][:, self.mode_order_coordinate], kind="stable")


@dataclass(frozen=True)
class TrackResult:
    """Result of tracking (Newton from a pose): ``poses`` (..., dof), ``converged`` (...) bool,
    ``residual`` (...) m (max_j |r_j(pose) - r_j|), ``sigma_min`` (...) the smallest singular
    value of the leg Jacobian at the result (the type's :meth:`~shrm.modules.base.ModuleType.sigma_min`),
    and ``engine`` (``"numba"`` or ``"numpy"``, not unpacked); unpacks as (poses, converged)."""

    poses: np.ndarray
    converged: np.ndarray
    residual: np.ndarray
    sigma_min: np.ndarray
    engine: str = "numpy"

    def __iter__(self):
        return iter((self.poses, self.converged))
