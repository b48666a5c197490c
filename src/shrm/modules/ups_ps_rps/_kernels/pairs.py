"""Compiled root bookkeeping: conjugate pairing in w, Z = +/- sqrt(w) L, the sort key of the roots.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ..tolerances import ROOT_ZERO_FLUSH
from .workspace import ZI, ZR


@njit(cache=True)
def _conjugate_pairs(wr, wi, paired):
    """Make the roots of a real polynomial exactly conjugate-symmetric, as the companion
    eigenvalues of the numpy path are: a root whose nearest partner to its conjugate is
    nearer than the root is to its own conjugate forms a pair with it (mean real part,
    +/- mean |imaginary part|); a root with no such partner is real."""
    n = wr.shape[0]
    for k in range(n):
        paired[k] = False
    for k in range(n):
        if paired[k]:
            continue
        if wi[k] == 0.0:
            paired[k] = True
            continue
        best = -1
        bd = 4.0 * wi[k] * wi[k]
        for j in range(n):
            if j == k or paired[j]:
                continue
            d = (wr[j] - wr[k]) ** 2 + (wi[j] + wi[k]) ** 2
            if d < bd:
                bd = d
                best = j
        paired[k] = True
        if best < 0:
            wi[k] = 0.0
        else:
            paired[best] = True
            xr = 0.5 * (wr[k] + wr[best])
            yi = 0.5 * (abs(wi[k]) + abs(wi[best]))
            wr[k] = xr
            wr[best] = xr
            wi[k] = yi
            wi[best] = -yi


@njit(cache=True, error_model="numpy")
def _z_from_w(wr, wi, L, wk):
    """Z = +/- sqrt(w) L of the 12 roots w into the slots ZR, ZI of wk (:mod:`.workspace`): Z_i
    into entry i, -Z_i into entry i + 12,
    real parts below ROOT_ZERO_FLUSH set to +0.  The principal square root (as cmath.sqrt, including
    the sign of zero imaginary parts) by the cancellation-free half-angle formulas, t =
    sqrt((r + |a|) / 2), then (t, b / 2t) for a >= 0 and (|b| / 2t, t sign b) otherwise; the
    branches are selections, so that the loop vectorises."""
    zr0 = np.uint64(ZR)
    zi0 = np.uint64(ZI)
    for i in range(np.uint64(12)):
        a = wr[i]
        b = wi[i]
        r = math.sqrt(a * a + b * b)
        t = math.sqrt(0.5 * (r + abs(a)))
        up = a >= 0.0
        v = (b if up else abs(b)) / (2.0 * t)
        zr = t if up else v
        zi = v if up else math.copysign(t, b)
        zero = r == 0.0
        zr = (0.0 if zero else zr) * L
        zi = (b if zero else zi) * L
        flush = abs(zr) < ROOT_ZERO_FLUSH
        wk[zr0 + i] = 0.0 if flush else zr
        wk[zi0 + i] = zi
        wk[zr0 + np.uint64(12) + i] = 0.0 if flush else -zr
        wk[zi0 + np.uint64(12) + i] = -zi


@njit(cache=True)
def _root_after(nv, zrv, ziv, nu, zru, ziu):
    """True when root v (non-real sort key nv, Z = zrv + i ziv) sorts after root u: key (non-real,
    real part, imaginary part).  Scalars only: a call with arrays in the sort's loops would cost
    reference counting."""
    if nv != nu:
        return nv
    if zrv != zru:
        return zrv > zru
    return ziv > ziu
