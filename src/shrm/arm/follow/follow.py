"""Follow-the-leader insertion of a fixed-base arm along a curve (docs/redundancy.md).

The arm's base is fixed (m_10, as everywhere in shrm), so the arm is inserted by lengthening:
at step k the tip is at arc length s_k along the leader curve (a polyline from the base origin,
:class:`.curve.LeaderCurve`) and module i's centre o_i at the station w_i s_k, w_i the share of
the start shape's centre chain up to o_i.  Every centre therefore stays on the curve the tip
traced (the body follows the tip), and the modules lengthen together, which spreads the
insertion over all the strokes.  Each step fits the pose coordinates (:class:`.fit.ChainFit`)
from the previous step's (extrapolated), so the modules stay on the branch they were on; the
legs are the type's IK (:meth:`~shrm.modules.base.ModuleType.ik`) of the fitted poses.

Checks, in order, each naming the first step and module where it fails (a fit that stops at its
iteration cap is judged by the same checks, at the pose it reached): the tip within
``tol_position`` of its station (else the insertion is out of reach); every centre within
``tol_position`` of the curve and every frame within ``tol_angle`` of its tangent; every leg
inside its stroke; every module on its working branch
(:func:`shrm.arm.branch.off_working_branch`); with a scene, every clearance >= its margin.
"""
import numpy as np

from ...errors import ShrmError
from ...tolerances import (FOLLOW_ANGLE_TOL_DEFAULT, FOLLOW_INSERTION_ROUNDING, FOLLOW_MAX_ITER_DEFAULT,
                           FOLLOW_POSITION_TOL_DEFAULT)
from .checks import checked
from .curve import LeaderCurve
from .fit import ChainFit
from .result import FollowResult

WHERE = "follow_the_leader"
#: default number of steps of the insertion
STEPS_DEFAULT = 50
#: the most steps of one insertion (a step is one fit, ~0.1-1 ms: 10**6 steps take minutes)
STEPS_MAX = 10**6
#: segments either side of a station searched for its centre's distance from the curve (an upper
#: bound of the exact distance: conservative against the tolerance)
DISTANCE_WINDOW = 8


def _start(arm, start, engine):
    """Start legs (n, dof) (m) and their working poses."""
    from ..working_mode import working_modes

    legs = arm.legs if start is None else start
    if legs is None:
        raise ShrmError(f"{WHERE}: the arm has no nominal legs; give start legs (n, dof) in m")
    legs = arm.check_array(legs, "start", WHERE, positive=True)
    return legs, working_modes(arm, legs[None], WHERE, engine=engine)[0]


def _stations(arm, poses0):
    """Each centre's share (n,) of the start shape's centre chain (o_0 = 0, o_1, ..., o_n)."""
    from ..fk import arm_fk_modules

    o = np.vstack([np.zeros(3), arm_fk_modules(arm, poses0[None]).centers[0]])
    d = np.linalg.norm(np.diff(o, axis=0), axis=-1)
    return np.cumsum(d) / d.sum(), float(d.sum())


def _insertion(curve, insertion, steps, chain_length):
    if insertion is None:
        if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or not 1 <= steps <= STEPS_MAX:
            raise ShrmError(f"{WHERE}: steps must be an integer between 1 and {STEPS_MAX}, got {steps!r}")
        return np.linspace(min(chain_length, curve.length), curve.length, int(steps))
    s = np.asarray(insertion, float).ravel()
    if s.size > STEPS_MAX:
        raise ShrmError(f"{WHERE}: insertion has {s.size} steps; at most {STEPS_MAX}")
    if not s.size or not np.all(np.isfinite(s)) or np.any(s <= 0) or np.any(s > curve.length * (1 + FOLLOW_INSERTION_ROUNDING)):
        raise ShrmError(f"{WHERE}: insertion must be arc lengths in (0, {curve.length:.6g}] m (the curve's length)")
    return s


def follow_the_leader(arm, path, insertion=None, *, steps=STEPS_DEFAULT, start=None, scene=None, body=None,
                      tol_position=None, tol_angle=FOLLOW_ANGLE_TOL_DEFAULT, max_iter=FOLLOW_MAX_ITER_DEFAULT,
                      self_collision=True, engine=None):
    """Insert the arm along the tip's path, the body following the tip (module docstring).

    Parameters
    ----------
    arm : Arm
        :class:`shrm.Arm`, with strokes or not.
    path : array-like, shape (N, 3) or LeaderCurve
        The tip's path (m, m_10); the curve runs from the base origin through it.
    insertion : array-like, shape (K,), optional
        The tip's arc length along the curve at each step (m).  Default: ``steps`` even steps
        from the length of the start shape's centre chain (the tip where the arm stands) to the
        curve's end.
    steps : int
        Steps of the default insertion (int).
    start : array-like, shape (n, dof), optional
        Start legs (m): their working poses start the first fit and set the stations (default
        the arm's nominal legs).
    scene : Scene, optional
        Obstacles and margin (m, m_10; :mod:`shrm.scene`): every step keeps the margin.
    body : ArmBody, optional
        The arm's covering (radii in m; :class:`shrm.scene.ArmBody`); default radii 0.
    tol_position : float, optional
        m, the bound of every centre's distance from the curve (default
        FOLLOW_POSITION_TOL_DEFAULT times the mean module size).
    tol_angle : float
        rad, the bound of every frame's angle from the curve's tangent.
    max_iter : int
        Gauss-Newton iterations per step (int; the first step gets three times as many).
    self_collision : bool
        With a scene, keep modules at least two apart clear of each other too (bool).
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`.

    Returns
    -------
    FollowResult
    """
    from ..model import Arm

    if not isinstance(arm, Arm):
        raise ShrmError(f"{WHERE}: arm must be an Arm, got {type(arm).__name__}")
    curve = path if isinstance(path, LeaderCurve) else LeaderCurve.from_tip_path(path, WHERE)
    legs0, poses0 = _start(arm, start, engine)
    w, chain = _stations(arm, poses0)
    s = _insertion(curve, insertion, steps, chain)
    tol_p = FOLLOW_POSITION_TOL_DEFAULT * float(np.mean(arm.sizes)) if tol_position is None else float(tol_position)
    fit = ChainFit(arm, engine)
    rows, fail = _run(fit, curve, w, s, poses0, float(tol_p), float(tol_angle), int(max_iter))
    return checked(arm, curve, w, s, rows, fail, tol_p, tol_angle, scene, body, self_collision, engine)


def _run(fit, curve, w, s, q, tol_p, tol_a, max_iter):
    """The fitted steps [(poses, legs, centres, deviation, angle, iterations, tip error)] and the
    first failure (status, step, module, message) or None.  The stations are looked up for all
    steps at once, the steps fitted in one compiled call where the type has compiled frames
    (:meth:`.fit.ChainFit.steps`; else :func:`_fit_steps`), and the deviations measured after the
    fits (the loop stops at a tip out of reach, whose successors would start from it)."""
    X, T = curve.at(np.asarray(s)[:, None] * w)                     # (K, n, 3) stations and tangents
    if fit.kern is not None:
        Qs, P, legs, its = fit.steps(q, X, T, s, tol_p, max_iter)
    else:
        Qs, P, legs, its = _fit_steps(fit, X, T, s, q, tol_p, max_iter)
    K = len(Qs)
    C, Z = P[:, :, :3, 3], P[:, :, :3, 2]
    dev = curve.distance(C, np.asarray(s[:K])[:, None] * w, DISTANCE_WINDOW)
    ang = np.arccos(np.minimum(np.maximum(np.einsum("kni,kni->kn", Z, T[:K]), -1.0), 1.0))
    tip = np.linalg.norm(C[:, -1] - X[:K, -1], axis=-1)
    rows = [(Qs[k], legs[k], C[k].copy(), dev[k], ang[k], int(its[k]), tip[k]) for k in range(K)]
    lo, hi = fit.arm.leg_bounds[..., 0], fit.arm.leg_bounds[..., 1]
    bad = np.flatnonzero((tip > tol_p) | np.any((dev > tol_p) | (ang > tol_a), axis=-1)
                         | np.any(fit.mask & ((legs < lo) | (legs > hi)), axis=(-2, -1)))
    if bad.size:                                     # (the checks of every step at once; the message of the first)
        k = int(bad[0])
        return rows[:k], _step_failure(fit, k, s[k], rows[k], tol_p, tol_a)
    return rows, None


def _fit_steps(fit, X, T, s, q, tol_p, max_iter):
    """The numpy route of the step loop (:func:`._steps.follow_steps`): poses (K', n, dof),
    platform frames (K', n, 4, 4), legs (K', n, dof) (m) and iterations (K',) of the steps fitted."""
    fits, hist = [], [np.array(q, float)]
    for k in range(len(s)):
        guess = hist[-1] if len(hist) < 2 or k < 2 else _extrapolate(hist, s, k)
        q, P, legs, it, _ = fit.solve(guess, X[k], T[k], max_iter * (3 if k == 0 else 1))
        fits.append((q, P, legs, it))
        d = P[-1, :3, 3] - X[k, -1]
        if not float(d @ d) <= tol_p * tol_p:
            break
        hist = (hist + [q])[-2:]
    return tuple(np.array([f[i] for f in fits]) for i in range(4))


def _step_failure(fit, k, sk, row, tol_p, tol_a):
    """(status, step, module, message) of step k's first failed check, or None."""
    _, legs, _, dev, ang, _, tip = row
    n = len(dev)
    if tip > tol_p:
        return ("deviation", k, n - 1, f"step {k} (insertion {sk:.6g} m): the tip (module {n}) is {tip:.4g} m from "
                                       f"its station (tolerance {tol_p:.4g} m): out of reach")
    bad = _over(dev, tol_p, ang, tol_a)
    if bad is not None:
        return ("deviation", k, bad[0], f"step {k} (insertion {sk:.6g} m): module {bad[0] + 1} is {bad[1]}")
    j = _out_of_stroke(fit, legs)
    if j is not None:
        return ("stroke", k, j, f"step {k} (insertion {sk:.6g} m): a leg of module {j + 1} would leave its stroke")
    return None


def _extrapolate(hist, s, k):
    """A linear extrapolation of the last two steps' poses to insertion s[k]."""
    a, b = hist
    ds = s[k - 1] - s[k - 2]
    return b + (b - a) * ((s[k] - s[k - 1]) / ds if ds != 0 else 0.0)


def _over(dev, tol_p, ang, tol_a):
    """(module, phrase) of the first centre or frame beyond its tolerance, or None."""
    i = np.flatnonzero((dev > tol_p) | (ang > tol_a))
    if not i.size:
        return None
    i = int(i[0])
    if dev[i] > tol_p:
        return i, f"{dev[i]:.4g} m off the curve (tolerance {tol_p:.4g} m)"
    return i, f"turned {ang[i]:.4g} rad from the curve's tangent (tolerance {tol_a:.4g} rad)"


def _out_of_stroke(fit, legs):
    lo, hi = fit.arm.leg_bounds[..., 0], fit.arm.leg_bounds[..., 1]
    bad = np.flatnonzero(np.any(fit.mask & ((legs < lo) | (legs > hi)), axis=-1))
    return int(bad[0]) if bad.size else None
