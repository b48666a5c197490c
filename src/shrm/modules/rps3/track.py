"""3-RPS forward kinematics by Newton from a nearby pose (tracking)."""
import numpy as np

from ...argcheck import as_array, check_option
from .checks import check_module_input
from ...engine import resolve
from ...errors import ShrmError
from ...tolerances import TRACK_MAX_ITER_DEFAULT, TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT, TRACK_TOL_DEFAULT
from .jacobian import leg_sigma_min
from .polish import newton
from .pose import pose_distance
from .result import Rps3TrackResult

WHERE = "rps3 fk_track"


def fk_track(L, l, legs, start, *, tol=None, max_iter=TRACK_MAX_ITER_DEFAULT, max_step=TRACK_MAX_STEP_DEFAULT,
             sing_tol=TRACK_SING_TOL_DEFAULT, engine=None):
    """The pose (..., 3) nearest ``start`` (..., 3) for legs (..., 3) (m), by Newton.

    ``converged`` is False where the residual exceeds ``tol`` (m; None: TRACK_TOL_DEFAULT times
    the power of two nearest L), sigma_min (:func:`.jacobian.leg_sigma_min`) is below
    ``sing_tol``, or the pose is farther than ``max_step`` (Z/L and rad) from ``start`` (a jump
    to another branch).  ``engine`` is checked; this type runs numpy.  Returns
    :class:`~.result.Rps3TrackResult`.
    """
    L, l, legs = check_module_input(L, l, legs, where=WHERE)
    tol = None if tol is None else check_option(tol, "tol", WHERE, positive=True)
    max_step = check_option(max_step, "max_step", WHERE, positive=True, finite=False)
    sing_tol = check_option(sing_tol, "sing_tol", WHERE, minimum=0.0)
    max_iter = check_option(max_iter, "max_iter", WHERE, integer=True, minimum=0)
    start = as_array(start, "start", WHERE, tail=(3,), finite=False)
    try:
        start = np.broadcast_to(start, legs.shape)
    except ValueError:
        raise ShrmError(f"{WHERE}: start of shape {start.shape} does not broadcast to the batch "
                        f"{legs.shape[:-1]} of L, l, legs") from None
    resolve(engine)
    s = 2.0 ** np.round(np.log2(L))
    t = TRACK_TOL_DEFAULT * s if tol is None else tol
    poses, res = newton(L, l, legs, start, max_iter)
    smin = leg_sigma_min(L, l, poses)
    with np.errstate(invalid="ignore"):
        jump = pose_distance(poses, start, L) > max_step
        conv = (res <= t) & (smin >= sing_tol) & ~jump & np.all(np.isfinite(poses), -1)
    return Rps3TrackResult(poses=poses, converged=conv, residual=res, sigma_min=smin, engine="numpy")
