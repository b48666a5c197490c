"""The cases of tests/test_split_golden.py: arm_ik, arm_path and the working-mode continuation
on both engines, every option, reachable and unreachable targets.  Each case gives a flat dict
{field: ndarray} of its result (every field of the result object; an error gives its message).

Recorded once from the code before the split of ``arm/ik/_kernels`` and
``numerics/continuation`` (``python tests/golden/split_cases.py``, from the repository root with
``PYTHONPATH=src``) into ``split.npz``, with the platform it was recorded on (the bits of numpy's
sin, cos and OpenBLAS depend on the CPU: tests/golden/record.py); the test recomputes every case
and compares bit for bit on that platform.
"""
import dataclasses
import inspect
import pathlib

import numpy as np

import shrm
from shrm.arm.path import arm_path
from shrm.modules.ups_ps_rps.working_mode import continuation, follow_leg_path, home_pose
from shrm.errors import ShrmError

HERE = pathlib.Path(__file__).resolve().parent
GOLDEN = HERE / "split.npz"
PAPER = HERE.parent.parent / "examples" / "paper.toml"
ENGINES = ("numba", "numpy")


def _paper(n, strokes=None, rates=False):
    """The paper's arm of n modules (Table I cycled), its nominal legs, L, l."""
    cfg = shrm.load_config(PAPER)
    mods = [cfg.modules[k % 4] for k in range(n)]
    nominal = np.array([m.legs for m in mods])
    st = None if strokes is None else np.stack([nominal * (1 - strokes), nominal * (1 + strokes)], -1)
    rl = np.full((n, 3), 0.05) if rates else None
    arm = shrm.Arm.alternating([shrm.UpsPsRps(m.L, m.l) for m in mods], strokes=st, rate_limits=rl, legs=nominal)
    return arm, nominal, np.array([m.L for m in mods]), np.array([m.l for m in mods])


def _working(L, l, legs):
    N, n = legs.shape[:2]
    return continuation(np.broadcast_to(L, (N, n)), np.broadcast_to(l, (N, n)), legs)[0]


def _sigma_floor(arm, nom):
    """The smallest module sigma_min at the nominal legs (a sing_tol just below it makes
    steps refused: SINGULAR)."""
    return float(shrm.arm_ik(arm, shrm.arm_fk_modules(arm, _working(*_paper(arm.n)[2:], nom[None])).platform2world[:, -1],
                             start=nom, max_iter=0, engine="numpy").sigma_min.min())


#: arm_ik's branch rule of the recorded code: "tracked" (the branch tracked from the start).
#: The recordings were made before ``branch`` existed; with it, "tracked" must give their bits
#: (the "working" rule is checked against shrm solve in tests/test_ik_branch.py).
TRACKED = {"branch": "tracked"} if "branch" in inspect.signature(shrm.arm_ik).parameters else {}
#: fields added after the recording: ArmIK's (tests/test_ik_branch.py checks them) and ArmPath's
#: column names (tests/test_golden_pathio.py, tests/test_toy_cli.py)
NEW_FIELDS = {"ArmIK": ("other_branch", "branch"), "ArmPath": ("names",)}


def _fields(obj):
    """Every field of a result (dataclass, tuple, dict) as {name: ndarray}."""
    if dataclasses.is_dataclass(obj):
        obj = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)
               if f.name not in NEW_FIELDS.get(type(obj).__name__, ())}
    elif isinstance(obj, tuple):
        obj = {str(i): v for i, v in enumerate(obj)}
    out = {}
    for name, v in obj.items():
        if isinstance(v, (dict, tuple)) or dataclasses.is_dataclass(v):
            out.update({f"{name}.{k}": a for k, a in _fields(v).items()})
        elif v is None:
            out[name] = np.array("<None>")
        else:
            out[name] = np.asarray(v)
    return out


def _run(fn):
    try:
        return _fields(fn())
    except ShrmError as e:  # (SingularityError included): the message and the class
        return {"error": np.array(f"{type(e).__name__}: {e}")}


def _ik_cases(eng):
    """(name, thunk) of arm_ik on engine ``eng``."""
    small = eng == "numpy"
    N = 4 if small else 16
    arm, nom, L, l = _paper(4)
    rng = np.random.default_rng(11)
    legs = nom * rng.uniform(0.85, 1.15, (N,) + nom.shape)
    T = shrm.arm_fk_modules(arm, _working(L, l, legs)).platform2world[:, -1]
    far = T.copy()
    far[:, :3, 3] *= 10.0  # unreachable
    mix = np.concatenate([T[: N // 2], far[N // 2:]])
    starts = nom * rng.uniform(0.95, 1.05, (N,) + nom.shape)
    sposes = _working(L, l, starts)
    w = rng.uniform(0.5, 2.0, 4)
    sarm, snom, sL, sl = _paper(4, strokes=0.1)
    slegs = snom * rng.uniform(0.8, 1.2, (N,) + snom.shape)  # some beyond the strokes
    sT = shrm.arm_fk_modules(sarm, _working(sL, sl, slegs)).platform2world[:, -1]
    arm6, nom6, L6, l6 = _paper(6)
    legs6 = nom6 * rng.uniform(0.8, 1.2, (N // 2,) + nom6.shape)
    T6 = shrm.arm_fk_modules(arm6, _working(L6, l6, legs6)).platform2world[:, -1]
    c = {
        "poses": lambda: shrm.arm_ik(arm, T, start=nom, engine=eng, **TRACKED),
        "default_start": lambda: shrm.arm_ik(arm, T, engine=eng, **TRACKED),
        "mixed": lambda: shrm.arm_ik(arm, mix, start=nom, engine=eng, **TRACKED),
        "mixed_norestart": lambda: shrm.arm_ik(arm, mix, start=nom, restart=False, engine=eng, **TRACKED),
        "points": lambda: shrm.arm_ik(arm, mix[:, :3, 3], start=nom, engine=eng, **TRACKED),
        "points_far": lambda: shrm.arm_ik(arm, far[:, :3, 3] * 0.4, engine=eng, **TRACKED),
        "start_poses": lambda: shrm.arm_ik(arm, T, start=starts, start_poses=sposes, engine=eng, **TRACKED),
        "start_each": lambda: shrm.arm_ik(arm, mix, start=starts, engine=eng, **TRACKED),
        "weights": lambda: shrm.arm_ik(arm, mix, start=nom, weights=w, engine=eng, **TRACKED),
        "options": lambda: shrm.arm_ik(arm, mix, start=nom, orientation_weight=0.3, tol_position=1e-8,
                                       tol_orientation=1e-6, max_iter=3, sing_tol=0.05, engine=eng, **TRACKED),
        "max_iter0": lambda: shrm.arm_ik(arm, T, start=nom, max_iter=0, engine=eng, **TRACKED),
        "singtol_high": lambda: shrm.arm_ik(arm, T, start=nom, sing_tol=0.5, engine=eng, **TRACKED),
        "singtol_near": lambda: shrm.arm_ik(arm, mix, start=nom, sing_tol=0.9 * _sigma_floor(arm, nom), engine=eng, **TRACKED),
        "strokes": lambda: shrm.arm_ik(sarm, sT, engine=eng, **TRACKED),
        "strokes_points": lambda: shrm.arm_ik(sarm, sT[:, :3, 3], restart=False, engine=eng, **TRACKED),
        "strokes_weights": lambda: shrm.arm_ik(sarm, sT, weights=w, orientation_weight=2.0, engine=eng, **TRACKED),
        "n6": lambda: shrm.arm_ik(arm6, T6, engine=eng, **TRACKED),
        "one": lambda: shrm.arm_ik(arm, T[0], start=nom, engine=eng, **TRACKED),
        "batch2d": lambda: shrm.arm_ik(arm, T[:4].reshape(2, 2, 4, 4), start=nom, engine=eng, **TRACKED),
        "empty": lambda: shrm.arm_ik(arm, T[:0], start=nom, engine=eng, **TRACKED),
        "bad_target": lambda: shrm.arm_ik(arm, T * 1.5, start=nom, engine=eng, **TRACKED),
        "bad_start": lambda: shrm.arm_ik(sarm, sT, start=snom * 2, engine=eng, **TRACKED),
    }
    return [(f"ik/{eng}/{k}", f) for k, f in c.items()]


def _path_cases(eng):
    N = 6 if eng == "numpy" else 16
    arm, nom, L, l = _paper(4, strokes=0.15, rates=True)
    T0 = shrm.arm_fk_modules(arm, _working(L, l, nom[None])).platform2world[0, -1]
    s = np.linspace(0, 1, N)
    line = np.repeat(T0[None], N, 0)
    line[:, 0, 3] += 0.08 * s
    line[:, 2, 3] -= 0.05 * s
    far = line.copy()
    far[:, 2, 3] += 2.0 * s  # leaves the workspace
    c = {
        "line": lambda: arm_path(arm, line, engine=eng),
        "line_points": lambda: arm_path(arm, line[:, :3, 3], start=nom, duration=3.0, engine=eng),
        "far": lambda: arm_path(arm, far, weights=np.arange(1.0, 5.0), max_iter=20, engine=eng),
        "options": lambda: arm_path(arm, line, orientation_weight=0.2, tol_position=1e-9, tol_orientation=1e-7,
                                    sing_tol=0.02, engine=eng),
    }
    return [(f"path/{eng}/{k}", f) for k, f in c.items()]


def _continuation_cases(eng):
    rng = np.random.default_rng(5)
    cfg = shrm.load_config(PAPER)
    L = np.array([m.L for m in cfg.modules] * 5)
    l = np.array([m.l for m in cfg.modules] * 5)
    nom = np.array([m.legs for m in cfg.modules] * 5)
    legs = nom * rng.uniform(0.9, 1.1, nom.shape)
    wild = nom * rng.uniform(0.2, 2.5, nom.shape)  # some meet singularities or have no home pose
    x0, r0 = home_pose(L, l, legs)
    grid = np.linspace(0, 1, 7)
    c = {
        "modes": lambda: continuation(L, l, legs, engine=eng),
        "modes_opts": lambda: continuation(L, l, legs, n_steps=3, tol=1e-11, sing_tol=0.05, max_halvings=4,
                                           engine=eng),
        "modes_flag": lambda: continuation(L, l, wild, on_failure="flag", engine=eng),
        "modes_raise": lambda: continuation(L, l, wild, engine=eng),
        "modes_one": lambda: continuation(L[0], l[0], legs[0], engine=eng),
        "modes_scaled": lambda: continuation(L * 8, l * 8, legs * 8, engine=eng),
        "follow_grid": lambda: follow_leg_path(L, l, x0, r0, legs, grid=grid, engine=eng),
        "follow_grid_part": lambda: follow_leg_path(L, l, x0, r0, legs, grid=[0.25, 0.5], n_steps=2, engine=eng),
        "follow_flag": lambda: follow_leg_path(L, l, x0, r0, wild, grid=grid, on_failure="flag", sing_tol=0.1,
                                               engine=eng),
        "follow_raise": lambda: follow_leg_path(L, l, x0, r0, wild, sing_tol=0.1, where=[f"m{k}" for k in range(20)],
                                                origin="here", advice="try again", engine=eng),
        "follow_tol": lambda: follow_leg_path(L, l, x0, r0, legs, tol=np.full(20, 1e-9), max_halvings=1,
                                              n_steps=1, on_failure="flag", engine=eng),
        "bad_grid": lambda: follow_leg_path(L, l, x0, r0, legs, grid=[0.5, 0.2], engine=eng),
        "bad_steps": lambda: follow_leg_path(L, l, x0, r0, legs, n_steps=0, engine=eng),
        "bad_failure": lambda: follow_leg_path(L, l, x0, r0, legs, on_failure="x", engine=eng),
    }
    return [(f"cont/{eng}/{k}", f) for k, f in c.items()]


def cases():
    """Every (name, thunk)."""
    out = []
    for eng in ENGINES:
        out += _ik_cases(eng) + _path_cases(eng) + _continuation_cases(eng)
    return out


def compute():
    """{case/field: ndarray} of every case."""
    out = {}
    for name, fn in cases():
        out.update({f"{name}/{k}": v for k, v in _run(fn).items()})
    return out


def platform():
    """The platform the bits depend on (:func:`record.platform`: numpy's SIMD level, OpenBLAS's core)."""
    import record

    return record.platform()


if __name__ == "__main__":
    data = compute()
    data["platform"] = np.array(platform())
    np.savez_compressed(GOLDEN, **data)
    print(f"{len(cases())} cases, {len(data)} fields -> {GOLDEN}")
