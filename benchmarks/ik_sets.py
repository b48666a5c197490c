"""The arms and targets of the IK benchmark (benchmarks/ik.py), and the exact check of a solution.

:func:`bench_arm` builds an arm of n modules cycling through the four of examples/paper.toml
(Hu et al. 2015, Table I) with the twist 60 deg; :func:`easy_targets` draws legs within
+/- :data:`LEG_SPREAD` of the nominal legs, follows each module's working pose from its home pose
(:func:`shrm.modules.ups_ps_rps.working_mode.continuation`) and takes the end pose of m_n1 in m_10 by arm FK
(Eqs. 19-21).  :func:`check_legs` is the one judge of every solver: the legs it is given,
sent through shrm's exact FK (module poses by :func:`shrm.module_fk_track` from the nominal
poses, then :func:`shrm.arm_fk_modules`), against the target.

numpy, scipy and shrm only (no mink, no MuJoCo): tests/test_ik_sets.py imports it.
"""
import pathlib
from dataclasses import dataclass

import numpy as np

import shrm
from shrm.modules.ups_ps_rps.working_mode import continuation

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: the four modules (L, l, nominal legs) the benchmark arms cycle through
PAPER_TOML = ROOT / "examples" / "paper.toml"
#: twist angle between consecutive modules (deg), as in the paper's arm
TWIST_DEG = 60.0
#: the targets' legs are drawn uniformly in nominal * (1 -/+ this) (pure number)
LEG_SPREAD = 0.15
#: success: |p - p_target| of the exact FK of the returned legs at most this (m) ...
POSITION_TOL = 1e-10
#: ... and the rotation angle of R_target R^T at most this (rad)
ORIENTATION_TOL = 1e-9
#: the exact check's tracker: no jump test (the legs may be 15 % away from nominal; the branch
#: is judged by the end pose, a different branch misses the target)
CHECK_MAX_STEP = np.inf


def bench_arm(n):
    """An arm of n modules cycling through the four modules of examples/paper.toml.

    Parameters
    ----------
    n : int
        Number of modules (>= 1).

    Returns
    -------
    arm : shrm.Arm
        Modules 1..n are the paper's modules 1, 2, 3, 4, 1, 2, ...; twist 60 deg (Eq. 19).
    nominal_legs : ndarray, shape (n, 3)
        The paper's leg lengths (m) of each module.
    """
    cfg = shrm.load_config(PAPER_TOML)
    mods = [cfg.modules[k % cfg.n] for k in range(n)]
    arm = shrm.Arm.alternating([shrm.UpsPsRps(m.L, m.l) for m in mods], np.deg2rad(TWIST_DEG))
    return arm, np.array([m.legs for m in mods], dtype=float)


def arm_sizes(arm):
    """Circumradii L, l (n,) (m) of an arm of 2-UPS/PS+RPS modules."""
    return (np.array([float(m.L) for m in arm.modules]), np.array([float(m.l) for m in arm.modules]))


def working_poses(arm, legs):
    """Module working poses (..., n, 3) at legs (..., n, 3) (m): the continuation of each module
    from its home pose (:func:`shrm.modules.ups_ps_rps.working_mode.continuation`); raises SingularityError where
    a path meets a singularity."""
    L, l = arm_sizes(arm)
    legs = np.asarray(legs, dtype=float)
    return continuation(np.broadcast_to(L, legs.shape[:-1]), np.broadcast_to(l, legs.shape[:-1]), legs)[0]


def end_pose(arm, poses):
    """The end pose (..., 4, 4): m_n1 -> m_10 (m) of the arm at module poses (..., n, 3)."""
    return shrm.arm_fk_modules(arm, poses).platform2world[..., -1, :, :]


@dataclass(frozen=True)
class TargetSet:
    """Targets and what made them.

    targets : (N, 4, 4)   end poses m_n1 -> m_10 (m)
    legs : (N, n, 3)      the legs (m) that reach them
    poses : (N, n, 3)     the module working poses (Z [m], beta [rad], lambda [rad]) at those legs
    """

    targets: np.ndarray
    legs: np.ndarray
    poses: np.ndarray


def easy_targets(arm, nominal_legs, N, seed):
    """N reachable end poses: legs uniform in nominal * (1 -/+ LEG_SPREAD), working poses by the
    continuation from home, end pose by arm FK (Eqs. 19-21).

    Parameters
    ----------
    arm : shrm.Arm                        of n 2-UPS/PS+RPS modules
    nominal_legs : array-like, (n, 3)     leg lengths (m)
    N : int                               number of targets
    seed : int                            numpy Generator seed: the same seed, the same targets

    Returns
    -------
    TargetSet
        Draws whose continuation meets a singularity are replaced by further draws (none at
        +/- 15 % for the paper's modules).
    """
    rng = np.random.default_rng(seed)
    nominal = np.asarray(nominal_legs, dtype=float)
    L, l = arm_sizes(arm)
    got_legs, got_poses = [], []
    have = 0
    while have < N:
        legs = nominal * rng.uniform(1 - LEG_SPREAD, 1 + LEG_SPREAD, (N - have,) + nominal.shape)
        shape = legs.shape[:-1]
        poses, info = continuation(np.broadcast_to(L, shape), np.broadcast_to(l, shape), legs, on_failure="flag")
        ok = ~info["failed"].any(-1)
        got_legs.append(legs[ok])
        got_poses.append(poses[ok])
        have += int(ok.sum())
    legs, poses = np.concatenate(got_legs)[:N], np.concatenate(got_poses)[:N]
    return TargetSet(targets=end_pose(arm, poses), legs=legs, poses=poses)


def pose_errors(T, T_target):
    """Position error |p - p_target| (...) (m) and orientation error (...) (rad), the rotation
    angle of R_target R^T, of end poses T (..., 4, 4) against T_target (..., 4, 4)."""
    T, T_target = np.asarray(T, dtype=float), np.asarray(T_target, dtype=float)
    dp = np.linalg.norm(T[..., :3, 3] - T_target[..., :3, 3], axis=-1)
    E = T_target[..., :3, :3] @ np.swapaxes(T[..., :3, :3], -1, -2)
    # the angle by atan2(|axis part|, cos part): accurate at small angles, unlike arccos
    w = np.stack([E[..., 2, 1] - E[..., 1, 2], E[..., 0, 2] - E[..., 2, 0], E[..., 1, 0] - E[..., 0, 1]], -1)
    angle = np.arctan2(0.5 * np.linalg.norm(w, axis=-1), 0.5 * (np.trace(E, axis1=-2, axis2=-1) - 1.0))
    return dp, angle


@dataclass(frozen=True)
class Check:
    """The exact check of legs against targets.

    ok : (...) bool                 within POSITION_TOL and ORIENTATION_TOL, the tracking converged
    position_error : (...) m        of the exact FK of the legs
    orientation_error : (...) rad
    """

    ok: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray


def check_legs(arm, legs, targets, nominal_poses, *, position_tol=POSITION_TOL, orientation_tol=ORIENTATION_TOL):
    """Judge legs (..., n, 3) (m) against targets (..., 4, 4) by shrm's exact FK, independently
    of any solver's own report: module poses by :func:`shrm.module_fk_track` from the nominal
    poses (n, 3) (the working branch), end pose by :func:`shrm.arm_fk_modules`.

    Returns
    -------
    Check
        NaN errors (and not ok) where the legs are not finite or the tracking did not converge.
    """
    L, l = arm_sizes(arm)
    legs = np.asarray(legs, dtype=float)
    n = legs.shape[-2]
    flat, T = legs.reshape(-1, n, 3), np.broadcast_to(targets, legs.shape[:-2] + (4, 4)).reshape(-1, 4, 4)
    dp, dr = np.full(len(flat), np.nan), np.full(len(flat), np.nan)
    fin = np.flatnonzero(np.isfinite(flat).all((-1, -2)))
    if fin.size:
        shape = (fin.size, n)
        tr = shrm.module_fk_track(np.broadcast_to(L, shape), np.broadcast_to(l, shape), flat[fin],
                                  np.broadcast_to(nominal_poses, shape + (3,)), max_step=CHECK_MAX_STEP)
        conv = tr.converged.all(-1)
        p, r = pose_errors(end_pose(arm, tr.poses), T[fin])
        dp[fin], dr[fin] = np.where(conv, p, np.nan), np.where(conv, r, np.nan)
    dp, dr = dp.reshape(legs.shape[:-2]), dr.reshape(legs.shape[:-2])
    return Check(ok=(dp <= position_tol) & (dr <= orientation_tol), position_error=dp, orientation_error=dr)
