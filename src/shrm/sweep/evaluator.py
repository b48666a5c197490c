"""One arm at N samples of its leg lengths, batched over the N n modules (no loop over samples).

Per sample: the working mode of every module (the one batched continuation from the home pose,
:func:`shrm.arm.working_mode.continuation` with ``on_failure="flag"``), the arm's end pose,
sigma_min of every module, the condition number of the 6 x 3n leg-to-end Jacobian, and the 6x6
end stiffness (its smallest translational and rotational eigenvalues) with the end deflection
C W under a wrench.  A sample that fails gets a status code and NaN in what it cannot have;
the other samples of the batch get the bits they get alone.

Two routes to the working modes, one definition (docs/maps.md "How it is fast"): without a
``box``, or with the numpy engine, every module is continued from home; with the compiled engine
and the sweep's ``box`` (its leg_min, leg_max), each module's pose is Newton from the
prediction of a table of working modes over that box (:mod:`.table`), accepted only where the
table's rules say it is the continuation's pose, and continued from home otherwise.  A sample's
bits then depend on the box and its own legs, not on the other samples of the batch.  The
compiled route computes the rest in one kernel per sample (:mod:`._kernels`).

Frames and units: the end pose is o_n and R(m_10 <- m_n1) in the arm's base frame m_10 (m);
the wrench [F (N); T (N m)] acts at o_n in m_10; stiffness eigenvalues in N/m (translation)
and N m/rad (rotation); deflections [dp (m); dtheta (rad)] in m_10.
"""
from dataclasses import dataclass

import numpy as np

from ..argcheck import as_array
from ..engine import resolve
from ..errors import ShrmError
from ..arm.fk import arm_fk_modules
from ..arm.statics import arm_statics_modules, deflection_maps_modules
from ..arm.working_mode import continuation
from ..modules.ups_ps_rps.module import UpsPsRps
from ..modules.ups_ps_rps.scale import size_exponents
from ..modules.ups_ps_rps.singularity import leg_sigma_min
from ..tolerances import COND_MAX_DEFAULT

#: status codes of a sample (ArmSamples.status)
OK = 0
#: a module's straight leg path from its home pose meets a singularity (the mode is ambiguous)
SINGULAR_PATH = 1
#: a module has no home pose (mean leg length <= |L - l|)
NO_HOME = 2
#: a module Jacobian, or the 6 x 3n leg-to-end Jacobian, has condition number > COND_MAX_DEFAULT
SINGULAR_JACOBIAN = 3
#: name of each status code
STATUS_NAMES = {OK: "ok", SINGULAR_PATH: "singular path", NO_HOME: "no home pose",
                SINGULAR_JACOBIAN: "singular Jacobian"}


@dataclass(frozen=True)
class ArmSamples:
    """An arm evaluated at N samples of its n modules' leg lengths.

    Rows of a sample with status SINGULAR_PATH or NO_HOME are NaN everywhere; with
    SINGULAR_JACOBIAN the poses, end pose, sigma_min and cond are kept and the stiffness
    quantities are NaN.

    poses : (N, n, 3)           working poses (Z [m], beta [rad], lambda [rad]), each module in
                                its own base frame m_i0
    status : (N,) int8          OK, SINGULAR_PATH, NO_HOME or SINGULAR_JACOBIAN (the first
                                failing module's reason, in module order; SINGULAR_JACOBIAN last)
    end_position : (N, 3)       o_n in m_10 (m)
    end_rotation : (N, 3, 3)    R(m_10 <- m_n1)
    sigma_min : (N, n)          smallest singular value of each module's scaled leg Jacobian at
                                its pose (pure number, :func:`~shrm.modules.ups_ps_rps.singularity.leg_sigma_min`)
    cond : (N,)                 2-norm condition number of the 6 x 3n leg-to-end Jacobian (the
                                leg columns of the deflection maps G_i, mixed units m/m, rad/m)
    k_trans_min : (N,)          smallest eigenvalue of K[:3, :3] (N/m), K the 6x6 end stiffness
                                at o_n in m_10
    k_rot_min : (N,)            smallest eigenvalue of K[3:, 3:] (N m/rad)
    deformation : (N, 6)        C W = [dp (m); dtheta (rad)] in m_10 under the wrench
    engine : str                the engine that made it, "numba" or "numpy"
    route : str                 how the working modes were found: "continuation" (every module
                                from home) or "table" (the tables of :mod:`.table` over the box,
                                the others from home)
    """

    poses: np.ndarray
    status: np.ndarray
    end_position: np.ndarray
    end_rotation: np.ndarray
    sigma_min: np.ndarray
    cond: np.ndarray
    k_trans_min: np.ndarray
    k_rot_min: np.ndarray
    deformation: np.ndarray
    engine: str = "numpy"
    route: str = "continuation"

    @property
    def ok(self):
        """(N,) bool: the samples with status OK."""
        return self.status == OK


def _check(arm, legs, wrench):
    """Checked legs (N, n, 3) (m), wrench (6,) and the modules' L, l (n,) (m), or a ShrmError."""
    where = "sweep.evaluate"
    if not all(isinstance(m, UpsPsRps) for m in arm.modules):
        raise ShrmError(f"{where}: every module must be a 2-UPS/PS+RPS module (UpsPsRps)")
    legs = arm.check_array(legs, "legs", where, positive=True)
    if legs.ndim != 3:
        raise ShrmError(f"{where}: legs must have shape (N, {arm.n}, 3), got {legs.shape}")
    wrench = np.zeros(6) if wrench is None else as_array(wrench, "wrench", where, tail=(6,))
    if wrench.shape != (6,):
        raise ShrmError(f"{where}: wrench must have shape (6,), got {wrench.shape}")
    L = np.array([float(m.L) for m in arm.modules])
    l = np.array([float(m.l) for m in arm.modules])
    return legs, wrench, L, l


def _module_modes(L, l, legs, eng):
    """Poses (m, 3) and codes (m,) int8 (OK, SINGULAR_PATH or NO_HOME; NaN poses where not OK)
    of m modules L, l (m,) (m) at legs (m, 3) (m), by the continuation from home."""
    home = legs.mean(-1) > np.abs(L - l)
    code = np.where(home, OK, NO_HOME).astype(np.int8)
    poses = np.full((len(L), 3), np.nan)
    if home.any():
        p, info = continuation(L[home], l[home], legs[home], where="module", engine=eng, on_failure="flag")
        poses[home] = p
        code[np.flatnonzero(home)[info["failed"]]] = SINGULAR_PATH
    return poses, code


def _first_failure(code):
    """status (N,) int8: the code of each sample's first module (N, n) that is not OK, else OK."""
    first = np.argmax(code != OK, axis=1)
    return code[np.arange(len(code)), first]


def _working_modes(L, l, legs, eng):
    """Poses (N, n, 3) and status (N,) int8 of the continuation from home of every module.

    Parameters
    ----------
    L, l : (n,)          circumradii (m)
    legs : (N, n, 3)     leg lengths (m)
    eng : str            resolved engine

    Returns
    -------
    poses : (N, n, 3)    NaN for every module of a sample with a failing module
    status : (N,) int8   OK, SINGULAR_PATH or NO_HOME (the first failing module's reason)
    """
    N, n = legs.shape[:2]
    poses, code = _module_modes(np.tile(L, N), np.tile(l, N), legs.reshape(N * n, 3), eng)
    status = _first_failure(code.reshape(N, n))
    poses = poses.reshape(N, n, 3)
    poses[status != OK] = np.nan
    return poses, status


def _leg_cond(G):
    """2-norm condition number (k,) of the 6 x 3n leg-to-end Jacobians of deflection maps G
    (k, n, 6, 6): the first 3 columns of every G_i side by side; inf where G is not finite.

    Parameters
    ----------
    G : (k, n, 6, 6)     module spring deflections -> end displacement

    Returns
    -------
    cond : (k,)          s_max / s_min of the (k, 6, 3n) stack (inf where s_min = 0)
    """
    k, n = G.shape[:2]
    J = np.moveaxis(G[..., :3], 1, 2).reshape(k, 6, 3 * n)
    fin = np.isfinite(J).all((-1, -2))
    cond = np.full(k, np.inf)
    if fin.any():
        s = np.linalg.svd(J[fin], compute_uv=False)
        with np.errstate(divide="ignore"):
            cond[fin] = s[:, 0] / s[:, -1]
    return cond


def _check_box(arm, box, where="sweep.evaluate"):
    """The box (leg_min, leg_max) as two float arrays (n, 3) (m), 0 < leg_min < leg_max, or None."""
    if box is None:
        return None
    try:
        lo, hi = (np.asarray(b, dtype=float) for b in box)
    except (TypeError, ValueError):
        raise ShrmError(f"{where}: box must be a pair (leg_min, leg_max) of arrays ({arm.n}, 3) (m)") from None
    if lo.shape != (arm.n, 3) or hi.shape != (arm.n, 3) or not (np.isfinite(lo).all() and np.isfinite(hi).all()):
        raise ShrmError(f"{where}: box must be a pair (leg_min, leg_max) of finite arrays ({arm.n}, 3) (m)")
    if not ((lo > 0) & (lo < hi)).all():
        raise ShrmError(f"{where}: the box needs 0 < leg_min < leg_max for every leg (m)")
    return lo, hi


def evaluate(arm, legs, wrench=None, *, engine=None, box=None, stiffness=True):
    """Working modes, end pose, singularity measures and end stiffness of an arm at N leg samples.

    All modules of all samples go through each step as one batch (the continuation from home,
    arm FK, deflection maps, statics; or, with ``box`` and the compiled engine, the tables of
    working modes and one compiled kernel per sample); samples that fail a step are left out of
    the next ones, so a sample's results do not depend on the other samples in its batch.

    Parameters
    ----------
    arm : Arm
        :class:`shrm.arm.model.Arm` of n 2-UPS/PS+RPS modules.
    legs : array-like, shape (N, n, 3)
        Leg lengths (m), positive and finite.
    wrench : array-like, shape (6,), optional
        [F (N); T (N m)] at the end o_n in m_10, the same for every sample; default zeros
        (the Arm holds no load: pass the config's ``wrench`` for its load).
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`; one engine makes every part.
    box : pair of array-like, shape (n, 3), optional
        (leg_min, leg_max) (m): the sweep's box, over which the compiled engine builds the tables
        of working modes (:mod:`.table`; the same box gives the same bits in every batch).  Used
        with the compiled engine for arms whose modules all have L in the unit band
        [UNIT_BAND_LOW, UNIT_BAND_HIGH]; otherwise (and without it) every module is continued
        from home.
    stiffness : bool
        False: only the working modes, end pose and sigma_min (cond, stiffness and deformation
        NaN, no SINGULAR_JACOBIAN status).

    Returns
    -------
    ArmSamples
        End pose in the arm's base frame m_10 (m); stiffness eigenvalues in N/m and N m/rad;
        NaN where a sample failed (``status``); ``route`` says how the modes were found.
    """
    legs, wrench, L, l = _check(arm, legs, wrench)
    box = _check_box(arm, box)
    eng = resolve(engine)
    if box is not None and eng == "numba" and size_exponents(L) is None:
        from .fast import evaluate_table

        return evaluate_table(arm, legs, wrench, L, l, box, bool(stiffness), COND_MAX_DEFAULT)
    N, n = legs.shape[:2]
    poses, status = _working_modes(L, l, legs, eng)
    end_p, end_R = np.full((N, 3), np.nan), np.full((N, 3, 3), np.nan)
    sigma = leg_sigma_min(np.broadcast_to(L, (N, n)), np.broadcast_to(l, (N, n)), poses)
    ok = np.flatnonzero(status == OK)
    out = dict(cond=np.full(N, np.nan), k_trans_min=np.full(N, np.nan), k_rot_min=np.full(N, np.nan),
               deformation=np.full((N, 6), np.nan))
    if ok.size:
        frames = arm_fk_modules(arm, poses[ok], engine=eng)
        end_p[ok], end_R[ok] = frames.end_position, frames.end_rotation
        if stiffness:
            reference_statics(arm, legs, poses, wrench, ok, status, out, eng)
    return ArmSamples(poses=poses, status=status, end_position=end_p, end_rotation=end_R, sigma_min=sigma,
                      engine=eng, **out)


def reference_statics(arm, legs, poses, wrench, ok, status, out, eng):
    """cond, SINGULAR_JACOBIAN and the stiffness of the samples ``ok`` (indices) by the arm
    functions (:func:`~shrm.arm.statics.deflection_maps_modules`, :func:`~shrm.arm.statics.arm_statics_modules`),
    into ``status`` (N,) and the arrays of ``out`` (cond, k_trans_min, k_rot_min, deformation),
    in place; a ShrmError where the statics of a sample cannot be computed (its message)."""
    G, module_cond = deflection_maps_modules(arm, poses[ok], cond_max=np.inf, engine=eng)
    out["cond"][ok] = _leg_cond(G)
    singular = ~(module_cond <= COND_MAX_DEFAULT).all(-1) | ~(out["cond"][ok] <= COND_MAX_DEFAULT)
    status[ok[singular]] = SINGULAR_JACOBIAN
    good = ok[~singular]
    if good.size:
        st = arm_statics_modules(arm, legs[good], poses[good], wrench, cond_max=np.inf, engine=eng)
        K = st.stiffness
        out["k_trans_min"][good] = np.linalg.eigvalsh(K[:, :3, :3])[:, 0]
        out["k_rot_min"][good] = np.linalg.eigvalsh(K[:, 3:, 3:])[:, 0]
        out["deformation"][good] = st.deformation
