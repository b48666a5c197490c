"""One arm at N samples of its leg lengths, batched over the N n modules (no loop over samples).

Any arm (:class:`shrm.arm.model.Arm` of modules of any types), through the module interface
(:class:`shrm.modules.base.ModuleType`).  Per sample: the working mode of every module (the
batched continuation from the home pose, :meth:`~shrm.modules.base.ModuleType.home_modes`),
the arm's end pose, :meth:`~shrm.modules.base.ModuleType.sigma_min` of every module, the
condition number of the 6 x (dof n) leg-to-end Jacobian, and the 6x6
end stiffness (its smallest translational and rotational eigenvalues) with the end deflection
C W under a wrench.  A sample that fails gets a status code and NaN in what it cannot have;
the other samples of the batch get the bits they get alone.

Two routes, one definition (docs/maps.md "How it is fast"): the generic route here (numpy
and the interface: every module continued from home, then the arm functions), and, with the
compiled engine and the sweep's ``box`` (its leg_min, leg_max), the compiled route of the
module type when all the arm's modules are of one type that has one
(:meth:`~shrm.modules.base.ModuleType.sweep_route`, e.g. tables of working modes over the box
and one compiled kernel per sample).  A compiled route keeps these definitions, statuses and NaN rules, and a sample's bits
depend on the box and its own legs, not on the other samples of the batch.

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
from ..tolerances import COND_MAX_DEFAULT

#: status codes of a sample (ArmSamples.status)
OK = 0
#: a module's straight leg path from its home pose meets a singularity (the mode is ambiguous)
SINGULAR_PATH = 1
#: a module has no home pose for its legs (:meth:`~shrm.modules.base.ModuleType.home_modes`)
NO_HOME = 2
#: a module Jacobian, or the 6 x (dof n) leg-to-end Jacobian, has condition number > COND_MAX_DEFAULT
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

    poses : (N, n, dof)         working poses (each module type's coordinates, SI: m, rad), each
                                module in its own base frame m_i0
    status : (N,) int8          OK, SINGULAR_PATH, NO_HOME or SINGULAR_JACOBIAN (the first
                                failing module's reason, in module order; SINGULAR_JACOBIAN last)
    end_position : (N, 3)       o_n in m_10 (m)
    end_rotation : (N, 3, 3)    R(m_10 <- m_n1)
    sigma_min : (N, n)          the regularity of each module at its pose (pure number,
                                :meth:`~shrm.modules.base.ModuleType.sigma_min`)
    cond : (N,)                 2-norm condition number of the 6 x (dof n) leg-to-end Jacobian (the
                                leg columns of the deflection maps G_i, mixed units m/m, rad/m)
    k_trans_min : (N,)          smallest eigenvalue of K[:3, :3] (N/m), K the 6x6 end stiffness
                                at o_n in m_10
    k_rot_min : (N,)            smallest eigenvalue of K[3:, 3:] (N m/rad)
    deformation : (N, 6)        C W = [dp (m); dtheta (rad)] in m_10 under the wrench
    engine : str                the engine that made it, "numba" or "numpy"
    route : str                 how the working modes were found: "continuation" (every module
                                from home) or the name of a type's compiled route (e.g.
                                "table": tables of working modes over the box)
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
    """Checked legs (N, n, dof) (m) and wrench (6,), or a ShrmError."""
    where = "sweep.evaluate"
    legs = arm.check_array(legs, "legs", where, positive=True)
    if legs.ndim != 3:
        raise ShrmError(f"{where}: legs must have shape (N, {arm.n}, {arm.dof}), got {legs.shape}")
    wrench = np.zeros(6) if wrench is None else as_array(wrench, "wrench", where, tail=(6,))
    if wrench.shape != (6,):
        raise ShrmError(f"{where}: wrench must have shape (6,), got {wrench.shape}")
    return legs, wrench


def module_modes(module, legs, eng):
    """Poses (..., dof) and codes (...) int8 (OK, SINGULAR_PATH or NO_HOME; NaN poses where not
    OK) of modules at legs (..., dof) (m), by the continuation from home
    (:meth:`~shrm.modules.base.ModuleType.home_modes` of ``module``, one module or k side by
    side on the last batch axis)."""
    poses, home, followed = module.home_modes(legs, engine=eng)
    code = np.where(home, np.where(followed, OK, SINGULAR_PATH), NO_HOME).astype(np.int8)
    return poses, code


def first_failure(code):
    """status (N,) int8: the code of each sample's first module (N, n) that is not OK, else OK."""
    first = np.argmax(code != OK, axis=1)
    return code[np.arange(len(code)), first]


def _working_modes(arm, legs, eng):
    """Poses (N, n, dof) and status (N,) int8 of the continuation from home of every module.

    Parameters
    ----------
    arm : Arm            of n modules of any types
    legs : (N, n, dof)   leg lengths (m)
    eng : str            resolved engine

    Returns
    -------
    poses : (N, n, dof)  NaN for every module of a sample with a failing module
    status : (N,) int8   OK, SINGULAR_PATH or NO_HOME (the first failing module's reason)
    """
    poses = np.full(legs.shape, np.nan) if arm.mixed_dof else np.empty(legs.shape)  # NaN: the padding
    code = np.empty(legs.shape[:2], np.int8)
    for mod, idx, _ in arm.groups:
        d = mod.dof  # (a module's own columns)
        part = legs if len(arm.groups) == 1 else legs[:, idx, :d]
        poses[:, idx, :d], code[:, idx] = module_modes(mod, part, eng)
    status = first_failure(code)
    poses[status != OK] = np.nan
    return poses, status


def _leg_cond(G, dof):
    """2-norm condition number (k,) of the 6 x (dof n) leg-to-end Jacobians of deflection maps G
    (k, n, 6, 6): the first dof columns (the actuated legs' springs) of every G_i side by side;
    inf where G is not finite.

    Parameters
    ----------
    G : (k, n, 6, 6)     module spring deflections -> end displacement
    dof : int or (n,)    actuated legs per module (a tuple: each module's, an arm mixing dofs)

    Returns
    -------
    cond : (k,)          s_max / s_min of the (k, 6, dof n) stack (inf where s_min = 0)
    """
    k, n = G.shape[:2]
    if isinstance(dof, tuple):
        J = np.concatenate([G[:, i, :, :d] for i, d in enumerate(dof)], -1)
    else:
        J = np.moveaxis(G[..., :dof], 1, 2).reshape(k, 6, dof * n)
    fin = np.isfinite(J).all((-1, -2))
    cond = np.full(k, np.inf)
    if fin.any():
        s = np.linalg.svd(J[fin], compute_uv=False)
        with np.errstate(divide="ignore"):
            cond[fin] = s[:, 0] / s[:, -1]
    return cond


def _check_box(arm, box, where="sweep.evaluate"):
    """The box (leg_min, leg_max) as two float arrays (n, dof) (m), 0 < leg_min < leg_max, or None."""
    if box is None:
        return None
    try:
        lo, hi = (np.asarray(b, dtype=float) for b in box)
    except (TypeError, ValueError):
        raise ShrmError(f"{where}: box must be a pair (leg_min, leg_max) of arrays ({arm.n}, {arm.dof}) (m)") from None
    shape = (arm.n, arm.dof)
    own = arm.leg_mask  # (an arm mixing dofs: NaN beyond a module's dof)
    if lo.shape != shape or hi.shape != shape or not (np.isfinite(lo[own]).all() and np.isfinite(hi[own]).all()):
        raise ShrmError(f"{where}: box must be a pair (leg_min, leg_max) of finite arrays ({arm.n}, {arm.dof}) (m)")
    if not ((lo[own] > 0) & (lo[own] < hi[own])).all():
        raise ShrmError(f"{where}: the box needs 0 < leg_min < leg_max for every leg (m)")
    return lo, hi


def evaluate(arm, legs, wrench=None, *, engine=None, box=None, stiffness=True):
    """Working modes, end pose, singularity measures and end stiffness of an arm at N leg samples.

    All modules of all samples go through each step as one batch (the continuation from home,
    arm FK, deflection maps, statics; or, with ``box`` and the compiled engine, the module
    type's compiled route); samples that fail a step are left out of
    the next ones, so a sample's results do not depend on the other samples in its batch.

    Parameters
    ----------
    arm : Arm
        :class:`shrm.arm.model.Arm` of n modules of any types (one dof).
    legs : array-like, shape (N, n, dof)
        Leg lengths (m), positive and finite.
    wrench : array-like, shape (6,), optional
        [F (N); T (N m)] at the end o_n in m_10, the same for every sample; default zeros
        (the Arm holds no load: pass the config's ``wrench`` for its load).
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`; one engine makes every part.
    box : pair of array-like, shape (n, dof), optional
        (leg_min, leg_max) (m): the sweep's box, which the compiled route of the modules' type
        may use (e.g. for tables of working modes; the same box gives the same bits in every
        batch).  Without it, with the numpy engine, or
        where the type has no compiled route, the generic route runs.
    stiffness : bool
        False: only the working modes, end pose and sigma_min (cond, stiffness and deformation
        NaN, no SINGULAR_JACOBIAN status).

    Returns
    -------
    ArmSamples
        End pose in the arm's base frame m_10 (m); stiffness eigenvalues in N/m and N m/rad;
        NaN where a sample failed (``status``); ``route`` says how the modes were found.
    """
    legs, wrench = _check(arm, legs, wrench)
    box = _check_box(arm, box)
    eng = resolve(engine)
    route = _compiled_route(arm) if box is not None and eng == "numba" else None
    out = None if route is None else route(arm, legs, wrench, box, bool(stiffness), COND_MAX_DEFAULT)
    return out if out is not None else _evaluate(arm, legs, wrench, eng, stiffness)


def _compiled_route(arm):
    """The compiled sweep route of the arm's module type (:meth:`~shrm.modules.base.ModuleType.sweep_route`)
    when all its modules are of one type that has one, else None."""
    return arm.groups[0][0].sweep_route() if len(arm.groups) == 1 else None


def _evaluate(arm, legs, wrench, eng, stiffness):
    """:func:`evaluate` by the generic route: the module interface, batched over the samples."""
    N, n = legs.shape[:2]
    poses, status = _working_modes(arm, legs, eng)
    end_p, end_R = np.full((N, 3), np.nan), np.full((N, 3, 3), np.nan)
    sigma = arm.per_module(lambda m, _, p: m.sigma_min(p), poses, tail=())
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
    out["cond"][ok] = _leg_cond(G, arm.dofs if arm.mixed_dof else arm.dof)
    singular = ~(module_cond <= COND_MAX_DEFAULT).all(-1) | ~(out["cond"][ok] <= COND_MAX_DEFAULT)
    status[ok[singular]] = SINGULAR_JACOBIAN
    good = ok[~singular]
    if good.size:
        st = arm_statics_modules(arm, legs[good], poses[good], wrench, cond_max=np.inf, engine=eng)
        K = st.stiffness
        out["k_trans_min"][good] = np.linalg.eigvalsh(K[:, :3, :3])[:, 0]
        out["k_rot_min"][good] = np.linalg.eigvalsh(K[:, 3:, 3:])[:, 0]
        out["deformation"][good] = st.deformation
