"""Inverse dynamics per sample: shrm.dynamics (compiled and numpy) for arms of n = 4 and n = 100 modules, and
MuJoCo's mj_inverse and Pinocchio's rnea on the same state of the same model (the exported MJCF
with the same inertias), in one run, one thread (only ratios of one run compare on a shared
machine).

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
  helper (settle, constraint rows, mj_jacDot, mj_inverse, the multipliers) per sample;
- Pinocchio rnea: one call on the spanning tree at the state of shrm.verify.pinocchio_dynamics
  (its tau = M a + C v + g, the loops' constraints apart), and that whole helper (the model
  from the MJCF, the projection onto the loops, v and a, rnea, the multipliers) per sample;
  n = 4 only (PINOCCHIO_N_MAX).

Columns: the median over --repeat calls per sample, the best of them (a shared machine's
load only adds), and the median over MuJoCo's mj_inverse and over Pinocchio's rnea of the
same arm in the same run.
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


def _median(fn, repeat, warm=True):
    """(median, best) of ``repeat`` timed calls of fn (s), after one untimed call (``warm``)."""
    if warm:
        fn()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out), min(out)


def _per(t, k):
    """A (median, best) time per one of k."""
    return (t[0] / k, t[1] / k)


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
        many = _median(lambda: call(slice(None)), repeat if engine == "numba" else max(1, repeat // 2))
        rows += [(f"shrm {engine}, n = {n}, 1 sample per call", one), (f"shrm {engine}, n = {n}, batch {batch}", _per(many, batch))]
    rows.insert(2, (f"shrm numba kernel alone, n = {n}, batch {batch}", _per(_kernel_alone(arm, inert, poses, rd, rdd, W, repeat), batch)))
    print(f"n = {n}: shrm rows done", file=sys.stderr, flush=True)
    rows += _mujoco_rows(arm, legs, poses, rd[0], rdd[0], inert, W, n, repeat)
    print(f"n = {n}: MuJoCo rows done", file=sys.stderr, flush=True)
    return rows + _pinocchio_rows(arm, legs, poses, rd[0], rdd[0], inert, W, n, repeat)


def _kernel_alone(arm, inert, poses, rd, rdd, W, repeat):
    """The compiled kernel's time on its packed arrays (no frames, no point rows, no packing)."""
    from shrm.dynamics import _kernels, compiled

    seen = []
    real = _kernels.inverse_dynamics
    _kernels.inverse_dynamics = lambda *a: seen.append(a) or real(*a)
    try:
        compiled.parts(arm, compiled.model(arm, inert), np.broadcast_to(poses, rd.shape), rd, rdd,
                       np.broadcast_to(W, rd.shape[:1] + (6,)))
    finally:
        _kernels.inverse_dynamics = real
    return _median(lambda: [real(*a) for a in seen], repeat)


#: the largest arm Pinocchio is run on here (its model of the n = 100 MJCF, or the projection
#: onto its loops, took more than 20 GB and was killed on the 23 GB machine)
PINOCCHIO_N_MAX = 10


def _helper_repeat(n, repeat):
    """The engines' whole helpers take seconds at n = 100: one call there, no warm-up."""
    return max(1, repeat // 3) if n < 10 else 1


def _mujoco_rows(arm, legs, poses, rd, rdd, inert, W, n, repeat):
    try:
        import mujoco
    except ImportError:
        return [(f"MuJoCo, n = {n}", "mujoco not installed (pip install mujoco)")]
    from shrm.verify.mjcf import arm_mjcf
    from shrm.verify.mujoco_check import load_model
    from shrm.verify.mujoco_dynamics import mujoco_inverse_dynamics

    helper = _median(lambda: mujoco_inverse_dynamics(arm, legs, poses, rd, rdd, inert, load=W), _helper_repeat(n, repeat),
                     warm=n < 10)
    m = load_model(mujoco, arm_mjcf(arm, legs, poses, inertia=inert))
    d = mujoco.MjData(m)
    d.qpos[:] = m.key_qpos[0]
    d.qvel[:] = np.random.default_rng(2).normal(size=m.nv)
    d.qacc[:] = np.random.default_rng(3).normal(size=m.nv)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    inv = _per(_median(lambda: [mujoco.mj_inverse(m, d) for _ in range(100)], repeat), 100)
    return [(f"MuJoCo mj_inverse, n = {n} (nv = {m.nv})", inv),
            (f"MuJoCo constrained inverse dynamics (helper), n = {n}", helper)]


def _pinocchio_rows(arm, legs, poses, rd, rdd, inert, W, n, repeat):
    if n > PINOCCHIO_N_MAX:
        return [(f"Pinocchio, n = {n}", "not run (PINOCCHIO_N_MAX: > 20 GB at n = 100)")]
    try:
        import pinocchio as pin
    except ImportError:
        return [(f"Pinocchio, n = {n}", "pinocchio not installed (pip install pin)")]
    from shrm.tolerances import CLOSURE_TOL_DEFAULT
    from shrm.verify.pinocchio_dynamics import _state, pinocchio_inverse_dynamics

    helper = _median(lambda: pinocchio_inverse_dynamics(arm, legs, poses, rd, rdd, inert, load=W),
                     _helper_repeat(n, repeat), warm=n < 10)
    model, data, _, q, v, _ = _state(pin, arm, legs, poses, rd, inert, CLOSURE_TOL_DEFAULT)
    a = np.random.default_rng(3).normal(size=model.nv)
    rnea = _per(_median(lambda: [pin.rnea(model, data, q, v, a) for _ in range(100)], repeat), 100)
    return [(f"Pinocchio rnea, n = {n} (nv = {model.nv})", rnea),
            (f"Pinocchio constrained inverse dynamics (helper), n = {n}", helper)]


def _ratio(rows, name, t, prefix):
    """t's median over the median of the row ``prefix`` of the same n, as text."""
    n = name.split("n = ")[1].split()[0].rstrip(",")
    ref = next((t2 for k, t2 in rows if k.startswith(prefix) and f"n = {n} " in k), None)
    return f"{t[0] / ref[0]:>10.3g}" if isinstance(ref, tuple) else f"{'':>10}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--quick", action="store_true", help="a smoke test: small batch, few repeats")
    a = ap.parse_args(argv)
    batch, repeat = (8, 2) if a.quick else (a.batch, a.repeat)
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} (before)")
    rows = _rows(4, batch, repeat) + _rows(100, batch, repeat)
    print(f"{'row':<58} {'us / sample':>12} {'best':>10} {'/ mj_inv':>10} {'/ rnea':>10}")
    for name, t in rows:
        if not isinstance(t, tuple):
            print(f"{name:<58} {t}")
            continue
        print(f"{name:<58} {t[0] * 1e6:>12.1f} {t[1] * 1e6:>10.1f} {_ratio(rows, name, t, 'MuJoCo mj_inverse')} "
              f"{_ratio(rows, name, t, 'Pinocchio rnea')}")
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} (after)")


if __name__ == "__main__":
    main()
