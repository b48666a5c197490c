"""Compiled coefficients of the FK polynomial in w = (Z/L)**2, CHUNK modules at a time.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""

import numpy as np
from numba import njit

from .._generated.kernel_coeffs import CHUNK, coefficients_w_lanes


#: the generated coefficients, CHUNK modules per call, as SIMD code: IEEE arithmetic without
#: contraction (so that the vector loop and its scalar remainder give the same bits and a
#: module's coefficients do not depend on its place in the batch), division by zero gives
#: inf instead of raising (which would keep the loop scalar)
_coeffs_lanes = njit(cache=True, error_model="numpy")(coefficients_w_lanes)


@njit(cache=True)
def _chunk_coeffs(L, l, legs, m0, n, wc, out):
    """module_fk.polynomial_coefficients of modules m0 .. m0 + n - 1 (n <= CHUNK): coefficient
    i of module m0 + j into out[i * CHUNK + j].  wc (4 * CHUNK,): work."""
    lv = wc[0:CHUNK]
    R2v = wc[CHUNK:2 * CHUNK]
    Sv = wc[2 * CHUNK:3 * CHUNK]
    dv = wc[3 * CHUNK:4 * CHUNK]
    for j in range(n):
        m = m0 + j
        L2 = L[m] * L[m]
        R1 = legs[m, 0] * legs[m, 0] / L2
        R2 = legs[m, 1] * legs[m, 1] / L2
        R3 = legs[m, 2] * legs[m, 2] / L2
        lv[j] = l[m] / L[m]
        R2v[j] = R2
        Sv[j] = R1 + R2 + R3
        dv[j] = (R3 - R1) ** 2
    _coeffs_lanes(lv, R2v, Sv, dv, out, n)


@njit(cache=True)
def coefficients(L, l, legs, out):
    """Coefficients (N, 13) of N modules, as fk_all computes them (for the tests)."""
    wc = np.empty(4 * CHUNK)
    cb = np.empty(13 * CHUNK)
    for m0 in range(0, L.shape[0], CHUNK):
        n = min(CHUNK, L.shape[0] - m0)
        _chunk_coeffs(L, l, legs, m0, n, wc, cb)
        for j in range(n):
            for i in range(13):
                out[m0 + j, i] = cb[i * CHUNK + j]
