"""Benchmark suite of shrm's hot paths against named baselines; prints one markdown table.

    .venv/bin/python benchmarks/run.py                                # full run (a few minutes)
    .venv/bin/python benchmarks/run.py --write docs/performance.md    # and put the table there
    .venv/bin/python benchmarks/run.py --quick    # small sizes, a smoke test of this script

Everything runs on one thread (OMP/OPENBLAS/MKL/NUMBA threads = 1, set before numpy is
imported).  Times are medians of repeated runs after one warm-up run (min in brackets), per
module or per call as the row says.  The table names the date, the commit, the machine and
each target with whether this run meets it; ``--write DOC`` replaces the block between the
marker lines BEGIN and END (defined below) of DOC with it.  Random modules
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
import importlib  # noqa: E402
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


def certified_times(L, l, legs):
    """Per-module wall times (s) of the certified path's proof of each module (exact polynomial,
    proven roots and modes: ``certify_module``, after the float seeds computed for the whole
    batch), the certified counts and precisions, and the wall time (s) of the whole public
    batch call ``module_fk_all(L, l, legs, certify=True)`` divided by the batch size; None
    without python-flint (extra ``certify``)."""
    try:
        import flint  # noqa: F401
    except ImportError:
        return None
    from shrm.modules.ups_ps_rps.certify.driver import certify_module
    from shrm.modules.ups_ps_rps.polynomial import _companion_roots_w, polynomial_coefficients
    seeds = _companion_roots_w(polynomial_coefficients(L, l, legs))
    certify_module(float(L[0]), float(l[0]), legs[0], seeds[0])  # warm-up: builds the exact polynomial once
    ts, counts, bits = [], [], []
    for k in range(len(L)):
        t = time.perf_counter()
        _, modes, _, b = certify_module(float(L[k]), float(l[k]), legs[k], seeds[k])
        ts.append(time.perf_counter() - t)
        counts.append(len(modes))
        bits.append(b)
    t = time.perf_counter()
    shrm.module_fk_all(L, l, legs, certify=True)
    batch = (time.perf_counter() - t) / len(L)
    return np.array(ts), np.array(counts), np.array(bits), batch


def _tests_package(name):
    """A module of the tests' support package (tests/oracle), which the benchmark borrows."""
    tests = str(pathlib.Path(__file__).resolve().parents[1] / "tests")
    if tests not in sys.path:
        sys.path.insert(0, tests)
    return importlib.import_module(name)


def near_singular_inputs(n):
    """n near-singular modules of the tests' generator (tests/oracle/near_singular.py: sigma_min
    of the generating pose log-uniform in 1e-10 .. 1e-3)."""
    return _tests_package("oracle.near_singular").near_singular_modules(n, 0)[:3]


def counted_times(count, L, l, legs):
    """Per-module wall times (s) and mode counts of ``count(L, l, (r1, r2, r3))`` on each
    module, as arrays."""
    ts, cnt = [], []
    for k in range(len(L)):
        t = time.perf_counter()
        cnt.append(count(float(L[k]), float(l[k]), tuple(map(float, legs[k]))))
        ts.append(time.perf_counter() - t)
    return np.array(ts), np.array(cnt)


def other_solvers():
    """The solvers timed beside the certified path: (row name, count function, modules in a
    full run, in a quick run), each only when its package is installed: the tests' exact
    oracle (tests/oracle, python-flint; no code shared with shrm) and Bertini 2 (homotopy
    continuation, uncertified; shrm.verify.bertini_check, the ``verify`` extra)."""
    out = []
    if importlib.util.find_spec("flint") is not None:
        exact_modes = _tests_package("oracle.exact_fk").exact_modes
        out.append(("exact oracle of the tests (tests/oracle)", lambda L, l, r: exact_modes(L, l, *r).count, 200, 20))
    if importlib.util.find_spec("bertini") is not None:
        from shrm.modules import UpsPsRps
        from shrm.verify.bertini_check import module_modes_bertini
        out.append(("Bertini 2 (bertini2, 48 paths)", lambda L, l, r: len(module_modes_bertini(UpsPsRps(L, l), r).poses),
                    10, 2))
    return out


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
        from llvmlite import binding

        versions.append(f"numba {numba.__version__} (LLVM target {binding.get_host_cpu_name()})")
    except ImportError:
        versions.append("numba not installed (numpy engine)")
    env = {k: os.environ.get(k) for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE") if os.environ.get(k)}
    return cpu, nproc, ", ".join(versions), env


# ----------------------------------------------------------------------------- the table
BEGIN = "<!-- benchmark table: written by benchmarks/run.py --write -->"
END = "<!-- end of benchmark table -->"


def _git(*args):
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def commit():
    """Short commit hash of the timed code, noting uncommitted changes to src/ or benchmarks/."""
    head = _git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = _git("status", "--porcelain", "--untracked-files=no", "--", "src", "benchmarks")
    return head + (" with uncommitted changes to src/ or benchmarks/" if dirty else "")


def target(value, bound, judge, name=None):
    """Target cell: "≤ bound: yes" or "≤ bound: **no**" (value and bound in s), or "name: yes"
    / "name: **no**" for a bound that is another row's; without a verdict unless ``judge``."""
    cell = name or f"≤ {fmt_us(bound)}"
    return f"{cell}: " + ("yes" if value <= bound else "**no**") if judge else cell


def split_block(text, path):
    """(head, tail) of a document around its benchmark table block (markers kept in head/tail)."""
    i, j = text.find(BEGIN), text.find(END)
    if i < 0 or j < i:
        raise SystemExit(f"{path}: no benchmark table block; put the lines {BEGIN!r} and {END!r} where it goes")
    return text[:i + len(BEGIN)] + "\n", text[j:]


# ----------------------------------------------------------------------------- main
def _arm_toml(n):
    """A config of n modules: the paper's four (examples/paper.toml) repeated."""
    text = (ROOT / "examples" / "paper.toml").read_text()
    head, mods = text.split("[[modules]]", 1)
    return head + ("[[modules]]" + mods) * (n // 4)


def _module_loop_time(cfg, k):
    """Seconds per module of the module-by-module route shrm solve took before it was batched
    (one module_fk_all call and one continuation with the numpy corrector per module, as in
    CHANGELOG's 'shrm solve batched'), over the first k modules of ``cfg``."""
    from shrm.modules.ups_ps_rps.working_mode import choose_mode, continuation
    from shrm.modules.ups_ps_rps.fk_all import module_modes_result

    t = time.perf_counter()
    for i, m in enumerate(cfg.modules[:k], start=1):
        res = module_modes_result(m.L, m.l, m.legs, where=f"module {i}")
        modes, _ = res.modes()
        pose, _ = continuation(m.L, m.l, m.legs, where=f"module {i}", engine="numpy")
        choose_mode(modes, m.L, how="continuation", pose=pose)
    return (time.perf_counter() - t) / k


def cli_solve_rows(quick, judge):
    """``shrm solve`` end to end (a new process: start-up, config, solve, output to a file) on
    arms of 2 000 and 10 000 modules, tables and --json, beside the module-by-module route."""
    import tempfile

    from shrm.io.config import load_config

    rows = []
    sizes = ((40, 2.0), (200, 10.0)) if quick else ((2000, 2.0), (10_000, 10.0))
    with tempfile.TemporaryDirectory() as tmp:
        for n, bound in sizes:
            cfg_path = pathlib.Path(tmp) / f"arm{n}.toml"
            cfg_path.write_text(_arm_toml(n))
            k = 8 if quick else 40
            before = _module_loop_time(load_config(cfg_path), k)
            for extra in ([], ["--json"]):
                def run():
                    with open(pathlib.Path(tmp) / "out", "w") as f:
                        subprocess.run([sys.executable, "-m", "shrm", "solve", str(cfg_path), *extra], stdout=f,
                                       check=True, cwd=ROOT)
                med, mn = timed(run, 1 if quick else 3)
                rows.append((f"`shrm solve{' --json' if extra else ''}`, end to end, per call", n, med, mn,
                             target(med, bound, judge), f"{med / (before * n):.3g}",
                             f"the paper's 4 modules repeated; ratio: to the module-by-module route "
                             f"({fmt_us(before)} per module, on {k} modules, x n; the issue measured "
                             f"57-68 s at n = 2000)"))
    return rows


def hexapod_fk_section(quick):
    """The lines of benchmarks/hexapod_fk.py (fk_all of the 6-UPS type per design, Bertini 2 and
    pycontinuum on the same general platforms, in this run), as a fenced block; ``quick``: its
    smoke run (no other solver)."""
    args = ["--quick"] if quick else ["--platforms", "30", "--bertini", "3", "--limit", "300"]
    out = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "hexapod_fk.py"), *args], capture_output=True,
                         text=True, cwd=ROOT)
    text = out.stdout.strip() if out.returncode == 0 else f"hexapod_fk.py failed (exit {out.returncode}): {out.stderr[-400:]}"
    return ["6-UPS hexapod, all 40 forward solutions (benchmarks/hexapod_fk.py):", "", "```", text, "```", ""]

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (smoke test of the script)")
    ap.add_argument("--batch", type=int, default=100_000, help="modules in the timed batch")
    ap.add_argument("--cases", type=int, default=1000, help="cases for the baselines' mode counts")
    ap.add_argument("--sympy-cases", type=int, default=5)
    ap.add_argument("--starts", type=int, default=32, help="least-squares starts per module")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--write", metavar="DOC", type=pathlib.Path,
                    help="also replace the benchmark table block of DOC (e.g. docs/performance.md) "
                         f"between the lines {BEGIN!r} and {END!r}")
    a = ap.parse_args(argv)
    if a.write is not None:  # fail before the run, not after it
        split_block(a.write.read_text(), a.write)
    if a.quick:
        a.batch, a.cases, a.sympy_cases, a.starts, a.repeat = 2000, 40, 1, 8, 2
    judge = not a.quick  # a smoke run judges no target
    rng = np.random.default_rng(20261213)
    engine = "numba" if shrm.engine.numba_available() else "numpy"
    cpu, nproc, versions, env = machine()
    out = []
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    sizes = (f"batch {a.batch}, {a.repeat} repeats, baselines on {a.cases} cases ({a.sympy_cases} for sympy), "
             f"{a.starts} least-squares starts")
    if a.quick:
        out.append(f"**Smoke run** (`benchmarks/run.py --quick`: {sizes}): it checks the script, it does not "
                   f"measure the speed, and judges no target.  {date}, commit {commit()}.")
    else:
        out.append(f"Run of {date}, commit {commit()} (`benchmarks/run.py`: {sizes}).")
    out.append("")
    out.append(f"    machine: {cpu}, nproc {nproc}; {versions}; 1 thread")
    if env:
        out.append(f"    note: {env} set in this environment")
    out.append(f"    engine: {engine}")
    out.append("")
    print("\n".join(out), flush=True)

    L, l, legs, P = random_modules(rng, a.batch)
    rows = []  # (what, n, median s, min s, target, ratio, notes)

    # ours: all modes, batch
    # (first call compiles or loads the cached kernels; timed() warms up first)
    tm, tn = timed(lambda: shrm.module_fk_all(L, l, legs, engine=engine), a.repeat)
    res = shrm.module_fk_all(L, l, legs, engine=engine)
    assert np.all(res.residual[res.valid] <= 1e-10)
    t_all = tm / a.batch
    rows.append((f"all-modes FK, ours ({engine}), per module", a.batch, t_all, tn / a.batch, target(t_all, 5e-6, judge), "1",
                 f"every mode polished: max residual {res.residual[res.valid].max():.2g} m (≤ 1e-10 m)"))
    # the same call writing into the arrays of the previous result (out=, a sweep in chunks):
    # no fresh 112 MB of outputs to allocate and first touch per call
    tmo, tno = timed(lambda: shrm.module_fk_all(L, l, legs, engine=engine, out=res), a.repeat)
    rows.append((f"all-modes FK, ours ({engine}), out= reused, per module", a.batch, tmo / a.batch, tno / a.batch, "",
                 f"{tmo / tm:.3g}", "outputs written into the arrays of an earlier call"))
    nref = min(a.batch, 2000)
    tm_np, tn_np = timed(lambda: shrm.module_fk_all(L[:nref], l[:nref], legs[:nref], engine="numpy"), 1)
    rows.append(("all-modes FK, ours (numpy engine), per module", nref, tm_np / nref, tn_np / nref, "",
                 f"{tm_np / nref / t_all:.3g}", ""))

    # the certified path (every mode proven), per module: median and max of the per-module times
    ncert = min(a.batch, 200 if a.quick else 2000)
    ct = certified_times(L[:ncert], l[:ncert], legs[:ncert])
    if ct is None:
        rows.append(("all-modes FK, certified, per module", ncert, float("nan"), None, "", "", "python-flint missing"))
    else:
        ts, cnt, bits, batch = ct
        agree = np.mean(cnt == res.valid[:ncert].sum(-1))
        raised = np.mean(bits > bits.min())
        rows.append(("all-modes FK, certified (python-flint), per module", ncert, float(np.median(ts)), None,
                     target(float(np.median(ts)), 1e-3, judge), f"{np.median(ts) / t_all:.3g}",
                     f"max {fmt_us(ts.max())}; the whole batch call {fmt_us(batch)} per module; counts equal "
                     f"ours in {agree:.4f}; precision raised in {raised:.3f}"))
        nsm = 30 if a.quick else 300
        ct_ns = certified_times(*near_singular_inputs(nsm))
        rows.append(("all-modes FK, certified, near-singular modules, per module", nsm, float(np.median(ct_ns[0])),
                     None, "", f"{np.median(ct_ns[0]) / np.median(ts):.3g}",
                     f"ratio to the row above; max {fmt_us(ct_ns[0].max())}; the whole batch call "
                     f"{fmt_us(ct_ns[3])} per module; precision raised in {np.mean(ct_ns[2] > ct_ns[2].min()):.3f}"))
        # beside it, on the first of the same modules: the exact oracle and Bertini
        for name, count, n_full, n_quick in other_solvers():
            no = min(ncert, n_quick if a.quick else n_full)
            ts_o, cnt_o = counted_times(count, L[:no], l[:no], legs[:no])
            rows.append((f"all-modes FK, {name}, per module", no, float(np.median(ts_o)), None, "",
                         f"{np.median(ts_o) / np.median(ts):.3g}",
                         f"ratio to the certified row; max {fmt_us(ts_o.max())}; counts equal the certified "
                         f"in {np.mean(cnt_o == cnt[:no]):.4f}"))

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
    rows.append((f"tracking FK, ours ({engine}), per module", a.batch, tt, ttn, target(tt, 0.5e-6, judge), "1",
                 f"start 1e-3 from the pose; converged {tr.converged.mean():.4f}"))
    nt = min(a.batch, 20000)
    tt_np, ttn_np = timed(lambda: shrm.module_fk_track(L[:nt], l[:nt], legs[:nt], start[:nt], engine="numpy"), 1)
    rows.append(("tracking FK, ours (numpy engine), per module", nt, tt_np / nt, ttn_np / nt, "",
                 f"{tt_np / nt / tt:.3g}", "ratio to the tracking row above"))

    # baselines on the first cases
    nc = min(a.cases, a.batch)
    ours = [res.modes(k)[0] for k in range(nc)]

    def baseline(name, solve, n, note=""):
        """Time ``solve(k)`` on the first n cases (one run each) and count its modes against ours."""
        t = time.perf_counter()
        theirs = [solve(k) for k in range(n)]
        tb = (time.perf_counter() - t) / n
        miss, imprecise, invented = np.array([compare(ours[k], theirs[k], L[k]) for k in range(n)]).sum(0)
        rows.append((name + ", per module", n, tb, None, "", f"{tb / t_all:.3g}",
                     f"{note}of {sum(len(ours[k]) for k in range(n))} modes: missed {miss}, "
                     f"imprecise {imprecise}, invented {invented}"))

    baseline("(b) numpy.roots, degree 24 in Z", lambda k: numpy_roots_modes(L[k], l[k], legs[k]), nc)
    lrng = np.random.default_rng(1)
    baseline(f"(c) scipy least_squares, {a.starts} starts",
             lambda k: least_squares_modes(L[k], l[k], legs[k], lrng, a.starts), nc)
    ns = min(a.sympy_cases, nc)
    baseline("(a) sympy exact resultant (paper's route)", lambda k: sympy_modes(L[k], l[k], legs[k]), ns,
             "data as exact rationals; ")

    # whole arm
    wrench = np.array([10.0, -5.0, -50.0, 1.0, 2.0, 0.5])
    per_module = {}
    for n in ((10, 100, 1000) if a.quick else (10, 100, 1000, 10_000)):
        La = rng.uniform(0.3, 2.0, n)
        la = La * rng.uniform(0.5, 1.0, n)
        Pa = np.stack([La * rng.uniform(0.8, 1.5, n), *np.deg2rad(rng.uniform(-30, 30, (2, n)))], -1)
        lg = shrm.module_ik(La, la, Pa)
        rates = rng.normal(scale=1e-2, size=(n, 3))
        rep = max(3, a.repeat)
        t1 = timed(lambda: shrm.arm_fk(Pa), rep)
        t2 = timed(lambda: shrm.arm_velocity(La, la, Pa, rates), rep)
        t3 = timed(lambda: shrm.arm_statics(La, la, lg, Pa, wrench), rep)
        s, smin = t1[0] + t2[0] + t3[0], t1[1] + t2[1] + t3[1]
        per_module[n] = s / n
        tgt = target(s, 0.1, judge) if n == 10_000 else ""
        ratio = ""
        note = ", ".join(f"{name} {fmt_us(med)} ({fmt_us(mn)})"
                         for name, (med, mn) in (("arm_fk", t1), ("arm_velocity", t2), ("arm_statics", t3)))
        note += f"; {fmt_us(s / n)} per module"
        if n > 100:  # linear growth: the time per module does not grow beyond that at n = 100
            ratio = f"{per_module[n] / per_module[100]:.3g}"
            tgt = (tgt + "; " if tgt else "") + target(per_module[n], per_module[100], judge, "linear")
            note += " (ratio: to n = 100)"
        rows.append(("whole arm, arm_fk + arm_velocity + arm_statics, per call", n, s, smin, tgt, ratio, note))

    rows += cli_solve_rows(a.quick, judge)

    table = ["| what | n | median | (min) | target | ratio | notes |", "|---|---|---|---|---|---|---|"]
    for name, n, med, mn, tgt, ratio, note in rows:
        mins = "(one run)" if mn is None else f"({fmt_us(mn)})"
        table.append(f"| {name} | {n} | {fmt_us(med)} | {mins} | {tgt} | {ratio} | {note} |")
    table.append("")
    table.append(f"Peak traced memory (tracemalloc) of one all-modes call on {a.batch} modules: {peak / 2**20:.1f} MiB "
                 f"(outputs: {(res.roots.nbytes + res.poses.nbytes + res.valid.nbytes + res.residual.nbytes) / 2**20:.1f} MiB); "
                 f"process max RSS {maxrss:.0f} MiB.")
    from module_types import section  # benchmarks/: the per-type rows beside 2-UPS/PS+RPS
    table += ["", section(a.quick), ""]
    table += [importlib.import_module("ik_redundancy_mink").section(a.quick), ""]  # mink on the redundancy scene
    table += hexapod_fk_section(a.quick)  # the hexapod's all-solutions rows, Bertini and pycontinuum beside them
    print("\n".join(table))
    if a.write is not None:
        head, tail = split_block(a.write.read_text(), a.write)
        a.write.write_text(head + "\n".join(out + table) + "\n" + tail)
        print(f"\nwritten into {a.write}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
