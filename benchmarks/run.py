"""Benchmark suite of shrm's hot paths against named baselines; prints a markdown table.

    .venv/bin/python benchmarks/run.py            # full run (a few minutes)
    .venv/bin/python benchmarks/run.py --quick    # small sizes, a smoke test of this script

Everything runs on one thread (OMP/OPENBLAS/MKL/NUMBA threads = 1, set before numpy is
imported).  Times are medians of repeated runs (min in brackets), per module.  Random modules
as in issue 2: L in [0.3, 2] m, l in [0.2, 1.2] L, Z in [0.3, 2] L, |beta|, |lambda| <= 80 deg,
legs from module_ik.  Baselines, on the same cases:

(a) the paper's route: an exact (sympy, the float data as exact rationals) Sylvester resultant of Eqs. (7a)-(7c)
    per module (derivation/resultant.py's equations with the data substituted first), its
    roots by sympy's nroots, back-substitution; a few cases only, it is slow;
(b) numpy.roots on the degree-24 polynomial in Z (the generated coefficients), roots with
    |Im Z| <= 1e-8 max(|Z|, L) taken as real, back-substitution (closed form, best of the
    six candidates), a mode where the leg residual is <= 1e-8 m (no polishing);
(c) scipy.optimize.least_squares on the three leg equations from --starts random starts
    (Z in [-2.5, 2.5] L, angles in (-pi, pi]), a mode where the leg residual is <= 1e-10 m,
    duplicates (1e-7) removed.

Modes are compared with ours (every one of ours is polished to <= 1e-10 m and checked
against an independent sweep in the tests): "missed" are our modes with none of theirs within
1e-3 (max of |dZ|/L and the angle differences), "imprecise" those they find only to within
(1e-6, 1e-3] (unpolished roots at near-double roots), "invented" theirs that are not ours.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import importlib.util  # noqa: E402
import pathlib  # noqa: E402
import platform  # noqa: E402
import resource  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402

import numpy as np  # noqa: E402

import shrm  # noqa: E402
from shrm.modules.ups_ps_rps.candidates import _candidates  # noqa: E402
from shrm.modules.ups_ps_rps.polish import leg_residual  # noqa: E402
from shrm.modules.ups_ps_rps.polynomial import polynomial_coefficients  # noqa: E402
from shrm.numerics.angles import _wrap  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def random_modules(rng, n):
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    Z = L * rng.uniform(0.3, 2.0, n)
    b, lam = np.deg2rad(rng.uniform(-80, 80, (2, n)))
    p = np.stack([Z, b, lam], -1)
    return L, l, shrm.module_ik(L, l, p), p


def timed(f, repeat):
    """(median, min) wall time in s of f() over ``repeat`` runs (after one warm-up run)."""
    f()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), min(ts)


def fmt_us(t):
    return f"{t * 1e6:.3g} µs" if t < 1e-3 else f"{t * 1e3:.3g} ms" if t < 1 else f"{t:.3g} s"


# ----------------------------------------------------------------------------- baselines
def _back_substitute(L, l, legs, Zs, tol):
    """Closed-form beta, lambda for real roots Zs (k,), best of the six candidates, no polish."""
    if len(Zs) == 0:
        return np.zeros((0, 3))
    k = len(Zs)
    cand = _candidates(np.full(k, L), np.full(k, l), np.broadcast_to(legs, (k, 3)), np.asarray(Zs))
    res = leg_residual(np.full((k, 6), L), np.full((k, 6), l), np.broadcast_to(legs, (k, 6, 3)), cand)
    res = np.where(np.isfinite(res), res, np.inf)
    best = res.argmin(-1)
    p = cand[np.arange(k), best]
    return p[res[np.arange(k), best] <= tol]


def numpy_roots_modes(L, l, legs, tol=1e-8):
    """Baseline (b): numpy.roots on the degree-24 polynomial in Z."""
    cw = polynomial_coefficients(L, l, legs)
    cz = np.zeros(25)
    cz[::2] = cw / L ** (2 * np.arange(13))  # ascending in Z
    Z = np.roots(cz[::-1])
    real = np.abs(Z.imag) <= 1e-8 * np.maximum(np.abs(Z), L)
    return _back_substitute(L, l, legs, Z.real[real], tol)


def least_squares_modes(L, l, legs, rng, starts, tol=1e-10):
    """Baseline (c): multi-start scipy least squares on r_j(pose) - r_j."""
    from scipy.optimize import least_squares

    fun = lambda x: shrm.module_ik(L, l, x) - legs  # noqa: E731
    jac = lambda x: shrm.leg_jacobian(L, l, x)  # noqa: E731
    found = []
    for _ in range(starts):
        x0 = np.array([rng.uniform(-2.5, 2.5) * L, rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi)])
        sol = least_squares(fun, x0, jac=jac, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=200)
        x = sol.x.copy()
        x[1:] = _wrap(x[1:])
        if np.abs(fun(x)).max() <= tol and not any(_dist(x, q, L) < 1e-7 for q in found):
            found.append(x)
    return np.array(found).reshape(-1, 3)


def sympy_modes(L, l, legs, digits=17):
    """Baseline (a): exact resultant (sympy) of the module's equations with rational data."""
    import sympy as sp

    spec = importlib.util.spec_from_file_location("derivation_resultant", ROOT / "derivation" / "resultant.py")
    deriv = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(deriv)
    q = lambda x: sp.Rational(f"{x:.{digits}g}")  # noqa: E731
    Lq, lq, rq = q(L), q(l), [q(r) for r in legs]
    Rsq = [(r / Lq) ** 2 for r in rq]
    subs = {deriv.l: lq / Lq, deriv.R2: Rsq[1], deriv.S: sum(Rsq), deriv.d: (Rsq[2] - Rsq[0]) ** 2}
    h2, h3 = deriv.equations()
    res = sp.Poly(sp.resultant(sp.expand(h2.subs(subs)), sp.expand(h3.subs(subs)), deriv.t), deriv.Z)
    z = np.array([complex(r) for r in res.nroots(n=17, maxsteps=200)]) * float(Lq)
    real = np.abs(z.imag) <= 1e-8 * np.maximum(np.abs(z), L)
    return _back_substitute(L, l, legs, z.real[real], 1e-8)


def _dist(a, b, L):
    a, b = np.asarray(a), np.asarray(b)
    return np.maximum(np.abs(a[..., 0] - b[..., 0]) / L, np.abs(_wrap(a[..., 1:] - b[..., 1:])).max(-1))


def compare(ours, theirs, L, tol=1e-6, far=1e-3):
    """(missed, imprecise, invented) of a mode set against ours: our modes with none of theirs
    within ``far``, our modes they found only to within (tol, far], and theirs farther than
    ``far`` from all of ours (distance: max(|dZ|/L, |d beta|, |d lambda|))."""
    if len(ours) == 0:
        return 0, 0, len(theirs)
    if len(theirs) == 0:
        return len(ours), 0, 0
    d = _dist(ours[:, None, :], theirs[None, :, :], L)
    near = d.min(1)
    return int((near > far).sum()), int(((near > tol) & (near <= far)).sum()), int((d.min(0) > far).sum())


# ----------------------------------------------------------------------------- machine
def machine():
    cpu = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:  # nproc honours OMP_NUM_THREADS, which this script sets to 1: ask without it
        env = {k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"}
        nproc = subprocess.run(["nproc"], capture_output=True, text=True, env=env).stdout.strip()
    except OSError:
        nproc = str(len(os.sched_getaffinity(0)))
    import scipy

    versions = [f"python {platform.python_version()}", f"numpy {np.__version__}", f"scipy {scipy.__version__}"]
    try:
        import numba

        versions.append(f"numba {numba.__version__}")
    except ImportError:
        versions.append("numba not installed (numpy engine)")
    env = {k: os.environ.get(k) for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE") if os.environ.get(k)}
    return cpu, nproc, ", ".join(versions), env


# ----------------------------------------------------------------------------- main
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (smoke test of the script)")
    ap.add_argument("--batch", type=int, default=100_000, help="modules in the timed batch")
    ap.add_argument("--cases", type=int, default=1000, help="cases for the baselines' mode counts")
    ap.add_argument("--sympy-cases", type=int, default=5)
    ap.add_argument("--starts", type=int, default=32, help="least-squares starts per module")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args(argv)
    if a.quick:
        a.batch, a.cases, a.sympy_cases, a.starts, a.repeat = 2000, 40, 1, 8, 2
    rng = np.random.default_rng(20261213)
    engine = "numba" if shrm.engine.numba_available() else "numpy"
    cpu, nproc, versions, env = machine()
    print(f"machine: {cpu}, nproc {nproc}; {versions}; 1 thread")
    if env:
        print(f"note: {env} set in this environment (see /work/.library/env/README.md)")
    print(f"engine: {engine}\n")

    L, l, legs, P = random_modules(rng, a.batch)
    rows = []

    # ours: all modes, batch
    # (first call compiles or loads the cached kernels; timed() warms up first)
    tm, tn = timed(lambda: shrm.module_fk_all(L, l, legs, engine=engine), a.repeat)
    res = shrm.module_fk_all(L, l, legs, engine=engine)
    assert np.all(res.residual[res.valid] <= 1e-10)
    rows.append(("all-modes FK, ours (" + engine + ")", tm / a.batch, tn / a.batch, a.batch, "1", "target ≤ 5 µs"))
    # the same call writing into the arrays of the previous result (out=, a sweep in chunks):
    # no fresh 112 MB of outputs to allocate and first touch per call
    tmo, tno = timed(lambda: shrm.module_fk_all(L, l, legs, engine=engine, out=res), a.repeat)
    rows.append(("all-modes FK, ours (" + engine + "), out= reused", tmo / a.batch, tno / a.batch, a.batch,
                 f"{tmo / tm:.3g}", "outputs written into the arrays of an earlier call"))
    nref = min(a.batch, 2000)
    tm_np, tn_np = timed(lambda: shrm.module_fk_all(L[:nref], l[:nref], legs[:nref], engine="numpy"), 1)
    rows.append(("all-modes FK, ours (numpy engine)", tm_np / nref, tn_np / nref, nref, f"{tm_np / nref / (tm / a.batch):.3g}", ""))

    # peak memory of the batch
    tracemalloc.start()
    shrm.module_fk_all(L, l, legs, engine=engine)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    maxrss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    # ours: tracking from the previous pose (controller step: start within 1e-3 of the pose)
    start = P + rng.normal(scale=1e-3, size=P.shape) * np.stack([L, np.ones_like(L), np.ones_like(L)], -1)
    tt, ttn = timed(lambda: shrm.module_fk_track(L, l, legs, start, engine=engine), a.repeat)
    tr = shrm.module_fk_track(L, l, legs, start, engine=engine)
    tt /= a.batch
    ttn /= a.batch
    rows.append(("tracking FK, ours (" + engine + ")", tt, ttn, a.batch, "1",
                 f"target ≤ 0.5 µs; converged {tr.converged.mean():.4f}"))
    nt = min(a.batch, 20000)
    tt_np, ttn_np = timed(lambda: shrm.module_fk_track(L[:nt], l[:nt], legs[:nt], start[:nt], engine="numpy"), 1)
    rows.append(("tracking FK, ours (numpy engine)", tt_np / nt, ttn_np / nt, nt, f"{tt_np / nt / tt:.3g}", ""))

    # baselines on the first cases
    nc = min(a.cases, a.batch)
    ours = [res.modes(k)[0] for k in range(nc)]
    def baseline(name, solve, n, note=""):
        """Time ``solve(k)`` on the first n cases and count its modes against ours."""
        t = time.perf_counter()
        theirs = [solve(k) for k in range(n)]
        tb = (time.perf_counter() - t) / n
        miss, imprecise, invented = np.array([compare(ours[k], theirs[k], L[k]) for k in range(n)]).sum(0)
        rows.append((name, tb, tb, n, f"{tb / (tm / a.batch):.3g}",
                     f"{note}of {sum(len(ours[k]) for k in range(n))} modes: missed {miss}, "
                     f"imprecise {imprecise}, invented {invented}"))

    baseline("(b) numpy.roots, degree 24 in Z", lambda k: numpy_roots_modes(L[k], l[k], legs[k]), nc)
    lrng = np.random.default_rng(1)
    baseline(f"(c) scipy least_squares, {a.starts} starts",
             lambda k: least_squares_modes(L[k], l[k], legs[k], lrng, a.starts), nc)
    ns = min(a.sympy_cases, nc)
    baseline("(a) sympy exact resultant (paper's route)", lambda k: sympy_modes(L[k], l[k], legs[k]), ns,
             f"{ns} cases, data as exact rationals; ")

    print("## Module forward kinematics (time per module)\n")
    print("| what | median | (min) | modules | × ours | notes |")
    print("|---|---|---|---|---|---|")
    for name, med, mn, n, ratio, note in rows:
        print(f"| {name} | {fmt_us(med)} | ({fmt_us(mn)}) | {n} | {ratio} | {note} |")
    print(f"\npeak traced memory (tracemalloc) of one all-modes call on {a.batch} modules: "
          f"{peak / 2**20:.1f} MiB (outputs: {(res.roots.nbytes + res.poses.nbytes + res.valid.nbytes + res.residual.nbytes) / 2**20:.1f} MiB); "
          f"process max RSS so far {maxrss:.0f} MiB")

    # whole arm
    print("\n## Whole arm (time per call; FK + velocity + stiffness target ≤ 100 ms at n = 10 000)\n")
    print("| n | arm_fk | arm_velocity | arm_statics | sum | sum / n |")
    print("|---|---|---|---|---|---|")
    wrench = np.array([10.0, -5.0, -50.0, 1.0, 2.0, 0.5])
    for n in ((10, 100, 1000) if a.quick else (10, 100, 1000, 10_000)):
        La = rng.uniform(0.3, 2.0, n)
        la = La * rng.uniform(0.5, 1.0, n)
        Pa = np.stack([La * rng.uniform(0.8, 1.5, n), *np.deg2rad(rng.uniform(-30, 30, (2, n)))], -1)
        lg = shrm.module_ik(La, la, Pa)
        rates = rng.normal(scale=1e-2, size=(n, 3))
        rep = max(3, a.repeat)
        t1 = timed(lambda: shrm.arm_fk(Pa), rep)[0]
        t2 = timed(lambda: shrm.arm_velocity(La, la, Pa, rates), rep)[0]
        t3 = timed(lambda: shrm.arm_statics(La, la, lg, Pa, wrench), rep)[0]
        s = t1 + t2 + t3
        print(f"| {n} | {fmt_us(t1)} | {fmt_us(t2)} | {fmt_us(t3)} | {fmt_us(s)} | {fmt_us(s / n)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
