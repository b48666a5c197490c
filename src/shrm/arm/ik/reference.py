"""The numpy engine of arm_ik: the reference, for any module type, batched over targets.

The algorithm (docs/ik.md), each rule a name of :mod:`shrm.tolerances` shared with the
compiled solver (:mod:`._kernels`):

1. At legs r and poses p, the task error e = [p_t - o_n (m); rho rotvec(R_t R_n^T)] (only the
   first three rows for a position target).  Done when |p_t - o_n| <= tol_position and the
   angle <= tol_orientation.
2. The leg-to-end Jacobian C (m x n dof): the end twist per unit leg rate, from each module's
   Jacobian (its leg-rate-to-twist columns J_i^-1 [:, :dof], moved to o_n in m_10 by
   :func:`shrm.arm.velocity.module_to_end`).  Here from the module interface's 6x6 Jacobians;
   the compiled solver builds the same columns from the 3x3 leg Jacobian.
3. The step: the minimum of sum_k w_k |dr_k|**2 subject to C dr = e over the free legs
   (Gauss-Newton's minimum-norm step, Levenberg-damped by IK_DAMPING only as a regulariser);
   a leg at a stroke limit that the step pushes outwards is held (active set,
   IK_ACTIVE_SET_PASSES); the step is scaled so that no leg moves more than IK_LEG_STEP_MAX
   times its module's size.
4. Line search: alpha = 1, 1/2, ... (IK_MAX_HALVINGS): legs clip(r + alpha dr) to the strokes,
   every module moved to the first-order prediction of its pose.  Where the prediction's own
   legs (the module's exact IK) lie within the strokes and no leg is clipped to a limit, the
   module takes that pose and those legs (a step in pose space); elsewhere it is tracked by
   Newton from the prediction to the clipped legs.  Refused when Newton does not converge, a
   module falls below sing_tol, moves more than TRACK_MAX_STEP_DEFAULT, or needs a correction
   (Newton's; after a pose step its first-order estimate) above IK_CORRECTOR_RATIO times the
   predicted move; accepted at the first alpha whose squared error is smaller.
5. No accepted alpha: SINGULAR when a refused step was a module's tracking, else AT_LIMIT when
   legs at a limit block the descent direction C^T e, else UNREACHABLE.  At the cap: AT_LIMIT
   when legs at a limit block it, else MAX_ITER.
"""
import numpy as np

from ...tolerances import (IK_ACTIVE_SET_PASSES, IK_CORRECTOR_FLOOR, IK_CORRECTOR_RATIO, IK_DAMPING, IK_LEG_STEP_MAX, IK_LIMIT_GAIN, IK_LIMIT_MARGIN,
                           IK_MAX_HALVINGS, IK_PREDICTOR_FD_STEP, IK_SECONDARY_ERROR, TRACK_MAX_STEP_DEFAULT)
from ..fk import arm_fk_modules
from ..velocity import module_to_end
from .formulas import norm3_cs, rotation_vector
from .result import AT_LIMIT, MAX_ITER, OK, SINGULAR, UNREACHABLE


def _error(frames, targets, full, rho):
    """Task errors e (T, 6), |position error| (T,) m, angle (T,) rad, merit |e|**2 (T,)."""
    E = frames.platform2world[..., -1, :, :]
    e = np.zeros((targets.shape[0], 6))
    e[:, :3] = targets[:, :3, 3] - E[:, :3, 3]
    with np.errstate(over="ignore", invalid="ignore"):  # (a far target: the merit is inf, its error finite)
        perr = norm3_cs(e[:, 0], e[:, 1], e[:, 2])
        merit = perr * perr
    if not full:
        return e, perr, np.zeros_like(perr), merit
    v = rotation_vector(targets[:, :3, :3] @ np.swapaxes(E[:, :3, :3], -1, -2))
    e[:, 3:] = rho * v
    oerr = np.sqrt(np.sum(v * v, -1))
    with np.errstate(over="ignore"):
        return e, perr, oerr, merit + (rho * oerr) ** 2


def _columns(arm, poses, frames, rho, eng):
    """C (T, n, dof, 6): the end twist (m_10, v at o_n; omega rows times rho) per unit leg rate."""
    J = arm.jacobians(poses, engine=eng)
    rhs = np.broadcast_to(np.eye(6)[:, :arm.dof], J.shape[:-1] + (arm.dof,))
    M = np.linalg.solve(J, rhs)  # leg rates -> module twists (m_i0, v at o_i)
    C = np.swapaxes(module_to_end(frames) @ M, -1, -2)
    C[..., 3:] *= rho
    if arm.mixed_dof:  # a module's columns beyond its dof are no legs: no motion (the padding never moves)
        C[..., ~arm.leg_mask, :] = 0.0
    return C


def _min_norm_step(C, w, free, e, m):
    """dr (T, n, dof) and ok (T,): the minimum weighted-norm solution of C dr = e[:, :m] over the
    free legs (0 elsewhere); ok False where the damped normal matrix is not positive definite."""
    Cf = C[..., :m] * free[..., None]
    Cw = Cf / w[None, :, None, None]
    A = np.einsum("tkjq,tkjr->tqr", Cw, Cf)
    mu = IK_DAMPING * np.trace(A, axis1=-2, axis2=-1) / m
    A = A + mu[:, None, None] * np.eye(m)
    ok = np.ones(C.shape[0], bool)
    y = np.zeros((C.shape[0], m))
    for t in range(C.shape[0]):
        try:
            G = np.linalg.cholesky(A[t])
        except np.linalg.LinAlgError:
            ok[t] = False
            continue
        y[t] = np.linalg.solve(G.T, np.linalg.solve(G, e[t, :m]))
    return np.einsum("tkjq,tq->tkj", Cw, y), ok


def _bounded_step(C, w, lo, hi, legs, e, m):
    """The minimum-norm step with the legs at a stroke limit it pushes outwards held; ok (T,)
    and the free legs (T, n, dof)."""
    free = np.ones(legs.shape, bool)
    for _ in range(IK_ACTIVE_SET_PASSES):
        dr, ok = _min_norm_step(C, w, free, e, m)
        fix = free & (((legs <= lo) & (dr < 0)) | ((legs >= hi) & (dr > 0)))
        if not fix.any():
            break
        free &= ~fix
    return dr, ok, free


def _limit_avoidance(C, w, free, m, lo, hi, legs):
    """The secondary motion (T, n, dof) and where it is not zero (T,): each free leg farther than
    IK_LIMIT_MARGIN of its half stroke from the middle pulled back by IK_LIMIT_GAIN of the excess,
    projected onto the task's weighted null space z - W^-1 C^T (C W^-1 C^T + mu I)^-1 C z."""
    half = 0.5 * (hi - lo)
    with np.errstate(invalid="ignore"):
        v = (legs - 0.5 * (lo + hi)) / half
    x = np.where(np.isfinite(half) & free, np.abs(v) - IK_LIMIT_MARGIN, 0.0)
    z = np.where(x > 0, -IK_LIMIT_GAIN * x * np.where(np.isfinite(half), half, 0.0) * np.sign(v), 0.0)
    used = (z != 0).any(axis=(-1, -2))
    Cf = C[..., :m] * free[..., None]
    Cw = Cf / w[None, :, None, None]
    A = np.einsum("tkjq,tkjr->tqr", Cw, Cf)
    A = A + (IK_DAMPING * np.trace(A, axis1=-2, axis2=-1) / m)[:, None, None] * np.eye(m)
    u = np.linalg.solve(A[used], np.einsum("tkjq,tkj->tq", Cf[used], z[used])[..., None])[..., 0]
    dz = np.zeros_like(z)
    dz[used] = z[used] - np.einsum("tkjq,tq->tkj", Cw[used], u)
    return dz, used


def _blocking(C, e, m, legs, lo, hi):
    """(T,) bool: some leg at a stroke limit is pushed outwards by the descent direction C^T e."""
    g = np.einsum("tkjq,tq->tkj", C[..., :m], e[:, :m])
    return (((legs <= lo) & (g < 0)) | ((legs >= hi) & (g > 0))).any(axis=(-1, -2))


def _pose_rates(mod, poses):
    """d pose / d legs (..., dof, dof) of a stacked module at poses (..., k, dof): the inverse of
    d legs / d pose, by central differences of the module's own IK (:meth:`ModuleType.ik`, step
    IK_PREDICTOR_FD_STEP)."""
    h = IK_PREDICTOR_FD_STEP
    dof = poses.shape[-1]
    J = np.empty(poses.shape + (dof,))
    for c in range(dof):
        dp = np.zeros(dof)
        dp[c] = h
        J[..., c] = (np.asarray(mod.ik(poses + dp)) - np.asarray(mod.ik(poses - dp))) / (2 * h)
    return np.linalg.inv(J)


def _track(arm, legs, poses, old_legs, lo, hi, sing_tol, eng):
    """Every module moved to the first-order prediction of its pose at legs (T, n, dof), poses +
    (d pose / d legs)(legs - old_legs): where the prediction's own legs (its exact IK) lie within
    the strokes lo, hi, those legs and that pose (the step in pose space: the loop closures hold
    by construction); elsewhere tracked by Newton from the prediction to ``legs``.  Refused (as
    the kernel's) where it does not converge, falls below sing_tol, moves more than
    TRACK_MAX_STEP_DEFAULT from ``poses``, or its correction (Newton's; after a pose step, the
    first-order one towards ``legs``, (d pose / d legs)(legs - own legs)) exceeds
    IK_CORRECTOR_RATIO times the predicted move plus IK_CORRECTOR_FLOOR.  Returns new legs and poses, tracked (T,)
    (all modules), the first module that did not (T,) int (-1) and its sigma_min (T,) (inf for
    a refused correction)."""
    new = np.full_like(poses, np.nan) if arm.mixed_dof else np.empty_like(poses)  # NaN: the padding
    legs = legs.copy()
    bad = np.zeros(legs.shape[:-1], bool)
    sig = np.full(legs.shape[:-1], np.nan)
    for mod, idx, _ in arm.groups:
        d = mod.dof  # (a module's own columns; the rest is padding)
        p = poses[:, idx, :d]
        rates = _pose_rates(mod, p)
        step = legs[:, idx, :d]
        pred = p + np.einsum("tkij,tkj->tki", rates, step - old_legs[:, idx, :d])
        own = np.asarray(mod.ik(pred))
        free = np.all((step != lo[idx, :d]) & (step != hi[idx, :d]), -1)  # no leg held at a limit
        inside = free & np.all((own >= lo[idx, :d]) & (own <= hi[idx, :d]), -1)
        legs[:, idx, :d] = np.where(inside[..., None], own, step)
        r = mod.fk_track(legs[:, idx, :d], pred, max_step=np.inf, sing_tol=sing_tol, engine=eng)
        q = np.asarray(r.poses)
        new[:, idx, :d] = q
        far = mod.pose_distance(q, p) > TRACK_MAX_STEP_DEFAULT
        # the correction: Newton's from the prediction, or where the pose step was taken the one it
        # would make towards the step's legs, to first order
        corr = np.where(inside[..., None], pred + np.einsum("tkij,tkj->tki", rates, step - own), q)
        big = mod.pose_distance(corr, pred) > IK_CORRECTOR_RATIO * mod.pose_distance(pred, p) + IK_CORRECTOR_FLOOR
        bad[:, idx] = ~np.asarray(r.converged) | far | big
        if getattr(r, "sigma_min", None) is not None:
            sig[:, idx] = np.where(np.asarray(r.converged) & ~far & big, np.inf, r.sigma_min)
    first = np.where(bad.any(-1), np.argmax(bad, -1), -1)
    return legs, new, first < 0, first, np.where(first >= 0, sig[np.arange(len(first)), np.maximum(first, 0)], np.nan)


def _line_search(arm, targets, legs, poses, dr, ok, merit, e, perr, oerr, lo, hi, full, rho, sing_tol, eng):
    """For alpha = 1, 1/2, ... (IK_MAX_HALVINGS) per target: the first trial legs clip(legs +
    alpha cap dr) whose modules all track and whose squared error is below ``merit``.  Returns
    (accepted (T,), legs, poses, e, perr, oerr, merit of the accepted trials (the old ones
    elsewhere), the module of the worst refused trial (-1: none), its sigma_min)."""
    size = arm.sizes
    with np.errstate(divide="ignore"):
        cap = np.minimum(np.min(IK_LEG_STEP_MAX * size[None, :, None] / np.abs(dr), (-1, -2)), 1.0)
    k = len(targets)
    alpha = np.where(ok, 1.0, 0.0)
    accepted = np.zeros(k, bool)
    smod, ssig = np.full(k, -1), np.full(k, np.nan)
    pend = ok.copy()
    out = [legs.copy(), poses.copy(), e.copy(), perr.copy(), oerr.copy(), merit.copy()]
    for _ in range(IK_MAX_HALVINGS):
        q = np.flatnonzero(pend)
        if q.size == 0:
            break
        tl = np.clip(legs[q] + (alpha[q] * cap[q])[:, None, None] * dr[q], lo, hi)
        tl, tp, tracked, first, sig = _track(arm, tl, poses[q], legs[q], lo, hi, sing_tol, eng)
        worse = ~tracked & ((smod[q] < 0) | (sig < ssig[q]) | np.isnan(ssig[q]))
        smod[q[worse]], ssig[q[worse]] = first[worse], sig[worse]
        g = np.flatnonzero(tracked)
        if g.size:
            te, tpe, toe, tm = _error(arm_fk_modules(arm, tp[g], engine=eng), targets[q[g]], full, rho)
            better = tm < merit[q[g]]
            h = q[g[better]]
            accepted[h] = True
            for x, y in zip(out, (tl[g[better]], tp[g[better]], te[better], tpe[better], toe[better], tm[better])):
                x[h] = y
        pend[q] = ~accepted[q]
        alpha[q] *= 0.5
    return [accepted] + out + [smod, ssig]


def solve_reference(arm, poses, targets, legs, lo, hi, opts, eng):
    """arm_ik of T targets (T, 4, 4) from start legs and poses (T, n, dof): (legs, poses, info
    (T, 6): status, iterations, position error m, angle rad, singular module, its sigma_min)."""
    w, rho, full, tol_p, tol_o, max_iter, sing_tol = opts
    m = 6 if full else 3
    legs, poses = legs.copy(), poses.copy()
    T = targets.shape[0]
    info = np.zeros((T, 6))
    info[:, 0], info[:, 4] = MAX_ITER, -1
    frames = arm_fk_modules(arm, poses, engine=eng)
    e, perr, oerr, merit = _error(frames, targets, full, rho)
    active = np.ones(T, bool)
    size = arm.sizes
    for it in range(max_iter + 1):
        done = active & (perr <= tol_p) & (oerr <= tol_o)
        info[done, 0] = OK
        active &= ~done
        if not active.any():
            break
        a = np.flatnonzero(active)
        fa = arm_fk_modules(arm, poses[a], engine=eng)
        C = _columns(arm, poses[a], fa, rho, eng)
        if it == max_iter:  # at the cap with legs at limits blocking: AT_LIMIT, not MAX_ITER
            info[a[_blocking(C, e[a], m, legs[a], lo, hi)], 0] = AT_LIMIT
            break
        dr, ok, free = _bounded_step(C, w, lo, hi, legs[a], e[a], m)
        big = (perr[a] > IK_SECONDARY_ERROR * np.mean(size)) | (oerr[a] > IK_SECONDARY_ERROR)
        dz, used = _limit_avoidance(C, w, free, m, lo, hi, legs[a])
        used &= big & ok
        trial = dr + np.where(used[:, None, None], dz, 0.0)
        res = _line_search(arm, targets[a], legs[a], poses[a], trial, ok, merit[a], e[a], perr[a], oerr[a], lo, hi,
                           full, rho, sing_tol, eng)
        again = np.flatnonzero(used & ~res[0])  # the step with the secondary motion failed: the plain step
        if again.size:
            res2 = _line_search(arm, targets[a[again]], legs[a[again]], poses[a[again]], dr[again], ok[again],
                                merit[a[again]], e[a[again]], perr[a[again]], oerr[a[again]], lo, hi, full, rho,
                                sing_tol, eng)
            for x, y in zip(res, res2):
                x[again] = y
        accepted, new_legs, new_poses, new_e, new_p, new_o, new_m, smod, ssig = res
        legs[a], poses[a] = new_legs, new_poses
        e[a], perr[a], oerr[a], merit[a] = new_e, new_p, new_o, new_m
        info[a[accepted], 1] += 1
        stuck = ~accepted
        if stuck.any():
            blk = _blocking(C[stuck], e[a[stuck]], m, legs[a[stuck]], lo, hi)
            code = np.where(smod[stuck] >= 0, SINGULAR, np.where(blk, AT_LIMIT, UNREACHABLE))
            info[a[stuck], 0] = code
            info[a[stuck], 4] = np.where(code == SINGULAR, smod[stuck], -1)
            info[a[stuck], 5] = np.where(code == SINGULAR, ssig[stuck], np.nan)
            active[a[stuck]] = False
    info[:, 2], info[:, 3] = perr, oerr
    return legs, poses, info
