"""The result of whole-arm inverse kinematics (:func:`shrm.arm_ik`) and its status codes."""
import dataclasses
from dataclasses import dataclass

import numpy as np

#: the target is reached within both tolerances
OK = 0
#: the error stopped decreasing with no leg held at a stroke limit: the target lies beyond what
#: the modules reach from this start (the result is the closest pose found; its distance is
#: ``position_error`` / ``orientation_error``)
UNREACHABLE = 1
#: the error stopped decreasing (or still crept down at the iteration cap) because legs held at
#: their stroke limits block it (``at_limit`` says which legs are at a limit); the result is the
#: closest pose found within the strokes
AT_LIMIT = 2
#: every step that would reduce the error takes a module below the singularity threshold
#: (``singular_module``, and ``sigma_min`` of the step that was refused)
SINGULAR = 3
#: the iteration cap was reached while the error was still decreasing, no leg at a limit blocking it
MAX_ITER = 4
#: the target is reached within both tolerances, but some module's pose is not its working mode
#: at the result's legs (the mode ``shrm solve`` gives there: :mod:`shrm.arm.branch`), or that
#: mode is not defined there; ``other_branch`` names the modules, and their poses as pose hints
#: reproduce the result (docs/ik.md, "Working branch")
OTHER_BRANCH = 5
#: internal: the start poses given do not track to the start legs (arm_ik raises a ShrmError)
START_FAILED = -1
#: name of each status code
STATUS_NAMES = {OK: "ok", UNREACHABLE: "unreachable", AT_LIMIT: "at_limit", SINGULAR: "singular",
                MAX_ITER: "max_iter", OTHER_BRANCH: "other_branch"}


@dataclass(frozen=True)
class ArmIK:
    """Inverse kinematics of an arm of n modules for targets of batch shape (...).

    Attributes
    ----------
    legs : ndarray, shape (..., n, dof)
        Leg lengths (m), within the strokes (:attr:`shrm.Arm.leg_bounds`).
    poses : ndarray, shape (..., n, dof)
        Each module's pose at those legs, on the branch it started on (each module in its base
        frame m_i0; the coordinates the type names in ``pose_names`` and ``pose_units``).
    end_pose : ndarray, shape (..., 4, 4)
        m_n1 -> m_10 at those poses (arm FK): rotation R(m_10 <- m_n1), end point o_n (m).
    position_error : ndarray, shape (...)
        |p_target - o_n| (m).
    orientation_error : ndarray, shape (...)
        Angle of R_target R_end^T (rad); 0 for position targets.
    iterations : ndarray, int, shape (...)
        Accepted Gauss-Newton steps.
    status : ndarray, int8, shape (...)
        :data:`OK`, :data:`UNREACHABLE`, :data:`AT_LIMIT`, :data:`SINGULAR`, :data:`MAX_ITER` or
        :data:`OTHER_BRANCH` (:data:`STATUS_NAMES`).
    at_limit : ndarray, bool, shape (..., n, dof)
        Legs at a stroke limit in the result.
    singular_module : ndarray, int, shape (...)
        With SINGULAR: the module (0-based) that a refused step took below the threshold; -1
        otherwise.
    sigma_min : ndarray, shape (..., n)
        Each module's sigma_min (pure number, :meth:`~shrm.modules.base.ModuleType.sigma_min`; NaN for a
        type without one) at the result.
    refused_sigma_min : ndarray, shape (...)
        With SINGULAR: the sigma_min the refused step would have given singular_module; NaN
        otherwise.
    restarted : ndarray, bool, shape (...)
        The targets whose result comes from a restart (``restart``: a solve from the middle of
        the strokes or from a quasi-random start), not from the start legs given.
    engine : str
        The engine that made it, ``"numba"`` or ``"numpy"``.
    other_branch : ndarray, bool, shape (..., n)
        With ``branch="working"``: the modules of a reached target (status OK or OTHER_BRANCH)
        whose pose is not their working mode at the result's legs; all False otherwise.
    branch : str
        ``"working"`` (OK means every module in its working mode) or ``"tracked"`` (OK means
        the target is reached on the branches tracked from the start poses).
    """

    legs: np.ndarray
    poses: np.ndarray
    end_pose: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    iterations: np.ndarray
    status: np.ndarray
    at_limit: np.ndarray
    singular_module: np.ndarray
    sigma_min: np.ndarray
    refused_sigma_min: np.ndarray
    restarted: np.ndarray
    engine: str = "numpy"
    other_branch: np.ndarray = None
    branch: str = "working"

    @property
    def ok(self):
        """(...) bool: the targets reached (status OK)."""
        return self.status == OK

    def __getattr__(self, name):
        """A field of a result made by :func:`lazy_result`, reshaped to the batch shape on first
        access (then kept)."""
        pending = self.__dict__.get("_pending")
        if pending is None or name not in pending:
            raise AttributeError(f"'{type(self).__name__}' object has no attribute '{name}'")
        flat, tail = pending[name]
        return self.__dict__.setdefault(name, flat.reshape(self.__dict__["_shape"] + tail))

    def status_names(self):
        """The status of every target as its name, an array of str of shape (...)."""
        names = np.array([STATUS_NAMES[k] for k in sorted(STATUS_NAMES)])
        return names[self.status]


def lazy_result(shape, fields, engine, branch):
    """An :class:`ArmIK` of batch shape ``shape`` whose array fields are the arrays of
    ``fields`` ({name: (array (T, ...), the field's shape after the batch's)}), reshaped on
    first access: a caller that reads a few fields does not pay for the others."""
    out = object.__new__(ArmIK)
    out.__dict__.update(_shape=shape, _pending=fields, engine=engine, branch=branch)
    for name in _DEFAULTED.intersection(fields):  # (a class attribute: __getattr__ would not see it)
        flat, tail = fields[name]
        out.__dict__[name] = flat.reshape(shape + tail)
    return out


#: the fields with a default (class attributes of ArmIK)
_DEFAULTED = frozenset(f.name for f in dataclasses.fields(ArmIK) if f.default is not dataclasses.MISSING)
