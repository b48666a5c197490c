"""Every module's assembly modes checked with Bertini 2 (homotopy continuation).

Method
    1. Take the module's forward kinematics as polynomials from its type
       (:meth:`shrm.modules.base.ModuleType.polynomial_system`: variables, equations as text
       with exact coefficients, the map from a solution to a pose); build them as Bertini
       expressions (:mod:`.polynomial_text`), one affine variable group.
    2. Solve with Bertini's ``ZeroDimSolver`` (adaptive precision, power-series endgame,
       total-degree start system).  Its records directory is switched off and everything it
       writes on stdout/stderr is captured (:class:`BertiniModes` ``.log``).
    3. Keep the finite solutions whose imaginary parts are at most
       ``shrm.tolerances.BERTINI_IMAG_TOL`` relative to their size and that the type maps to a
       real pose, each mapped to its pose.
    4. Compare with shrm's modes (as solved by :func:`shrm.solve_arm`): the counts must be
       equal and every mode of either set must have one of the other within the pose bound
       (:func:`compare_modes`).

shrm's FK solver is not used; only the type's equations and, in the tests, its IK.
Units: SI and radians (:mod:`shrm.conventions`).
"""
import contextlib
import time
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from ..numerics.angles import angle_gap
from ..tolerances import BERTINI_IMAG_TOL
from ._engines import import_bertini
from ._quiet import engine_output
from .polynomial_text import expression

#: Bertini's endgame codes of the paths that diverged (solutions at infinity), not failures
DIVERGED = ("GoingToInfinity", "SecurityMaxNormReached")


@dataclass(frozen=True)
class BertiniModes:
    """The real assembly modes of one module found by Bertini.

    poses : (m, dof)     the module type's pose coordinates (m, rad), sorted by the first
    imag : (m,)          their relative imaginary parts (pure number, see BERTINI_IMAG_TOL)
    paths : int          paths tracked (the system's total degree)
    finite : int         finite solutions, real or complex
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


def _system(bertini, names, equations):
    """The Bertini System of the equations (texts) in one affine group of the variables."""
    x = {name: bertini.Variable(name) for name in names}
    system = bertini.System()
    system.add_variable_group(bertini.VariableGroup([x[name] for name in names]))
    for text in equations:
        system.add_function(expression(text, x, bertini.coefficient, bertini.sqrt))
    return system


def _real_modes(X, to_pose, imag_tol, nvar):
    """Real modes (m, dof) sorted by the first coordinate and their relative imaginary parts
    (m,), from the finite solutions X (k, nvar) complex and the type's map to poses."""
    X = np.asarray(X, dtype=complex).reshape(-1, nvar)
    imag = np.abs(X.imag).max(axis=1) / np.maximum(1.0, np.abs(X).max(axis=1)) if len(X) else np.zeros(0)
    mapped = [to_pose(x) for x in X]
    keep = (imag <= imag_tol) & np.array([bool(real) for _, real in mapped], dtype=bool)
    poses = np.array([p for (p, _), k in zip(mapped, keep) if k], dtype=float)
    if not len(poses):
        return poses.reshape(0, 0), imag[keep]
    order = np.argsort(poses[:, 0], kind="stable")
    return poses[order], imag[keep][order]


def module_modes_bertini(module, legs, *, imag_tol=BERTINI_IMAG_TOL, seed=0):
    """All real assembly modes of one module from Bertini 2 (total-degree homotopy).

    Parameters
    ----------
    module : ModuleType
        One module (its :meth:`~shrm.modules.base.ModuleType.polynomial_system`).
    legs : sequence of dof float
        Leg lengths (m).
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
    try:
        names, equations, to_pose = module.polynomial_system([float(r) for r in legs])
    except NotImplementedError as e:
        raise ShrmError(f"Bertini check: {e} (ModuleType.polynomial_system); verify it with --engine mujoco "
                        "or opensees") from None
    log = []
    t0 = time.perf_counter()
    with _quiet(bertini, log):
        from bertini.nag_algorithm import ZeroDimSolver

        bertini.random.set_random_seed(int(seed))
        solver = ZeroDimSolver(_system(bertini, names, equations), num_threads=1)
        solver.solve()
        X = [[complex(v) for v in p] for p in solver.finite_solutions()]
        codes = [str(m.endgame_success_code).rsplit(".", 1)[-1] for m in solver.solution_metadata()]
        paths = int(solver.num_paths())
    seconds = time.perf_counter() - t0
    poses, imag = _real_modes(X, to_pose, imag_tol, len(names))
    if not len(poses):
        poses = np.zeros((0, module.dof))
    failed = sum(c != "Success" and c not in DIVERGED for c in codes)
    return BertiniModes(poses=poses, imag=imag, paths=paths, finite=len(X), failed=failed, seconds=seconds,
                        log="".join(log))


def compare_modes(modes_a, modes_b, units=("m", "rad", "rad")):
    """Counts and largest distance between two sets of a module's modes.

    Parameters
    ----------
    modes_a, modes_b : array-like, shape (m, dof) and (k, dof)
        Modes (the type's pose coordinates).
    units : sequence of dof str
        The coordinates' units (:attr:`~shrm.modules.base.ModuleType.pose_units`): "rad"
        differences are wrapped to [0, pi], others taken as they are.

    Returns
    -------
    count_a, count_b : int
        m and k.
    distance : float
        The Hausdorff distance (m or rad): the largest, over the modes of either set, of the
        distance max over coordinates of |d| (wrapped for angles) to the nearest mode of the
        other set; 0 when both are empty, inf when only one is.
    """
    dof = len(units)
    a = np.asarray(modes_a, dtype=float).reshape(-1, dof)
    b = np.asarray(modes_b, dtype=float).reshape(-1, dof)
    if len(a) == 0 or len(b) == 0:
        return len(a), len(b), 0.0 if len(a) == len(b) else float("inf")
    d = a[:, None, :] - b[None, :, :]
    gaps = [angle_gap(d[..., c]) if u == "rad" else np.abs(d[..., c]) for c, u in enumerate(units)]
    dist = gaps[-1]
    for g in gaps[-2::-1]:
        dist = np.maximum(g, dist)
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
        From :func:`shrm.solve_arm`; its modules' ``modes`` are shrm's (the types' ``fk_all``).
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
    modules = sol.arm.modules
    n = len(modules)
    rows = []
    for i, (module, legs, ms) in enumerate(zip(modules, sol.legs, sol.modules)):
        bm = module_modes_bertini(module, legs, imag_tol=imag_tol, seed=seed)
        ca, cb, dist = compare_modes(ms.modes, bm.poses, module.pose_units)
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
