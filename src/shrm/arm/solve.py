"""Solve a configured arm: every module's modes, the working modes, arm FK, velocity, statics.

This is the engine behind ``shrm solve``; it returns plain arrays in an :class:`ArmSolution`
that the report and the verification engines read.
"""
from dataclasses import dataclass

import numpy as np

from ..engine import resolve
from ..errors import ShrmError, SingularityError
from ..modules.ups_ps_rps.fk_all import module_fk_all, no_real_mode_error
from .fk import arm_fk_modules
from .model import Arm
from .statics import arm_statics_modules
from .velocity import arm_velocity_modules
from .working_mode import choose_mode, continuation


@dataclass(frozen=True)
class ModuleSolution:
    index: int            # 1-based module number
    roots: np.ndarray     # (24,) complex, m
    modes: np.ndarray     # (m, 3) real assembly modes sorted by Z
    residuals: np.ndarray  # (m,) m
    working_index: int    # index into modes
    how: str              # "continuation" | "pose_hint" | "index"
    info: dict
    count_certain: bool = True       # False: the float count may be off (near-singular module)
    near_singular: np.ndarray = None  # (m,) bool, per mode (shrm.modules.ups_ps_rps.count)

    @property
    def working(self):
        return self.modes[self.working_index]


@dataclass(frozen=True)
class ArmSolution:
    config: object
    modules: tuple
    poses: np.ndarray        # (n, 3) working poses
    frames: object           # ArmFrames
    velocity: object         # ArmVelocity
    statics: object          # ArmStatics
    arm: object = None       # the Arm built from the config
    certified: object = None  # CertifiedFKResult (n,) of the modules with certify=True: their modes are the modes

    @property
    def engine(self):
        """The engine that made the solution, "numba" or "numpy" (:mod:`shrm.engine`)."""
        return self.frames.engine

    @property
    def L(self):
        return np.array([m.L for m in self.config.modules])

    @property
    def l(self):
        return np.array([m.l for m in self.config.modules])

    @property
    def legs(self):
        return np.array([m.legs for m in self.config.modules])

    @property
    def rates(self):
        """Leg rates (n, 3), m/s, from the config (0 where not given)."""
        return np.array([m.rates for m in self.config.modules])


def solve_modules(configs, tol=None, *, engine=None, progress=None, first_index=1, certify=False, fk=None):
    """Modes and working modes of configured 2-UPS/PS+RPS modules, batched.

    All modes of every module come from one call of :func:`module_fk_all`, and the working
    modes of the modules without ``mode`` or ``pose_hint`` from one batched continuation
    (:func:`~shrm.arm.working_mode.continuation`); both give each module the bits it gets
    alone.  Errors are those of a module-by-module loop: the first module (in order) that has
    no real mode, a bad ``mode`` index, no home pose, or a path that meets a singularity.

    Parameters
    ----------
    configs : sequence of ModuleConfig
    tol : float or None     leg residual bound (m) of the modes (None: module_fk_all's default)
    engine : {None, "auto", "numba", "numpy"}
    progress : callable (i, n), optional   called after each module
    first_index : int       the 1-based number of ``configs[0]`` in messages
    certify : bool
        True: the modes are the certified ones (``module_fk_all(..., certify=True)``,
        docs/certification.md): the modes, roots and residuals of every module, and the working
        mode chosen among them (continuation, pose_hint or index); a configured working mode
        that is not among them is an error that says so.
    fk : ModuleFKResult, optional
        The all-modes result of these modules when already computed (e.g. the certified one).

    Returns
    -------
    list of ModuleSolution
    """
    n = len(configs)
    names = [f"module {first_index + k}" for k in range(n)]
    L = np.array([m.L for m in configs], dtype=float)
    l = np.array([m.l for m in configs], dtype=float)
    legs = np.array([m.legs for m in configs], dtype=float).reshape(n, 3)
    res = module_fk_all(L, l, legs, tol, engine=engine, certify=certify) if fk is None else fk
    count = res.valid.sum(-1)
    # the first module (in order) that fails before any continuation: no real mode, a mode
    # index out of range, no home pose
    follow = np.array([m.mode is None and m.pose_hint is None for m in configs], dtype=bool)
    mode_index = np.array([-1 if m.mode is None else m.mode for m in configs])
    rbar = legs.mean(-1) if n else np.zeros(0)
    bad = (count == 0) | ((mode_index >= 0) & (mode_index >= count)) | (follow & (rbar <= np.abs(L - l)))
    first_bad = int(np.flatnonzero(bad)[0]) if bad.any() else n
    # one continuation for the modules before it that need one
    cont = np.flatnonzero(follow[:first_bad])
    cont_pose, cont_info, stop, cont_error = {}, {}, n, None
    while cont.size:
        try:
            poses, info = continuation(L[cont], l[cont], legs[cont], tol=tol, where=[names[k] for k in cont],
                                       engine=engine)
        except SingularityError as e:  # again for the modules before it (their paths do not change)
            cont_error, stop, cont = e, int(cont[e.index]), cont[:e.index]
            continue
        for j, k in enumerate(cont):
            cont_pose[k] = poses[j]
            cont_info[k] = {"sigma_min": float(info["sigma_min"][j]), "steps": int(info["steps"][j])}
        break
    out = []
    for k, m in enumerate(configs):
        where = names[k]
        if k == stop:
            raise cont_error
        if count[k] == 0:
            raise _certified_error(no_real_mode_error(where, m.L, m.l, m.legs), certify, 0, "none is proven")
        modes, resid = res.modes(k)
        i, how, info = _working(m, modes, where, cont_pose.get(k), cont_info.get(k), tol, engine, certify)
        out.append(ModuleSolution(index=first_index + k, roots=res.roots[k], modes=modes, residuals=resid,
                                  working_index=i, how=how, info=info, count_certain=bool(res.count_certain[k]),
                                  near_singular=res.mode_flags(k)))
        if progress is not None:
            progress(k + 1, n)
    return out


def _working(m, modes, where, cont_pose, cont_info, tol, engine, certify):
    """(index, how, info) of the working mode of module config ``m`` among ``modes`` (m, 3):
    its ``mode`` index, the mode nearest its ``pose_hint``, or the one its continued pose
    ``cont_pose`` matches (None: the module's own continuation, which raises its error).
    With ``certify`` a choice that fails says that the modes are the certified ones."""
    if m.pose_hint is None and m.mode is None and cont_pose is None:  # the first module that fails
        continuation(m.L, m.l, m.legs, tol=tol, where=where, engine=engine)
    if m.mode is not None:
        how, kw, info = "index", {"index": m.mode}, {}
    elif m.pose_hint is not None:
        how, kw, info = "pose_hint", {"pose": m.pose_hint}, {"pose_hint": list(m.pose_hint)}
    else:
        how, kw, info = "continuation", {"pose": cont_pose}, cont_info
    try:
        i, _ = choose_mode(modes, m.L, how=how, where=where, **kw)
    except ShrmError as e:
        raise _certified_error(e, certify, len(modes), _WHAT[how]) from None
    return i, how, info


#: what a failed choice of the working mode means when the modes are the certified ones
_WHAT = {"index": "the configured working mode (its index) is not among them",
         "pose_hint": "the configured pose_hint is not near one of them",
         "continuation": "the working mode that continuation reaches is not among them"}


def _certified_error(e, certify, count, what):
    """``e`` itself, or with certify an error of its type that adds that the modes are the
    ``count`` certified ones and ``what`` that means for the working mode."""
    if not certify:
        return e
    return type(e)(f"{e} (certify: the modes are the {count} proven real assembly modes; {what})")


def solve_arm(cfg, tol=None, progress=None, *, engine=None, certify=False):
    """Solve every module and the whole arm for an :class:`~shrm.io.config.ArmConfig`.

    Parameters
    ----------
    cfg : ArmConfig
    tol : float or None
        Leg residual bound (m) of the modes (None: :func:`module_fk_all`'s default).
    progress : callable (i, n), optional
        Called after each module.
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`; one engine makes every part.
    certify : bool
        True (``shrm solve --certify``): the certified modes are the modes (see
        :func:`solve_modules`); the solution's ``certified`` holds their CertifiedFKResult.

    Returns
    -------
    ArmSolution
        With ``arm``, the :class:`~shrm.arm.model.Arm` of the config (its module objects
        make the frames, velocities and statics).
    """
    eng = resolve(engine)
    arm = Arm.from_config(cfg)
    if not isinstance(certify, (bool, np.bool_)):
        raise ShrmError(f"solve_arm: certify must be True or False, got {certify!r}")
    cert = None
    if certify:
        n = len(cfg.modules)
        L, l = (np.array([getattr(m, a) for m in cfg.modules], dtype=float) for a in ("L", "l"))
        legs = np.array([m.legs for m in cfg.modules], dtype=float).reshape(n, 3)
        cert = module_fk_all(L, l, legs, tol, engine=eng, certify=True)
    mods = solve_modules(cfg.modules, tol, engine=eng, progress=progress, certify=bool(certify), fk=cert)
    poses = np.array([ms.working for ms in mods])
    legs = np.array([m.legs for m in cfg.modules])
    rates = np.array([m.rates for m in cfg.modules])
    frames = arm_fk_modules(arm, poses, engine=eng)
    vel = arm_velocity_modules(arm, poses, rates, engine=eng)
    st = arm_statics_modules(arm, legs, poses, np.array(cfg.wrench), engine=eng)
    return ArmSolution(config=cfg, modules=tuple(mods), poses=poses, frames=frames, velocity=vel, statics=st,
                       arm=arm, certified=cert)
