"""The 6-UPS all-solutions forward kinematics (shrm.modules.hexapod.fk.fk_all): time per platform,
beside the other all-solutions solvers installable from PyPI (extra ``bench``) on a few platforms
of the same run: Bertini 2 (``bertini2``) and pycontinuum.

    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_fk.py [--platforms 30] [--bertini 3]
    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_fk.py --quick     # smoke test

One thread.  Rows (median and max over the platforms, after a warm-up call that compiles):
fk_all on Dietmaier's platform (40 real), on random general, planar and semi-regular designs
(legs from a random pose); the compiled tracking of the 40 paths alone (kernel), with its steps
per path and time per step.  Then, on the first --bertini general platforms: fk_all again, shrm's
certified counts (fk_all's solutions through shrm.modules.hexapod.certify), and per solver
(--solvers) its time (median and max, s) and (finite, real) counts, with whether it found all 40
and every certified real pose: Bertini 2 (double precision, total-degree homotopy of the e.e = 1
formulation, 256 paths, tests/bertini_hexapod.py) and pycontinuum (pure Python, its total-degree
homotopy of the same system, its defaults).  Ratios: to the 1 ms target, and solver / fk_all.
The anchor of docs/hexapod-fk.md (Martyushev's elimination template, 18 ms median) is not run here.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import importlib.util  # noqa: E402
import pathlib  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
from test_hexapod_fk import (DIETMAIER_BASE, DIETMAIER_LEGS, DIETMAIER_PLATFORM, legs_of,  # noqa: E402
                             random_design, random_pose)

from shrm.modules.hexapod.fk import _kernels as K, fk_all  # noqa: E402
from shrm.modules.hexapod.fk.solve import GAMMAS, _target, start_system  # noqa: E402

TARGET_MS = 1.0


def designs(kind, n, seed):
    rng = np.random.default_rng(seed)
    if kind == "Dietmaier":
        return [(DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS)] * n
    out = []
    for _ in range(n):
        base, platform = random_design(rng, kind)
        q, p = random_pose(rng)
        out.append((base, platform, legs_of(base, platform, q, p)))
    return out


def time_fk_all(cases):
    """Wall and CPU times (s) of fk_all on each case, and its (finite, real) counts."""
    t, c, counts = [], [], []
    for base, platform, legs in cases:
        t0, c0 = time.perf_counter(), time.process_time()
        res = fk_all(base, platform, legs)
        t.append(time.perf_counter() - t0)
        c.append(time.process_time() - c0)
        counts.append((int(res.n_finite), int(res.n_real)))
    return np.array(t), np.array(c), counts


def time_kernel(cases):
    """Tracking of the 40 paths alone (first gamma): times (s) and steps per path."""
    P0, c, X0 = start_system()
    n = X0.shape[0]
    X, tend, steps, rc, wk = np.zeros_like(X0), np.zeros(n), np.zeros(n, np.int64), np.zeros(n), K.workspace()
    t, cpu, s = [], [], []
    for base, platform, legs in cases:
        P1 = _target(base, platform, legs)[0]
        t0, c0 = time.perf_counter(), time.process_time()
        K.track_all(X0, P0, P1, c, GAMMAS[0], X, tend, steps, rc, wk)
        t.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        s.append(steps.mean())
    return np.array(t), np.array(cpu), np.array(s)


def time_bertini(cases, seed=1):
    """Wall and CPU times (s) of Bertini 2's solve (in this process) per case and its (finite,
    real) counts."""
    import bertini_hexapod
    t, c, counts = [], [], []
    with tempfile.TemporaryDirectory() as d:
        for k, (base, platform, legs) in enumerate(cases):
            t0, c0 = time.perf_counter(), time.process_time()
            counts.append(bertini_hexapod.solve(base, platform, legs, seed=seed + k, directory=pathlib.Path(d) / str(k)))
            t.append(time.perf_counter() - t0)
            c.append(time.process_time() - c0)
    return np.array(t), np.array(c), counts


def pycontinuum_system(base, platform, legs):
    """The system of tests/bertini_hexapod.py (e.e = 1, e.g = 0, six legs; total degree 256) in
    pycontinuum's polynomials, and its variables (e, g)."""
    import bertini_hexapod
    import pycontinuum as pc
    e, g = pc.polyvar(*[f"e{k}" for k in range(4)]), pc.polyvar(*[f"g{k}" for k in range(4)])
    F = [sum(e[k] * e[k] for k in range(4)) - 1, sum(e[k] * g[k] for k in range(4))]
    for j in range(6):
        a, b = [0.0] + [float(v) for v in base[j]], [0.0] + [float(v) for v in platform[j]]
        eb, ae = bertini_hexapod._qmul(e, b), bertini_hexapod._qmul(a, e)
        u = [eb[k] - ae[k] - 2 * g[k] for k in range(4)]
        F.append(sum(u[k] * u[k] for k in range(4)) - float(legs[j]) ** 2)
    return pc.PolynomialSystem(F), list(e) + list(g)


def distinct_counts(X, real_tol=1e-8, same_tol=1e-6):
    """(distinct finite poses, real ones) of Study solutions X (k, 8) complex, +-(e, g) one pose
    (tests/bertini_hexapod.py's rule)."""
    X = np.asarray(X, complex).reshape(-1, 8)
    X = X[np.isfinite(X).all(1)] * np.where(X[np.isfinite(X).all(1), 0].real < 0, -1, 1)[:, None]
    keep = []
    for i, x in enumerate(X):
        if all(np.abs(x - X[j]).max() > same_tol for j in keep):
            keep.append(i)
    X = X[keep]
    return len(X), int((np.abs(X.imag).max(1) < real_tol * np.maximum(np.abs(X).max(1), 1)).sum())


def _pycontinuum_solve(base, platform, legs, out):
    """In a child process: pycontinuum.solve's (wall s, CPU s, (finite, real)) into the queue."""
    import pycontinuum as pc
    S, v = pycontinuum_system(base, platform, legs)
    t0, c0 = time.perf_counter(), time.process_time()
    res = pc.solve(S, variables=v)
    t, c = time.perf_counter() - t0, time.process_time() - c0
    out.put((t, c, distinct_counts([[complex(sol.values[x]) for x in v] for sol in res.solutions])))


def time_pycontinuum(cases, limit):
    """Wall and CPU times (s) of pycontinuum.solve (total degree, its defaults) per case and its
    (finite, real) counts; a case still running after ``limit`` s of wall time is stopped
    (times NaN, counts None)."""
    import multiprocessing as mp
    t, c, counts = [], [], []
    for base, platform, legs in cases:
        q = mp.Queue()
        child = mp.Process(target=_pycontinuum_solve, args=(base, platform, legs, q))
        child.start()
        child.join(limit)
        if child.is_alive():
            child.terminate()
            child.join()
            t.append(np.nan), c.append(np.nan), counts.append(None)
            continue
        ti, ci, n = q.get()
        t.append(ti), c.append(ci), counts.append(n)
    return np.array(t), np.array(c), counts


def certified_counts(cases):
    """shrm's certified (real, all certified, count_certain) per case: fk_all's finite solutions
    certified by Krawczyk (shrm.modules.hexapod.certify)."""
    from shrm.modules.hexapod.certify import certify_solutions
    out = []
    for base, platform, legs in cases:
        res = fk_all(base, platform, legs)
        ok = np.isfinite(res.quaternion).all(-1) & np.isfinite(res.position).all(-1)
        cert = certify_solutions(base, platform, legs, (res.quaternion[ok], res.position[ok]))
        out.append((int(cert.count), int(cert.n_certified), bool(cert.count_certain)))
    return out


def found_all(counts, certified):
    """'k of n platforms': all 40 finite solutions and every certified real pose found."""
    hit = sum(n is not None and n[0] == 40 and n[1] == c[0] for n, c in zip(counts, certified))
    return f"all 40 and every real pose on {hit} of {len(counts)}"


def row(name, t, cpu=None, unit="ms", extra=""):
    """A table row: wall median and max, CPU median and max (this process), ratio of the CPU
    median (the wall one without CPU times) to the 1 ms target."""
    f = 1e3 if unit == "ms" else 1.0
    ref = t if cpu is None else cpu
    cm, cx = ("", "") if cpu is None else (f"{np.median(cpu) * f:10.2f}", f"{cpu.max() * f:10.2f}")
    ratio = f"{np.median(ref) * 1e3 / TARGET_MS:8.1f}x" if unit == "ms" else ""
    print(f"{name:38s} {np.median(t) * f:10.2f} {t.max() * f:10.2f} {cm:>10s} {cx:>10s} {unit:>4s} {ratio:>9s}  {extra}")


def other_solvers(cases, which, limit):
    """The rows of the other all-solutions solvers on ``cases`` (the same platforms), beside
    fk_all's time on them in this run and shrm's certified counts."""
    mine = time_fk_all(cases)
    cert = certified_counts(cases)
    print(f"on {len(cases)} general platforms: fk_all {np.median(mine[0]) * 1e3:.2f} ms wall, "
          f"{np.median(mine[1]) * 1e3:.2f} ms CPU median, "
          f"(finite, real) {mine[2]}; certified (real, certified, all 40 certified) {cert}")
    if "bertini" in which and importlib.util.find_spec("bertini") is None:
        print("Bertini 2: not installed (pip install bertini2, extra 'bench')")
    elif "bertini" in which:
        tb, ctb, cb = time_bertini(cases)
        row("Bertini 2 (double, 256 paths)", tb, ctb, unit="s", extra=f"(finite, real) {cb}; {found_all(cb, cert)}; "
            f"Bertini / fk_all {np.median(ctb) / np.median(mine[1]):.0f}x (CPU), {np.median(tb) / np.median(mine[0]):.0f}x (wall)")
    if "pycontinuum" in which and importlib.util.find_spec("pycontinuum") is None:
        print("pycontinuum: not installed (pip install pycontinuum, extra 'bench')")
    elif "pycontinuum" in which:
        tp, cp, counts = time_pycontinuum(cases, limit)
        if np.isnan(tp).all():
            print(f"pycontinuum (total degree, 256 paths): none of {len(cases)} platforms within {limit:g} s each")
            return
        done = np.isfinite(tp)
        row("pycontinuum (total degree, 256 paths)", tp[done], cp[done], unit="s", extra=f"(finite, real) {counts} "
            f"(None: stopped after {limit:g} s); {found_all(counts, cert)}; "
            f"pycontinuum / fk_all {np.nanmedian(cp) / np.median(mine[1]):.0f}x (CPU)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--platforms", type=int, default=30)
    ap.add_argument("--bertini", type=int, default=3,
                    help="general platforms also solved by the other all-solutions solvers (0: none)")
    ap.add_argument("--solvers", default="bertini,pycontinuum", help="which of them (comma-separated)")
    ap.add_argument("--limit", type=float, default=600.0, help="s of wall time per platform for pycontinuum")
    ap.add_argument("--quick", action="store_true", help="a smoke test: 2 platforms per row, no other solver")
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    n, nb = (2, 0) if a.quick else (a.platforms, a.bertini)
    fk_all(DIETMAIER_BASE, DIETMAIER_PLATFORM, DIETMAIER_LEGS)          # compile
    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")
    print(f"{'row (per platform, one thread)':38s} {'wall med':>10s} {'wall max':>10s} {'cpu med':>10s} {'cpu max':>10s} "
          f"{'':4s} {'/ 1 ms':>9s}")
    general = designs("general", n, a.seed)
    for kind in ("Dietmaier", "general", "planar", "semi-regular"):
        cases = general if kind == "general" else designs(kind, n, a.seed + 1)
        t, cpu, counts = time_fk_all(cases)
        fin = sorted({c[0] for c in counts})
        row(f"fk_all, {kind}", t, cpu, extra=f"finite {fin}, real median {int(np.median([c[1] for c in counts]))}")
    tk, ck, steps = time_kernel(general)
    row("tracking kernel alone, general", tk, ck, extra=f"steps/path median {np.median(steps):.0f}, "
        f"{np.median(ck / (40 * steps)) * 1e6:.1f} us/step (CPU)")
    if nb:
        other_solvers(general[:nb], a.solvers, a.limit)


if __name__ == "__main__":
    main()
