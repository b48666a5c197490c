"""Solve a configured arm: every module's modes, the working modes, arm FK, velocity, statics.

This is the engine behind ``shrm solve``; it returns plain arrays in an :class:`ArmSolution`
that the report and the verification engines read.  A module is reached only through its type
(:class:`shrm.modules.base.ModuleType`): its modes from ``fk_all`` (certified with
``certify=True``), its home pose, size and own parameters; the modules of one type are solved
in one batched call, each module with the bits it gets alone.
"""
from dataclasses import dataclass

import numpy as np

from ..engine import resolve
from ..errors import NoRealModeError, ShrmError, SingularityError
from .fk import arm_fk_modules
from .model import Arm, pad_rows
from .statics import arm_statics_modules
from .velocity import arm_velocity_modules


@dataclass(frozen=True)
class ModuleSolution:
    """The modes of one module and its working mode.

    index : int                1-based module number
    roots : ndarray (max_modes,) complex, or None   the roots of the type's forward kinematics
                               (in its first pose coordinate's unit), None when its fk_all gives none
    modes : ndarray (m, dof)   real assembly modes, sorted by the first pose coordinate
    residuals : ndarray (m,)   leg residual of each mode (m)
    working_index : int        index into modes
    how : str                  "continuation" | "pose_hint" | "index"
    info : dict                how it was chosen (continuation: what the type's continuation_info
                               reports, e.g. sigma_min, steps; pose_hint: the hint)
    count_certain : bool       False: the float count may be off (near-singular module)
    near_singular : ndarray (m,) bool, per mode, or None
    """

    index: int
    roots: np.ndarray
    modes: np.ndarray
    residuals: np.ndarray
    working_index: int
    how: str
    info: dict
    count_certain: bool = True
    near_singular: np.ndarray = None

    @property
    def working(self):
        return self.modes[self.working_index]


@dataclass(frozen=True)
class ArmSolution:
    """A solved arm: its config, the module solutions, the working poses (n, dof), the frames
    (ArmFrames), velocity (ArmVelocity) and statics (ArmStatics), the :class:`Arm` (its
    ``modules`` and ``twist_angles``), and with certify the certified results (one per type of
    module, in order of first appearance; a single result when the arm has one type).  A type's
    own parameters are those of its modules (``arm.modules[k]``, ``config.modules[k].params``)."""

    config: object
    modules: tuple
    poses: np.ndarray
    frames: object
    velocity: object
    statics: object
    arm: object = None
    certified: object = None

    @property
    def engine(self):
        """The engine that made the solution, "numba" or "numpy" (:mod:`shrm.engine`)."""
        return self.frames.engine

    @property
    def legs(self):
        """Leg lengths (n, dof), m, from the config (NaN padding on an arm mixing dofs:
        :func:`shrm.arm.model.pad_rows`)."""
        return pad_rows([m.legs for m in self.config.modules])

    @property
    def rates(self):
        """Leg rates (n, dof), m/s, from the config (0 where not given; NaN padding as legs)."""
        return pad_rows([m.rates for m in self.config.modules])

    def certified_of(self, k):
        """(certified result, index in it) of module k (0-based), or None without certify."""
        return None if self.certified is None else _slots(self.certified, self.config.modules)[k]


def _groups(configs):
    """The module configs by type, in order of first appearance: list of index arrays."""
    by_type = {}
    for k, m in enumerate(configs):
        by_type.setdefault(type(m.module), []).append(k)
    return [np.array(idx, dtype=int) for idx in by_type.values()]


def _stacked(configs, idx):
    """The modules ``configs[idx]`` (one type) as one stacked module, and their legs (k, dof)."""
    mods = [configs[k].module for k in idx]
    legs = np.array([configs[k].legs for k in idx], dtype=float).reshape(len(idx), mods[0].dof)
    return type(mods[0]).stack(mods), legs


def _slots(results, configs):
    """For each module k: (the result of its type among ``results`` (one per type in the order
    of :func:`_groups`, or a single one), the index of module k in it)."""
    results = results if isinstance(results, (list, tuple)) else [results]
    out = [None] * len(configs)
    for r, idx in zip(results, _groups(configs)):
        for j, k in enumerate(idx):
            out[k] = (r, j)
    return out


def fk_all_modules(configs, tol=None, *, engine=None, certify=False):
    """Every real assembly mode of configured modules: one ``fk_all`` call per type of module
    (:meth:`ModuleType.fk_all`), a list of results in the order of :func:`_groups`."""
    out = []
    for idx in _groups(configs):
        mod, legs = _stacked(configs, idx)
        out.append(mod.fk_all(legs, tol=tol, engine=engine, certify=certify))
    return out


def no_real_mode_error(where, module, legs):
    """The :class:`NoRealModeError` of a module ``where`` without a real mode (legs in m; the
    module's own parameters, :meth:`ModuleType.to_table`, in their units)."""
    units = dict(type(module).config_keys)
    params = ", ".join(f"{k} = {v} {units[k]}" for k, v in module.to_table().items())
    return NoRealModeError(f"{where}: leg lengths {np.asarray(legs, dtype=float).tolist()} m admit no real "
                           f"assembly mode ({params})")


def _continuation(module, legs, *, tol, where, engine):
    """The working modes of ``module`` (one module, or stacked ones) continued from its home
    pose to legs (..., dof): (poses, info) (:meth:`ModuleType.continuation_info`)."""
    return module.continuation_info(legs, tol=tol, where=where, engine=engine)


def _has_home(module, legs):
    """Whether ``module`` has a home pose for ``legs`` (its continuation can start)."""
    try:
        module.home_pose(legs)
    except ShrmError:
        return False
    return True


def _continue_all(configs, follow, first_bad, tol, names, engine):
    """The continued poses of the modules before ``first_bad`` that follow their home pose, one
    batched continuation per type: ({k: pose}, {k: info}, the first module (in order) whose path
    meets a singularity (len(configs) when none), its SingularityError)."""
    poses_of, info_of, stop, error = {}, {}, len(configs), None
    for idx in _groups(configs):
        cont = idx[follow[idx] & (idx < first_bad)]
        while cont.size:
            mod, legs = _stacked(configs, cont)
            try:
                poses, info = _continuation(mod, legs, tol=tol, where=[names[k] for k in cont], engine=engine)
            except SingularityError as e:  # again for the modules before it (their paths do not change)
                if int(cont[e.index]) < stop:
                    error, stop = e, int(cont[e.index])
                cont = cont[:e.index]
                continue
            for j, k in enumerate(cont):
                poses_of[int(k)] = poses[j]
                info_of[int(k)] = {key: np.asarray(v)[j].item() for key, v in info.items()}
            break
    return poses_of, info_of, stop, error


def solve_modules(configs, tol=None, *, engine=None, progress=None, first_index=1, certify=False, fk=None):
    """Modes and working modes of configured modules (of any types), batched.

    All modes of the modules of one type come from one call of its ``fk_all``, and the working
    modes of the modules without ``mode`` or ``pose_hint`` from one batched continuation per
    type (:meth:`ModuleType.continuation_info`); both give each module the bits it gets
    alone.  Errors are those of a module-by-module loop: the first module (in order) that has
    no real mode, a bad ``mode`` index, no home pose, or a path that meets a singularity.

    Parameters
    ----------
    configs : sequence of ModuleConfig
    tol : float or None     leg residual bound (m) of the modes (None: the type's default)
    engine : {None, "auto", "numba", "numpy"}
    progress : callable (i, n), optional   called after each module
    first_index : int       the 1-based number of ``configs[0]`` in messages
    certify : bool
        True: the modes are the certified ones (``fk_all(..., certify=True)``,
        docs/certification.md): the modes, roots and residuals of every module, and the working
        mode chosen among them (continuation, pose_hint or index); a configured working mode
        that is not among them is an error that says so.
    fk : result or list of results, optional
        The all-modes results of these modules when already computed (e.g. the certified ones):
        one per type of module in order of first appearance (:func:`fk_all_modules`), or a
        single result when they are of one type.

    Returns
    -------
    list of ModuleSolution
    """
    n = len(configs)
    names = [f"module {first_index + k}" for k in range(n)]
    res = fk_all_modules(configs, tol, engine=engine, certify=certify) if fk is None else fk
    slots = _slots(res, configs)
    count = np.array([int(r.valid[j].sum()) for r, j in slots], dtype=int)
    # the first module (in order) that fails before any continuation: no real mode, a mode
    # index out of range, no home pose
    follow = np.array([m.mode is None and m.pose_hint is None for m in configs], dtype=bool)
    mode_index = np.array([-1 if m.mode is None else m.mode for m in configs])
    no_home = np.array([f and not _has_home(m.module, m.legs) for f, m in zip(follow, configs)], dtype=bool)
    bad = (count == 0) | ((mode_index >= 0) & (mode_index >= count)) | no_home
    first_bad = int(np.flatnonzero(bad)[0]) if bad.any() else n
    cont_pose, cont_info, stop, cont_error = _continue_all(configs, follow, first_bad, tol, names, engine)
    out = []
    for k, m in enumerate(configs):
        where, (r, j) = names[k], slots[k]
        if k == stop:
            raise cont_error
        if count[k] == 0:
            raise _certified_error(no_real_mode_error(where, m.module, m.legs), certify, 0, "none is proven")
        modes, resid = _modes_of(r, j, m)
        i, how, info = _working(m, modes, where, cont_pose.get(k), cont_info.get(k), tol, engine, certify)
        roots = getattr(r, "roots", None)
        flags = getattr(r, "near_singular", None)
        certain = getattr(r, "count_certain", None)
        out.append(ModuleSolution(index=first_index + k, roots=None if roots is None else roots[j], modes=modes,
                                  residuals=resid, working_index=i, how=how, info=info,
                                  count_certain=True if certain is None else bool(certain[j]),
                                  near_singular=None if flags is None else r.mode_flags(j)))
        if progress is not None:
            progress(k + 1, n)
    return out


def _modes_of(r, j, m):
    """(modes (m, dof), leg residuals (m,) (m)) of module j of an fk_all result ``r`` of module
    config ``m``'s type: the result's own ``modes(j)`` where it has one, else its ``valid``
    ``poses`` sorted by the first pose coordinate, with max_j |ik(pose)_j - r_j| (m)."""
    if hasattr(r, "modes"):
        return r.modes(j)
    p = np.asarray(r.poses, float)[j][np.asarray(r.valid, bool)[j]]
    p = p[np.argsort(p[:, 0], kind="stable")]
    resid = np.max(np.abs(np.asarray(m.module.ik(p), float) - np.asarray(m.legs, float)), axis=-1)
    return p, resid


def _working(m, modes, where, cont_pose, cont_info, tol, engine, certify):
    """(index, how, info) of the working mode of module config ``m`` among ``modes`` (m, dof):
    its ``mode`` index, the mode nearest its ``pose_hint``, or the one its continued pose
    ``cont_pose`` matches (None: the module's own continuation, which raises its error).
    With ``certify`` a choice that fails says that the modes are the certified ones."""
    if m.pose_hint is None and m.mode is None and cont_pose is None:  # the first module that fails
        _continuation(m.module, m.legs, tol=tol, where=where, engine=engine)
    if m.mode is not None:
        how, kw, info = "index", {"index": m.mode}, {}
    elif m.pose_hint is not None:
        how, kw, info = "pose_hint", {"pose": m.pose_hint}, {"pose_hint": list(m.pose_hint)}
    else:
        how, kw, info = "continuation", {"pose": cont_pose}, cont_info
    try:
        i, _ = m.module.choose_mode(modes, how=how, where=where, **kw)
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
        Leg residual bound (m) of the modes (None: each type's default).
    progress : callable (i, n), optional
        Called after each module.
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`; one engine makes every part.
    certify : bool
        True (``shrm solve --certify``): the certified modes are the modes (see
        :func:`solve_modules`); the solution's ``certified`` holds their certified results
        (one per type; the result itself when the arm has one type).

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
    cert = fk_all_modules(cfg.modules, tol, engine=eng, certify=True) if certify else None
    if cert is not None and len(cert) == 1:
        cert = cert[0]
    mods = solve_modules(cfg.modules, tol, engine=eng, progress=progress, certify=bool(certify), fk=cert)
    poses = pad_rows([ms.working for ms in mods])
    legs = pad_rows([m.legs for m in cfg.modules])
    rates = pad_rows([m.rates for m in cfg.modules])
    frames = arm_fk_modules(arm, poses, engine=eng)
    vel = arm_velocity_modules(arm, poses, rates, engine=eng)
    st = arm_statics_modules(arm, legs, poses, np.array(cfg.wrench), engine=eng)
    return ArmSolution(config=cfg, modules=tuple(mods), poses=poses, frames=frames, velocity=vel, statics=st,
                       arm=arm, certified=cert)
