"""Compiled leg Jacobians d r / d pose (:func:`..ik.leg_jacobian`) and the distance from a
singularity: sigma_min and det of the scaled leg Jacobian (:mod:`..singularity`), for the
continuation of the working modes with the compiled engine.

Imported only when numba is installed (extra ``fast``).  The rows are those of the shared
d(r**2)/d pose (:mod:`.legs`) over 2 r; sigma_min by the compiled cubic of
``shrm.numerics._kernels.linalg._sigma_min3_near`` (the tracking kernel's), det by the rule of Sarrus;
:func:`_sigma_min_above` decides ``sigma_min >= tol`` from the cubic's start without its climb.
Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.linalg import _invariants3, _sigma_min3_near
from ....tolerances import SIGMA_MIN_BOUND_MARGIN
from .legs import _legs_sq, _legs_sq_jacobian


@njit(cache=True)
def _regularity(L, l, Z, cb, sb, cl, sl, Js, guess=0.0):
    """(sigma_min, det) of the leg Jacobian d r / d pose scaled by (1, 1/L, 1/L) (pure numbers,
    shrm.modules.ups_ps_rps.singularity) at a pose given by Z (m) and the cos/sin of its angles;
    Js (9,) scratch; guess: of sigma_min**2, where to start its iteration (0: none).  The rows
    are those of d(r**2)/d pose over 2 r (as the tracking kernel).  A leg of length 0 or a pose
    that is not finite gives NaN for both."""
    q1, q2, q3 = _legs_sq(L, l, Z, cb, sb, cl, sl)
    _legs_sq_jacobian(L, l, Z, cb, sb, cl, sl, Js)
    iL = 1.0 / L
    for j, q in enumerate((q1, q2, q3)):
        ir = 0.5 / math.sqrt(max(q, 0.0))
        Js[3 * j] = Js[3 * j] * ir
        Js[3 * j + 1] = Js[3 * j + 1] * ir * iL
        Js[3 * j + 2] = Js[3 * j + 2] * ir * iL
    a, b, c, d, e, f, g, h, i = Js[0], Js[1], Js[2], Js[3], Js[4], Js[5], Js[6], Js[7], Js[8]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    sm = _sigma_min3_near(Js, guess)
    if not (abs(det) < np.inf) or math.isnan(sm):
        return np.nan, np.nan
    return sm, det


@njit(cache=True, inline="always")
def _leg_jacobians(L, l, x, Jr, Js):
    """d r / d(Z, beta, lambda) at a pose x (3,) (Z m, beta, lambda rad) into Jr (9,) (rows: legs;
    m/m, m/rad, m/rad), operation for operation as :func:`leg_jacobians`, and the same scaled by
    (1, 1/L, 1/L) into Js (9,), operation for operation as :func:`_regularity` (pure numbers),
    from one evaluation of the cos/sin and the leg equations; returns det Js (Sarrus, as
    :func:`_regularity`).  A leg of length 0 raises ZeroDivisionError, as in both."""
    cb, sb, cl, sl = math.cos(x[1]), math.sin(x[1]), math.cos(x[2]), math.sin(x[2])
    q1, q2, q3 = _legs_sq(L, l, x[0], cb, sb, cl, sl)
    _legs_sq_jacobian(L, l, x[0], cb, sb, cl, sl, Jr)
    iL = 1.0 / L
    for j, q in enumerate((q1, q2, q3)):
        r = math.sqrt(max(q, 0.0))
        ir = 0.5 / r
        Js[3 * j] = Jr[3 * j] * ir
        Js[3 * j + 1] = Jr[3 * j + 1] * ir * iL
        Js[3 * j + 2] = Jr[3 * j + 2] * ir * iL
        for c in range(3):
            Jr[3 * j + c] = Jr[3 * j + c] / (2.0 * r)
    a, b, c, d, e, f, g, h, i = Js[0], Js[1], Js[2], Js[3], Js[4], Js[5], Js[6], Js[7], Js[8]
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


@njit(cache=True, inline="always")
def _sigma_min_above(J, tol):
    """True when ``_sigma_min3_near(J, 0.0) >= tol`` is certain without running it, for a 3x3 J
    (9 entries, row-major): det**2 / m >= (tol (1 + SIGMA_MIN_BOUND_MARGIN))**2, with det and
    m the invariants of _sigma_min3_near computed by the same operations.  False means
    "not decided" (the caller then computes sigma_min).

    Why it is certain: d2 / m is where _sigma_min3_near's climb starts (without a guess), and
    the climb never goes down (each step adds -q / dq with q < 0 < dq), so the sigma_min it
    returns is at least sqrt(d2 / m).  It is also a lower bound of the true sigma_min:
    m = s1**2 s2**2 + s1**2 s3**2 + s2**2 s3**2 >= s1**2 s2**2 and |det| = s1 s2 s3.  The
    margin covers any rounding of the comparison.  Not finite invariants, det = 0 or m <= 0:
    False (_sigma_min3_near's own cases)."""
    det, t, m = _invariants3(J)
    d2 = det * det
    if not (np.isfinite(det) and np.isfinite(t) and np.isfinite(m)) or d2 == 0.0 or not m > 0.0:
        return False
    bound = tol * (1.0 + SIGMA_MIN_BOUND_MARGIN)
    return d2 / m >= bound * bound


@njit(cache=True)
def leg_regularity(L, l, poses, sigma, det, cs):
    """sigma_min (m,) and det (m,) of the scaled leg Jacobians of m modules L, l (m,) (m) at
    poses (m, 3) (Z m, beta, lambda rad), into the given arrays (NaN where not finite), and the
    poses' (cos beta, sin beta, cos lambda, sin lambda) into cs (m, 4)."""
    Js = np.empty(9)
    for m in range(poses.shape[0]):
        b, lam = poses[m, 1], poses[m, 2]
        cb, sb, cl, sl = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
        cs[m, 0], cs[m, 1], cs[m, 2], cs[m, 3] = cb, sb, cl, sl
        sigma[m], det[m] = _regularity(L[m], l[m], poses[m, 0], cb, sb, cl, sl, Js)


@njit(cache=True)
def leg_jacobians(L, l, poses, J):
    """J (m, 3, 3) = d r / d(Z, beta, lambda) of m modules L, l (m,) (m) at poses (m, 3): the
    shared d(r**2)/d pose (:mod:`.legs`) over 2 r, operation for operation as
    :func:`shrm.modules.ups_ps_rps.ik.leg_jacobian` (row j = leg; m/m, m/rad, m/rad)."""
    Js = np.empty(9)
    for m in range(poses.shape[0]):
        Z, b, lam = poses[m, 0], poses[m, 1], poses[m, 2]
        cb, sb, cl, sl = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
        q1, q2, q3 = _legs_sq(L[m], l[m], Z, cb, sb, cl, sl)
        _legs_sq_jacobian(L[m], l[m], Z, cb, sb, cl, sl, Js)
        r1, r2, r3 = math.sqrt(max(q1, 0.0)), math.sqrt(max(q2, 0.0)), math.sqrt(max(q3, 0.0))
        for c in range(3):
            J[m, 0, c] = Js[c] / (2.0 * r1)
            J[m, 1, c] = Js[3 + c] / (2.0 * r2)
            J[m, 2, c] = Js[6 + c] / (2.0 * r3)
