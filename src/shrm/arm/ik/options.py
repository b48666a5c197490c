"""arm_ik's options checked, and what it keeps per arm: the strokes, the compiled arm IK of the
arm's module type and its constants, the options' defaults checked once (:func:`checked_options`)
and the compiled working-branch check (:func:`branch_route`).  Units: lengths m, angles rad."""
import weakref

import numpy as np

from ...argcheck import as_array, check_option
from ...errors import ShrmError
from ...tolerances import (IK_MAX_ITER_DEFAULT, IK_ORIENTATION_TOL_DEFAULT, IK_POSITION_TOL_DEFAULT,
                           IK_SING_TOL_DEFAULT, IK_TOL_FLOOR)

WHERE = "arm_ik"

#: per-arm values kept for the arms of the last calls: {(kind, id(arm)): (weakref to the arm, value)}
_KEPT = {}
_KEPT_ARMS = 64


def _kept(kind, arm, make):
    """make(arm), computed once per arm (frozen) and kind and then kept: a solve in a control
    loop pays for it once.  The callers only read the values."""
    key = (kind, id(arm))
    hit = _KEPT.get(key)
    if hit is not None and hit[0]() is arm:
        return hit[1]
    val = make(arm)
    if len(_KEPT) >= _KEPT_ARMS:
        _KEPT.clear()
    _KEPT[key] = (weakref.ref(arm), val)
    return val


def _arm_constants(arm):
    """(lo, hi (n, dof) m (:func:`_bounds`), unit weights (n,), the mean module size (m)) of an
    arm, kept (:func:`_kept`)."""
    return _kept("constants", arm, lambda a: _bounds(a) + (np.ones(a.n), float(np.mean(a.sizes))))


def _entry(arm, eng):
    """The compiled arm IK that serves the arm under engine ``eng``, or None (the numpy
    reference then solves it): the ``arm_ik`` of its modules' type's kernels
    (:meth:`~shrm.modules.base.ModuleType.kernels`) when every module is of that one type and
    the engine is numba."""
    if eng != "numba":
        return None
    return _kept("entry", arm, _find_entry)[0]


def _find_entry(arm):
    """(the compiled arm IK of the arm's one module type, or None,) (:func:`_entry`)."""
    if len(arm.groups) != 1:
        return (None,)
    kern = arm.modules[0].kernels()
    return (getattr(kern, "arm_ik", None) if kern is not None else None,)


def _compiled_constants(arm, entry):
    """The compiled arm IK's constants of an arm (its ``constants(arm)``), kept."""
    return _kept("compiled", arm, entry.constants)


def branch_route(arm, eng):
    """(the compiled arm IK's ``check_branch``, its constants) when it checks the arm's
    solutions under engine ``eng``: every module of one type, followed from its home pose (no
    ``mode`` or ``pose_hint`` in :attr:`shrm.Arm.working_modes`, so its codes are the type's
    :meth:`~shrm.modules.base.ModuleType.working_mode_codes`); else None.  Kept per arm."""
    entry = _entry(arm, eng)
    if entry is None:
        return None
    return _kept("branch", arm, lambda a: _find_check(a, entry))


def _find_check(arm, entry):
    """(:func:`branch_route`) of an arm whose compiled arm IK is ``entry``."""
    check = getattr(entry, "check_branch", None)
    if check is None or not all(s is None for s in arm.working_modes):
        return None
    return check, _compiled_constants(arm, entry)


def _bounds(arm):
    """Stroke limits lo, hi (n, dof) (m): the arm's strokes, or (0, inf)."""
    b = getattr(arm, "leg_bounds", None)
    if b is None:
        return np.zeros((arm.n, arm.dof)), np.full((arm.n, arm.dof), np.inf)
    b = np.asarray(b, dtype=float)
    return np.ascontiguousarray(b[..., 0]), np.ascontiguousarray(b[..., 1])


def _weights(arm, weights):
    """Per-module weights (n,) of the leg change (1, positive; default 1)."""
    if weights is None:
        return np.ones(arm.n)
    w = as_array(weights, "weights", WHERE, positive=True)
    if w.shape != (arm.n,):
        raise ShrmError(f"{WHERE}: weights must have shape ({arm.n},), one per module, got {w.shape}")
    return np.ascontiguousarray(w)


def checked_options(arm, weights, orientation_weight, tol_position, tol_orientation, max_iter, sing_tol):
    """(lo, hi (n, dof) m, (w (n,), rho m/rad, tol_p m, tol_o rad, max_iter, sing_tol)) of
    arm_ik's options, checked (a ShrmError names a bad one).  The defaults (every option not
    given) are checked once per arm and kept: a control loop does not check them again."""
    if (weights is None and orientation_weight is None and tol_position is None
            and tol_orientation is IK_ORIENTATION_TOL_DEFAULT and max_iter is IK_MAX_ITER_DEFAULT
            and sing_tol is IK_SING_TOL_DEFAULT):
        return _kept("defaults", arm, lambda a: _options(a, None, None, None, IK_ORIENTATION_TOL_DEFAULT,
                                                         IK_MAX_ITER_DEFAULT, IK_SING_TOL_DEFAULT))
    return _options(arm, weights, orientation_weight, tol_position, tol_orientation, max_iter, sing_tol)


def _options(arm, weights, orientation_weight, tol_position, tol_orientation, max_iter, sing_tol):
    """:func:`checked_options`, every time."""
    lo, hi, ones, size = _arm_constants(arm)
    w = ones if weights is None else _weights(arm, weights)
    rho = size if orientation_weight is None else check_option(orientation_weight, "orientation_weight", WHERE,
                                                               positive=True)
    tol_p = IK_POSITION_TOL_DEFAULT * size if tol_position is None else check_option(
        tol_position, "tol_position", WHERE, positive=True)
    tol_o = check_option(tol_orientation, "tol_orientation", WHERE, positive=True)
    _check_tolerances(arm, tol_p, tol_o, size)
    max_iter = check_option(max_iter, "max_iter", WHERE, integer=True, minimum=0)
    sing_tol = check_option(sing_tol, "sing_tol", WHERE, minimum=0.0)
    return lo, hi, (w, rho, tol_p, tol_o, max_iter, sing_tol)


def _check_tolerances(arm, tol_p, tol_o, size):
    """A ShrmError for tolerances below the rounding of the end pose (IK_TOL_FLOOR)."""
    floor_p, floor_o = IK_TOL_FLOOR * arm.n * size, IK_TOL_FLOOR * arm.n
    if tol_p < floor_p:
        raise ShrmError(f"{WHERE}: tol_position = {tol_p:.3g} m is below the rounding of this arm's end position "
                        f"({floor_p:.3g} m for {arm.n} modules of mean size {size:.3g} m); give at least that")
    if tol_o < floor_o:
        raise ShrmError(f"{WHERE}: tol_orientation = {tol_o:.3g} rad is below the rounding of this arm's end rotation "
                        f"({floor_o:.3g} rad for {arm.n} modules); give at least that")
