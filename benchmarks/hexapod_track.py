"""6-UPS hexapod tracking (fk_track: Newton on the six leg equations, with sigma_min), per module,
one thread: the compiled kernel and the numpy engine, beside the 3-RPS and 2-UPS/PS+RPS
fk_track of the same run (ratios; on a shared machine only ratios of one run compare).

    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_track.py [--batch 20000] [--repeat 7]
    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_track.py --quick     # smoke test

Modules: the semi-regular hexapod of examples/hexapods.toml (radii 0.20 / 0.15 m, half angles
12 deg) and Dietmaier's general platform (tests/hexapod_fixtures.py's data), poses within
+/- 3 cm and 0.25 rad of a nominal pose, starts 1 cm / 0.01 rad off (a tracking step).  Time:
the median of --repeat calls on --batch modules, after a warm-up (numba compiled).  Target of
the compiled row: 2 µs per module, with the near-singularity flag (sigma_min < sing_tol, the
default 1e-8: one Cholesky factorisation of the shifted Gram matrix, the SVD only near or below
it).  The 6-UPS rows also run with ``sing_tol=0`` (Newton only: no flag) and, compiled, with
``sigma_min`` read (the value, computed when read: the Gram route where trace / sigma_min**2 <=
1e3, the semi-regular design, and the 6 x 6 Jacobi SVD above, Dietmaier's platform).
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from shrm.modules.hexapod.designs import DIETMAIER_BASE, DIETMAIER_PLATFORM  # noqa: E402

TARGET_S = 2e-6


def _median_time(fn, repeat):
    """Median wall time and median CPU time of this process (s) of ``repeat`` calls of ``fn``
    after one warm-up: on a loaded machine the CPU time is the truer cost of the call."""
    fn()
    ts, cs = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        ts.append(time.perf_counter() - t)
        cs.append(time.process_time() - c)
    return statistics.median(ts), statistics.median(cs)


def _hexapod_case(name, n, rng):
    from shrm.modules.hexapod.geometry import semi_regular
    from shrm.modules.hexapod.module import Hexapod
    if name == "semi-regular":
        m, h = Hexapod(base=semi_regular(0.2, 12.0), platform=semi_regular(0.15, 12.0, platform=True)), 0.27
    else:
        m, h = Hexapod(base=DIETMAIER_BASE, platform=DIETMAIER_PLATFORM), 0.8
    x = np.concatenate([rng.uniform(-0.03, 0.03, (n, 3)) + [0, 0, h], rng.uniform(-0.15, 0.15, (n, 3))], -1)
    return m, m.ik(x), x + rng.uniform(-0.01, 0.01, x.shape)


def _three_leg_case(type_name, n, rng):
    from shrm.modules import module_type
    cls = module_type(type_name)
    x = np.c_[rng.uniform(0.9, 1.1, n), rng.uniform(-0.3, 0.3, (n, 2))]
    m = cls(L=1.0, l=0.8)
    return m, m.ik(x), x + rng.uniform(-0.01, 0.01, x.shape)


def _variants(name, engine):
    """(fk_track keywords, row label) of a module's rows (``read``: sigma_min read too)."""
    if not name.startswith("6-UPS"):
        return [({}, engine)]
    out = [({}, engine + " (flag)"), ({"sing_tol": 0.0}, engine + " (no flag)")]
    return out + ([({"read": True}, engine + " (sigma_min read)")] if engine == "numba" else [])


def _call(m, legs, start, engine, kw):
    kw = dict(kw)
    read = kw.pop("read", False)
    res = m.fk_track(legs, start, engine=engine, **kw)
    return res.sigma_min if read else res


def rows(batch, repeat):
    from shrm.engine import numba_available
    rng = np.random.default_rng(0)
    out = []
    cases = [("6-UPS semi-regular", _hexapod_case("semi-regular", batch, rng)),
             ("6-UPS Dietmaier", _hexapod_case("dietmaier", batch, rng)),
             ("3-RPS", _three_leg_case("3-RPS", batch, rng)), ("2-UPS/PS+RPS", _three_leg_case("2-UPS/PS+RPS", batch, rng))]
    for name, (m, legs, start) in cases:
        for engine in (["numba"] if numba_available() else []) + ["numpy"]:
            for kw, label in _variants(name, engine):
                res = m.fk_track(legs, start, engine=engine, **{k: v for k, v in kw.items() if k != "read"})
                t, c = (x / batch for x in _median_time(lambda: _call(m, legs, start, engine, kw), repeat))
                out.append((name, label, t, c, float(np.mean(res.converged)),
                            float(np.mean(getattr(res, "iterations", np.nan)))))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--quick", action="store_true", help="a smoke test: --batch 200 --repeat 1")
    a = ap.parse_args(argv)
    batch, repeat = (200, 1) if a.quick else (a.batch, a.repeat)
    table = rows(batch, repeat)
    base = {e: c for n, e, _, c, _, _ in table if n == "2-UPS/PS+RPS"}
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"fk_track per module, one thread, batch {batch}, median of {repeat} (target compiled 6-UPS with the "
          f"flag: {TARGET_S * 1e6:g} µs); load average {load}")
    print(f"{'module':<20} {'engine':<26} {'µs/module':>10} {'CPU µs':>8} {'x 2-UPS/PS+RPS (CPU)':>21} {'converged':>10} {'Newton steps':>13}")
    for name, engine, t, c, conv, it in table:
        ratio = c / base[engine.split()[0]]
        print(f"{name:<20} {engine:<26} {t * 1e6:>10.3g} {c * 1e6:>8.3g} {ratio:>21.3g} {conv:>10.3f} {it:>13.3g}")


if __name__ == "__main__":
    main()
