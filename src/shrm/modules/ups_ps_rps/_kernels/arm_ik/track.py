"""The modules of the compiled whole-arm IK one at a time: the tracking scratch, Newton from a
predicted pose to a module's legs, its leg Jacobian and sigma_min, and the check of the start
(:func:`_start`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ..legs import _legs_sq_jacobian, _pose_distance, _residual_cs
from ..polish import _newton
from .....numerics._kernels.linalg import _sigma_min3
from .....tolerances import TRACK_MAX_ITER_DEFAULT, TRACK_MAX_STEP_DEFAULT
from ...tolerances import STEP_TOL

#: the scratch W of the tracking: a tuple of 1-D arrays (the loops make no views: their
#: reference counts cost as much as a part of a module's Newton step), Newton's Jacobian (9,),
#: residual and step (3,), the scaled leg Jacobian (9,), and one module's tracked pose (3,),
#: its cos/sin (4,) and leg Jacobian (9,) before they go into their rows
_J, _F, _DX, _JS, _X, _CS, _JR = range(7)


@njit(cache=True)
def _scratch():
    """A new tracking scratch W (see above)."""
    return (np.empty(9), np.empty(3), np.empty(3), np.empty(9), np.empty(3), np.empty(4), np.empty(9))


@njit(cache=True, error_model="numpy")
def _track(L, l, r0, r1, r2, s0, s1, s2, p0, p1, p2, W, track_tol, sing_tol):
    """Newton from pose (s0, s1, s2) to legs (r0, r1, r2) (m) of one module: the pose into
    W[_X] (3,), its cos/sin into W[_CS] (4,), the leg Jacobian d r / d pose there into W[_JR]
    (9,); returns (tracked, sigma_min or a lower bound of it that is >= sing_tol).  Tracked:
    residual <= track_tol (m), sigma_min of the scaled leg Jacobian >= sing_tol, within
    TRACK_MAX_STEP_DEFAULT of the previous pose (p0, p1, p2)."""
    x, cs = W[_X], W[_CS]
    x[0], x[1], x[2] = s0, s1, s2
    cs[0], cs[1], cs[2], cs[3] = math.cos(s1), math.sin(s1), math.cos(s2), math.sin(s2)
    res = _newton(L, l, r0, r1, r2, x, cs, TRACK_MAX_ITER_DEFAULT, STEP_TOL, W[_J], W[_F], W[_DX])
    sm = _leg_jacobian(L, l, r0, r1, r2, x[0], cs, W[_JR], W[_JS], sing_tol)
    jump = _pose_distance(x[0], x[1], x[2], p0, p1, p2, L)
    ok = (res <= track_tol) and (sm >= sing_tol) and (jump <= TRACK_MAX_STEP_DEFAULT)
    return ok, sm


@njit(cache=True, inline="always")
def _keep(W, k, X, CS, JR):
    """The module's tracked pose, cos/sin and leg Jacobian (W[_X], W[_CS], W[_JR]) into row k of
    X (n, 3), CS (n, 4), JR (n, 9)."""
    x, cs, jr = W[_X], W[_CS], W[_JR]
    for a in range(3):
        X[k, a] = x[a]
    for a in range(4):
        CS[k, a] = cs[a]
    for a in range(9):
        JR[k, a] = jr[a]


@njit(cache=True, error_model="numpy")
def _leg_jacobian(L, l, r0, r1, r2, Z, cs, Jr, Js, sing_tol):
    """d r / d(Z, beta, lambda) (9,) row-major into Jr at the pose Z (m), cos/sin cs (4,) of legs
    (r0, r1, r2) (m), and
    sigma_min of its columns scaled by (1, 1/L, 1/L) (pure number; Js scratch (9,)) -- or, where
    the cheap bound sigma_min >= |det Js| / |Js|_F**2 already shows sigma_min >= sing_tol, that
    bound (the exact value costs a Newton iteration on a cubic, :func:`_scaled_sigma`)."""
    _legs_sq_jacobian(L, l, Z, cs[0], cs[1], cs[2], cs[3], Jr)
    iL = 1.0 / L
    for j, r in enumerate((r0, r1, r2)):
        ir = 0.5 / r  # d r_j = d(r_j**2) / (2 r_j)
        Jr[3 * j] *= ir
        Jr[3 * j + 1] *= ir
        Jr[3 * j + 2] *= ir
        Js[3 * j] = Jr[3 * j]
        Js[3 * j + 1] = Jr[3 * j + 1] * iL
        Js[3 * j + 2] = Jr[3 * j + 2] * iL
    a, b, c, d, e, f, g, h, i = Js[0], Js[1], Js[2], Js[3], Js[4], Js[5], Js[6], Js[7], Js[8]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    fro = a * a + b * b + c * c + d * d + e * e + f * f + g * g + h * h + i * i
    bound = abs(det) / fro  # sigma_1 sigma_2 <= |J|_F**2 / 2
    return bound if bound >= sing_tol else _sigma_min3(Js)


@njit(cache=True, error_model="numpy")
def _scaled_sigma(L, JR, sig, Js):
    """The exact sigma_min (n,) of every module's leg Jacobian JR (n, 9), columns scaled by
    (1, 1/L, 1/L), into sig."""
    for k in range(L.shape[0]):
        iL = 1.0 / L[k]
        for j in range(3):
            Js[3 * j] = JR[k, 3 * j]
            Js[3 * j + 1] = JR[k, 3 * j + 1] * iL
            Js[3 * j + 2] = JR[k, 3 * j + 2] * iL
        sig[k] = _sigma_min3(Js)


@njit(cache=True, error_model="numpy")
def _start(L, l, legs, poses, cs, JR, sig, track_tol, W):
    """Every module checked at its given pose and start legs, in place (poses, cs, JR, sig): a
    pose within track_tol (m) of its legs is kept, any other tracked by Newton.  Returns -1, or
    the first module that does not track (its pose is not one of its legs)."""
    c, jr = W[_CS], W[_JR]
    for k in range(L.shape[0]):
        Z, b, lam = poses[k, 0], poses[k, 1], poses[k, 2]
        c[0], c[1], c[2], c[3] = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
        if _residual_cs(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], Z, c[0], c[1], c[2], c[3]) <= track_tol:
            sig[k] = _leg_jacobian(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], Z, c, jr, W[_JS], 0.0)
            W[_X][0], W[_X][1], W[_X][2] = Z, b, lam
        else:
            ok, sig[k] = _track(L[k], l[k], legs[k, 0], legs[k, 1], legs[k, 2], Z, b, lam, Z, b, lam, W, track_tol,
                                0.0)
            if not ok:
                return k
        _keep(W, k, poses, cs, JR)
    return -1
