"""Newton on a hexapod's six leg equations r_j(R, p) = r_j (numpy, batched): the reference of
the compiled kernel :func:`._kernels.track.track`, step for step.

Each step solves J [dv; dw] = -(r(R, p) - r) with the Jacobian in twist form (:mod:`.jacobian`,
m_i0) and moves the platform by that small displacement: p <- p + dv, q <- q(dw) q (quaternions,
w first, :func:`.geometry.quaternion`), renormalised.  It stops after ``max_iter`` steps, or
when every residual is below HEXAPOD_NEWTON_RES_STOP units, or when the step is below
HEXAPOD_NEWTON_STEP_TOL (dv / unit and dw in rad).
"""
import numpy as np

from .tolerances import HEXAPOD_NEWTON_RES_STOP, HEXAPOD_NEWTON_STEP_TOL
from .geometry import ik, quaternion, quaternion_matrix, rotation_vector


def quaternion_product(a, b):
    """a b (..., 4) of quaternions a, b (..., 4) (w first): R(a b) = R(a) R(b)."""
    aw, av, bw, bv = a[..., :1], a[..., 1:], b[..., :1], b[..., 1:]
    return np.concatenate([aw * bw - (av * bv).sum(-1, keepdims=True), aw * bv + bw * av + np.cross(av, bv)], -1)


def _residual_and_jacobian(base, platform, q, p, legs):
    """f = r(q, p) - legs (n, 6) (m) and the twist-form Jacobian (n, 6, 6)."""
    Rb = np.einsum("nab,njb->nja", quaternion_matrix(q), platform)
    d = Rb + p[:, None, :] - base
    r = np.linalg.norm(d, axis=-1)
    e = d / r[..., None]
    return r - legs, np.concatenate([e, np.cross(Rb, e)], -1)


def _solve(J, f):
    """-J^-1 f (n, 6), NaN rows where J is singular (numpy's LinAlgError)."""
    try:
        return -np.linalg.solve(J, f[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full(f.shape, np.nan)
        for i in range(len(f)):
            try:
                out[i] = -np.linalg.solve(J[i], f[i])
            except np.linalg.LinAlgError:
                pass
        return out


def newton(base, platform, legs, start, unit, max_iter):
    """Poses (n, 6), leg residuals max_j |r_j(pose) - r_j| (n,) (m) and steps taken (n,) int of
    Newton from ``start`` (n, 6) at legs (n, 6) (m), joints (n, 6, 3) (m), ``unit`` (n,) (m)."""
    q = quaternion(start[:, 3:])
    p = np.array(start[:, :3], float)
    iters = np.zeros(len(p), np.int64)
    active = np.isfinite(start).all(-1)
    for _ in range(max_iter):
        a = np.flatnonzero(active)
        if not a.size:
            break
        f, J = _residual_and_jacobian(base[a], platform[a], q[a], p[a], legs[a])
        done = np.abs(f).max(-1) <= HEXAPOD_NEWTON_RES_STOP * unit[a]
        active[a[done]] = False
        a, f, J = a[~done], f[~done], J[~done]
        if not a.size:
            break
        dx = _solve(J, f)
        p[a] += dx[:, :3]
        qa = quaternion_product(quaternion(dx[:, 3:]), q[a])
        q[a] = qa / np.linalg.norm(qa, axis=-1, keepdims=True)
        iters[a] += 1
        step = np.maximum(np.abs(dx[:, :3]).max(-1) / unit[a], np.abs(dx[:, 3:]).max(-1))
        active[a[~(step > HEXAPOD_NEWTON_STEP_TOL)]] = False
    poses = np.concatenate([p, rotation_vector(q)], -1)
    return poses, np.abs(ik(base, platform, poses) - legs).max(-1), iters
