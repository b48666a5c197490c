"""Newton on the six leg equations of a 6-UPS module in the pose chart (real poses).

Unknowns: the increment (dp, omega) of p (m, m_i0) and of the rotation, R <- exp([omega]x) R
(omega in m_i0, rad).  Leg j: r_j = |v_j|, v_j = R b_j + p - a_j, so dr_j = n_j.dp
+ ((R b_j) x n_j).omega with n_j = v_j / r_j.  Vectorised over a batch of poses.
"""
import numpy as np

from ....tolerances import SCALE_FLOOR
from ..tolerances import HEXAPOD_FK_LEG_RTOL, HEXAPOD_FK_POLISH_ITER
from .study import qmul, rotation, sign_fixed


def _rotvec_quaternion(w):
    """Unit quaternion (k, 4) of the rotation vector w (k, 3) rad."""
    th = np.linalg.norm(w, axis=-1)
    half = 0.5 * th
    s = np.where(th > 0, np.sin(half) / np.maximum(th, SCALE_FLOOR), 0.5)
    return np.concatenate([np.cos(half)[:, None], s[:, None] * w], axis=-1)


def relative_leg_error(base, platform, legs, q, p):
    """max_j |r_j(q, p) - legs_j| / legs_j (k,) of poses q (k, 4), p (k, 3) m."""
    R = rotation(q)
    v = np.einsum("nik,jk->nji", R, platform) + p[:, None, :] - base
    return np.max(np.abs(np.linalg.norm(v, axis=-1) - legs) / legs, axis=-1)


def polish(base, platform, legs, q, p, max_iter=HEXAPOD_FK_POLISH_ITER, rtol=HEXAPOD_FK_LEG_RTOL):
    """Newton from poses (q (k, 4), p (k, 3) m) on |R b_j + p - a_j| = legs_j for one
    platform (base, platform (6, 3) m, legs (6,) m).  Returns (q, p, relative leg error (k,)),
    q unit and sign-fixed; the iteration stops per pose once its error is below ``rtol``."""
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    p = p.copy()
    err = relative_leg_error(base, platform, legs, q, p)
    for _ in range(max_iter):
        todo = err > rtol
        if not todo.any():
            break
        Rb = np.einsum("nik,jk->nji", rotation(q[todo]), platform)
        v = Rb + p[todo, None, :] - base
        r = np.linalg.norm(v, axis=-1)
        n = v / r[..., None]
        J = np.concatenate([n, np.cross(Rb, n)], axis=-1)
        try:
            d = np.linalg.solve(J, (legs - r)[..., None])[..., 0]
        except np.linalg.LinAlgError:
            d = np.linalg.lstsq(J[0], (legs - r)[0], rcond=None)[0][None] if len(r) == 1 else \
                np.stack([np.linalg.lstsq(Jk, rk, rcond=None)[0] for Jk, rk in zip(J, legs - r)])
        p[todo] += d[:, :3]
        qn = qmul(_rotvec_quaternion(d[:, 3:]), q[todo])
        q[todo] = qn / np.linalg.norm(qn, axis=-1, keepdims=True)
        err = relative_leg_error(base, platform, legs, q, p)
    return sign_fixed(q), p, err
