"""The result of :func:`~shrm.arm.follow.follow.follow_the_leader`."""
from dataclasses import dataclass

import numpy as np

#: statuses: every step followed; a centre or a frame off the curve beyond the tolerance; a leg
#: out of its stroke; a module off its working branch; the body within the scene's margin of an
#: obstacle or of itself
STATUSES = ("ok", "deviation", "stroke", "off_branch", "no_clearance")


@dataclass(frozen=True)
class FollowResult:
    """An insertion along a leader curve (docs/redundancy.md, "Follow-the-leader").

    The arrays hold the K steps that were followed (all of them when ``status`` is "ok"; else
    those before ``step``, the first that failed).

    insertion : (K,)             m, the tip's arc length along the curve at each step
    legs, poses : (K, n, dof)    m, and each type's pose coordinates (m, rad), on the working branch
    centres : (K, n, 3)          m, o_i in m_10
    deviation : (K, n)           m, the distance of each o_i from the curve
    angle : (K, n)               rad, the angle of each platform's z axis from the curve's tangent
                                 at its station
    clearance : (K,)             m, the least clearance (a lower bound) of the body; +inf without a scene
    iterations : (K,) int        Gauss-Newton iterations of each step
    tip_error : (K,)             m, the tip's distance from its station c(s_k)
    status : str                 one of :data:`STATUSES`
    step, module : int           the first failing step (0-based, of the requested insertion) and
                                 module (0-based), -1 when "ok" (module -1 too where no module is named)
    message : str                one line on what happened
    tol_position : float         m, the bound of ``deviation``
    tol_angle : float            rad, the bound of ``angle``
    stations : (n,)              each centre's station as a share of the insertion
    curve : LeaderCurve          the curve (m, m_10)
    """

    insertion: np.ndarray
    legs: np.ndarray
    poses: np.ndarray
    centres: np.ndarray
    deviation: np.ndarray
    angle: np.ndarray
    clearance: np.ndarray
    iterations: np.ndarray
    tip_error: np.ndarray
    status: str
    step: int
    module: int
    message: str
    tol_position: float
    tol_angle: float
    stations: np.ndarray
    curve: object

    @property
    def ok(self):
        """True when every step was followed."""
        return self.status == "ok"

    @property
    def max_deviation(self):
        """m, the largest centre deviation over the steps followed (0 without steps)."""
        return float(self.deviation.max()) if self.deviation.size else 0.0

    @property
    def max_angle(self):
        """rad, the largest frame angle over the steps followed (0 without steps)."""
        return float(self.angle.max()) if self.angle.size else 0.0
