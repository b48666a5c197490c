"""The result of :func:`.solve.fk_all`: all forward solutions of 6-UPS modules and their flags."""
import dataclasses

import numpy as np

from .... import __version__
from ..tolerances import (
    HEXAPOD_FK_DISTINCT_TOL,
    HEXAPOD_FK_INFINITY_TOL,
    HEXAPOD_FK_LEG_RTOL,
    HEXAPOD_FK_REAL_TOL,
    HEXAPOD_FK_REAL_TRY_TOL,
    HEXAPOD_FK_SINGULAR_RCOND,
)

#: the generic number of forward solutions (Raghavan 1993; Ronga & Vust 1995)
N_SOLUTIONS = 40
#: status of a solution slot: a regular end point; a path that went to infinity (e.e -> 0, no
#: finite pose); a singular end point (a multiple solution, or a path that stalled near t = 1);
#: a failed path; an empty slot (fewer distinct solutions than 40)
REGULAR, AT_INFINITY, SINGULAR, FAILED, MISSING = 0, 1, 2, 3, 4
STATUS_NAMES = ("regular", "at infinity", "singular", "failed", "missing")


@dataclasses.dataclass(frozen=True)
class HexapodFkAll:
    """All forward solutions of 6-UPS modules, shape (...) of the broadcast input.

    Attributes
    ----------
    quaternion : ndarray, shape (..., 40, 4), complex
        Rotation quaternions (w, x, y, z) of the 40 solutions, q.q = 1 (bilinear), sign-fixed
        (real part of the first component with one positive); NaN at infinity and in empty slots.
        Real solutions come first.
    position : ndarray, shape (..., 40, 3), complex
        p, m, frame m_i0 (x_i0 = R(q) x_i1 + p).
    study : ndarray, shape (..., 40, 8), complex
        Study parameters (e, g) of the centred, scaled platform (docs/hexapod-fk.md), e.e = 1.
    status : ndarray, shape (..., 40), int8
        :data:`REGULAR`, :data:`AT_INFINITY`, :data:`SINGULAR`, :data:`FAILED`, :data:`MISSING`.
    is_real : ndarray, shape (..., 40), bool
        A real pose, polished until every leg reproduces to HEXAPOD_FK_LEG_RTOL relative.
    real_quaternion, real_position : ndarray, shape (..., 40, 4) and (..., 40, 3), float
        The polished real poses (unit quaternion, w > 0; p in m, m_i0); NaN where not tried.
    leg_error : ndarray, shape (..., 40)
        max_j |r_j(pose) - legs_j| / legs_j of the polished pose (NaN where not tried).
    uncertain_solution : ndarray, shape (..., 40), bool
        The slot's realness or multiplicity is in doubt: a near-real pair, a singular end point,
        a real candidate that did not polish, two candidates that polished to one pose.
    complete : ndarray, shape (...), bool
        Every path ended (regular, at infinity or singular) and no path jumped, or 40 distinct
        regular solutions were found: the slots hold all solutions.
    attempts, steps : ndarray, shape (...), int
        Tracking attempts (gammas) and the homotopy steps of all of them.
    info : dict
        How the result was made: method, engine, tolerances, version.
    """
    quaternion: np.ndarray
    position: np.ndarray
    study: np.ndarray
    status: np.ndarray
    is_real: np.ndarray
    real_quaternion: np.ndarray
    real_position: np.ndarray
    leg_error: np.ndarray
    uncertain_solution: np.ndarray
    complete: np.ndarray
    attempts: np.ndarray
    steps: np.ndarray
    info: dict = dataclasses.field(default_factory=dict)

    @property
    def n_real(self):
        """Number of real solutions (...), int."""
        return self.is_real.sum(axis=-1)

    @property
    def n_finite(self):
        """Number of distinct finite solutions (regular or singular end points) (...), int."""
        return ((self.status == REGULAR) | (self.status == SINGULAR)).sum(axis=-1)

    @property
    def n_at_infinity(self):
        """Number of paths that went to infinity (...), int."""
        return (self.status == AT_INFINITY).sum(axis=-1)

    @property
    def uncertain(self):
        """Some solution or the count is in doubt (...), bool."""
        return self.uncertain_solution.any(axis=-1) | ~self.complete | (self.status == FAILED).any(axis=-1)

    @classmethod
    def stack(cls, parts, shape, engine="numba"):
        """Stack per-platform dicts (:func:`.solve._platform`) into a result of leading ``shape``."""
        fields = [f.name for f in dataclasses.fields(cls) if f.name != "info"]
        if len(parts) == 1:
            arrays = {k: np.asarray(parts[0][k])[None] for k in fields}
        else:
            arrays = {k: np.stack([np.asarray(d[k]) for d in parts]) for k in fields}
        arrays = {k: v.reshape(tuple(shape) + v.shape[1:]) for k, v in arrays.items()}
        return cls(**arrays, info=_info(engine))


def _info(engine):
    return dict(method="parameter homotopy, Study parameters, stored generic start system", engine=engine,
                version=__version__, n_solutions=N_SOLUTIONS,
                tolerances=dict(HEXAPOD_FK_LEG_RTOL=HEXAPOD_FK_LEG_RTOL, HEXAPOD_FK_REAL_TOL=HEXAPOD_FK_REAL_TOL,
                                HEXAPOD_FK_REAL_TRY_TOL=HEXAPOD_FK_REAL_TRY_TOL,
                                HEXAPOD_FK_INFINITY_TOL=HEXAPOD_FK_INFINITY_TOL,
                                HEXAPOD_FK_DISTINCT_TOL=HEXAPOD_FK_DISTINCT_TOL,
                                HEXAPOD_FK_SINGULAR_RCOND=HEXAPOD_FK_SINGULAR_RCOND))
