"""Compiled back-substitution of a real root Z to its six candidate poses (Eqs. 7a-7b): the
shared formulas of ``candidates.py``, compiled, and the loops of a module's jobs around them.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ....numerics._kernels.bind import compiled
from ..candidates import _beta_branch_cs, candidate_residual_cs, candidates_cs
from ..polynomial import start_z_cs
from .legs import _legs_sq, _residual_sq
from .workspace import CV

#: both beta branches of a root (division by zero gives inf: Eq. 7a's denominator may vanish)
_candidates = compiled(candidates_cs, inline="always",
                       _beta_branch_cs=compiled(_beta_branch_cs, inline="always"))
#: a candidate's normalised (cos lambda, sin lambda) and its leg residual (inlined: SIMD loop)
_candidate_residual = compiled(candidate_residual_cs, inline="always", legs_squared_cs=_legs_sq,
                               residual_sq_cs=_residual_sq)
#: the Z a tried root's candidates come from (polynomial.start_z_cs)
_start_z = compiled(start_z_cs, inline="always")


@njit(cache=True)
def _job_candidates(L, l, r1, r2, r3, Z, q, cz, cv, oz=0, ov=0):
    """The six candidates of job q (one real root Z, m), in the order of candidates.py (branch
    +1 with lambda from Eq. 7a, +sqrt, -sqrt, then branch -1), before the normalisation of
    (cos lambda, sin lambda) (_candidate_residuals): candidate 6 q + k into cz[oz + 6 q + k] (Z)
    and cv[ov + i * CV + 6 q + k] (i = 0..3: cos beta, sin beta, the unnormalised cos lambda,
    sin lambda).  The offsets let cz and cv be slots of one workspace array: no view is made."""
    cp, sp, clp, slap, slbp, cm, sm, clm, slam, slbm = _candidates(L, l, r1, r2, r3, Z)
    for bi in range(2):
        c = cp if bi == 0 else cm
        s = sp if bi == 0 else sm
        cl = clp if bi == 0 else clm
        sla = slap if bi == 0 else slam
        slb = slbp if bi == 0 else slbm
        for j in range(3):
            k = 6 * q + 3 * bi + j
            cz[oz + k] = Z
            cv[ov + k] = c
            cv[ov + CV + k] = s
            cv[ov + 2 * CV + k] = cl
            cv[ov + 3 * CV + k] = sla if j == 0 else (slb if j == 1 else -slb)


@njit(cache=True, error_model="numpy")
def _candidate_residuals(L, l, r1, r2, r3, cz, cv, nc, oz=0, ov=0):
    """Normalise (cos lambda, sin lambda) of candidates 0 .. nc - 1 and put their leg residuals
    into cv[ov + 4 * CV + k] (offsets oz, ov as in _job_candidates); one loop that vectorises
    (no branches, constant row offsets, unsigned indices)."""
    z0 = np.uint64(oz)
    v0 = np.uint64(ov)
    for k in range(np.uint64(nc)):
        ccl, csl, res = _candidate_residual(L, l, r1, r2, r3, cz[z0 + k], cv[v0 + k], cv[v0 + np.uint64(CV) + k],
                                            cv[v0 + np.uint64(2 * CV) + k], cv[v0 + np.uint64(3 * CV) + k])
        cv[v0 + np.uint64(2 * CV) + k] = ccl
        cv[v0 + np.uint64(3 * CV) + k] = csl
        cv[v0 + np.uint64(4 * CV) + k] = res
