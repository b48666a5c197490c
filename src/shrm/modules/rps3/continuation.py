"""The 3-RPS working-mode continuation: modules followed along straight leg segments, numpy form.

RPS3_CONTINUATION_STEPS equal grid intervals from a pose at legs a to legs b (m), each one step
or, where that fails, halved up to RPS3_CONTINUATION_MAX_HALVINGS times; each step's Newton
starts from a second-order prediction (the leg Jacobian's first-order one plus the previous
step's correction, the pose less its first-order prediction, scaled by the square of the ratio
of the step lengths) and stops once the leg residual is within the tracking tolerance of
:func:`.track.fk_track` (TRACK_TOL_DEFAULT times the power of two nearest L; the last step: at
rounding).  A step fails where its residual is above it,
sigma_min (:func:`.jacobian.leg_sigma_min`) is below TRACK_SING_TOL_DEFAULT, it moves beyond
TRACK_MAX_STEP_DEFAULT (:func:`.pose.pose_distance`), the pose is not finite, or det J has
another sign than at the start (the step crossed a fold onto the partner branch).  This defines
the working mode of a 3-RPS module (:meth:`.module.Rps3.follow`); the compiled form is
:func:`._arm_ik.branch._follow` (the same steps; poses agree to rounding, not bit for bit:
tests/test_rps3_continuation.py).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np

from ...tolerances import (
    TRACK_MAX_ITER_DEFAULT,
    TRACK_MAX_STEP_DEFAULT,
    TRACK_SING_TOL_DEFAULT,
    TRACK_TOL_DEFAULT,
)
from .tolerances import (
    RPS3_CONTINUATION_MAX_HALVINGS,
    RPS3_CONTINUATION_STEPS,
    RPS3_NEWTON_STEP_TOL,
)
from .geometry import ik
from .jacobian import leg_jacobian, leg_sigma_min
from .pose import pose_distance


def follow(L, l, a, b, start, n_steps=RPS3_CONTINUATION_STEPS):
    """Poses (m, 3) reached from poses ``start`` (m, 3) at legs a (m, 3) along the straight leg
    segments a -> b (m, 3) (m) of modules L, l (m,) m (module docstring), and (m,) bool: True
    where every step passed.  Each of the n_steps equal grid intervals is one step
    (:func:`_step`) or, where that fails, 2**k equal substeps for the least k <=
    RPS3_CONTINUATION_MAX_HALVINGS that pass (from the interval's start again)."""
    L, l, a, b = (np.asarray(v, float) for v in (L, l, a, b))
    x = np.array(start, float)
    with np.errstate(all="ignore"):
        q, J = ik(L, l, x), leg_jacobian(L, l, x)
        st = dict(x=x, q=q, J=J, c=np.zeros_like(x), h=np.full(len(x), 1.0 / n_steps))
        fixed = dict(L=L, l=l, a=a, b=b, ttol=TRACK_TOL_DEFAULT * 2.0 ** np.round(np.log2(L)),
                     sign0=np.sign(np.linalg.det(J)))
        ok = np.all(np.isfinite(x), -1)
        for j in range(n_steps):
            saved = {k: v.copy() for k, v in st.items()}
            todo = np.flatnonzero(ok)
            for k in range(RPS3_CONTINUATION_MAX_HALVINGS + 1):
                if not todo.size:
                    break
                for name in st:
                    st[name][todo] = saved[name][todo]
                m, good = 1 << k, np.ones(todo.size, bool)
                for i in range(1, m + 1):
                    rows = todo[good]
                    good[good] = _step(fixed, st, rows, (j * m + i) / (n_steps * m), j == n_steps - 1 and i == m,
                                       1.0 / (n_steps * m))
                todo = todo[~good]
            ok[todo] = False
    return st["x"], ok


def _step(fixed, st, rows, s, last, h):
    """One step of the rows' states st (x, q, J, c, h: pose, legs, leg Jacobian, the previous
    step's second-order term and length) to the legs a + s (b - a), of length h (path fraction),
    in place (:func:`._arm_ik.branch._step`, the same rules); (len(rows),) bool, True where it
    passed."""
    L, l, a, b = (fixed[k][rows] for k in ("L", "l", "a", "b"))
    x, q, J, c, hp = (st[k][rows] for k in ("x", "q", "J", "c", "h"))
    t = a + s * (b - a)
    d, solved = _solve(J, t - q)
    c = np.where(solved[:, None], ((h / hp) ** 2)[:, None] * c, 0.0)
    e = x + (d + c)
    ttol = fixed["ttol"][rows]
    y, q, J, res = _newton(L, l, t, e, TRACK_MAX_ITER_DEFAULT, np.zeros_like(L) if last else ttol)
    st["x"][rows], st["q"][rows], st["J"][rows], st["c"][rows], st["h"][rows] = y, q, J, c + (y - e), h
    return ((res <= ttol) & (leg_sigma_min(L, l, y) >= TRACK_SING_TOL_DEFAULT)
            & (pose_distance(y, x, L) <= TRACK_MAX_STEP_DEFAULT) & np.all(np.isfinite(y), -1)
            & (np.linalg.det(J) * fixed["sign0"][rows] > 0.0))


def _solve(J, f):
    """(s, ok): J s = f per row, s = 0 and ok False where J is singular or s not finite."""
    det = np.linalg.det(J)
    ok = (det != 0.0) & np.isfinite(det)
    s = np.zeros_like(f)
    if ok.any():
        s[ok] = np.linalg.solve(J[ok], f[ok][..., None])[..., 0]
    ok &= np.all(np.isfinite(s), -1)
    return np.where(ok[:, None], s, 0.0), ok


def _newton(L, l, t, x, max_iter, res_stop):
    """Newton on the legs of poses x (m, 3) = t (m, 3) (m), per row until the residual is <=
    res_stop (m,) m, a step is below RPS3_NEWTON_STEP_TOL (Z/L and rad), J is singular, or after
    max_iter steps.  Returns x, its legs, its leg Jacobian and the residual (m,) (m)."""
    x = x.copy()
    q, J = ik(L, l, x), leg_jacobian(L, l, x)
    active = np.ones(len(x), bool)
    for _ in range(max_iter):
        active &= ~(np.max(np.abs(q - t), -1) <= res_stop)
        if not active.any():
            break
        k = np.flatnonzero(active)
        step, good = _solve(J[k], q[k] - t[k])
        active[k[~good]] = False
        k = k[good]
        x[k] -= step[good]
        q[k], J[k] = ik(L[k], l[k], x[k]), leg_jacobian(L[k], l[k], x[k])
        active[k[np.max(np.abs(step[good]) / np.stack([L[k], np.ones(len(k)), np.ones(len(k))], -1), -1)
                 <= RPS3_NEWTON_STEP_TOL]] = False
    return x, q, J, np.max(np.abs(q - t), -1)
