"""Solve a configured arm: every module's modes, the working modes, arm FK, velocity, statics.

This is the engine behind ``shrm solve``; it returns plain arrays in an :class:`ArmSolution`
that the report and the verification engines read.
"""
from dataclasses import dataclass

import numpy as np

from ..engine import resolve
from ..modules.ups_ps_rps.fk_all import module_modes_result
from ..tolerances import RESIDUAL_TOL_DEFAULT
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


def solve_module(m, index, tol=RESIDUAL_TOL_DEFAULT, *, engine=None):
    """Modes and working mode of one configured 2-UPS/PS+RPS module (a
    :class:`~shrm.io.config.ModuleConfig`; 1-based ``index`` for messages)."""
    where = f"module {index}"
    res = module_modes_result(m.L, m.l, m.legs, tol, where=where, engine=engine)
    roots = res.roots
    modes, resid = res.modes()
    if m.mode is not None:
        k, _ = choose_mode(modes, m.L, how="index", index=m.mode, where=where)
        how, info = "index", {}
    elif m.pose_hint is not None:
        k, _ = choose_mode(modes, m.L, how="pose_hint", pose=m.pose_hint, where=where)
        how, info = "pose_hint", {"pose_hint": list(m.pose_hint)}
    else:
        pose, info = continuation(m.L, m.l, m.legs, tol=tol, where=where)
        k, _ = choose_mode(modes, m.L, how="continuation", pose=pose, where=where)
        how = "continuation"
    return ModuleSolution(index=index, roots=roots, modes=modes, residuals=resid, working_index=k,
                          how=how, info=info, count_certain=bool(res.count_certain),
                          near_singular=res.mode_flags())


def solve_arm(cfg, tol=RESIDUAL_TOL_DEFAULT, progress=None, *, engine=None):
    """Solve every module and the whole arm for an :class:`~shrm.io.config.ArmConfig`.

    Parameters
    ----------
    cfg : ArmConfig
    tol : float
        Leg residual bound (m) of the modes.
    progress : callable (i, n), optional
        Called after each module.
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`; one engine makes every part.

    Returns
    -------
    ArmSolution
        With ``arm``, the :class:`~shrm.arm.model.Arm` of the config (its module objects
        make the frames, velocities and statics).
    """
    eng = resolve(engine)
    arm = Arm.from_config(cfg)
    mods = []
    for i, m in enumerate(cfg.modules, start=1):
        mods.append(solve_module(m, i, tol, engine=eng))
        if progress is not None:
            progress(i, cfg.n)
    poses = np.array([ms.working for ms in mods])
    legs = np.array([m.legs for m in cfg.modules])
    rates = np.array([m.rates for m in cfg.modules])
    frames = arm_fk_modules(arm, poses, engine=eng)
    vel = arm_velocity_modules(arm, poses, rates, engine=eng)
    st = arm_statics_modules(arm, legs, poses, np.array(cfg.wrench), engine=eng)
    return ArmSolution(config=cfg, modules=tuple(mods), poses=poses, frames=frames, velocity=vel, statics=st,
                       arm=arm)
