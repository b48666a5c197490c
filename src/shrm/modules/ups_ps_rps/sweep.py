"""The compiled route of the sweep evaluator (:func:`shrm.sweep.evaluator.evaluate`) for arms of
2-UPS/PS+RPS modules (:meth:`UpsPsRps.sweep_route <shrm.modules.base.ModuleType.sweep_route>`):
working modes from the tables of :mod:`.sweep_table` (the continuation from home where the
table's rules do not hold), then one compiled kernel per sample for the end pose, sigma_min,
cond and the end stiffness (:mod:`._kernels.sweep`).  Same definitions, statuses and NaN rules
as the generic route (:mod:`shrm.sweep.evaluator`); the values agree with it to rounding
(tests/test_sweep_fast.py).

Imported only with the compiled engine (extra ``fast``).  Frames and units:
:mod:`shrm.sweep.evaluator`.
"""
import numpy as np

from ...sweep.evaluator import OK, SINGULAR_JACOBIAN, ArmSamples, first_failure, module_modes, reference_statics
from . import _kernels as mod_kern
from ._kernels import sweep as kern
from .module import UpsPsRps
from .scale import size_exponents
from .sweep_table import arm_tables


def _stacked(tables):
    """The distinct tables of the modules as the kernel's arrays: (tix (n,), lo, hi, step (T, 3),
    k, data (T, k**3, NODE_WIDTH), cell_sign (T, (k-1)**3))."""
    uniq, tix = [], []
    for t in tables:
        j = next((i for i, u in enumerate(uniq) if u is t), None)
        if j is None:
            uniq.append(t)
            j = len(uniq) - 1
        tix.append(j)
    return (np.array(tix, dtype=np.int64), np.array([t.lo for t in uniq]), np.array([t.hi for t in uniq]),
            np.array([t.step for t in uniq]), int(uniq[0].nodes), np.ascontiguousarray([t.data for t in uniq]),
            np.ascontiguousarray([t.cell_sign for t in uniq]))


def table_modes(arm, legs, L, l, box):
    """Working modes of every module: the table's where its rules hold, else the continuation.

    Parameters
    ----------
    arm : Arm                of n 2-UPS/PS+RPS modules, L in the unit band
    legs : (N, n, 3)         leg lengths (m)
    L, l : (n,)              circumradii (m)
    box : (leg_min, leg_max) each (n, 3) (m)

    Returns
    -------
    poses : (N, n, 3)        working poses (NaN for every module of a sample that is not OK)
    cs : (N, n, 4)           their (cos beta, sin beta, cos lambda, sin lambda)
    sigma : (N, n)           sigma_min at them (NaN where the sample is not OK)
    status : (N,) int8       OK, SINGULAR_PATH or NO_HOME
    from_table : (N, n) bool the modules whose pose came from the table
    """
    N, n = legs.shape[:2]
    tix, lo, hi, step, k, data, sign = _stacked(arm_tables(arm, *box))
    poses, cs, sigma = np.empty((N, n, 3)), np.empty((N, n, 4)), np.empty((N, n))
    from_table = np.empty((N, n), dtype=bool)
    legs = np.ascontiguousarray(legs)
    kern.table_poses(L, l, legs, tix, lo, hi, step, k, data, sign, poses, cs, sigma, from_table)
    code = np.full((N, n), OK, dtype=np.int8)
    s, i = np.nonzero(~from_table)
    if s.size:
        p, code[s, i] = module_modes(UpsPsRps(L[i], l[i]), legs[s, i], "numba")
        c4, sg = np.empty((len(s), 4)), np.empty(len(s))
        mod_kern.leg_regularity(L[i], l[i], np.ascontiguousarray(p), sg, np.empty(len(s)), c4)
        poses[s, i], cs[s, i], sigma[s, i] = p, c4, sg
    status = first_failure(code)
    bad = status != OK
    poses[bad], cs[bad], sigma[bad] = np.nan, np.nan, np.nan
    return poses, cs, sigma, status, from_table


def evaluate_compiled(arm, legs, wrench, box, stiffness, cond_max):
    """The route of :meth:`~shrm.modules.base.ModuleType.sweep_route`: :func:`evaluate_table` of an
    arm of 2-UPS/PS+RPS modules, or None (the generic route runs) where a module's L is out of
    the unit band (:mod:`.scale`)."""
    L = np.array([float(m.L) for m in arm.modules])
    if size_exponents(L) is not None:
        return None
    l = np.array([float(m.l) for m in arm.modules])
    return evaluate_table(arm, legs, wrench, L, l, box, stiffness, cond_max)


def evaluate_table(arm, legs, wrench, L, l, box, stiffness, cond_max):
    """:func:`~.evaluator.evaluate` by the compiled route (checked arrays; ``cond_max`` the bound
    of SINGULAR_JACOBIAN).  Samples whose statics the kernel cannot finish (a spring stiffness,
    C or K not finite or positive) go through the arm functions, which raise what they raise."""
    N, n = legs.shape[:2]
    poses, cs, sigma, status, _ = table_modes(arm, legs, L, l, box)
    ok = status == OK
    end_p, end_R = np.full((N, 3), np.nan), np.full((N, 3, 3), np.nan)
    out = dict(cond=np.full(N, np.nan), k_trans_min=np.full(N, np.nan), k_rot_min=np.full(N, np.nan),
               deformation=np.full((N, 6), np.nan))
    ang = np.array(arm.twist_angles)
    if not stiffness:
        kern.arm_kinematics(poses, cs, ok, np.cos(ang), np.sin(ang), end_p, end_R)
    else:
        ES = np.array([m["E"] * m["S"] for m in arm.materials])
        EI = np.array([m["EI"] for m in arm.materials])
        code = np.full(N, -1, dtype=np.int8)
        kern.arm_stiffness(poses, cs, legs, ok, L, l, np.cos(ang), np.sin(ang), ES, EI, wrench, float(cond_max),
                           end_p, end_R, out["cond"], out["k_trans_min"], out["k_rot_min"], out["deformation"], code)
        status[code == kern.STATICS_SINGULAR] = SINGULAR_JACOBIAN
        refer = np.flatnonzero(code == kern.STATICS_REFER)
        if refer.size:
            reference_statics(arm, legs, poses, wrench, refer, status, out, "numba")
    return ArmSamples(poses=poses, status=status, end_position=end_p, end_rotation=end_R, sigma_min=sigma,
                      engine="numba", route="table", **out)


__all__ = ["evaluate_compiled", "evaluate_table", "table_modes"]
