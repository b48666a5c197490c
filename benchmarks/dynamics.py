"""Inverse dynamics per sample: shrm.dynamics (compiled and numpy) for arms of n = 4 and n = 100 modules, and
MuJoCo's mj_inverse on the same state of the same model (the exported MJCF with the same
inertias), in one run, one thread (only ratios of one run compare on a shared machine).

    PYTHONPATH=src .venv/bin/python benchmarks/dynamics.py [--batch 256] [--repeat 7]
    PYTHONPATH=src .venv/bin/python benchmarks/dynamics.py --quick     # smoke test

Arms: examples/paper.toml's four modules, and 100 modules (those four repeated, twist 60 deg),
at the nominal legs, random leg rates and accelerations (|.| <= 0.3 m/s, m/s^2), every body
massive (random inertias).  Rows:

- shrm compiled (engine "numba", :mod:`shrm.dynamics.compiled`) and numpy (the reference), one
  sample per call (median of --repeat calls), and per sample in a batch of --batch samples (the
  call's time / batch); the compiled kernel alone (its packed arrays given) per sample;
- MuJoCo mj_inverse: one call at the settled state with its qvel and qacc (constraints
  disabled: the M qacc + bias part that shrm.verify.mujoco_dynamics uses), and that whole
  helper (settle, constraint rows, mj_jacDot, mj_inverse, the multipliers) per sample.

The last column: each row's time over MuJoCo's mj_inverse of the same arm in the same run.
The issue's targets (compiled): n = 4 <= 10 us, n = 100 <= 200 us.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import pathlib  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))


def _median(fn, repeat):
    fn()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


def _arm(n):
    from shrm.arm.model import Arm
    from shrm.io.config import load_config

    cfg = load_config(ROOT / "examples" / "paper.toml")
    base = Arm.from_config(cfg)
    mods = tuple(base.modules[k % 4] for k in range(n))
    arm = Arm.alternating(mods, base.twist_angles[1]) if n != 4 else base
    legs = np.array([cfg.modules[k % 4].legs for k in range(n)], float)
    return cfg, arm, legs


def _rows(n, batch, repeat):
    from test_dynamics import _random_inertia
    from shrm.dynamics import inverse_dynamics

    cfg, arm, legs = _arm(n)
    rng = np.random.default_rng(1)
    inert = _random_inertia(arm, rng)
    poses = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs, tail=(3,))
    rd, rdd = rng.uniform(-0.3, 0.3, (2, batch) + legs.shape)
    W = np.r_[cfg.force, cfg.torque]
    rows = []
    for engine in ("numba", "numpy"):
        call = lambda k: inverse_dynamics(arm, legs, rd[k], rdd[k], inert, load=W, poses=poses, engine=engine)
        one = _median(lambda: call(0), repeat)
        many = _median(lambda: call(slice(None)), max(1, repeat // 2))
        rows += [(f"shrm {engine}, n = {n}, 1 sample per call", one), (f"shrm {engine}, n = {n}, batch {batch}", many / batch)]
    rows.insert(2, (f"shrm numba kernel alone, n = {n}, batch {batch}", _kernel_alone(arm, inert, poses, rd, rdd, W, repeat) / batch))
    return rows + _mujoco_rows(arm, legs, poses, rd[0], rdd[0], inert, W, n, repeat)


def _kernel_alone(arm, inert, poses, rd, rdd, W, repeat):
    """The compiled kernel's time on its packed arrays (no frames, no point rows, no packing)."""
    from shrm.dynamics import _kernels, compiled

    seen = {}
    real = _kernels.inverse_dynamics
    _kernels.inverse_dynamics = lambda *a: seen.setdefault("args", a) and real(*a)
    try:
        compiled.parts(arm, compiled.model(arm, inert), np.broadcast_to(poses, rd.shape), rd, rdd,
                       np.broadcast_to(W, rd.shape[:1] + (6,)))
    finally:
        _kernels.inverse_dynamics = real
    return _median(lambda: real(*seen["args"]), repeat)


def _mujoco_rows(arm, legs, poses, rd, rdd, inert, W, n, repeat):
    try:
        import mujoco
    except ImportError:
        return [(f"MuJoCo, n = {n}", "mujoco not installed (pip install mujoco)")]
    from shrm.verify.mjcf import arm_mjcf
    from shrm.verify.mujoco_check import load_model
    from shrm.verify.mujoco_dynamics import mujoco_inverse_dynamics

    helper = _median(lambda: mujoco_inverse_dynamics(arm, legs, poses, rd, rdd, inert, load=W), max(1, repeat // 3))
    m = load_model(mujoco, arm_mjcf(arm, legs, poses, inertia=inert))
    d = mujoco.MjData(m)
    d.qpos[:] = m.key_qpos[0]
    d.qvel[:] = np.random.default_rng(2).normal(size=m.nv)
    d.qacc[:] = np.random.default_rng(3).normal(size=m.nv)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    inv = _median(lambda: [mujoco.mj_inverse(m, d) for _ in range(100)], repeat) / 100
    return [(f"MuJoCo mj_inverse, n = {n} (nv = {m.nv})", inv),
            (f"MuJoCo constrained inverse dynamics (helper), n = {n}", helper)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--quick", action="store_true", help="a smoke test: small batch, few repeats")
    a = ap.parse_args(argv)
    batch, repeat = (8, 2) if a.quick else (a.batch, a.repeat)
    rows = _rows(4, batch, repeat) + _rows(100, batch, repeat)
    print(f"{'row':<58} {'us / sample':>12} {'/ mj_inverse':>13}")
    for name, t in rows:
        n = name.split("n = ")[1].split()[0].rstrip(",")
        ref = next((t2 for k, t2 in rows if k.startswith("MuJoCo mj_inverse") and f"n = {n} " in k), None)
        ratio = f"{t / ref:>13.3g}" if isinstance(t, float) and isinstance(ref, float) else ""
        print(f"{name:<58} {t * 1e6:>12.1f} {ratio}" if isinstance(t, float) else f"{name:<58} {t}")

if __name__ == "__main__":
    main()
