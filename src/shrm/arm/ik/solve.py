"""Whole-arm inverse kinematics: an end pose (or point) in, leg lengths within the strokes out.

The method, the redundancy criterion and the statuses: docs/ik.md.  Frames and units:
:mod:`shrm.conventions` (targets are the top platform frame m_n1 in the arm's base frame m_10).
"""
import numpy as np

from ...argcheck import as_array
from ...engine import resolve
from ...errors import ShrmError
from ...tolerances import (IK_MAX_ITER_DEFAULT, IK_ORIENTATION_TOL_DEFAULT, IK_RESTART_SPAN, IK_RESTARTS,
                           IK_ROTATION_CHECK_TOL, IK_SING_TOL_DEFAULT)
from ..model import Arm
from .options import _compiled_constants, _entry, branch_route, checked_options
from .reference import solve_reference
from .result import AT_LIMIT, MAX_ITER, OK, OTHER_BRANCH, SINGULAR, UNREACHABLE, ArmIK, lazy_result
from .start import known_modes, start_poses_of, tracked

WHERE = "arm_ik"


def _targets(target, entry):
    """(targets (T, 4, 4), batch shape, full): a position target (..., 3) gets the identity
    rotation and full False; a pose (..., 4, 4) is checked to be a rigid transform (by the
    compiled arm IK's ``first_bad_target`` when there is one, ``entry``: :func:`_entry`)."""
    t = as_array(target, "target", WHERE)
    if t.ndim >= 1 and t.shape[-1] == 3:
        shape = t.shape[:-1]
        T = np.zeros(shape + (4, 4))
        T[..., 0, 0] = T[..., 1, 1] = T[..., 2, 2] = T[..., 3, 3] = 1.0
        T[..., :3, 3] = t
        return T.reshape(-1, 4, 4), shape, False
    if t.ndim < 2 or t.shape[-2:] != (4, 4):
        raise ShrmError(f"{WHERE}: target must be a position (..., 3) or a pose (..., 4, 4) (m), got shape {t.shape}")
    flat = np.ascontiguousarray(t.reshape(-1, 4, 4))
    if entry is not None:
        bad = entry.first_bad_target(flat, IK_ROTATION_CHECK_TOL)
    else:
        R = flat[:, :3, :3]
        dev = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max(axis=(-1, -2))
        wrong = (dev > IK_ROTATION_CHECK_TOL) | (np.abs(np.linalg.det(R) - 1.0) > IK_ROTATION_CHECK_TOL)
        wrong |= np.abs(flat[:, 3, :] - (0.0, 0.0, 0.0, 1.0)).max(axis=-1) > 0
        bad = int(np.argmax(wrong)) if wrong.any() else -1
    if bad >= 0:
        k = np.unravel_index(bad, t.shape[:-2])
        raise ShrmError(f"{WHERE}: target{list(int(i) for i in k) if k else ''} is not a rigid transform (its "
                        "rotation part must be orthonormal with det 1, its last row (0, 0, 0, 1))")
    return flat, t.shape[:-2], True


def _start_legs(arm, start, shape, lo, hi):
    """Start legs (T, n, dof) (m) for T targets of batch shape ``shape``, checked inside the strokes."""
    if start is None:
        start = getattr(arm, "legs", None)
        if start is None:
            raise ShrmError(f"{WHERE}: give start legs (n, {arm.dof}): the arm has no nominal legs")
    s = arm.check_array(start, "start", WHERE, positive=True)
    try:
        if s.shape != shape + (arm.n, arm.dof):
            s = np.broadcast_to(s, shape + (arm.n, arm.dof))
    except ValueError:
        raise ShrmError(f"{WHERE}: start of shape {s.shape} does not broadcast to the targets' batch {shape}") from None
    if (s < lo).any() or (s > hi).any():
        k = np.argwhere((s < lo) | (s > hi))[0]
        raise ShrmError(f"{WHERE}: start leg r{k[-1] + 1} of module {k[-2] + 1} = {s[tuple(k)]:.6g} m lies outside "
                        f"its stroke [{lo[k[-2], k[-1]]:.6g}, {hi[k[-2], k[-1]]:.6g}] m")
    return np.ascontiguousarray(s.reshape(-1, arm.n, arm.dof), dtype=float)


def arm_ik(arm, target, start=None, *, start_poses=None, weights=None, orientation_weight=None, tol_position=None,
           tol_orientation=IK_ORIENTATION_TOL_DEFAULT, max_iter=IK_MAX_ITER_DEFAULT, sing_tol=IK_SING_TOL_DEFAULT,
           restart=True, branch=None, engine=None):
    """Leg lengths that put the arm's end at ``target``, every module on its working branch.

    Parameters
    ----------
    arm : Arm
        :class:`shrm.Arm`; its strokes (``leg_bounds``) bound the legs.
    target : array-like, shape (..., 3) or (..., 4, 4)
        End point o_n (m) or end pose (the transform m_n1 -> m_10: rotation R(m_10 <- m_n1),
        translation o_n in m) in the arm's base frame m_10, for a batch of targets.
    start : array-like, shape (n, dof) or (..., n, dof), optional
        Start legs (m), inside the strokes; default the arm's nominal legs (``arm.legs``).
    start_poses : array-like, shape (n, dof) or (..., n, dof), optional
        The modules' poses at the start legs (each module's coordinates, m and rad): the
        branches the solution stays on.  Default: the working modes (the continuation from
        each module's home pose, :func:`shrm.arm.working_mode.working_modes`).
    weights : array-like, shape (n,), optional
        Weight (1, positive) of each module's leg change in the minimised norm; default 1.
    orientation_weight : float, optional
        rho (m/rad): the orientation error counts as rho times its angle in the step; default
        the mean module size.  It shapes the iterations, not the solution.
    tol_position : float, optional
        m; default IK_POSITION_TOL_DEFAULT times the mean module size (1e-10 m for 1 m modules).
    tol_orientation : float
        rad (pose targets).
    max_iter : int
        Cap on accepted steps.
    sing_tol : float
        A step that would put a module's sigma_min (pure number) below this is refused.
    restart : bool
        Where the solve from ``start`` stops UNREACHABLE, AT_LIMIT, SINGULAR or MAX_ITER (a local
        minimum of the error within the strokes, or a singularity on the way), solve again from the middle of the strokes and then
        from fixed quasi-random legs within them (IK_RESTARTS starts in all; an arm without
        finite strokes: the same points within IK_RESTART_SPAN of its nominal legs), keeping the first result that reaches the target
        (``restarted`` says where).  A restart starts from the working modes at its legs.
    branch : {None, "working", "tracked"}
        What an OK result promises (docs/ik.md, "Working branch").  "working": every module's
        pose is its working mode at the result's legs (:attr:`shrm.Arm.working_modes`, the mode
        ``shrm solve`` gives there, :mod:`shrm.arm.branch`); a reached target whose poses are
        not gets OTHER_BRANCH (``other_branch`` names the modules) after the restarts.
        "tracked": the target is reached on the branches tracked from the start poses (the
        motion's branch: what a path from sample to sample needs).  None: "working" when
        ``start_poses`` is not given, else "tracked".
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`: under numba the compiled solver of the modules' type serves an arm
        whose every module is of one type that has one (``kernels().arm_ik``,
        :meth:`shrm.modules.base.ModuleType.kernels`); the numpy reference
        (:mod:`.reference`) solves any arm, on the module interface.

    Returns
    -------
    ArmIK
        Legs (..., n, dof) m, poses, end pose (..., 4, 4), errors (m, rad), iterations, status.
    """
    if not isinstance(arm, Arm):
        raise ShrmError(f"{WHERE}: arm must be an Arm, got {type(arm).__name__}")
    eng = resolve(engine)
    entry = _entry(arm, eng)
    lo, hi, checked = checked_options(arm, weights, orientation_weight, tol_position, tol_orientation, max_iter,
                                      sing_tol)
    if not isinstance(restart, (bool, np.bool_)):
        raise ShrmError(f"{WHERE}: restart must be True or False, got {restart!r}")
    if branch not in (None, "working", "tracked"):
        raise ShrmError(f"{WHERE}: branch must be 'working', 'tracked' or None, got {branch!r}")
    working = (start_poses is None) if branch is None else branch == "working"
    if entry is not None:
        fast = _fast(arm, entry, target, start, start_poses, lo, hi, checked, restart, working)
        if fast is not None:
            return fast
    targets, shape, full = _targets(target, entry)
    legs = _start_legs(arm, start, shape, lo, hi)
    poses = start_poses_of(arm, legs, start_poses, shape, WHERE)
    w, rho, tol_p, tol_o, max_iter, sing_tol = checked
    opts = (w, rho, full, tol_p, tol_o, max_iter, sing_tol)
    out = _solve(arm, targets, legs, poses, lo, hi, opts, eng)
    other = _check_branch(arm, out, eng) if working else np.zeros(legs.shape[:2], bool)
    restarted = np.zeros(targets.shape[0], bool)
    if restart:
        out, other, restarted = _restart(arm, targets, out, other, lo, hi, opts, eng, working)
    return _result(arm, out, other, restarted, shape, lo, hi, eng, working)


def _check_branch(arm, out, eng):
    """The reached targets (status OK) of a solver output whose modules are not in their
    working modes (:func:`shrm.arm.branch.off_working_branch`) set to OTHER_BRANCH, in place;
    returns those modules, (T, n) bool.  In one compiled call where the arm's compiled IK has
    the check (:func:`.options.branch_route`: the kernel of the type's ``working_mode_codes``,
    so the same codes)."""
    legs, poses, info = out[0], out[1], out[4]
    route = branch_route(arm, eng)
    if route is not None:
        return route[0](route[1], np.ascontiguousarray(legs, dtype=float), np.ascontiguousarray(poses, dtype=float),
                        info)
    from ..branch import off_working_branch

    reached = info[:, 0] == OK
    other = off_working_branch(arm, legs, poses, reached, engine=eng) != 0
    info[reached & other.any(-1), 0] = OTHER_BRANCH
    return other


def _start_array(x, shape, nd):
    """x (nd = (n, dof), or the targets' batch ``shape`` + nd) as (1 or T, n, dof) for
    :func:`_fast`, or None where only the checking route takes it (not a C-contiguous float64
    array of one of those shapes)."""
    if type(x) is not np.ndarray or x.dtype != np.float64 or not x.flags.c_contiguous:
        return None
    if x.shape == nd:
        return x.reshape((1,) + nd)
    if x.shape == shape + nd:
        return x.reshape((-1,) + nd)
    return None


def _fast(arm, entry, target, start, start_poses, lo, hi, opts, restart, working):
    """arm_ik in one compiled call (the compiled arm IK's ``fast``: the input checks, the solve
    and the result's fields) for the usual call of a control loop: targets (..., 4, 4) or (..., 3), start
    legs and start poses (given, or the working modes of an earlier call) as float64 arrays.
    The same kernel and inputs as the checking route, so the same bits.  None where the call
    needs that route: other input types or shapes, arms the one-call route does not serve,
    and every input the kernel's checks refuse (the route then says which and why)."""
    if type(target) is not np.ndarray or target.dtype != np.float64 or target.ndim < 1:
        return None
    full = target.shape[-2:] == (4, 4)
    if not full and target.shape[-1] != 3:
        return None
    shape, nd = target.shape[:-2] if full else target.shape[:-1], (arm.n, arm.dof)
    legs0 = _start_array(arm.legs if start is None else start, shape, nd)
    if legs0 is None:
        return None
    if start_poses is None:
        poses0 = known_modes(arm, legs0[0]) if legs0.shape[0] == 1 else None
    else:
        poses0 = _start_array(start_poses, shape, nd)
    if poses0 is None:
        return None
    if full:
        targets = np.ascontiguousarray(target.reshape(-1, 4, 4))
    else:  # a point: the identity rotation, not used (as _targets)
        targets = np.zeros(shape + (4, 4))
        targets[..., 0, 0] = targets[..., 1, 1] = targets[..., 2, 2] = targets[..., 3, 3] = 1.0
        targets[..., :3, 3] = target
        targets = targets.reshape(-1, 4, 4)
    T = targets.shape[0]
    w, rho, tol_p, tol_o, max_iter, sing_tol = opts
    opts = (w, rho, full, tol_p, tol_o, max_iter, sing_tol)  # (as _solve's)
    out = entry.fast(_compiled_constants(arm, entry), targets, legs0, poses0, lo, hi, opts)
    if out is None:
        return None  # (a refused input, or start poses that do not track: the checking route says which)
    legs, poses, end, sig, info, status, iters, smod, refused, at_limit = out
    if working and T:
        other = _check_branch(arm, (legs, poses, end, sig, info), "numba")
        status[:] = info[:, 0]
    else:
        other = np.zeros((T, arm.n), bool)
    if restart and T and (status[0] if T == 1 else status.max()) > OK:
        out, other, restarted = _restart(arm, targets, (legs, poses, end, sig, info), other, lo, hi, opts, "numba",
                                         working)
        return _result(arm, out, other, restarted, shape, lo, hi, "numba", working)
    return lazy_result(shape, dict(legs=(legs, nd), poses=(poses, nd), end_pose=(end, (4, 4)),
                                   position_error=(info[:, 2], ()), orientation_error=(info[:, 3], ()),
                                   iterations=(iters, ()), status=(status, ()), at_limit=(at_limit, nd),
                                   singular_module=(smod, ()), sigma_min=(sig, nd[:1]), refused_sigma_min=(refused, ()),
                                   restarted=(np.zeros(T, bool), ()), other_branch=(other, nd[:1])),
                       "numba", "working" if working else "tracked")


#: the statuses after which arm_ik tries again from the restart legs
RESTARTED = (UNREACHABLE, AT_LIMIT, SINGULAR, MAX_ITER, OTHER_BRANCH)


def _solve(arm, targets, legs, poses, lo, hi, opts, eng):
    """(legs, poses, end poses, sigma_min, info) of the targets from start legs and poses, by
    the compiled solver where it serves the arm, else the reference."""
    out = None
    entry = _entry(arm, eng)
    if entry is not None:
        out = entry.solve(_compiled_constants(arm, entry), targets, legs, poses, lo, hi, opts, WHERE)
    if out is None:
        legs, poses, info = solve_reference(arm, tracked(arm, legs, poses, WHERE), targets, legs, lo, hi, opts, eng)
        from ..fk import arm_fk_modules

        out = legs, poses, arm_fk_modules(arm, poses, engine=eng).platform2world[:, -1], _sigma_min(arm, poses), info
    return out


def _restart_points(arm, lo, hi):
    """Start legs (n, dof) of the restarts, in order: the middle of the strokes, then
    IK_RESTARTS - 1 points of a fixed (unscrambled) Halton sequence over the strokes.  An arm
    without finite strokes has for strokes here its nominal legs r times (1 -/+
    IK_RESTART_SPAN) (clipped to its bounds), and IK_RESTARTS Halton points (the middle would
    be r itself, the default start); without nominal legs it has no restarts."""
    from scipy.stats import qmc

    middle = True
    if not np.all(np.isfinite(hi[arm.leg_mask])):  # (an arm mixing dofs: its padding is NaN)
        legs = getattr(arm, "legs", None)
        if legs is None:
            return []
        legs = np.asarray(legs, dtype=float)
        lo, hi = np.maximum(lo, legs * (1 - IK_RESTART_SPAN)), np.minimum(hi, legs * (1 + IK_RESTART_SPAN))
        middle = False
    h = qmc.Halton(d=lo.size, scramble=False).random(IK_RESTARTS + 1 - middle)[1:]  # (the first point is 0)
    return [0.5 * (lo + hi)] * middle + [lo + u.reshape(lo.shape) * (hi - lo) for u in h]


def _restart(arm, targets, out, other, lo, hi, opts, eng, working):
    """Targets that stopped UNREACHABLE, AT_LIMIT, SINGULAR, MAX_ITER or OTHER_BRANCH solved
    again from each restart point (:func:`_restart_points`) in turn, with its working modes,
    until one reaches them; a restart's result replaces the first where it is OK, or where it
    reaches the target on another branch (OTHER_BRANCH) and the first did not reach it.
    Returns (out, other (T, n) bool, restarted (T,) bool)."""
    restarted = np.zeros(targets.shape[0], bool)
    if not (len(targets) and out[4][:, 0].max() > OK):  # (every status but OK is positive here)
        return out, other, restarted
    for legs in _restart_points(arm, lo, hi):
        st = out[4][:, 0]
        again = np.flatnonzero(np.isin(st, RESTARTED))
        if again.size == 0:
            break
        try:
            poses = start_poses_of(arm, legs[None], None, (1,), WHERE)
        except ShrmError:  # a point whose working modes are not defined: skip it
            continue
        k = again.size
        second = _solve(arm, targets[again], np.ascontiguousarray(np.broadcast_to(legs, (k,) + legs.shape)),
                        np.ascontiguousarray(np.broadcast_to(poses[0], (k,) + legs.shape)), lo, hi, opts, eng)
        o2 = _check_branch(arm, second, eng) if working else np.zeros((k, arm.n), bool)
        s2 = second[4][:, 0]
        won = (s2 == OK) | ((s2 == OTHER_BRANCH) & (st[again] != OTHER_BRANCH))
        for a, b in zip(out, second):
            a[again[won]] = b[won]
        other[again[won]] = o2[won]
        restarted[again[won]] = True
    return out, other, restarted


def _result(arm, out, other, restarted, shape, lo, hi, eng, working):
    """ArmIK of batch shape ``shape`` from the solver's legs, poses (T, n, dof), end poses
    (T, 4, 4), sigma_min (T, n) and info (T, 6)."""
    legs, poses, end, sigma, info = out
    n, dof = arm.n, arm.dof
    status = info[:, 0].astype(np.int8)
    smod = info[:, 4].astype(int)
    refused = np.where(smod >= 0, info[:, 5], np.nan)
    return ArmIK(legs=legs.reshape(shape + (n, dof)), poses=poses.reshape(shape + (n, dof)),
                 end_pose=end.reshape(shape + (4, 4)),
                 position_error=info[:, 2].reshape(shape), orientation_error=info[:, 3].reshape(shape),
                 iterations=info[:, 1].astype(int).reshape(shape), status=status.reshape(shape),
                 at_limit=((legs <= lo) | (legs >= hi)).reshape(shape + (n, dof)),
                 singular_module=smod.reshape(shape), sigma_min=sigma.reshape(shape + (n,)),
                 refused_sigma_min=refused.reshape(shape), restarted=restarted.reshape(shape), engine=eng,
                 other_branch=other.reshape(shape + (n,)), branch="working" if working else "tracked")


def _sigma_min(arm, poses):
    """sigma_min (T, n) of every module at poses (T, n, dof) (:meth:`ModuleType.sigma_min`);
    NaN for types without one."""
    out = np.full(poses.shape[:-1], np.nan)
    for mod, idx, _ in arm.groups:
        try:
            out[:, idx] = mod.sigma_min(poses[:, idx, :mod.dof])
        except NotImplementedError:
            pass
    return out
