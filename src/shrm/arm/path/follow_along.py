"""A path of the arm by follow-the-leader insertion along a curve (``shrm path --follow-the-leader``,
docs/redundancy.md, "Paths with a scene").

The curve's sampled end positions (m, m_10; a rotation the curve carries is not followed: the
insertion sets the frames along the curve's tangent) are the tip path of
:func:`shrm.follow_the_leader` (its leader curve runs from the base origin through them), and the
tip's insertion at step k is the arc length of sample k along that curve, so step k puts the tip
on sample k.  The steps followed become an :class:`~.path.ArmPath` (targets the sample positions,
position errors the tip's distance from them); its deviation per sample is the largest distance
of a module centre from the leader curve.  With a scene every step's clearance is measured and
every interval between steps checked by :func:`shrm.scene.motion.interval_bound` (no bisection:
an interval below the margin is "not_certified"; more ``steps`` refine it).
"""
from dataclasses import replace

import numpy as np

from ...errors import ShrmError
from ...tolerances import FOLLOW_ANGLE_TOL_DEFAULT, FOLLOW_BASE_GAP


def _insertion(points):
    """(the leader curve of the tip path ``points`` (N, 3), the arc length (N,) of each point)."""
    from ..follow import LeaderCurve

    if np.linalg.norm(points[0]) <= FOLLOW_BASE_GAP:
        raise ShrmError("--follow-the-leader: the path starts at the base origin; the tip cannot be inserted to it")
    curve = LeaderCurve.from_tip_path(points, "--follow-the-leader")
    return curve, curve.s[1:]


def follow_path(arm, curve, steps, *, scene=None, body=None, start=None, self_collision=True, tol_position=None,
                tol_angle=FOLLOW_ANGLE_TOL_DEFAULT, duration=None, engine=None):
    """Insert the arm along a curve's samples and check it against a scene (module docstring).

    Parameters
    ----------
    arm : Arm
    curve : curve of :mod:`.curves`
        The end's path in m_10 (m); its positions are followed.
    steps : int
        Equal steps of the curve's parameter (steps + 1 samples, each one insertion step).
    scene : Scene, optional
        Obstacles and margin (m, m_10): each step's clearance and each interval's bound.
    body : ArmBody, optional
        The arm's covering (radii in m); default radii 0.
    start : array-like, shape (n, dof), optional
        Start legs (m) of the insertion (default the arm's nominal legs).
    self_collision : bool
        With a scene, count the modules at least two apart against each other too.
    tol_position, tol_angle : optional
        m and rad, :func:`shrm.follow_the_leader`'s bounds of the deviation and frame angle.
    duration : float, optional
        Total time (s) of the timing.
    engine : {None, "auto", "numba", "numpy"}

    Returns
    -------
    ScenePath
        ``method`` "follow-the-leader", ``follow`` the FollowResult, ``deviation`` per sample;
        without a scene, clearances +inf and intervals "certified" (nothing to hit); ``path``
        None when not even the first step was followed (``follow.message`` says why).
    """
    from ..follow import follow_the_leader
    from .path import leg_path
    from .clear_path import ScenePath

    u = np.linspace(0.0, 1.0, int(steps) + 1)
    t = curve.at(u)
    pts = t[:, :3, 3] if t.ndim == 3 else t
    leader, s = _insertion(pts)
    res = follow_the_leader(arm, leader, s, start=start, tol_position=tol_position, tol_angle=tol_angle,
                            engine=engine)
    K = len(res.insertion)
    if K == 0:  # (nothing followed: no path, the result says why)
        e = np.zeros(0)
        return ScenePath(path=None, u=e, given=e.astype(bool), margin=0.0 if scene is None else float(scene.margin),
                         clearance=e, worst_pair=(), sample_status=(), interval_bound=e, interval_pair=(),
                         interval_status=(), method="follow-the-leader", follow=res, deviation=e)
    p = leg_path(arm, res.legs, res.poses, duration=duration, engine=engine)
    p = replace(p, targets=pts[:K], position_error=res.tip_error.astype(float))
    clear, pairs, bound, ipair, istatus, margin = _scene_checks(arm, scene, body, res.poses, self_collision)
    status = tuple("ok" if c >= margin else "no_clearance" for c in clear)
    return ScenePath(path=p, u=u[:K], given=np.ones(K, bool), margin=margin, clearance=clear, worst_pair=pairs,
                     sample_status=status, interval_bound=bound, interval_pair=ipair, interval_status=istatus,
                     method="follow-the-leader", follow=res, deviation=res.deviation.max(-1))


def _scene_checks(arm, scene, body, poses, self_collision):
    """Per step clearance (K,) and worst pair, per interval bound (K - 1,), pair and status, margin."""
    from ...scene import ArmBody
    from ...scene.clearance import clearances
    from ...scene.motion import interval_bound, primitive_motion
    from .clear_path import sample_frames

    K = len(poses)
    if scene is None:
        return np.full(K, np.inf), ("",) * K, np.full(K - 1, np.inf), ("",) * (K - 1), ("certified",) * (K - 1), 0.0
    body = ArmBody(arm) if body is None else body
    frames = [sample_frames(arm, q) for q in poses]
    cl = [clearances(body, scene, q, frames=f, gradients=False, self_collision=self_collision)
          for q, f in zip(poses, frames)]
    bounds = [interval_bound(cl[k], cl[k + 1], primitive_motion(body, frames[k], frames[k + 1])) for k in range(K - 1)]
    lb = np.array([b for b, _ in bounds], float)
    return (np.array([c.minimum for c in cl]), tuple(c.worst() for c in cl), lb, tuple(p for _, p in bounds),
            tuple("certified" if b >= scene.margin else "not_certified" for b in lb), float(scene.margin))
