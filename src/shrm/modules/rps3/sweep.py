"""The compiled route of the sweep evaluator (:func:`shrm.sweep.evaluator.evaluate`) for arms of
3-RPS modules (:meth:`Rps3.sweep_route <shrm.modules.base.ModuleType.sweep_route>`): working
modes from the tables of :mod:`.sweep_table` (the compiled continuation from home where the
table's rules do not hold), then one compiled kernel per sample for the frames of the chain,
the end pose, cond and the end stiffness (:mod:`._sweep.arm`).  Same definitions, statuses and
NaN rules as the generic route (:mod:`shrm.sweep.evaluator`); the values agree with it to
rounding (tests/test_rps3_sweep.py).

Imported only with the compiled engine (extra ``fast``).  Frames and units:
:mod:`shrm.sweep.evaluator`.
"""
import numpy as np

from ...numerics.units import size_exponents
from ...sweep.evaluator import OK, SINGULAR_JACOBIAN, ArmSamples, reference_statics
from ..ups_ps_rps.sweep import _stacked
from .sweep_table import arm_tables, home_modes, track_tol


def table_modes(arm, legs, L, l, box):
    """Working modes of every module: the table's where its rules hold, else the continuation.

    Parameters
    ----------
    arm : Arm                of n 3-RPS modules
    legs : (N, n, 3)         leg lengths (m)
    L, l : (n,)              circumradii (m)
    box : (leg_min, leg_max) each (n, 3) (m)

    Returns
    -------
    poses : (N, n, 3)        working poses (NaN for every module of a sample that is not OK)
    sigma : (N, n)           sigma_min at them (NaN where the sample is not OK)
    status : (N,) int8       OK, SINGULAR_PATH or NO_HOME
    from_table : (N, n) bool the modules whose pose came from the table
    """
    from ._sweep.modes import table_poses

    N, n = legs.shape[:2]
    tix, lo, hi, step, k, data, sign = _stacked(arm_tables(arm, *box))
    poses, sigma = np.empty((N, n, 3)), np.empty((N, n))
    from_table = np.empty((N, n), dtype=bool)
    legs = np.ascontiguousarray(legs)
    table_poses(L, l, track_tol(L), legs, tix, lo, hi, step, k, data, sign, poses, sigma, from_table)
    status = np.full(N, OK, dtype=np.int8)
    for i in range(n):  # module by module: a sample stops at its first failing module (its status)
        s = np.flatnonzero(~from_table[:, i] & (status == OK))
        if s.size:
            poses[s, i], sigma[s, i], code = home_modes(L[i], l[i], legs[s, i])
            status[s] = code
    bad = status != OK
    poses[bad], sigma[bad] = np.nan, np.nan
    return poses, sigma, status, from_table


def evaluate_compiled(arm, legs, wrench, box, stiffness, cond_max):
    """The route of :meth:`~shrm.modules.base.ModuleType.sweep_route`: :func:`evaluate_table` of an
    arm of 3-RPS modules, or None (the generic route runs) where a module's size is out of the
    unit band (:func:`shrm.numerics.units.size_exponents`: the generic route measures its
    Jacobian in its own units)."""
    L = np.array([float(m.L) for m in arm.modules])
    if size_exponents(L) is not None:
        return None
    l = np.array([float(m.l) for m in arm.modules])
    return evaluate_table(arm, legs, wrench, L, l, box, stiffness, cond_max)


def evaluate_table(arm, legs, wrench, L, l, box, stiffness, cond_max):
    """:func:`~shrm.sweep.evaluator.evaluate` by the compiled route (checked arrays; ``cond_max``
    the bound of SINGULAR_JACOBIAN).  Samples whose statics the kernel cannot finish (a spring
    stiffness, C or K not finite or positive) go through the arm functions, which raise what
    they raise."""
    from ._sweep import arm as kern

    N, n = legs.shape[:2]
    poses, sigma, status, _ = table_modes(arm, legs, L, l, box)
    ok = status == OK
    end_p, end_R = np.full((N, 3), np.nan), np.full((N, 3, 3), np.nan)
    out = dict(cond=np.full(N, np.nan), k_trans_min=np.full(N, np.nan), k_rot_min=np.full(N, np.nan),
               deformation=np.full((N, 6), np.nan))
    ang = np.array(arm.twist_angles)
    if not stiffness:
        kern.arm_kinematics(L, l, poses, ok, np.cos(ang), np.sin(ang), end_p, end_R)
    else:
        ES = np.array([m["E"] * m["S"] for m in arm.materials])
        EI = np.array([m["EI"] for m in arm.materials], dtype=float)
        code = np.full(N, -1, dtype=np.int8)
        kern.arm_stiffness(L, l, poses, legs, ok, np.cos(ang), np.sin(ang), ES, EI, wrench, float(cond_max),
                           end_p, end_R, out["cond"], out["k_trans_min"], out["k_rot_min"], out["deformation"], code)
        status[code == kern.STATICS_SINGULAR] = SINGULAR_JACOBIAN
        refer = np.flatnonzero(code == kern.STATICS_REFER)
        if refer.size:
            reference_statics(arm, legs, poses, wrench, refer, status, out, "numba")
    return ArmSamples(poses=poses, status=status, end_position=end_p, end_rotation=end_R, sigma_min=sigma,
                      engine="numba", route="table", **out)


__all__ = ["evaluate_compiled", "evaluate_table", "table_modes"]
