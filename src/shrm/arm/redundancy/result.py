"""The result of :func:`~shrm.arm.redundancy.solve.arm_ik_redundant`."""
from dataclasses import dataclass

import numpy as np

#: statuses besides those of :data:`shrm.arm.ik.STATUS_NAMES` (which pass through when the
#: first solve does not reach the target)
NO_CLEARANCE = "no_clearance"


@dataclass(frozen=True)
class RedundantIK:
    """A solution that uses the arm's redundancy (docs/redundancy.md).

    legs, poses : (n, dof)         m and each type's pose coordinates (m, rad)
    end_pose : (4, 4)              m_n1 -> m_10
    status : str                   "ok"; "no_clearance" (the target is reached, but no pose found
                                   keeps the margin: the legs are the clearest pose found); else
                                   the first solve's status ("unreachable", ...)
    ik : ArmIK                     the plain minimum-norm solve (:func:`shrm.arm_ik`) it started from
    clearance : float              m, the least clearance (a lower bound) of the result; +inf
                                   without a scene
    clearance_before : float       m, that of the plain solve
    worst_pair : str               the pair at ``clearance``
    before, after : dict           each objective's measure {name: float} at the plain solve and
                                   at the result
    iterations : int               accepted null-space steps
    position_error, orientation_error : float   m, rad, of the result's end from the target
    message : str                  one line on what happened
    """

    legs: np.ndarray
    poses: np.ndarray
    end_pose: np.ndarray
    status: str
    ik: object
    clearance: float
    clearance_before: float
    worst_pair: str
    before: dict
    after: dict
    iterations: int
    position_error: float
    orientation_error: float
    message: str = ""

    @property
    def ok(self):
        """True when the status is "ok"."""
        return self.status == "ok"
