"""The arm's redundancy used: clearance from obstacles and secondary objectives in the task's null
space, the end pose still exact (docs/redundancy.md).

:func:`arm_ik_redundant` first solves the target with :func:`shrm.arm_ik` (the minimum-norm
solution on the working branch), then moves in the task's null space: each step is the
prioritised descent direction of the objectives (:func:`.step.prioritised_direction`), made to
keep the linearised clearances, the strokes and a trust region by a QP (:func:`.step.qp_step`),
then re-projected onto the exact solution set by the arm's own Newton (:func:`shrm.arm_ik` from
the stepped legs, tracked from the current poses, no restarts).  A step is accepted when the
re-projected pose reaches the target to arm_ik's tolerances, keeps every clearance >= the
margin (a lower bound of the true one) and lowers the objective; the result is then checked
against the working branch, stepping back along the accepted poses where it is not.
"""
import math
from dataclasses import replace
from functools import cached_property

import numpy as np

from ...engine import resolve
from ...errors import ShrmError
from ...scene.body import ArmBody
from ...scene.load import Scene
from ...tolerances import (IK_MAX_ITER_DEFAULT, IK_ORIENTATION_TOL_DEFAULT, IK_SING_TOL_DEFAULT,
                           REDUNDANCY_CLEARANCE_SLACK, REDUNDANCY_HALVINGS, REDUNDANCY_MAX_ITER_DEFAULT,
                           REDUNDANCY_PRIORITY_RATIO, REDUNDANCY_REL_IMPROVEMENT, REDUNDANCY_STEP_MAX, SCENE_NORM_FLOOR)
from .. import branch
from ..fk import arm_fk_modules
from ..ik import OK, STATUS_NAMES, arm_ik
from ..ik.options import checked_options
from ..model import Arm
from . import fast
from .closest import closest_clear, start_poses
from .fast import FAST_OBJECTIVES, serves
from .fast_branch import checked_path
from .objectives import parse_objectives
from .result import BLOCKED, NO_CLEARANCE, RedundantIK
from .step import prioritised_direction, qp_step, task_jacobian

WHERE = "arm_ik_redundant"


class _Problem:
    """The fixed parts of one solve: arm, target, scene, body, objectives, IK options."""

    def __init__(self, arm, target, scene, body, objectives, ik_opts, self_collision):
        self.arm, self.target, self.scene, self.body = arm, target, scene, body
        self.objectives, self.ik_opts, self.self_collision = objectives, ik_opts, self_collision
        self.full = np.ndim(target) == 2
        self.lo, self.hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
        self.levels = sorted({p for _, _, p in objectives})

    @cached_property
    def L(self):
        """The modules' sizes (n, dof) m, per leg."""
        return np.broadcast_to(self.arm.sizes[:, None], self.lo.shape)

    def frames(self, poses):
        f = arm_fk_modules(self.arm, poses[None])
        return type(f)(f.base2world[0], f.platform2world[0])

    def clearance(self, poses, frames, gradients):
        from ...scene.clearance import clearances

        if self.scene is None:
            return None
        return clearances(self.body, self.scene, poses, frames=frames, gradients=gradients,
                          self_collision=self.self_collision)

    def merit(self, legs, poses):
        """The weighted objective: level l weighs REDUNDANCY_PRIORITY_RATIO**l."""
        return sum(REDUNDANCY_PRIORITY_RATIO ** self.levels.index(p) * w * o.value(self.arm, legs, poses)
                   for o, w, p in self.objectives)

    def measures(self, legs, poses):
        return {o.name: o.measure(self.arm, legs, poses) for o, _, _ in self.objectives}

    def penalty(self, clear):
        """Sum of squared shortfalls (m^2) of the clearances below margin + slack, and its gradient."""
        short = np.maximum(self.scene.margin + REDUNDANCY_CLEARANCE_SLACK - clear.distance, 0.0)
        return float(np.sum(short ** 2)), -2.0 * np.einsum("p,pnd->nd", short, clear.gradient)


def arm_ik_redundant(arm, target, *, scene=None, body=None, objectives=("strokes",), reference=None, start=None,
                     max_iter=REDUNDANCY_MAX_ITER_DEFAULT, self_collision=True, tol_position=None,
                     tol_orientation=IK_ORIENTATION_TOL_DEFAULT, engine=None, method=None):
    """Leg lengths that put the arm's end at ``target``, clear of a scene, best for objectives.

    Parameters
    ----------
    arm : Arm
        :class:`shrm.Arm`; its strokes bound the legs.
    target : array-like, shape (3,) or (4, 4)
        One end point o_n (m) or pose (m_n1 -> m_10, m), as :func:`shrm.arm_ik`.
    scene : Scene, optional
        Obstacles and margin (m, m_10; :mod:`shrm.scene`); None: objectives only.
    body : ArmBody, optional
        The arm's covering (radii in m; :class:`shrm.scene.ArmBody`); default radii 0 (the
        legs' segments, no discs).
    objectives : sequence
        Names ("strokes", "singularity", "shape"), or (name, weight (1), priority (int, 0
        first)) tuples (:mod:`.objectives`); empty: clearance only.
    reference : array-like, shape (n, dof), optional
        The reference legs (m) of "shape" (default the arm's nominal legs).
    start : array-like, shape (n, dof), optional
        Start legs (m) of the first solve (default the nominal legs).
    max_iter : int
        Cap on null-space iterations.
    self_collision : bool
        Keep the modules at least two apart clear of each other.
    tol_position : float, optional
        m, as :func:`shrm.arm_ik` (every pose of the iteration reaches the target to it).
    tol_orientation : float
        rad, as :func:`shrm.arm_ik`.
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`, of every arm_ik call.
    method : {None, "fast", "reference"}
        "fast": the compiled null-space iteration in the poses' coordinates (:mod:`.fast`;
        objectives "strokes" and "shape", the numba engine, modules of one number of pose
        coordinates); "reference": SLSQP steps each
        re-projected by :func:`shrm.arm_ik` (every objective, either engine).  None: "fast"
        where it serves, else "reference".

    Returns
    -------
    RedundantIK
    """
    if not isinstance(arm, Arm):
        raise ShrmError(f"{WHERE}: arm must be an Arm, got {type(arm).__name__}")
    if scene is not None and not isinstance(scene, Scene):
        raise ShrmError(f"{WHERE}: scene must be a shrm.scene.Scene, got {type(scene).__name__}")
    target = np.asarray(target, float)
    if target.shape not in ((3,), (4, 4)):
        raise ShrmError(f"{WHERE}: target must be one point (3,) or pose (4, 4), got shape {target.shape}")
    body = ArmBody(arm) if body is None else body
    if not isinstance(body, ArmBody) or body.arm is not arm and body.arm != arm:
        raise ShrmError(f"{WHERE}: body must be a shrm.scene.ArmBody of this arm")
    ik_opts = dict(tol_position=tol_position, tol_orientation=tol_orientation, engine=engine)
    prob = _Problem(arm, target, scene, body, parse_objectives(objectives, reference), ik_opts, bool(self_collision))
    if _method(prob, method) == "fast":
        return _with_closest(prob, _solve_fast(prob, start, int(max_iter)), start, int(max_iter))
    ik = arm_ik(arm, target, start, branch="working", **ik_opts)
    if int(ik.status) != OK:
        res = _result(prob, ik, ik.legs, ik.poses, ik.end_pose, STATUS_NAMES[int(ik.status)], 0,
                      f"the plain solve did not reach the target ({STATUS_NAMES[int(ik.status)]})")
    else:
        res = _solve_reference(prob, ik, int(max_iter))
    return _with_closest(prob, res, start, int(max_iter))


def _solve_reference(prob, ik, max_iter):
    """The RedundantIK of the reference route from the plain solve ``ik``."""
    path = _iterate(prob, ik, max_iter)
    legs, poses, end, k = _on_branch(prob, path)
    clear = prob.clearance(poses, prob.frames(poses), False)
    if clear is not None and clear.minimum < prob.scene.margin:
        return _result(prob, ik, legs, poses, end, NO_CLEARANCE, k,
                       f"no pose that reaches the target keeps the margin {prob.scene.margin:g} m: the clearest found "
                       f"has {clear.minimum:.4g} m ({clear.worst()})")
    return _result(prob, ik, legs, poses, end, "ok", k, "")


def _with_closest(prob, res, start, max_iter):
    """``res``, or where its pose is not clear (status NO_CLEARANCE, or a plain solve that did not
    reach the target), the closest clear pose (:mod:`.closest`) in its place: status BLOCKED for
    NO_CLEARANCE, the plain status kept otherwise; ``res`` with the message amended where none
    is found."""
    if prob.scene is None or res.clearance >= prob.scene.margin:
        return res
    found = closest_clear(prob, [res.poses, start_poses(prob, start)], max_iter)
    if found is None:
        return replace(res, message=f"{res.message}; no pose found keeps the margin {prob.scene.margin:g} m")
    pe, oe = _errors(prob.target, found.end_pose)
    miss = f"{pe:.4g} m" + (f" and {oe:.4g} rad" if prob.full else "")
    note = f"the closest clear pose is {miss} from it (clearance {found.clearance:.4g} m)"
    if res.status == NO_CLEARANCE:
        status, msg = BLOCKED, (f"the target cannot be reached with the margin {prob.scene.margin:g} m; {note}; the "
                                f"clearest pose found that reaches it has {res.clearance:.4g} m, at {res.worst_pair}")
    else:
        status, msg = res.status, f"{res.message}; {note}"
    return replace(res, legs=found.legs, poses=found.poses, end_pose=found.end_pose, status=status,
                   clearance=found.clearance, worst_pair=found.worst_pair,
                   after=prob.measures(found.legs, found.poses), position_error=pe, orientation_error=oe,
                   closest_steps=found.steps, closest_start_error=found.start_error, message=msg)


def _method(prob, method):
    """The route that solves ``prob``: "fast" or "reference" (:func:`arm_ik_redundant`'s ``method``)."""
    if method not in (None, "fast", "reference"):
        raise ShrmError(f"{WHERE}: method must be None, 'fast' or 'reference', got {method!r}")
    if method == "reference" or (prob.scene is not None and prob.scene.reference_only(method, WHERE)):
        return "reference"
    fits = serves(prob) and resolve(prob.ik_opts["engine"]) == "numba"
    if method == "fast" and not fits:
        raise ShrmError(f"{WHERE}: method 'fast' needs the numba engine, objectives among "
                        f"{', '.join(FAST_OBJECTIVES)} and modules of one number of pose coordinates; "
                        f"use method='reference'")
    return "fast" if fits else "reference"


def _solve_fast(prob, start, max_iter):
    """The RedundantIK of the fast route (:mod:`.fast`) from start legs ``start`` (as
    :func:`arm_ik_redundant`'s): the plain solve and the working-branch checks of
    :func:`.fast_branch.checked_path` (the result always checked, the start only where needed)."""
    opts = checked_options(prob.arm, None, None, prob.ik_opts["tol_position"], prob.ik_opts["tol_orientation"],
                           IK_MAX_ITER_DEFAULT, IK_SING_TOL_DEFAULT)[2]
    run = fast._Run(prob, opts[2], opts[3])
    ik, path, k = checked_path(prob, start, lambda q0: fast.iterate(run, q0, max_iter),
                               lambda states: _on_branch(prob, [(s.r, s.q, None) for s in states])[3])
    if path is None:
        name = STATUS_NAMES[int(ik.status)]
        return _result(prob, ik, ik.legs, ik.poses, ik.end_pose, name, 0,
                       f"the plain solve did not reach the target ({name})")
    st = path[k]
    legs, poses = (st.r, st.q) if k else (np.asarray(ik.legs, float), np.asarray(ik.poses, float))
    end = fast.end_pose(run, st) if k else np.asarray(ik.end_pose)
    c1, pair = fast.worst(run, st)
    status, msg = "ok", ""
    if prob.scene is not None and c1 < prob.scene.margin:
        status, msg = NO_CLEARANCE, (f"no pose that reaches the target keeps the margin {prob.scene.margin:g} m: the "
                                     f"clearest found has {c1:.4g} m ({pair})")
    pe, oe = _errors(prob.target, end)
    return RedundantIK(legs=legs, poses=poses, end_pose=end, status=status, ik=ik,
                       clearance=c1, clearance_before=fast.least(path[0]), worst_pair=pair,
                       before=prob.measures(np.asarray(ik.legs, float), np.asarray(ik.poses, float)),
                       after=prob.measures(legs, poses), iterations=k, position_error=pe, orientation_error=oe,
                       message=msg)


def _iterate(prob, ik, max_iter):
    """The accepted iterates [(legs, poses, end pose)], from the plain solve's."""
    legs, poses = np.array(ik.legs, float), np.array(ik.poses, float)
    path = [(legs, poses, np.array(ik.end_pose))]
    trust, floor = REDUNDANCY_STEP_MAX, REDUNDANCY_STEP_MAX * 0.5 ** REDUNDANCY_HALVINGS
    for _ in range(max_iter):
        step = _try_steps(prob, legs, poses, trust, floor)
        if step is None:
            break
        legs, poses, end, trust, gain = step
        path.append((legs, poses, end))
        if gain is not None and gain < REDUNDANCY_REL_IMPROVEMENT:
            break
    return path


def _direction(prob, legs, poses, frames, clear):
    """(phase, descent direction (n * dof,), current figure): "clear" lowers the clearance
    penalty while some clearance is below the margin, "objective" the weighted objective."""
    C = task_jacobian(prob.arm, poses, frames, prob.full)
    if clear is not None and clear.minimum < prob.scene.margin:
        pen, g = prob.penalty(clear)
        return C, "clear", prioritised_direction(C, [g.ravel()]), pen
    grads = []
    for level in prob.levels:
        grads.append(sum(REDUNDANCY_PRIORITY_RATIO ** prob.levels.index(p) * w * o.gradient(prob.arm, legs, poses)
                         for o, w, p in prob.objectives if p == level).ravel())
    return C, "objective", prioritised_direction(C, grads), prob.merit(legs, poses)


def _try_steps(prob, legs, poses, trust, floor):
    """One accepted step (legs, poses, end, next trust, relative gain) or None (no step found
    down to the trust ``floor``)."""
    frames = prob.frames(poses)
    clear = prob.clearance(poses, frames, True)
    C, phase, d, now = _direction(prob, legs, poses, frames, clear)
    scale = np.max(np.abs(d.reshape(legs.shape)) / prob.L)
    if not scale > 0:
        return None
    while trust >= floor:
        dr = _constrained(prob, C, d * (trust / scale), legs, clear, trust)
        trial = None if dr is None else _reproject(prob, legs + dr.reshape(legs.shape), poses)
        if trial is not None:
            new = _judge(prob, phase, trial, now)
            if new is not None:
                gain = None if phase == "clear" else (now - new) / max(abs(now), SCENE_NORM_FLOOR)
                return trial + (min(2 * trust, REDUNDANCY_STEP_MAX), gain)
        trust *= 0.5
    return None


def _constrained(prob, C, d, legs, clear, trust):
    """The QP's step (:func:`.step.qp_step`): clearances kept to first order (>= margin + slack,
    or no worse where below it), strokes and the trust region of 2 ``trust`` L per leg."""
    pad = ~prob.arm.leg_mask  # (an arm mixing dofs: its padding does not move)
    lo = np.where(pad, 0.0, np.maximum(prob.lo - legs, -2 * trust * prob.L)).ravel()
    hi = np.where(pad, 0.0, np.minimum(prob.hi - legs, 2 * trust * prob.L)).ravel()
    G, b = np.zeros((0, C.shape[1])), np.zeros(0)
    if clear is not None:
        k = np.flatnonzero(clear.exact)
        need = prob.scene.margin + REDUNDANCY_CLEARANCE_SLACK - clear.distance[k]
        G, b = clear.gradient[k].reshape(len(k), C.shape[1]), np.where(need > 0, 0.0, need)
        if clear.minimum >= prob.scene.margin:
            b = need
    return qp_step(C, d, G, b, lo, hi)


def _reproject(prob, legs, poses):
    """(legs, poses, end pose) on the exact solution set from trial legs (clipped to the strokes),
    tracked from ``poses``; None where the arm's Newton does not reach the target."""
    legs = np.clip(legs, prob.lo, prob.hi)
    try:
        r = arm_ik(prob.arm, prob.target, legs, start_poses=poses, branch="tracked", restart=False, **prob.ik_opts)
    except ShrmError:
        return None
    if int(r.status) != OK:
        return None
    return np.array(r.legs), np.array(r.poses), np.array(r.end_pose)


def _judge(prob, phase, trial, now):
    """The trial's figure when it is accepted (lower than ``now``, every clearance kept in the
    objective phase), else None."""
    legs, poses, _ = trial
    clear = prob.clearance(poses, prob.frames(poses), False)
    if phase == "clear":
        new = _penalty_value(prob, clear)
        return new if new < now else None
    if clear is not None and clear.minimum < prob.scene.margin:
        return None
    new = prob.merit(legs, poses)
    return new if new < now else None


def _penalty_value(prob, clear):
    short = np.maximum(prob.scene.margin + REDUNDANCY_CLEARANCE_SLACK - clear.distance, 0.0)
    return float(np.sum(short ** 2))


def _on_branch(prob, path):
    """The last accepted iterate whose every module is on its working branch
    (:func:`shrm.arm.branch.off_working_branch`), and its index (the plain solve's is)."""
    for k in range(len(path) - 1, 0, -1):
        legs, poses, end = path[k]
        if not np.any(branch.off_working_branch(prob.arm, legs[None], poses[None], engine=prob.ik_opts["engine"])):
            return legs, poses, end, k
    return path[0] + (0,)


def _errors(target, end):
    """(position error m, orientation error rad) of an end pose from the target: the angle of
    R_target R_end^T."""
    d = end[:3, 3] - (target if target.shape == (3,) else target[:3, 3])
    pe = math.sqrt(d.dot(d))  # (np.linalg.norm's operations, without its checks)
    if target.shape == (3,):
        return pe, 0.0
    E = (target[:3, :3] @ end[:3, :3].T).tolist()
    w = np.array([E[2][1] - E[1][2], E[0][2] - E[2][0], E[1][0] - E[0][1]])
    s = 0.5 * math.sqrt(w.dot(w))
    return pe, math.atan2(s, 0.5 * ((E[0][0] + E[1][1] + E[2][2]) - 1.0))


def _result(prob, ik, legs, poses, end, status, iterations, message):
    legs, poses = np.asarray(legs, float), np.asarray(poses, float)
    ik_frames = prob.frames(np.asarray(ik.poses, float))
    c0 = prob.clearance(np.asarray(ik.poses, float), ik_frames, False)
    c1 = prob.clearance(poses, prob.frames(poses), False)
    pe, oe = _errors(prob.target, np.asarray(end))
    return RedundantIK(legs=legs, poses=poses, end_pose=np.asarray(end), status=status, ik=ik,
                       clearance=np.inf if c1 is None else c1.minimum,
                       clearance_before=np.inf if c0 is None else c0.minimum,
                       worst_pair="" if c1 is None else c1.worst(),
                       before=prob.measures(np.asarray(ik.legs, float), np.asarray(ik.poses, float)),
                       after=prob.measures(legs, poses), iterations=iterations, position_error=pe,
                       orientation_error=oe, message=message)
