"""``shrm warmup``: compile the numba kernels of every command once, ahead of time.

numba compiles a kernel on its first call and keeps the machine code in its on-disk cache
(:mod:`shrm._numba_cache`), so the first ``shrm solve`` after an install would spend about a
minute compiling in silence.  :func:`warm_up` runs what the commands run -- the solve of an arm
(``solve``, ``plot``, ``view``, ``verify``), the viewer's leg path, the inverse kinematics of a
pose and of a point (``ik``), a timed path of each (``path``) and the fast sweep evaluator
(``sweep``), the inverse dynamics along a path (``dynamics``), the redundancy resolution in a
scene (``ik --scene``, in the ik step) and a follow-the-leader insertion (``follow``) -- on small
built-in arms, as
given and scaled down, so every later command loads its kernels from the cache.  By default the
arm of the default type only (the paper's example with strokes and rate limits: a new user's
first command waits for no other type's kernels); on request (``types``) also, or instead, an arm
of four modules of another registered type that gives a warm-up module
(:attr:`shrm.modules.base.ModuleType.warmup_table`): ``"all"`` every such type.  The solve step
also solves each type's :attr:`~shrm.modules.base.ModuleType.warmup_extra_tables` (modules whose
solve takes other kernels, e.g. long legs), each as an arm of one module.  A command that
meets a kernel not compiled yet compiles it then, saying so first (:mod:`shrm._numba_cache`).
Without numba (no extra ``fast``) there is nothing to compile.
"""
import time
from dataclasses import dataclass

import numpy as np

#: the arm of the warm-up: the paper's example (examples/paper.toml) with strokes and rate limits
WARMUP_CONFIG = {
    "title": "warm-up arm", "twist_deg": 60.0, "stroke": [0.7, 1.6], "rate_max": 0.6,
    "load": {"force": [-30.0, -30.0, -50.0], "torque": [0.0, 0.0, 0.0]},
    "modules": [{"L": L, "l": L - 0.2, "legs": [L, L + 0.2, L + 0.3], "rates": [0.5, 0.5, 0.5]}
                for L in (1.1, 1.0, 0.9, 0.8)],
}
#: the warm-up arm of another type: its warm-up module four times, these limits times its legs' and rates'
#: extremes (the default arm's proportions)
WARMUP_STROKE_SPAN = (0.7, 1.2)
WARMUP_RATE_SPAN = 1.2
#: the default type's warm-up arm's length scales: as given (L in [0.25, 2] m: the kernels' unit
#: routes) and scaled (modules far from 1 m are solved in their own units: other kernels and
#: signatures); the other types' arms run as given only (the warm-up stays a few minutes)
WARMUP_SCALES = (1.0, 2.0 ** -20)
#: how far the warm-up's IK target and path move the end from its nominal position (m)
WARMUP_MOVE_M = 0.02
#: how far beyond the end an unreachable IK target of the warm-up lies (m)
WARMUP_FAR_M = 100.0
#: samples of the warm-up's sweep
WARMUP_SWEEP_SAMPLES = 8
#: samples of the warm-up's dynamics path
WARMUP_DYNAMICS_SAMPLES = 4
#: the warm-up's tiny scene (``shrm ik --scene``, ``shrm follow --scene``): one sphere of this
#: radius, this far beside the arm's end, and this margin (m, times the arm's length scale)
WARMUP_SCENE_RADIUS_M, WARMUP_SCENE_OFFSET_M, WARMUP_SCENE_MARGIN_M = 0.05, 0.3, 0.01
#: steps of the warm-up's follow-the-leader insertion (three: the compiled loop's extrapolated starts)
WARMUP_FOLLOW_STEPS = 3


@dataclass(frozen=True)
class WarmupReport:
    """What :func:`warm_up` did.

    compiled : int        kernels (signatures) compiled now; 0 when the cache held them all
    seconds : float       wall time (s)
    steps : tuple of str  the commands' workloads run, in order
    types : tuple of str  the module types whose arms they ran on
    """

    compiled: int
    seconds: float
    steps: tuple
    types: tuple = ()


def _scaled_module(table, s, kind_name=None):
    """A ``[[modules]]`` table with its legs, rates and its type's own lengths (the
    :attr:`~shrm.modules.base.ModuleType.config_keys` in m: numbers or nested lists of them)
    times ``s``; ``kind_name`` the config's type where the table names none."""
    from .modules import DEFAULT_MODULE_TYPE, module_type

    kind = module_type(table.get("type", kind_name or DEFAULT_MODULE_TYPE), "warm-up module type")
    own = {k: np.multiply(table[k], s).tolist() for k, unit in kind.config_keys if unit == "m" and k in table}
    return dict(table, **own, legs=[r * s for r in table["legs"]], rates=[v * s for v in table["rates"]])


def _scaled(config, s):
    """The warm-up config with every length times ``s``."""
    mods = [_scaled_module(m, s, config.get("type")) for m in config["modules"]]
    return dict(config, stroke=[r * s for r in config["stroke"]], rate_max=config["rate_max"] * s, modules=mods)


def warmup_types(types=None):
    """The registered type names ``types`` asks for, the default type first: None the default
    type alone, ``"all"`` every type with a warm-up module (and the default), else an iterable of
    names (each checked by :func:`shrm.modules.module_type`)."""
    from .modules import DEFAULT_MODULE_TYPE, MODULE_TYPES, module_type

    if types is None:
        return (DEFAULT_MODULE_TYPE,)
    if isinstance(types, str) and types == "all":
        wanted = [k for k, c in MODULE_TYPES.items() if k == DEFAULT_MODULE_TYPE or c.warmup_table is not None]
    else:
        wanted = [module_type(t, "warm-up module type").type_name for t in ([types] if isinstance(types, str)
                                                                             else types)]
    return tuple(k for k in MODULE_TYPES if k in wanted)


def warmup_configs(types=None):
    """(type name, config) of the warm-up arms of :func:`warmup_types` ``(types)``: WARMUP_CONFIG
    for the default type; for every other type with a
    :attr:`~shrm.modules.base.ModuleType.warmup_table` an arm of four such modules with
    WARMUP_CONFIG's twist and load and limits around its legs and rates (WARMUP_STROKE_SPAN,
    WARMUP_RATE_SPAN)."""
    from .errors import ShrmError
    from .modules import DEFAULT_MODULE_TYPE, MODULE_TYPES

    out = []
    for name in warmup_types(types):
        if name == DEFAULT_MODULE_TYPE:
            out.append((name, WARMUP_CONFIG))
            continue
        table = MODULE_TYPES[name].warmup_table
        if table is None:
            raise ShrmError(f"warm-up: the module type {name!r} gives no warm-up module")
        lo, hi = min(table["legs"]), max(table["legs"])
        out.append((name, dict(WARMUP_CONFIG, title=f"warm-up arm of {name}", type=name, modules=[dict(table)] * 4,
                               stroke=[WARMUP_STROKE_SPAN[0] * lo, WARMUP_STROKE_SPAN[1] * hi],
                               rate_max=WARMUP_RATE_SPAN * max(table["rates"]))))
    return tuple(out)


def warmup_extra_configs(types=None):
    """(type name, config) of an arm of one module for every
    :attr:`~shrm.modules.base.ModuleType.warmup_extra_tables` entry of the :func:`warmup_types`
    ``(types)``: WARMUP_CONFIG's twist and load, no limits (the modules' legs are their own).
    The warm-up solves them (its solve step only)."""
    from .modules import MODULE_TYPES

    base = {k: v for k, v in WARMUP_CONFIG.items() if k not in ("stroke", "rate_max")}
    return tuple((name, dict(base, title=f"warm-up module {k + 1} of {name}", type=name, modules=[dict(table)]))
                 for name in warmup_types(types) for k, table in enumerate(MODULE_TYPES[name].warmup_extra_tables))


def _solve(state):
    from .arm.solve import solve_arm
    from .io.config import parse_config

    from .modules import DEFAULT_MODULE_TYPE

    state["arms"] = []
    for name, config in warmup_configs(state.get("types")):
        state["type"] = name
        # (the other types as given: a short warm-up)
        for s in WARMUP_SCALES if name == DEFAULT_MODULE_TYPE else WARMUP_SCALES[:1]:
            cfg = parse_config(_scaled(config, s), source=f"warm-up arm of {name} (lengths x {s:g})")
            state["arms"].append((cfg, solve_arm(cfg, engine="numba"), s))
    for name, config in warmup_extra_configs(state.get("types")):  # (solved only: not in state["arms"])
        state["type"] = name
        solve_arm(parse_config(config, source=config["title"]), engine="numba")


def _each_type(state):
    """The warm-up arms (config, solution, scale), each with its type's name in state["type"]
    (the progress notes name it)."""
    for cfg, sol, s in state["arms"]:
        state["type"] = sol.arm.modules[0].type_name
        yield cfg, sol, s


def _view(state):
    from .viz.path import working_path

    for _, sol, _ in _each_type(state):
        working_path(sol.arm, sol.legs, sol.poses, steps=4)


def _targets(sol, s, steps=None):
    """The pose and the point targets near the nominal end of ``sol`` (lengths times ``s``): one
    each, or a line of ``steps``."""
    from .arm.path.targets import line_poses, pose_matrix

    end = sol.frames.platform2world[-1]
    a, b = end[:3, 3], end[:3, 3] + WARMUP_MOVE_M * s
    if steps is None:
        return pose_matrix(b, end[:3, :3]), np.array(b)
    return line_poses(pose_matrix(a, end[:3, :3]), pose_matrix(b, end[:3, :3]), steps), line_poses(a, b, steps)


def _ik(state):
    from .arm.ik import arm_ik

    for _, sol, s in _each_type(state):
        pose, point = _targets(sol, s)
        for target in (pose, point, point + WARMUP_FAR_M * s):  # the last unreachable: arm_ik's restart
            # (shrm ik's call: branch "working", whose check runs the compiled continuation from home)
            arm_ik(sol.arm, target, sol.legs, start_poses=sol.poses, branch="working", engine="numba")
        arm_ik(sol.arm, pose, engine="numba")  # (the default start poses: the one-call route with the check)
    _ik_scene(state)


def _tiny_scene(sol, s):
    """One sphere beside the end of ``sol`` (lengths times ``s``): WARMUP_SCENE_*."""
    from .scene import parse_scene

    end = sol.frames.platform2world[-1][:3, 3]
    sphere = dict(shape="sphere", center=(end + [WARMUP_SCENE_OFFSET_M * s, 0.0, 0.0]).tolist(),
                  radius=WARMUP_SCENE_RADIUS_M * s)
    return parse_scene(dict(margin=WARMUP_SCENE_MARGIN_M * s, obstacles=[sphere]), source="warm-up scene")


def _ik_scene(state):
    """``shrm ik --scene`` (with and without objectives, to a point and to a pose): the public
    :func:`shrm.arm.redundancy.arm_ik_redundant`, on the arms as given."""
    from .arm.redundancy import arm_ik_redundant
    from .scene import ArmBody

    for cfg, sol, s in _each_type(state):
        if s != 1.0:
            continue
        scene, body = _tiny_scene(sol, s), ArmBody.from_config(cfg, sol.arm)
        pose, point = _targets(sol, s)
        for target, objectives in ((point, ()), (pose, ("strokes", "shape"))):
            arm_ik_redundant(sol.arm, target, scene=scene, body=body, objectives=objectives, start=sol.legs,
                             engine="numba")


def _path(state):
    from .arm.path.continuity import branch_continuity
    from .arm.path.path import arm_path

    for _, sol, s in _each_type(state):
        for targets in _targets(sol, s, steps=3):
            p = arm_path(sol.arm, targets, sol.legs, start_poses=sol.poses, engine="numba")
        # poses off the tracked branch: the continuity check's finer steps, over several samples and
        # over one (its arrays of one sample are read-only broadcasts: another signature)
        for bad in (slice(1, None), slice(1, 2)):
            off = p.poses.copy()
            off[bad, :, 0] += WARMUP_MOVE_M * s
            branch_continuity(sol.arm, p.legs, off, engine="numba")


def _sweep(state):
    from .arm.model import Arm
    from .sweep.evaluator import evaluate
    from .sweep.sampling import sample_chunk
    from .sweep.settings import sweep_settings

    n = WARMUP_SWEEP_SAMPLES
    for cfg, _, _ in _each_type(state):
        st = sweep_settings(cfg)
        legs = sample_chunk(st.leg_min, st.leg_max, st.method, st.seed, 0, n, n)
        evaluate(Arm.from_config(cfg), legs, cfg.wrench, engine="numba", box=(st.leg_min, st.leg_max))


def _dynamics(state):
    """``shrm dynamics`` as it runs on a path file: the working modes of the samples by the
    type's continuation, the legs' rates and accelerations of the spline, the inverse dynamics
    (of the arms whose types give the dynamics its :meth:`~shrm.modules.base.ModuleType.jacobian_rate`)."""
    from .dynamics import inverse_dynamics
    from .dynamics.pathcsv import leg_motion
    from .modules.base import ModuleType

    for cfg, sol, s in _each_type(state):
        arm = sol.arm
        if any(type(m).jacobian_rate is ModuleType.jacobian_rate for m in arm.modules):
            continue
        t = np.linspace(0.0, 1.0, WARMUP_DYNAMICS_SAMPLES)
        legs = sol.legs + np.multiply.outer(t, np.full(sol.legs.shape, WARMUP_MOVE_M * s))
        poses = arm.per_module(lambda m, _, r: m.continuation(r)[0], legs, tail=(arm.dof,))
        rates, accels = leg_motion(t, legs)
        inverse_dynamics(arm, legs, rates, accels, cfg.arm_inertia(), load=np.r_[cfg.force, cfg.torque], poses=poses)


def _follow(state):
    """``shrm follow --scene``: :func:`shrm.follow_the_leader` along the start shape's centres and
    on past the end, with the tiny scene, on the arms as given."""
    from .arm.follow import follow_the_leader
    from .scene import ArmBody

    for cfg, sol, s in _each_type(state):
        if s != 1.0:
            continue
        end = sol.frames.platform2world[-1]
        pts = np.vstack([sol.frames.platform2world[:, :3, 3], end[:3, 3] + WARMUP_MOVE_M * s * end[:3, 2]])
        follow_the_leader(sol.arm, pts, steps=WARMUP_FOLLOW_STEPS, start=sol.legs, scene=_tiny_scene(sol, s),
                          body=ArmBody.from_config(cfg, sol.arm), engine="numba")


#: (name, workload) in the order run; each takes the state the earlier ones filled
STEPS = (("solve", _solve), ("view", _view), ("ik", _ik), ("path", _path), ("sweep", _sweep),
         ("dynamics", _dynamics), ("follow", _follow))


def warm_up(progress=None, types=None):
    """Compile (or load from numba's cache) every kernel the commands use on arms of ``types``.

    Parameters
    ----------
    progress : callable(done, total, note), optional
        Called before and after each step and at each kernel numba starts compiling (``note``:
        the step and the kernel).
    types : None, "all" or iterable of str
        The module types whose kernels to compile (:func:`warmup_types`): None the default
        type's only (the paper's), "all" every registered type with a warm-up module.

    Returns
    -------
    WarmupReport

    Raises
    ------
    MissingExtraError
        numba is not installed (extra ``fast``).
    """
    from .engine import resolve

    resolve("numba")
    from ._numba_cache import watch_compilation

    t0 = time.monotonic()
    state, count, where = {"types": warmup_types(types)}, [0], [""]

    def on_compile(name, starting):
        if starting:
            count[0] += 1
            if progress is not None:
                kind = state.get("type")
                progress(done[0], len(STEPS), f"{where[0]}{f' of {kind}' if kind else ''}: {name}")

    done = [0]
    with watch_compilation(on_compile):
        for name, step in STEPS:
            where[0] = name
            if progress is not None:
                progress(done[0], len(STEPS), name)
            step(state)
            done[0] += 1
        if progress is not None:
            progress(done[0], len(STEPS), "done")
    return WarmupReport(compiled=count[0], seconds=time.monotonic() - t0, steps=tuple(n for n, _ in STEPS),
                        types=state["types"])
