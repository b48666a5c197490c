"""The checks of a followed insertion made once over all its steps: the legs by each type's IK,
the working branch, and with a scene the clearance (:mod:`.follow`)."""
import numpy as np

from ...tolerances import FOLLOW_LEG_AGREEMENT
from .result import FollowResult



def type_legs(arm, poses):
    """Legs (..., n, dof) (m) of poses (..., n, dof) by each module type's IK."""
    return arm.per_module(lambda m, _, p: m.ik(p), poses, tail=(arm.dof,), legwise_out=True)


def checked(arm, curve, w, s, rows, fail, tol_p, tol_a, scene, body, self_collision, engine):
    """The :class:`FollowResult` of the fitted ``rows`` (:func:`.follow._run`) and their first
    failure ``fail``, after the branch and clearance checks (which may fail earlier)."""
    from ...errors import ShrmError

    n, dof = arm.n, arm.dof
    K = len(rows)
    poses = np.array([r[0] for r in rows]).reshape(K, n, dof)
    legs = type_legs(arm, poses) if K else np.zeros((0, n, dof))
    fitted = np.array([r[1] for r in rows]).reshape(K, n, dof)
    gap = np.abs(np.where(arm.leg_mask, legs - fitted, 0.0)) / arm.sizes[:, None]
    if K and not np.all(gap <= FOLLOW_LEG_AGREEMENT):
        raise ShrmError("follow_the_leader: this module type's legs are not the distances of its joint centres "
                        "(legs_layout); follow-the-leader does not serve it")
    clear = np.full(K, np.inf)
    late = _branch(arm, legs, poses, engine)
    if scene is not None and K:
        clear, bad = _clearance(arm, scene, body, poses, self_collision, late[1] if late else K)
        if bad is not None and (late is None or bad[1] < late[1]):
            late = bad
    if late is not None and (fail is None or late[1] < fail[1]):
        fail = late
    K = fail[1] if fail is not None else K
    status, step, module, message = fail if fail is not None else ("ok", -1, -1, f"followed {len(s)} steps")
    cut = slice(0, K)
    return FollowResult(insertion=np.asarray(s)[cut], legs=legs[cut], poses=poses[cut],
                        centres=np.array([r[2] for r in rows]).reshape(-1, n, 3)[cut],
                        deviation=np.array([r[3] for r in rows]).reshape(-1, n)[cut],
                        angle=np.array([r[4] for r in rows]).reshape(-1, n)[cut], clearance=clear[cut],
                        iterations=np.array([r[5] for r in rows], int)[cut],
                        tip_error=np.array([r[6] for r in rows], float)[cut], status=status, step=int(step),
                        module=int(module), message=message, tol_position=float(tol_p), tol_angle=float(tol_a),
                        stations=w, curve=curve)


def _branch(arm, legs, poses, engine):
    """(status, step, module, message) of the first step with a module off its working branch, or None."""
    from ..branch import ON_BRANCH, off_working_branch

    if not len(legs):
        return None
    codes = off_working_branch(arm, legs, poses, engine=engine)
    bad = np.argwhere(codes != ON_BRANCH)
    if not bad.size:
        return None
    k, i = (int(v) for v in bad[0])
    return "off_branch", k, i, f"step {k}: module {i + 1} left its working branch"


def _clearance(arm, scene, body, poses, self_collision, upto):
    """Clearances (K,) (m, lower bounds) of the steps before ``upto`` and the first step below the margin."""
    from ...scene.body import ArmBody
    from ...scene.clearance import clearances

    body = ArmBody(arm) if body is None else body
    out = np.full(len(poses), np.inf)
    for k in range(min(upto, len(poses))):
        c = clearances(body, scene, poses[k], self_collision=self_collision, gradients=False)
        out[k] = c.minimum
        if c.minimum < scene.margin:
            return out, ("no_clearance", k, -1, f"step {k}: clearance {c.minimum:.4g} m below the margin "
                                                f"{scene.margin:g} m ({c.worst()})")
    return out, None
