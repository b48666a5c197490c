"""The fast route's whole null-space iteration in one compiled call (:func:`iterate`), the twin
of :func:`shrm.arm.redundancy.fast.iterate` (the same steps, tests and halvings; module
docstring there) for a type whose frames are compiled: ``frames`` and ``rates`` are the type's
``arm_frames`` and ``local_rates`` as first-class functions of fixed signatures
(:func:`run_iterate`, :mod:`shrm.numerics._kernels.first_class`), so this kernel is compiled
once and cached for every type (a closure or a dispatcher argument would put a per-process
identity into numba's cache key and compile it in every process).

A trial's cheap tests (strokes, determinants, a lower objective) run before its clearances
are computed; the order of the tests does not change which trial is accepted.
"""
import numpy as np
from numba import njit

from ....tolerances import REDUNDANCY_HALVINGS, REDUNDANCY_FAST_REL_IMPROVEMENT, REDUNDANCY_STEP_MAX, SCENE_NORM_FLOOR
from .trial import MARGIN, PAIRS, dets, dmin, legs_kept, merit, penalty, project, qp_direction, qp_scale, rescan, state

_compiled = {}


def run_iterate(frames, rates, args):
    """:func:`iterate` (``frames``, ``rates``: the type's arm_frames and local_rates
    dispatchers, or :func:`.kinematics.no_local_rates`, passed as first-class functions:
    :mod:`shrm.numerics._kernels.first_class`) on ``args`` (its other arguments), compiled for
    their types; numba's disk cache serves every process, the machine code not depending on
    which type's functions it calls."""
    from ....numerics._kernels.first_class import FRAMES_SIGNATURE, RATES_SIGNATURE, call_with_functions

    return call_with_functions(iterate.py_func, _compiled, ((frames, FRAMES_SIGNATURE), (rates, RATES_SIGNATURE)),
                               args)


@njit(cache=True)
def _record(k, q, scr, run, pairs, Qp, Rp, Dp, Ep):
    """Path entry k: poses, legs, clearances and end pose (m_n1 -> m_10) of the state in ``scr``
    (the frames in ``run`` are its own)."""
    n = q.shape[0]
    Qp[k], Rp[k] = q, scr[4]
    if pairs:
        Dp[k] = scr[12]
    Ep[k] = run[4][0, n - 1]


@njit(cache=True)
def _trial(frames, rates, qt, run, lay, tri, prm, clear, now, det0, d):
    """(accepted, figure, rows) of the trial from poses qt (re-projected in place into ``tri``)."""
    code = project(frames, rates, qt, run, lay, tri, prm)
    if code == 0 or not legs_kept(run, tri, det0, d):
        return False, 0.0, 0
    pairs = prm[PAIRS] > 0
    new = 0.0
    if not clear:
        new = merit(run, tri[4])
        if not new < now:
            return False, new, 0
    count = rescan(run, lay, tri, prm)
    if clear:
        new = penalty(tri[12], prm[MARGIN], pairs)
    elif dmin(tri[12], pairs) < prm[MARGIN]:
        return False, new, count
    return new < now, new, count


@njit(cache=True)
def iterate(frames, rates, q0, run, lay, cur, tri, prm, max_iter, Qp, Rp, Dp, Ep):
    """The accepted states from the plain solve's poses q0 (n, dof) into Qp, Rp (max_iter + 1,
    n, dof), Dp (max_iter + 1, Np), Ep (max_iter + 1, 4, 4) (:func:`_record`); returns their
    count (the plain solve's first).  ``cur``, ``tri``: two :data:`.evaluate.SCRATCH` tuples."""
    pairs = prm[PAIRS] > 0
    q = q0.copy()
    count = state(frames, rates, q, run, lay, cur, prm, True)
    n = q.shape[0]
    det0, d = np.empty(n), np.empty(n)
    dets(cur[5], run[7], det0)
    _record(0, q, cur, run, pairs, Qp, Rp, Dp, Ep)
    floor = REDUNDANCY_STEP_MAX * 0.5 ** REDUNDANCY_HALVINGS
    trust, k, dq = REDUNDANCY_STEP_MAX, 1, run[17]
    for _ in range(max_iter):
        clear = dmin(cur[12], pairs) < prm[MARGIN]
        if not clear and run[11].shape[0] == 0:
            break
        now = penalty(cur[12], prm[MARGIN], pairs) if clear else merit(run, cur[4])
        found = False
        big = qp_direction(run, cur, count, prm, clear) if trust >= floor else 0.0
        while trust >= floor:
            qp_scale(run, big, trust)
            qt = q + dq.reshape(q.shape)
            ok, new, tcount = _trial(frames, rates, qt, run, lay, tri, prm, clear, now, det0, d)
            if ok:
                found = True
                break
            trust *= 0.5
        if not found:
            break
        cur, tri = tri, cur
        q, count = qt, tcount
        _record(k, q, cur, run, pairs, Qp, Rp, Dp, Ep)
        k += 1
        trust = min(2.0 * trust, REDUNDANCY_STEP_MAX)
        if not clear and (now - new) / max(abs(now), SCENE_NORM_FLOOR) < REDUNDANCY_FAST_REL_IMPROVEMENT:
            break
    return k
