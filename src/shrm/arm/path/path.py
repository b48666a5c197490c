"""A path of the whole arm: every sample of a target path solved by the arm's inverse kinematics.

:func:`arm_path` solves target k by :func:`shrm.arm.ik.arm_ik` from the legs and module poses
of sample k - 1 (``start``, ``start_poses``), so the arm follows one branch of its inverse
kinematics continuously; the first sample starts from ``start`` (default the arm's nominal
legs).  A sample the IK does not solve (status not ok) keeps its closest pose, and the next
sample starts from the last solved sample (a closest pose may sit next to a singularity or a
stroke limit, where a new start would stick).  The legs are then timed
(:mod:`.timing`), differentiated into leg rates, and checked for continuity
(:mod:`.continuity`).  :func:`leg_path` does the same for legs and poses given directly
(no IK: a path swept in leg space).

Frames and units: :mod:`shrm.conventions`; targets and end poses are m_n1 in m_10.
"""
from dataclasses import dataclass

import numpy as np

from ...errors import ShrmError
from .continuity import branch_continuity, rate_continuity
from .targets import check_target
from .timing import time_derivative, time_scaling


@dataclass(frozen=True)
class ArmPath:
    """A sampled path of an arm of n modules (N samples).

    targets : (N, 3) or (N, 4, 4)      end positions (m) or poses m_n1 -> m_10 asked for
    legs : (N, n, dof)                 leg lengths (m)
    poses : (N, n, dof)                module poses (each type's :attr:`~shrm.modules.base.ModuleType.pose_names`)
    end_pose : (N, 4, 4)               m_n1 -> m_10 reached (translation in m)
    status : (N,) int8                 IK status of every sample (:data:`shrm.arm.ik.STATUS_NAMES`)
    position_error : (N,)              distance of o_n from the target (m)
    orientation_error : (N,)           angle of the rotation error (rad; 0 for position targets)
    iterations : (N,) int              IK iterations
    at_limit : (N, n, dof) bool        legs held at their stroke limits
    singular_module : (N,) int         -1, or the 0-based module a step would take through a singularity
    times : (N,) s                     sample times from 0 (:func:`.timing.time_scaling`)
    rates : (N, n, dof) m/s            leg rates at the samples (:func:`.timing.time_derivative`)
    branch_ok : (N, n) bool            module i on the branch tracked from sample k - 1 (:mod:`.continuity`)
    rate_ok : (N,) bool                no leg outran its limit since sample k - 1 (True without limits)
    rate_limits : (n, dof) m/s or None the limits the times were scaled to
    engine : str                       the engine that made it, "numba" or "numpy"
    names : tuple or None              per module (leg names, ((pose name, unit), ...)) of its type (the
                                       CSV column names, :func:`.columns.module_names`); None: r1.., q1..
    """

    targets: np.ndarray
    legs: np.ndarray
    poses: np.ndarray
    end_pose: np.ndarray
    status: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    iterations: np.ndarray
    at_limit: np.ndarray
    singular_module: np.ndarray
    times: np.ndarray
    rates: np.ndarray
    branch_ok: np.ndarray
    rate_ok: np.ndarray
    rate_limits: np.ndarray = None
    engine: str = "numpy"
    names: tuple = None

    @property
    def n_samples(self):
        """N, the number of samples."""
        return int(self.legs.shape[0])

    @property
    def duration(self):
        """The path's total time (s)."""
        return float(self.times[-1])

    @property
    def continuous(self):
        """(N,) bool: every module on its branch and every leg within its rate at sample k."""
        return self.branch_ok.all(-1) & self.rate_ok

    @property
    def ok(self):
        """True when every sample is solved (status ok) and the path is continuous."""
        from ..ik import OK
        return bool(np.all(self.status == OK) and self.continuous.all())

    @property
    def rate_ratio(self):
        """(N,) the largest |leg rate| / rate limit at every sample (1; NaN without limits)."""
        if self.rate_limits is None:
            return np.full(self.n_samples, np.nan)
        ratio = np.abs(self.rates) / self.rate_limits
        return ratio.max((-1, -2)) if not np.isnan(self.rate_limits).any() else np.nanmax(ratio, (-1, -2))

    def status_counts(self):
        """{status name: number of samples} of the statuses met."""
        from ..ik import STATUS_NAMES
        codes, counts = np.unique(self.status, return_counts=True)
        return {STATUS_NAMES[int(c)]: int(k) for c, k in zip(codes, counts)}


def _targets(arm, targets):
    t, is_pose = check_target(targets, "targets", "arm_path")
    if t.ndim != (3 if is_pose else 2) or t.shape[0] < 1:
        raise ShrmError(f"arm_path: targets must have shape (N, 3) or (N, 4, 4), N >= 1, got {t.shape}")
    return t


def arm_path(arm, targets, start=None, *, start_poses=None, duration=None, weights=None, orientation_weight=None,
             tol_position=None, tol_orientation=None, max_iter=None, sing_tol=None, engine=None, progress=None):
    """Solve a target path sample by sample from the previous sample (module docstring).

    Parameters
    ----------
    arm : Arm
        With ``rate_limits`` (n, dof) (m/s) the path is timed to them, else equally spaced.
    targets : array-like, shape (N, 3) or (N, 4, 4)
        End positions (m) or end poses m_n1 -> m_10 (e.g. :func:`.targets.line_poses`).
    start : array-like, shape (n, dof), optional
        Legs (m) the first sample's IK starts from; None: the arm's nominal legs.
    start_poses : array-like, shape (n, dof), optional
        The modules' poses at ``start`` (m, rad); None: arm_ik's default (the continuation from home).
    duration : float, optional
        Total time (s, > 0) (:func:`.timing.time_scaling`).
    weights, orientation_weight, tol_position, tol_orientation, max_iter, sing_tol : optional
        Passed to every :func:`shrm.arm.ik.arm_ik` call (its units: weights (n,) and sing_tol
        pure numbers, orientation_weight m/rad, tolerances (m) and rad, max_iter an int; None:
        its defaults).
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`.
    progress : callable(done, total), optional
        Called after every sample.

    Returns
    -------
    ArmPath
    """
    from ..ik import OK, arm_ik

    t = _targets(arm, targets)
    opts = dict(weights=weights, orientation_weight=orientation_weight, tol_position=tol_position,
                tol_orientation=tol_orientation, max_iter=max_iter, sing_tol=sing_tol)
    opts = dict({k: v for k, v in opts.items() if v is not None}, engine=engine)  # None: arm_ik's default
    results = []
    legs, poses = start, start_poses
    for k in range(t.shape[0]):
        r = arm_ik(arm, t[k], legs, start_poses=poses, **opts)
        results.append(r)
        if progress is not None:
            progress(k + 1, t.shape[0])
        if int(r.status) == OK:
            legs, poses = r.legs, r.poses
    field = {name: np.stack([np.asarray(getattr(r, name)) for r in results])
             for name in ("legs", "poses", "end_pose", "status", "position_error", "orientation_error", "iterations",
                          "at_limit", "singular_module")}
    return _assemble(arm, t, field, duration, engine, results[0].engine)


def leg_path(arm, legs, poses, *, duration=None, engine=None):
    """The path of given legs and poses (no inverse kinematics): timed, differentiated, checked.

    Its targets are the end poses the legs reach, every status ok, every error 0.

    Parameters
    ----------
    arm : Arm
    legs : array-like, shape (N, n, dof)
        Leg lengths (m), N >= 1, within the arm's strokes (the bounds included).
    poses : array-like, shape (N, n, dof)
        The modules' poses at them (m, rad), e.g. tracked by :func:`shrm.module_fk_track`:
        every module's legs at its pose (module IK) within PATH_POSE_RESIDUAL_TOL times its
        size of the legs given (a ShrmError names the first sample and module that is not).
    duration : float, optional
        Total time (s, > 0) (:func:`.timing.time_scaling`).
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`.

    Returns
    -------
    ArmPath
    """
    from ..fk import arm_fk_modules
    from ..ik import OK

    where = "leg_path"
    legs = arm.check_array(legs, "legs", where, positive=True)
    poses = arm.check_array(poses, "poses", where)
    if legs.ndim != 3 or poses.shape != legs.shape:
        raise ShrmError(f"{where}: legs and poses must have one shape (N, {arm.n}, {arm.dof}), "
                        f"got {legs.shape} and {poses.shape}")
    _check_leg_path(arm, legs, poses, where)
    frames = arm_fk_modules(arm, poses, engine=engine)
    N = legs.shape[0]
    end = frames.platform2world[:, -1]
    field = dict(legs=legs, poses=poses, end_pose=end, status=np.full(N, OK, np.int8), position_error=np.zeros(N),
                 orientation_error=np.zeros(N), iterations=np.zeros(N, int), at_limit=np.zeros(legs.shape, bool),
                 singular_module=np.full(N, -1))
    return _assemble(arm, end, field, duration, engine, frames.engine)


def _check_leg_path(arm, legs, poses, where):
    """A ShrmError for the first leg outside its stroke, or the first pose that is not a pose of
    its legs (PATH_POSE_RESIDUAL_TOL)."""
    from ...tolerances import PATH_POSE_RESIDUAL_TOL

    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    out = (legs < lo) | (legs > hi)
    if out.any():
        k, i, j = np.argwhere(out)[0]
        raise ShrmError(f"{where}: legs[{k}] r{j + 1} of module {i + 1} = {legs[k, i, j]:.6g} m lies outside its "
                        f"stroke [{lo[i, j]:.6g}, {hi[i, j]:.6g}] m")
    with np.errstate(all="ignore"):
        r = arm.per_module(lambda m, _, p: np.asarray(m.ik(p), float), poses, tail=(arm.dof,), legwise_out=True)
        dev = np.abs(r - legs)
        if arm.mixed_dof:  # (the padding: no leg)
            dev = np.where(arm.leg_mask, dev, 0.0)
        bad = ~(dev.max(-1) <= PATH_POSE_RESIDUAL_TOL * arm.sizes)
    if bad.any():
        k, i = np.argwhere(bad)[0]
        d = arm.dofs[i]
        raise ShrmError(f"{where}: poses[{k}] of module {i + 1} is not a pose of its legs: its legs would be "
                        f"{np.round(r[k, i, :d], 9).tolist()} m, legs[{k}] gives {legs[k, i, :d].tolist()} m")


def _assemble(arm, targets, field, duration, engine, made_by):
    """The ArmPath of solved samples ``field`` (arrays (N, ...)): times, rates, continuity.  On an
    arm mixing dofs the timing and the rate check see the modules' own legs only (the padding as
    a leg that never moves, without limit); its rates are NaN there."""
    from .columns import module_names

    lim = arm.rate_limits
    legs, lim_of = field["legs"], lim
    if arm.mixed_dof:
        legs = np.where(arm.leg_mask, legs, 0.0)
        lim_of = None if lim is None else np.where(arm.leg_mask, lim, np.inf)
    times = time_scaling(legs, lim_of, duration)
    rates = time_derivative(times, legs)
    if arm.mixed_dof:
        rates = np.where(arm.leg_mask, rates, np.nan)
    branch_ok, _ = branch_continuity(arm, field["legs"], field["poses"], engine=engine)
    rate_ok = rate_continuity(legs, times, lim_of)
    return ArmPath(targets=np.asarray(targets, float), times=times, rates=rates, branch_ok=branch_ok, rate_ok=rate_ok,
                   rate_limits=lim, engine=made_by, names=module_names(arm.modules), **field)
