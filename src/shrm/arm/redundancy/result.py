"""The result of :func:`~shrm.arm.redundancy.solve.arm_ik_redundant`."""
from dataclasses import dataclass

import numpy as np

#: statuses besides those of :data:`shrm.arm.ik.STATUS_NAMES` (which pass through when the
#: first solve does not reach the target; docs/redundancy.md, "Statuses"):
#: the target is reached, but no pose found that reaches it keeps the margin, and no clear pose
#: was found either (the result is the clearest pose found that reaches the target)
NO_CLEARANCE = "no_clearance"
#: the target cannot be reached with the clearance: no pose found that reaches it keeps the
#: margin; the result is the closest clear pose (:mod:`.closest`), its end error reported
BLOCKED = "blocked"


@dataclass(frozen=True)
class RedundantIK:
    """A solution that uses the arm's redundancy (docs/redundancy.md).

    legs, poses : (n, dof)         m and each type's pose coordinates (m, rad)
    end_pose : (4, 4)              m_n1 -> m_10
    status : str                   "ok": the target reached, every clearance >= the margin;
                                   "blocked": no pose found that reaches the target keeps the
                                   margin; the result is the closest clear pose (every clearance
                                   >= the margin, strokes held, working branch, the end nearest
                                   the target: :mod:`.closest`), its end error below;
                                   "no_clearance": as "blocked", but no clear pose was found
                                   either: the result is the clearest pose found that reaches
                                   the target; else the plain solve's status ("unreachable",
                                   "at_limit", "singular", "max_iter", "other_branch": the target
                                   not reached even without the scene), the result arm_ik's
                                   closest pose, or with a scene where that is not clear the
                                   closest clear pose (``clearance`` says which)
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
    closest_steps : int            accepted steps of the closest-clear-pose search (0: none ran)
    closest_start_error : tuple    (m, rad) the end error of that search's first clear pose, or None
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
    closest_steps: int = 0
    closest_start_error: tuple = None

    @property
    def ok(self):
        """True when the status is "ok"."""
        return self.status == "ok"
