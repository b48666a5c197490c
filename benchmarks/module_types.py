"""Per module type, in one run: all-modes FK, whole-arm IK and the sweep, each type beside the
2-UPS/PS+RPS rows of the same run (ratios; on a shared machine only ratios of one run compare).

    PYTHONPATH=src .venv/bin/python benchmarks/module_types.py [--batch 20000] [--targets 30]
    PYTHONPATH=src .venv/bin/python benchmarks/module_types.py --quick     # smoke test

Types: the example configs examples/paper.toml (2-UPS/PS+RPS, the baseline) and
examples/rps3.toml (3-RPS), whichever this shrm loads.  Rows, one thread:

- all-modes FK per module: random modules of the type (L in [0.3, 2] m, l in [0.2, 1.2] L, Z in
  [0.3, 2] L, tilts within +/- 40 deg, legs by the type's ik), the compiled engine and the numpy
  engine, ``type(module).stack(...)``'s ``fk_all`` (median of --repeat calls after a warm-up);
- arm_ik per target: an arm of 10 modules (the example's modules repeated, its twist), targets
  the end poses at legs within +/- 5 % of the nominal ones, one target per call from the
  nominal legs (median over --targets targets), engine auto;
- sweep samples/s: ``evaluate(arm, legs, wrench, box=box)`` (stiffness on) over the config's
  default box, best of --rounds rounds.

A row a type cannot run (its route missing in this shrm) says why instead of a time.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import pathlib  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXAMPLES = (("2-UPS/PS+RPS", "paper.toml"), ("3-RPS", "rps3.toml"))
BASELINE = "2-UPS/PS+RPS"
#: targets of the type rows: (fk_all compiled s/module, arm_ik s/target, sweep samples/s)
TARGETS = {"3-RPS": (5e-6, 0.2e-3, 100_000)}


def fmt(t):
    return f"{t * 1e6:.3g} µs" if t < 1e-3 else f"{t * 1e3:.3g} ms" if t < 1 else f"{t:.3g} s"


def _median_time(fn, repeat):
    fn()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def _config(name, n=None):
    """The example config, with its modules repeated to n modules when n is given."""
    import tempfile

    import shrm
    text = (ROOT / "examples" / name).read_text()
    if n is not None:
        head, *mods = text.split("[[modules]]")
        text = head + "".join("[[modules]]" + mods[k % len(mods)] for k in range(n))
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(text)
    try:
        return shrm.load_config(f.name)
    finally:
        os.unlink(f.name)


def random_modules(module_type, n, rng):
    """One stacked instance of n random modules of the type and their legs (n, 3)."""
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    P = np.stack([L * rng.uniform(0.3, 2.0, n), *np.deg2rad(rng.uniform(-40, 40, (2, n)))], -1)
    mod = module_type(L=L, l=l)
    return mod, mod.ik(P)


def fk_all_time(name, mod, legs, engine, repeat):
    """Seconds per module of the type's fk_all on the batch (2-UPS/PS+RPS: shrm.module_fk_all)."""
    import shrm
    if name == BASELINE:
        call = (lambda: shrm.module_fk_all(mod.L, mod.l, legs, engine=engine))
    else:
        call = (lambda: mod.fk_all(legs, engine=engine))
    return _median_time(call, repeat) / len(legs)


def arm_ik_time(cfg, n_targets, rng):
    """Median seconds per target of shrm.arm_ik on the config's arm, one target per call."""
    import shrm
    arm = shrm.Arm.from_config(cfg)
    legs = arm.legs * rng.uniform(0.95, 1.05, (n_targets,) + arm.legs.shape)
    poses = _working_modes(arm, legs)
    T = shrm.arm_fk_modules(arm, poses).platform2world[..., -1, :, :]
    shrm.arm_ik(arm, T[0])  # warm-up (compiles or loads the kernels)
    ts, ok = [], 0
    for k in range(n_targets):
        t = time.perf_counter()
        r = shrm.arm_ik(arm, T[k])
        ts.append(time.perf_counter() - t)
        ok += bool(np.all(np.asarray(r.status) == 0))
    return statistics.median(ts), ok


def _working_modes(arm, legs):
    """The working modes (T, n, dof) at legs (T, n, dof); a shrm before the module interface
    (main of issue 24): the 2-UPS/PS+RPS continuation."""
    from shrm.arm import working_mode
    if hasattr(working_mode, "working_modes"):
        return working_mode.working_modes(arm, legs, "bench targets")
    L, l = (np.broadcast_to([float(getattr(m, k)) for m in arm.modules], legs.shape[:-1]) for k in ("L", "l"))
    return working_mode.continuation(L, l, legs)[0]


def sweep_rate(cfg, samples, rounds):
    """Samples/s (best round) of the sweep evaluator with stiffness over the config's box."""
    from shrm.arm.model import Arm
    from shrm.sweep import evaluate, sweep_settings
    from shrm.sweep.sampling import sample_chunk
    arm = Arm.from_config(cfg)
    s = sweep_settings(cfg)
    box = (s.leg_min, s.leg_max)
    legs = sample_chunk(box[0], box[1], "uniform", 1, 0, samples, samples)
    evaluate(arm, legs[:50], cfg.wrench, box=box)
    best = np.inf
    for _ in range(rounds):
        t = time.perf_counter()
        evaluate(arm, legs, cfg.wrench, box=box)
        best = min(best, time.perf_counter() - t)
    return samples / best


def _try(fn, *args):
    """fn(*args), or the one-line reason it cannot run here."""
    try:
        return fn(*args)
    except Exception as e:  # noqa: BLE001 -- a route missing in this shrm: say so in the row
        return f"not run: {type(e).__name__}: {str(e).splitlines()[0][:120] if str(e) else ''}"


def measure(a, types):
    """{type name: {row: value or reason}} of the loadable example types."""
    from shrm.modules import module_type
    rng = np.random.default_rng(20261223)
    out = {}
    for name, toml in EXAMPLES:
        if types and name not in types:
            continue
        try:
            cls = module_type(name)
            cfg = _config(toml)
        except Exception as e:  # noqa: BLE001 -- this shrm does not know the type
            print(f"{name}: skipped ({type(e).__name__}: {e})")
            continue
        mod, legs = random_modules(cls, a.batch, rng)
        rows = {"fk_all compiled": _try(fk_all_time, name, mod, legs, "numba", a.repeat)}
        nn = min(a.batch, 2000)
        sub, sub_legs = cls(L=mod.L[:nn], l=mod.l[:nn]), legs[:nn]
        rows["fk_all numpy"] = _try(fk_all_time, name, sub, sub_legs, "numpy", max(1, a.repeat // 2))
        if "ik" not in a.skip:
            rows["arm_ik 10 modules"] = _try(arm_ik_time, _config(toml, 10), a.targets, rng)
        if "sweep" not in a.skip:
            rows["sweep samples/s"] = _try(sweep_rate, cfg, a.samples, a.rounds)
        out[name] = rows
        print(f"{name}: {rows}", flush=True)
    return out


def table(res, judge=True):
    """Markdown rows: value, target (judged unless ``judge`` is False: a smoke run) and the ratio
    to the baseline type's row."""
    base = res.get(BASELINE, {})
    lines = ["| type | row | value | target | × 2-UPS/PS+RPS |", "|---|---|---|---|---|"]
    for name, rows in res.items():
        tg = TARGETS.get(name)
        for k, (row, v) in enumerate(rows.items()):
            b = base.get(row)
            if isinstance(v, tuple):  # arm_ik: (median s, reached)
                v, note = v[0], f" ({v[1]} reached)"
                b = b[0] if isinstance(b, tuple) else b
            else:
                note = ""
            if isinstance(v, str):
                lines.append(f"| {name} | {row} | {v} | | |")
                continue
            rate = row.startswith("sweep")
            cell = f"{v:,.0f}" if rate else fmt(v)
            bound = None if tg is None else {"fk_all compiled": tg[0], "arm_ik 10 modules": tg[1],
                                             "sweep samples/s": tg[2]}.get(row)
            ok = "" if bound is None or not judge else (("≥ " if rate else "≤ ") + (f"{bound:,}" if rate else fmt(bound))
                                           + (": yes" if (v >= bound if rate else v <= bound) else ": **no**"))
            ratio = f"{v / b:.3g}" if isinstance(b, float) and name != BASELINE else ""
            lines.append(f"| {name} | {row} | {cell}{note} | {ok} | {ratio} |")
    return "\n".join(lines)


def section(quick):
    """The markdown section benchmarks/run.py prints (and writes) after its table: this file's
    table at its default sizes (``--quick``'s under a smoke run)."""
    a = _parser().parse_args(["--quick"] if quick else [])
    _sizes(a)
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    return (f"Module types (`benchmarks/module_types.py`, load average {load} at the start):\n\n"
            + table(measure(a, a.types), judge=not quick))


def _sizes(a):
    if a.quick:
        a.batch, a.repeat, a.targets, a.samples, a.rounds = 500, 1, 3, 500, 1


def _parser():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=20_000, help="modules in the fk_all batch")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--targets", type=int, default=30, help="arm_ik targets")
    ap.add_argument("--samples", type=int, default=20_000, help="sweep samples per round")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--types", nargs="*", default=[], help="only these type names")
    ap.add_argument("--skip", nargs="*", default=[], choices=["ik", "sweep"])
    ap.add_argument("--quick", action="store_true")
    return ap


def main(argv=None):
    a = _parser().parse_args(argv)
    _sizes(a)
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}", flush=True)
    print(table(measure(a, a.types), judge=not a.quick))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
