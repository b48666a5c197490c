"""The cases of tests/test_core_golden.py: arm_ik on both engines with the working and the
tracked branch rule, a few hundred targets of examples/paper_limits.toml and
examples/paper.toml, the arms' working modes (the continuation from home) and their
off-working-branch codes, and the modules' own continuation (:meth:`ModuleType.follow`).

Recorded once from the code before arm/ik, arm/working_mode.py and arm/branch.py were made
type-generic (``python tests/golden/core_cases.py`` from the repository root with
``PYTHONPATH=src``) into ``core.npz`` with the platform it was recorded on (as
tests/golden/split_cases.py, whose field walk this reuses); the test recomputes every case and
compares bit for bit on that platform.
"""
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import shrm.modules  # noqa: E402,F401  (before split_cases: the import order of the recorded code)
import split_cases  # noqa: E402

import shrm  # noqa: E402
from shrm.arm.branch import off_working_branch  # noqa: E402
from shrm.arm.ik.start import start_poses_of  # noqa: E402
from shrm.engine import use_engine  # noqa: E402

GOLDEN = HERE / "core.npz"
EXAMPLES = HERE.parent.parent / "examples"
ENGINES = ("numba", "numpy")


def _arm(name):
    return shrm.Arm.from_config(shrm.load_config(EXAMPLES / name))


def _targets(arm, n, spread, seed):
    """n end poses (n, 4, 4) of legs spread around the nominal ones, through the working modes."""
    rng = np.random.default_rng(seed)
    legs = np.asarray(arm.legs) * rng.uniform(1 - spread, 1 + spread, (n, arm.n, arm.dof))
    if arm.leg_bounds is not None:
        b = np.asarray(arm.leg_bounds)
        legs = np.clip(legs, b[..., 0], b[..., 1])
    poses = start_poses_of(arm, legs, None, (n,), "golden")
    T = shrm.arm_fk_modules(arm, poses, engine="numpy").platform2world[:, -1]
    far = T.copy()
    far[n // 2:, :3, 3] *= 1.6  # half of them out of reach
    return legs, poses, T, far


def _ik_cases(eng):
    n = 240 if eng == "numba" else 48
    out = []
    for name, seed in (("paper_limits.toml", 3), ("paper.toml", 4)):
        arm = _arm(name)
        legs, poses, T, far = _targets(arm, n, 0.12, seed)
        key = name.split(".")[0]
        for br in ("working", "tracked"):
            out += [(f"ik/{eng}/{key}/{br}/poses", lambda a=arm, t=T, b=br: shrm.arm_ik(a, t, branch=b, engine=eng)),
                    (f"ik/{eng}/{key}/{br}/far", lambda a=arm, t=far, b=br: shrm.arm_ik(a, t, branch=b, engine=eng)),
                    (f"ik/{eng}/{key}/{br}/points",
                     lambda a=arm, t=far[:, :3, 3], b=br: shrm.arm_ik(a, t, branch=b, restart=False, engine=eng))]
        out += [(f"ik/{eng}/{key}/start_poses",
                 lambda a=arm, t=T, s=legs[::-1].copy(), p=poses[::-1].copy():
                 shrm.arm_ik(a, t, start=s, start_poses=p, engine=eng)),
                (f"branch/{eng}/{key}",
                 lambda a=arm, r=legs, p=poses: {"codes": off_working_branch(a, r, p[::-1].copy(), engine=eng)}),
                (f"branch/{eng}/{key}/same", lambda a=arm, r=legs, p=poses: {"codes": off_working_branch(a, r, p, engine=eng)})]
    return out


def _mode_cases(eng):
    out = []
    for name, seed in (("paper_limits.toml", 7), ("paper.toml", 8)):
        arm = _arm(name)
        rng = np.random.default_rng(seed)
        legs = np.asarray(arm.legs) * rng.uniform(0.7, 1.3, (64, arm.n, arm.dof))
        key = name.split(".")[0]
        out += [(f"modes/{eng}/{key}", lambda a=arm, r=legs: _modes(a, r, eng))]
        for g, (mod, idx, _) in enumerate(arm.groups):
            r1 = legs[:, idx]
            x0 = np.asarray(mod.home_pose(r1), float)  # at the mean legs: the continuation's start
            r0 = np.asarray(mod.ik(x0), float)
            out.append((f"follow/{eng}/{key}/{g}", lambda m=mod, a=r0, b=r1, x=x0: m.follow(a, b, x, engine=eng)))
    return out


def _modes(arm, legs, eng):
    """The working modes of the arm's modules at legs (U, n, dof) under engine ``eng``."""
    with use_engine(eng):
        return {"poses": start_poses_of(arm, legs, None, (legs.shape[0],), "golden")}


def cases():
    """Every (name, thunk)."""
    out = []
    for eng in ENGINES:
        out += _ik_cases(eng)
    out += _mode_cases("numba") + _mode_cases("numpy")
    return out


def compute():
    """{case/field: ndarray} of every case."""
    out = {}
    for name, fn in cases():
        out.update({f"{name}/{k}": v for k, v in split_cases._run(fn).items()})
    return out


if __name__ == "__main__":
    data = compute()
    data["platform"] = np.array(split_cases.platform())
    np.savez_compressed(GOLDEN, **data)
    print(f"{len(cases())} cases, {len(data)} fields -> {GOLDEN}")
