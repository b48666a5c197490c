"""The compiled per-step loop of follow-the-leader (:func:`.follow._run`'s numba route): every
step's Gauss-Newton fit (:meth:`.fit.ChainFit.solve`, the same arithmetic), its warm start
(:func:`.follow._extrapolate`) and the tip's reach check, in one call.

The type's compiled ``arm_frames`` (:func:`shrm.arm.fk.compiled_frames_kernels`) is passed in as
a first-class function of a fixed signature (:mod:`shrm.numerics._kernels.first_class`), so this
kernel is compiled (and cached) once, whatever type computes the frames.

Declared records (built by :class:`.fit.ChainFit`):

- FIT, the fit's constants: free (m,) int64 the free coordinates' flat indices in q (n, dof);
  h (m,) their difference steps and unit (m,) their units (m or 1); bT, pT (n, 3, dof) the
  actuated legs' joint centres in m_i0 and m_i1 (m); lo, hi (n, dof) the inset strokes (m); size
  (n,) the modules' sizes (m); mask (n, dof) bool the actuated legs; ctw, stw (n,) cos and sin of
  the twist angles.
- SCRATCH: Qb (m + 1, n, dof) the perturbed poses, Bb and Pb (m + 1, n, 4, 4) their frames,
  R (m + 1, 6 n + n dof) the residual rows, legs (n, dof) m.
"""
import numpy as np
from numba import njit

from ._kernel import gn_rows

FIT = ("free", "h", "unit", "bT", "pT", "lo", "hi", "size", "mask", "ctw", "stw")
SCRATCH = ("Qb", "Bb", "Pb", "R", "legs")


@njit(cache=True)
def _largest(dq, unit):
    out = 0.0
    for j in range(dq.size):
        out = max(out, abs(dq[j]) / unit[j])
    return out


@njit(cache=True)
def _add(q, free, dq):
    flat = q.reshape(-1)
    for j in range(free.size):
        flat[free[j]] += dq[j]


@njit(cache=True)
def _evaluate(frames, q, x, t, fit, scr, wt, ws, damp):
    """Cost and Gauss-Newton step at q (n, dof); the frames into scr's Pb, the legs into its legs."""
    free, h, _, bT, pT, lo, hi, size, mask, ctw, stw = fit
    Qb, Bb, Pb, R, legs = scr
    for a in range(Qb.shape[0]):
        Qb[a] = q
    flat = Qb.reshape((Qb.shape[0], -1))
    for j in range(free.size):
        flat[j + 1, free[j]] += h[j]
    frames(Qb, ctw, stw, Bb, Pb)
    return gn_rows(Bb, Pb, bT, pT, lo, hi, size, mask, x, t, wt, ws, h, damp, R, legs)


@njit(cache=True)
def _solve(frames, q0, x, t, fit, scr, par, max_iter, q_out, P_out, legs_out):
    """:meth:`.fit.ChainFit.solve` from q0 (n, dof): the fitted poses, platform frames (n, 4, 4)
    and legs (n, dof) (m) into the outputs; returns the iterations."""
    wt, ws, damp, step_tol = par
    unit, free = fit[2], fit[0]
    q, prev = q0.copy(), q0.copy()
    best, dq, started, it = np.inf, np.zeros(free.size), False, 0
    for it in range(1, max_iter + 1):
        cost, step = _evaluate(frames, q, x, t, fit, scr, wt, ws, damp)
        if started and not cost <= best:          # backtrack: half the last step
            dq = 0.5 * dq
            if _largest(dq, unit) < step_tol:
                break
            q[:] = prev
            _add(q, free, dq)
            continue
        best = cost
        q_out[:], P_out[:], legs_out[:] = q, scr[2][0], scr[4]
        dq = step
        if _largest(dq, unit) < step_tol:
            return it
        prev[:], started = q, True
        _add(q, free, dq)
    return it


@njit(cache=True)
def follow_steps(frames, q0, X, T, s, fit, scr, par, max_iter, tol_p, Q_out, P_out, L_out, it_out):
    """The steps of :func:`.follow._run` from the start poses q0 (n, dof), stations X and unit
    tangents T (K, n, 3) (m_10), insertion s (K,) (m), par = (tangent weight, stroke weight,
    damping, step tolerance): each step's poses, platform frames (K, n, 4, 4), legs (m) and
    iterations into the outputs.  Returns the steps fitted: up to and including the first whose
    tip is farther than tol_p (m) from its station."""
    K, n = s.size, q0.shape[0]
    a, b, guess = q0.copy(), q0.copy(), q0.copy()
    for k in range(K):
        if k >= 2:                                 # linear extrapolation of the last two steps
            ds = s[k - 1] - s[k - 2]
            guess[:] = b + (b - a) * ((s[k] - s[k - 1]) / ds if ds != 0 else 0.0)
        else:
            guess[:] = b
        it_out[k] = _solve(frames, guess, X[k], T[k], fit, scr, par, max_iter * (3 if k == 0 else 1),
                           Q_out[k], P_out[k], L_out[k])
        d2 = 0.0
        for i in range(3):
            d2 += (P_out[k, n - 1, i, 3] - X[k, n - 1, i]) ** 2
        if not d2 <= tol_p * tol_p:
            return k + 1
        a[:] = b
        b[:] = Q_out[k]
    return K


_compiled = {}


def run_steps(frames, *args):
    """:func:`follow_steps` (frames, *args), compiled for these argument types with ``frames`` (a
    type's arm_frames dispatcher) passed as a first-class function
    (:mod:`shrm.numerics._kernels.first_class`: the machine code does not depend on which type's
    arm_frames it calls, so numba's disk cache serves every process)."""
    from ...numerics._kernels.first_class import call_with_frames

    return call_with_frames(follow_steps.py_func, _compiled, frames, args)
