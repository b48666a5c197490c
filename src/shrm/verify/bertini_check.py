"""Every module's assembly modes checked with Bertini 2 (homotopy continuation).

Method
    1. Write the module's three leg equations as polynomials (paper Eqs. 6-7, the squared leg
       lengths expanded from Eq. 5 with the geometry of :mod:`shrm.conventions`) in five
       unknowns x = (z, cb, sb, cl, sl): z = Z/L, cb, sb = cos, sin beta and cl, sl = cos,
       sin lambda, with cb**2 + sb**2 = 1 and cl**2 + sl**2 = 1 (:func:`leg_polynomials`).
       Legs 1 and 3 enter as their half sum (degree 2) and half difference (degree 3), so the
       total degree is 2 * 3 * 2 * 2 * 2 = 48.  Every coefficient is exact: the config's
       doubles as rationals, sqrt(3) as Bertini's own square root.
    2. Solve with Bertini's ``ZeroDimSolver`` (adaptive precision, power-series endgame,
       total-degree start system: 48 paths).  Its records directory is switched off and
       everything it writes on stdout/stderr is captured (:class:`BertiniModes` ``.log``).
    3. Keep the finite solutions whose imaginary parts are at most
       ``shrm.tolerances.BERTINI_IMAG_TOL`` relative to their size; each gives a mode
       (Z, beta, lambda) = (L z, atan2(sb, cb), atan2(sl, cl)).
    4. Compare with shrm's modes (:func:`shrm.module_fk_all`, as solved by
       :func:`shrm.solve_arm`): the counts must be equal and every mode of either set must
       have one of the other within the pose bound (:func:`compare_modes`).

shrm's FK solver is not used; only the geometry and, in the tests, its closed-form IK.
Units: SI and radians (:mod:`shrm.conventions`).
"""
import contextlib
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..conventions import SQRT3
from ..numerics.angles import angle_gap
from ..tolerances import BERTINI_IMAG_TOL
from ._engines import import_bertini
from ._quiet import engine_output

#: Bertini's endgame codes of the paths that diverged (solutions at infinity), not failures
DIVERGED = ("GoingToInfinity", "SecurityMaxNormReached")


def leg_polynomials(x, L, l, legs, coef=float, sqrt3=None):
    """The five polynomials of a module's forward kinematics (paper Eqs. 6-7, over L**2).

    With z = Z/L, rho = l/L and q_j = r_j/L (pure numbers), the squared legs of
    :func:`shrm.modules.ups_ps_rps.ik.legs_squared_cs` over L**2 are
    common +- odd (legs 1, 3) and leg2, where

    - common = 1 + rho**2 + z**2 - rho cb / 2 - 3 rho cl / 2 - z rho sb
    - odd = sqrt(3) (rho sb sl / 2 - z rho sl cb)
    - leg2 = 1 + rho**2 + z**2 - 2 rho cb + 2 z rho sb

    Parameters
    ----------
    x : sequence of 5 numbers or Bertini variables
        (z, cb, sb, cl, sl): Z/L, cos beta, sin beta, cos lambda, sin lambda (pure numbers).
    L, l : float
        Base and platform circumradii (m).
    legs : sequence of 3 float
        Leg lengths (r1, r2, r3) (m).
    coef : callable
        Turns an exact rational (a ``fractions.Fraction``) into a coefficient: ``float`` to
        evaluate numbers, a Bertini coefficient to build expressions.
    sqrt3 : number or Bertini node, optional
        sqrt(3) in the arithmetic of x (default: the float).

    Returns
    -------
    polys : tuple of 5
        (common - (q1**2 + q3**2)/2, odd - (q1**2 - q3**2)/2, leg2 - q2**2, cb**2 + sb**2 - 1,
        cl**2 + sl**2 - 1): all zero at an assembly mode (pure numbers).
    """
    z, cb, sb, cl, sl = x
    if sqrt3 is None:
        sqrt3 = SQRT3
    Lq = Fraction(L)
    rho = Fraction(l) / Lq
    q1, q2, q3 = (Fraction(r) / Lq for r in legs)
    half = Fraction(1, 2)
    base = coef(1 + rho * rho)
    common = (base + z * z - coef(half * rho) * cb - coef(3 * half * rho) * cl - coef(rho) * z * sb
              - coef(half * (q1 * q1 + q3 * q3)))
    odd = sqrt3 * (coef(half * rho) * sb * sl - coef(rho) * z * sl * cb) - coef(half * (q1 * q1 - q3 * q3))
    leg2 = base + z * z - coef(2 * rho) * cb + coef(2 * rho) * z * sb - coef(q2 * q2)
    one = coef(Fraction(1))
    return common, odd, leg2, cb * cb + sb * sb - one, cl * cl + sl * sl - one


@dataclass(frozen=True)
class BertiniModes:
    """The real assembly modes of one module found by Bertini.

    poses : (m, 3)       (Z m, beta rad, lambda rad), sorted by Z
    imag : (m,)          their relative imaginary parts (pure number, see BERTINI_IMAG_TOL)
    paths : int          paths tracked (48, the total degree)
    finite : int         finite solutions, real or complex (24 for a generic module)
    failed : int         paths that neither converged nor diverged
    seconds : float      wall time of the solve (s)
    log : str            what Bertini wrote on stdout and stderr (captured)
    """

    poses: np.ndarray
    imag: np.ndarray
    paths: int
    finite: int
    failed: int
    seconds: float
    log: str


@contextlib.contextmanager
def _quiet(bertini, log):
    """Run Bertini without its records directory and with stdout/stderr (the Python objects
    and file descriptors 1 and 2) captured; the captured text is appended to ``log`` (list)."""
    was = bertini.recording()
    with engine_output(log):
        bertini.recording(False)
        try:
            yield
        finally:
            bertini.recording(was)


def _leg_system(bertini, L, l, legs):
    """The Bertini System of :func:`leg_polynomials` in one affine group (z, cb, sb, cl, sl)."""
    x = [bertini.Variable(name) for name in ("z", "cb", "sb", "cl", "sl")]
    system = bertini.System()
    system.add_variable_group(bertini.VariableGroup(x))
    for f in leg_polynomials(x, L, l, legs, coef=bertini.coefficient, sqrt3=bertini.sqrt(bertini.coefficient(3))):
        system.add_function(f)
    return system


def _real_modes(X, L, imag_tol):
    """Real modes (m, 3) sorted by Z and their relative imaginary parts (m,), from the finite
    solutions X (k, 5) complex (z, cb, sb, cl, sl)."""
    X = np.asarray(X, dtype=complex).reshape(-1, 5)
    imag = np.abs(X.imag).max(axis=1) / np.maximum(1.0, np.abs(X).max(axis=1))
    keep = imag <= imag_tol
    R = X[keep].real
    poses = np.column_stack([L * R[:, 0], np.arctan2(R[:, 2], R[:, 1]), np.arctan2(R[:, 4], R[:, 3])])
    order = np.argsort(poses[:, 0], kind="stable")
    return poses[order], imag[keep][order]


def module_modes_bertini(L, l, legs, *, imag_tol=BERTINI_IMAG_TOL, seed=0):
    """All real assembly modes of one module from Bertini 2 (total-degree homotopy, 48 paths).

    Parameters
    ----------
    L, l : float
        Base and platform circumradii (m).
    legs : sequence of 3 float
        Leg lengths (r1, r2, r3) (m).
    imag_tol : float
        Largest relative imaginary part of a real solution (pure number,
        ``shrm.tolerances.BERTINI_IMAG_TOL``).
    seed : int
        Bertini's random seed (its gamma and start system), set before the solve.

    Returns
    -------
    BertiniModes

    Raises
    ------
    MissingExtraError
        bertini2 is not installed (the ``verify`` extra).
    """
    bertini = import_bertini()
    log = []
    t0 = time.perf_counter()
    with _quiet(bertini, log):
        from bertini.nag_algorithm import ZeroDimSolver

        bertini.random.set_random_seed(int(seed))
        solver = ZeroDimSolver(_leg_system(bertini, L, l, legs), num_threads=1)
        solver.solve()
        X = [[complex(v) for v in p] for p in solver.finite_solutions()]
        codes = [str(m.endgame_success_code).rsplit(".", 1)[-1] for m in solver.solution_metadata()]
        paths = int(solver.num_paths())
    seconds = time.perf_counter() - t0
    poses, imag = _real_modes(X, float(L), imag_tol)
    failed = sum(c != "Success" and c not in DIVERGED for c in codes)
    return BertiniModes(poses=poses, imag=imag, paths=paths, finite=len(X), failed=failed, seconds=seconds,
                        log="".join(log))


def compare_modes(modes_a, modes_b):
    """Counts and largest distance between two sets of a module's modes.

    Parameters
    ----------
    modes_a, modes_b : array-like, shape (m, 3) and (k, 3)
        Modes (Z m, beta rad, lambda rad).

    Returns
    -------
    count_a, count_b : int
        m and k.
    distance : float
        The Hausdorff distance (m or rad): the largest, over the modes of either set, of the
        distance max(|dZ|, |wrapped d beta|, |wrapped d lambda|) to the nearest mode of the
        other set; 0 when both are empty, inf when only one is.
    """
    a = np.asarray(modes_a, dtype=float).reshape(-1, 3)
    b = np.asarray(modes_b, dtype=float).reshape(-1, 3)
    if len(a) == 0 or len(b) == 0:
        return len(a), len(b), 0.0 if len(a) == len(b) else float("inf")
    d = a[:, None, :] - b[None, :, :]
    dist = np.maximum(np.abs(d[..., 0]), np.maximum(angle_gap(d[..., 1]), angle_gap(d[..., 2])))
    return len(a), len(b), float(max(dist.min(axis=1).max(), dist.min(axis=0).max()))


@dataclass(frozen=True)
class BertiniCheck:
    """Bertini against shrm for every module of an arm.

    count_shrm, count_bertini : (n,) int   real assembly modes found by each
    pose_error : (n,)          per module, :func:`compare_modes`' distance (m or rad)
    count_certain : (n,) bool  shrm's own flag (False: a near-singular module, its count may be off)
    paths, finite, failed : (n,) int   Bertini's paths, finite solutions and failed paths
    seconds : (n,)             wall time of each module's solve (s)
    mode_count_mismatch : int  modules whose two counts differ
    pose_error_max : float     max of pose_error (m or rad)
    imag_tol : float           BERTINI_IMAG_TOL used (pure number)
    seed : int                 Bertini's random seed
    version : str              bertini2's version
    log : str                  what Bertini wrote on stdout/stderr (captured, never printed)
    """

    count_shrm: np.ndarray
    count_bertini: np.ndarray
    pose_error: np.ndarray
    count_certain: np.ndarray
    paths: np.ndarray
    finite: np.ndarray
    failed: np.ndarray
    seconds: np.ndarray
    mode_count_mismatch: int
    pose_error_max: float
    imag_tol: float
    seed: int
    version: str
    log: str

    def to_json(self):
        """Plain-Python dict (the ``bertini`` section of ``shrm verify --json``); an infinite
        distance (one set empty) is null."""
        def num(v):
            return float(v) if np.isfinite(v) else None

        modules = [{"index": i + 1, "count_shrm": int(self.count_shrm[i]), "count_bertini": int(self.count_bertini[i]),
                    "pose_error": num(self.pose_error[i]), "count_certain": bool(self.count_certain[i]),
                    "paths": int(self.paths[i]), "finite": int(self.finite[i]), "failed": int(self.failed[i]),
                    "seconds": float(self.seconds[i])} for i in range(len(self.count_shrm))]
        return {"mode_count_mismatch": self.mode_count_mismatch, "pose_error_max": num(self.pose_error_max),
                "imag_tol": self.imag_tol, "seed": self.seed, "version": self.version,
                "start_system": "total degree", "modules": modules}


def check_bertini(sol, *, imag_tol=BERTINI_IMAG_TOL, seed=0, progress=None):
    """Solve every module of a solved arm with Bertini and compare the modes with shrm's.

    Parameters
    ----------
    sol : ArmSolution
        From :func:`shrm.solve_arm`; its modules' ``modes`` are shrm's (module_fk_all).
    imag_tol : float
        Largest relative imaginary part of a real Bertini solution (pure number).
    seed : int
        Bertini's random seed, the same for every module.
    progress : callable(done, total) or None
        Called after each module.

    Returns
    -------
    BertiniCheck

    Raises
    ------
    MissingExtraError
        bertini2 is not installed (the ``verify`` extra).
    """
    bertini = import_bertini()
    n = sol.config.n
    rows = []
    for i, (m, ms) in enumerate(zip(sol.config.modules, sol.modules)):
        bm = module_modes_bertini(m.L, m.l, m.legs, imag_tol=imag_tol, seed=seed)
        ca, cb, dist = compare_modes(ms.modes, bm.poses)
        rows.append((ca, cb, dist, bool(ms.count_certain), bm.paths, bm.finite, bm.failed, bm.seconds, bm.log))
        if progress is not None:
            progress(i + 1, n)
    cols = list(zip(*rows))
    count_shrm, count_b = np.array(cols[0], dtype=int), np.array(cols[1], dtype=int)
    pose_error = np.array(cols[2], dtype=float)
    return BertiniCheck(count_shrm=count_shrm, count_bertini=count_b, pose_error=pose_error,
                        count_certain=np.array(cols[3], dtype=bool), paths=np.array(cols[4], dtype=int),
                        finite=np.array(cols[5], dtype=int), failed=np.array(cols[6], dtype=int),
                        seconds=np.array(cols[7], dtype=float),
                        mode_count_mismatch=int(np.sum(count_shrm != count_b)),
                        pose_error_max=float(np.max(pose_error)), imag_tol=float(imag_tol), seed=int(seed),
                        version=str(getattr(bertini, "__version__", "unknown")), log="".join(cols[8]))
