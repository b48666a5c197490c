"""One arm at N samples of its leg lengths, batched over the N n modules (no loop over samples).

Per sample: the working mode of every module (the one batched continuation from the home pose,
:func:`shrm.arm.working_mode.continuation` with ``on_failure="flag"``), the arm's end pose,
sigma_min of every module, the condition number of the 6 x 3n leg-to-end Jacobian, and the 6x6
end stiffness (its smallest translational and rotational eigenvalues) with the end deflection
C W under a wrench.  A sample that fails gets a status code and NaN in what it cannot have;
the other samples of the batch get the bits they get alone.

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
    Lf, lf = np.tile(L, N), np.tile(l, N)
    flat = legs.reshape(N * n, 3)
    home = flat.mean(-1) > np.abs(Lf - lf)
    code = np.where(home, OK, NO_HOME).astype(np.int8)
    poses = np.full((N * n, 3), np.nan)
    if home.any():
        p, info = continuation(Lf[home], lf[home], flat[home], where="module", engine=eng, on_failure="flag")
        poses[home] = p
        code[np.flatnonzero(home)[info["failed"]]] = SINGULAR_PATH
    code = code.reshape(N, n)
    first = np.argmax(code != OK, axis=1)
    status = code[np.arange(N), first]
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


def evaluate(arm, legs, wrench=None, *, engine=None):
    """Working modes, end pose, singularity measures and end stiffness of an arm at N leg samples.

    All modules of all samples go through each step as one batch (the continuation from home,
    arm FK, deflection maps, statics); samples that fail a step are left out of the next ones,
    so a sample's results do not depend on the other samples in its batch.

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

    Returns
    -------
    ArmSamples
        End pose in the arm's base frame m_10 (m); stiffness eigenvalues in N/m and N m/rad;
        NaN where a sample failed (``status``).
    """
    legs, wrench, L, l = _check(arm, legs, wrench)
    eng = resolve(engine)
    N, n = legs.shape[:2]
    poses, status = _working_modes(L, l, legs, eng)
    end_p, end_R = np.full((N, 3), np.nan), np.full((N, 3, 3), np.nan)
    cond, kt, kr, defo = np.full(N, np.nan), np.full(N, np.nan), np.full(N, np.nan), np.full((N, 6), np.nan)
    sigma = leg_sigma_min(np.broadcast_to(L, (N, n)), np.broadcast_to(l, (N, n)), poses)
    ok = np.flatnonzero(status == OK)
    if ok.size:
        frames = arm_fk_modules(arm, poses[ok], engine=eng)
        end_p[ok], end_R[ok] = frames.end_position, frames.end_rotation
        G, module_cond = deflection_maps_modules(arm, poses[ok], cond_max=np.inf, engine=eng)
        cond[ok] = _leg_cond(G)
        singular = ~(module_cond <= COND_MAX_DEFAULT).all(-1) | ~(cond[ok] <= COND_MAX_DEFAULT)
        status[ok[singular]] = SINGULAR_JACOBIAN
        good = ok[~singular]
        if good.size:
            st = arm_statics_modules(arm, legs[good], poses[good], wrench, cond_max=np.inf, engine=eng)
            K = st.stiffness
            kt[good] = np.linalg.eigvalsh(K[:, :3, :3])[:, 0]
            kr[good] = np.linalg.eigvalsh(K[:, 3:, 3:])[:, 0]
            defo[good] = st.deformation
    return ArmSamples(poses=poses, status=status, end_position=end_p, end_rotation=end_R, sigma_min=sigma,
                      cond=cond, k_trans_min=kt, k_rot_min=kr, deformation=defo, engine=eng)
