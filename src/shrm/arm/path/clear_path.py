"""A path of the arm among obstacles (docs/redundancy.md, "Paths with a scene").

:func:`scene_path` solves every sample of a curve (:mod:`.curves`) by
:func:`shrm.arm_ik_redundant` from the previous solved sample's legs (so the arm moves on
continuously), keeping the scene's margin at every sample; then it checks every interval between
consecutive samples by :func:`shrm.scene.motion.interval_bound` (the clearance at the two ends
less how far any body point can move between them) and, where that bound is below the margin,
bisects the interval, solving the sample at its mid-parameter, until the bound clears the margin
(status "certified") or ``max_depth`` bisections are spent ("not_certified"); an interval with an
end that is not solved is "not_solved".  The result, a :class:`ScenePath`, holds every sample,
those of the requested steps and those the bisections added, in the order of the curve.
"""
from dataclasses import dataclass

import numpy as np

from ...errors import ShrmError
from ...tolerances import PATH_SUBDIVISION_DEPTH

#: interval statuses
INTERVAL_STATUSES = ("certified", "not_certified", "not_solved")


@dataclass(frozen=True)
class ScenePath:
    """A path with its clearance at and between the samples (N samples, N - 1 intervals).

    path : ArmPath                     the samples (:class:`.path.ArmPath`: legs, poses, times, ...)
    u : (N,)                           each sample's curve parameter in [0, 1]
    given : (N,) bool                  a sample of the requested steps (else added by a bisection)
    margin : float                     m, the scene's margin
    clearance : (N,)                   m, the least clearance (a lower bound) at each sample
    worst_pair : tuple of N str        the pair at it
    sample_status : tuple of N str     "ok", "no_clearance", "blocked" (the target not reachable
                                       with the margin: the sample holds the closest clear pose) or
                                       the IK status that reached no solution
    interval_bound : (N - 1,)          m, the certified lower bound of the clearance over each interval
    interval_pair : tuple of N - 1 str the pair at it
    interval_status : tuple of N - 1 str  one of :data:`INTERVAL_STATUSES`
    method : str                       "redundant" (:func:`scene_path`) or "follow-the-leader"
    follow : FollowResult or None      the insertion (:mod:`.follow_along`)
    deviation : (N,) or None           m, the largest centre distance from the curve per sample (follow)
    """

    path: object
    u: np.ndarray
    given: np.ndarray
    margin: float
    clearance: np.ndarray
    worst_pair: tuple
    sample_status: tuple
    interval_bound: np.ndarray
    interval_pair: tuple
    interval_status: tuple
    method: str = "redundant"
    follow: object = None
    deviation: np.ndarray = None

    @property
    def samples_clear(self):
        """(N,) bool: the sample is solved with clearance >= margin."""
        return np.array([s == "ok" for s in self.sample_status], bool)

    @property
    def ok(self):
        """Every sample clear, every interval certified (and the follow-the-leader insertion ok)."""
        return (bool(self.samples_clear.all()) and all(s == "certified" for s in self.interval_status)
                and (self.follow is None or self.follow.ok))


class _Sample:
    """One solved sample: u, legs, poses, end pose, the solver's result, clearance, frames."""

    def __init__(self, u, target, res, clear, frames, margin):
        self.u, self.target, self.res, self.clear, self.frames = u, target, res, clear, frames
        self.legs, self.poses = np.array(res.legs, float), np.array(res.poses, float)  # (copies: kept)
        reached = res.status in ("ok", "no_clearance")
        self.status = res.status if not reached else ("ok" if res.ok and clear.minimum >= margin else "no_clearance")
        self.solved = reached


def sample_frames(arm, poses):
    """The ArmFrames (base2world, platform2world (n, 4, 4)) of one pose (n, dof)."""
    from ..fk import arm_fk_modules

    f = arm_fk_modules(arm, np.asarray(poses, float)[None])
    return type(f)(f.base2world[0], f.platform2world[0])


class _Solver:
    """Solves a target by arm_ik_redundant and measures its clearance at the result."""

    def __init__(self, arm, curve, scene, body, opts, self_collision):
        self.arm, self.curve, self.scene, self.body = arm, curve, scene, body
        self.opts, self.self_collision = opts, self_collision

    def __call__(self, u, start):
        from ...scene.clearance import clearances
        from ..redundancy import arm_ik_redundant

        target = self.curve.at([u])[0]
        res = arm_ik_redundant(self.arm, target, scene=self.scene, body=self.body, start=start,
                               self_collision=self.self_collision, **self.opts)
        fr = sample_frames(self.arm, res.poses)
        clear = clearances(self.body, self.scene, res.poses, frames=fr, gradients=False,
                           self_collision=self.self_collision)
        return _Sample(float(u), target, res, clear, fr, self.scene.margin)


def refine(solve, body, a, b, margin, max_depth, depth=0):
    """[(sample, bound, pair, status)] of the interval a -> b: each sub-interval's end sample and
    its bound (m), bisected (``solve(u, start legs)``) while the bound is below ``margin`` (m)."""
    from ...scene.motion import interval_bound, primitive_motion

    lb, pair = interval_bound(a.clear, b.clear, primitive_motion(body, a.frames, b.frames))
    if not (a.solved and b.solved):
        return [(b, lb, pair, "not_solved")]
    if lb >= margin:
        return [(b, lb, pair, "certified")]
    if depth >= max_depth:
        return [(b, lb, pair, "not_certified")]
    mid = solve(0.5 * (a.u + b.u), a.legs)
    return (refine(solve, body, a, mid, margin, max_depth, depth + 1)
            + refine(solve, body, mid, b, margin, max_depth, depth + 1))


def scene_path(arm, curve, steps, scene, *, body=None, objectives=(), start=None, max_iter=None,
               self_collision=True, max_depth=PATH_SUBDIVISION_DEPTH, duration=None, tol_position=None,
               tol_orientation=None, engine=None, method=None, progress=None):
    """Solve a curve's samples clear of a scene and certify the motion between them (module docstring).

    Parameters
    ----------
    arm : Arm
    curve : curve of :mod:`.curves`, or array-like (N, 3) or (N, 4, 4)
        The end's targets in m_10 (m); an array: the :class:`.curves.PolylineCurve` through them
        (its samples, ``steps`` = N - 1).
    steps : int or None
        Equal steps of the curve's parameter (steps + 1 samples); None with an array.
    scene : Scene
        Obstacles and margin (m, m_10).
    body : ArmBody, optional
        The arm's covering (radii in m); default radii 0.
    objectives : sequence
        Of every sample (:func:`shrm.arm_ik_redundant`'s); default none: each sample is the plain
        solve from the previous one, moved in the null space only as far as the clearance needs
        (an objective optimised per sample may move the arm far between near targets: the
        interval check then reports the jump).
    max_iter, self_collision, tol_position, tol_orientation, engine, method :
        Passed to every :func:`shrm.arm_ik_redundant` call (None: its defaults).
    start : array-like, shape (n, dof), optional
        Legs (m) the first sample starts from (default the arm's nominal legs).
    max_depth : int
        Bisections of one requested interval at most (its samples at most 2**max_depth + 1).
    duration : float, optional
        Total time (s) of the timing (:func:`.timing.time_scaling`).
    progress : callable(done, total), optional
        Called after every sample of the requested steps.

    Returns
    -------
    ScenePath
    """
    from ...scene import ArmBody, Scene
    from .curves import PolylineCurve

    if not isinstance(scene, Scene):
        raise ShrmError(f"scene_path: scene must be a shrm.scene.Scene, got {type(scene).__name__}")
    if not hasattr(curve, "at"):
        t = np.asarray(curve, float)
        curve, steps = PolylineCurve(t), len(t) - 1 if steps is None else steps
    body = ArmBody(arm) if body is None else body
    opts = dict(objectives=objectives, max_iter=max_iter, tol_position=tol_position, tol_orientation=tol_orientation,
                engine=engine, method=method)
    solve = _Solver(arm, curve, scene, body, {k: v for k, v in opts.items() if v is not None}, bool(self_collision))
    us = np.linspace(0.0, 1.0, int(steps) + 1)
    given, legs = [], start
    for k, u in enumerate(us):
        s = solve(u, legs)
        given.append(s)
        legs = s.legs if s.solved else legs
        if progress is not None:
            progress(k + 1, len(us))
    out = [(given[0], np.nan, "", "")]
    for a, b in zip(given[:-1], given[1:]):
        out += refine(solve, body, a, b, scene.margin, int(max_depth))
    return _assemble_scene(arm, out, {id(s) for s in given}, scene.margin, duration, engine)


def _assemble_scene(arm, out, given_ids, margin, duration, engine):
    """The ScenePath of [(sample, bound of the interval ending there, its pair, its status)]."""
    from ..ik import OK, STATUS_NAMES
    from .path import _assemble

    smp = [o[0] for o in out]
    code = {name: k for k, name in STATUS_NAMES.items()}
    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    legs = np.stack([s.legs for s in smp])
    field = dict(legs=legs, poses=np.stack([s.poses for s in smp]),
                 end_pose=np.stack([np.asarray(s.res.end_pose, float) for s in smp]),
                 status=np.array([OK if s.solved else code.get(s.res.status, code["unreachable"]) for s in smp], np.int8),
                 position_error=np.array([s.res.position_error for s in smp], float),
                 orientation_error=np.array([s.res.orientation_error for s in smp], float),
                 iterations=np.array([int(s.res.ik.iterations) + int(s.res.iterations) for s in smp]),
                 at_limit=(legs <= lo) | (legs >= hi),
                 singular_module=np.array([int(s.res.ik.singular_module) for s in smp]))
    p = _assemble(arm, np.stack([s.target for s in smp]), field, duration, engine, smp[0].res.ik.engine)
    return ScenePath(path=p, u=np.array([s.u for s in smp]), given=np.array([id(s) in given_ids for s in smp]),
                     margin=float(margin), clearance=np.array([s.clear.minimum for s in smp]),
                     worst_pair=tuple(s.clear.worst() for s in smp), sample_status=tuple(s.status for s in smp),
                     interval_bound=np.array([o[1] for o in out[1:]], float),
                     interval_pair=tuple(o[2] for o in out[1:]), interval_status=tuple(o[3] for o in out[1:]))
