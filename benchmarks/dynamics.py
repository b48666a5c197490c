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
  n <= PINOCCHIO_N_MAX only (the parser's model); a check line: the API-built tree
  (shrm.verify.pinocchio_tree) against the parser's, rnea at the same (q, v, a);
- beyond PINOCCHIO_N_MAX (n = 100): rnea of the tree built by shrm.verify.pinocchio_tree, by
  segments (SegmentedRnea: one pin.Data of nv = 1200 would hold nv^3 tensors, ~100 GB) at the
  keyframe's q and random v, a: the segments' rnea calls alone and the whole segmented call,
  with the build's time and resident memory.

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


#: the largest arm Pinocchio's MJCF parser and one pin.Data are used on here: both grow steeply
#: (the parser alone 0.36 s and 0.44 GB at n = 20, out of memory under 8 GB at n = 100; a Data
#: holds nv^3 tensors of second-order derivatives, 4 GB at nv = 400); beyond it the tree is
#: built by shrm.verify.pinocchio_tree and its rnea run by segments (SegmentedRnea)
PINOCCHIO_N_MAX = 10
#: modules per segment of the segmented rnea (20 models of nv <= 66 at n = 100)
PINOCCHIO_SEGMENT = 5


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
    try:
        import pinocchio as pin
    except ImportError:
        return [(f"Pinocchio, n = {n}", "pinocchio not installed (pip install pin)")]
    if n > PINOCCHIO_N_MAX:
        return _pinocchio_segmented_rows(pin, arm, legs, poses, inert, n, repeat)
    from shrm.tolerances import CLOSURE_TOL_DEFAULT
    from shrm.verify.pinocchio_dynamics import _state, pinocchio_inverse_dynamics

    helper = _median(lambda: pinocchio_inverse_dynamics(arm, legs, poses, rd, rdd, inert, load=W),
                     _helper_repeat(n, repeat), warm=n < 10)
    model, data, _, q, v, _ = _state(pin, arm, legs, poses, rd, inert, CLOSURE_TOL_DEFAULT)
    a = np.random.default_rng(3).normal(size=model.nv)
    rnea = _per(_median(lambda: [pin.rnea(model, data, q, v, a) for _ in range(100)], repeat), 100)
    return [(f"Pinocchio rnea, n = {n} (nv = {model.nv}), MJCF parser's tree", rnea),
            (f"Pinocchio constrained inverse dynamics (helper), n = {n}", helper),
            (f"Pinocchio check, n = {n}", _tree_check(pin, arm, legs, poses, inert, model, q, v, a))]


def _tree_check(pin, arm, legs, poses, inert, model, q, v, a):
    """The API-built tree (and its rnea by one-module segments) against the parser's, as text."""
    from shrm.verify.mjcf import arm_mjcf
    from shrm.verify.pinocchio_tree import SegmentedRnea, build_tree

    xml = arm_mjcf(arm, legs, poses, inertia=inert).xml
    tree = build_tree(pin, xml)
    if list(tree.names) != list(model.names) or tree.nq != model.nq:
        return "API-built tree: joints differ from the parser's"
    ref = np.array(pin.rnea(model, model.createData(), q, v, a))
    rel = lambda t: np.abs(t - ref).max() / np.abs(ref).max()
    seg = SegmentedRnea(pin, xml, [f"m{k}_base" for k in range(2, arm.n + 1)])
    return (f"rnea max rel. diff. to the parser's tree: API-built {rel(pin.rnea(tree, tree.createData(), q, v, a)):.2g}, "
            f"by 1-module segments {rel(seg.rnea(q, v, a)):.2g} (nq {tree.nq}, nv {tree.nv})")


def _rss():
    """The process's resident memory (bytes)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def _pinocchio_segmented_rows(pin, arm, legs, poses, inert, n, repeat):
    """rnea of the API-built tree (shrm.verify.pinocchio_tree) by segments of PINOCCHIO_SEGMENT
    modules at the keyframe's q and random v, a: the segments' rnea calls alone, and the whole
    call (+ each cut's forward kinematics)."""
    from shrm.verify.mjcf import arm_mjcf
    from shrm.verify.pinocchio_dynamics import _configuration
    from shrm.verify.pinocchio_tree import SegmentedRnea, build_tree

    mj = arm_mjcf(arm, legs, poses, inertia=inert)
    m0, t0 = _rss(), time.perf_counter()
    seg = SegmentedRnea(pin, mj.xml, [f"m{k}_base" for k in range(1 + PINOCCHIO_SEGMENT, n + 1, PINOCCHIO_SEGMENT)])
    build, mem = time.perf_counter() - t0, (_rss() - m0) / 1e6
    q = _configuration(pin, build_tree(pin, mj.xml), mj)
    v, a = np.random.default_rng(3).normal(size=(2, seg.nv))
    parts = list(zip(seg.segs, seg._local(q, v, a)))
    rnea = _median(lambda: [pin.rnea(s["m"], s["d"], *x, s["fext"]) for s, x in parts], repeat)
    whole = _median(lambda: seg.rnea(q, v, a), repeat)
    k = len(seg.segs)
    return [(f"Pinocchio rnea, n = {n} (nv = {seg.nv}), API-built tree, {k} segments' calls", rnea),
            (f"Pinocchio segmented rnea (+ cuts' kinematics), n = {n}", whole),
            (f"Pinocchio build, n = {n}", f"API builder, {k} segments of {PINOCCHIO_SEGMENT} modules: {build:.2f} s, "
                                          f"{mem:.0f} MB resident"),
            (f"Pinocchio constrained inverse dynamics (helper), n = {n}",
             f"not run (it needs the MJCF parser's model and one Data: n <= {PINOCCHIO_N_MAX})")]


def _ratio(rows, name, t, prefix):
    """t's median over the median of the row ``prefix`` of the same n, as text."""
    n = name.split("n = ")[1].split()[0].rstrip(",")
    ref = next((t2 for k, t2 in rows if k.startswith(prefix) and f"n = {n} " in k), None)
    return f"{t[0] / ref[0]:>10.3g}" if isinstance(ref, tuple) else f"{'':>10}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--n", type=int, nargs="+", default=[4, 100], help="the arms' numbers of modules (default 4 100)")
    ap.add_argument("--quick", action="store_true", help="a smoke test: small batch, few repeats")
    a = ap.parse_args(argv)
    batch, repeat = (8, 2) if a.quick else (a.batch, a.repeat)
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} (before)")
    rows = [r for n in a.n for r in _rows(n, batch, repeat)]
    print(f"{'row':<72} {'us / sample':>12} {'best':>10} {'/ mj_inv':>10} {'/ rnea':>10}")
    for name, t in rows:
        if not isinstance(t, tuple):
            print(f"{name:<72} {t}")
            continue
        print(f"{name:<72} {t[0] * 1e6:>12.1f} {t[1] * 1e6:>10.1f} {_ratio(rows, name, t, 'MuJoCo mj_inverse')} "
              f"{_ratio(rows, name, t, 'Pinocchio rnea')}")
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} (after)")


if __name__ == "__main__":
    main()
