"""Whole-arm IK benchmark: shrm.arm_ik against the two baselines a user would otherwise pick.

    .venv/bin/python benchmarks/ik.py                          # n = 4 10 100 1000, 100 targets
    .venv/bin/python benchmarks/ik.py --n 4 10 --targets 20 --only baselines

Same process, same targets (benchmarks/ik_sets.py: arms cycling through the four modules of
examples/paper.toml, twist 60 deg; end poses of legs drawn within +/- 15 % of the nominal ones),
each solve from the nominal legs, one target at a time, timed by time.perf_counter after one
untimed warm-up solve, on one thread (OMP/OPENBLAS/MKL/NUMBA threads = 1, set before numpy is
imported).  Solvers:

- mink (benchmarks/ik_mink.py): differential IK on shrm's MJCF with the slides freed and the
  loop closures as hard constraints, QP solver daqp, stopped at 1e-10 m & 1e-9 rad and, as a
  second row, at 1e-6 m & 1e-6 rad; at most --mink-targets targets for n >= 100 (a solve of
  n = 100 takes seconds) and not run above n = MINK_MAX_N (its dense QP has 12 n variables);
- scipy.optimize.least_squares(method="dogbox") on shrm's FK with the analytic Jacobian
  (benchmarks/ik_lsq.py);
- shrm's arm_ik (when this shrm has it) one target at a time, given the nominal working poses
  as start_poses (computed once, like the baselines' start mechanisms) and with the default
  start_poses (a continuation from home in every call), and all targets in one call (median of
  BATCH_REPEATS calls).

Success is judged for every solver the same way, by shrm's exact FK of the returned legs
(ik_sets.check_legs: within 1e-10 m and 1e-9 rad); "claimed" counts the solves the solver
itself reports as within its stop rule.  "× shrm" is the row's median over that of arm_ik with
start_poses given.  The bench arms have no strokes: arm_ik and mink run unbounded, least_squares
within nominal * (1 -/+ 20 %) (ik_lsq.stroke_bounds); the targets' legs lie within 15 %.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import datetime  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass  # noqa: E402

import numpy as np  # noqa: E402

import shrm  # noqa: E402
from ik_sets import (LEG_SPREAD, ORIENTATION_TOL, POSITION_TOL, bench_arm, check_legs, easy_targets,  # noqa: E402
                     working_poses)
from run import commit, machine  # noqa: E402

#: mink's stop rules: (position m, orientation rad); the first is the success bound, the second
#: the issue's figures (1e-6 m)
MINK_STOPS = ((POSITION_TOL, ORIENTATION_TOL), (1e-6, 1e-6))
#: above this n mink is not run: its dense QP (12 n variables, 9 n equality rows) does not fit
MINK_MAX_N = 100
#: from this n on mink solves at most --mink-targets targets (seconds per solve)
MINK_LARGE_N = 100
#: calls of the batched row (all targets in one call); the row gives their median
BATCH_REPEATS = 21


def find_arm_ik():
    """(arm_ik, its name): shrm.arm_ik, or shrm.arm.ik.arm_ik where the top level does not export
    it yet; (None, None) in a shrm without it."""
    if hasattr(shrm, "arm_ik"):
        return shrm.arm_ik, "shrm.arm_ik"
    try:
        from shrm.arm.ik import arm_ik
    except ImportError:
        return None, None
    return arm_ik, "shrm.arm.ik.arm_ik"


@dataclass
class Row:
    """One line of the table: a solver on one arm."""

    n: int
    solver: str
    stop: str
    times: list          # s per solve
    iterations: list     # the solver's iterations (or residual evaluations) per solve
    ok: np.ndarray       # exact check of each solve
    claimed: np.ndarray  # the solver's own verdict of each solve
    batch_time: float = None  # s for all targets in one call (a batched row)
    ok_stop: np.ndarray = None  # exact check of each solve at the row's own stop rule (mink's rows)
    note: str = ""


def timed_solves(solve, targets):
    """solve(target) -> (legs, iterations, claimed) over the targets, one warm-up first.
    Returns legs (N, n, 3), times (s), iterations and claimed (N,) bool."""
    solve(targets[0])
    legs, times, its, claimed = [], [], [], []
    for T in targets:
        t = time.perf_counter()
        x, it, c = solve(T)
        times.append(time.perf_counter() - t)
        legs.append(x)
        its.append(it)
        claimed.append(c)
    return np.array(legs), times, its, np.array(claimed)


def mink_rows(arm, nominal, ts, P, n_targets):
    """Rows of mink at both stop rules (ik_mink.MinkSolver) on the first n_targets targets."""
    try:
        import mink  # noqa: F401
        from ik_mink import MinkSolver
    except ImportError as e:
        raise SystemExit(f"benchmarks/ik.py: mink is missing ({e}); install the bench extra: "
                         "pip install -e '.[bench]'") from None
    n = arm.n
    if n > MINK_MAX_N:
        return [Row(n, "mink + daqp", "—", [], [], np.zeros(0, bool), np.zeros(0, bool),
                    note=f"not run: n > {MINK_MAX_N} (dense QP of {12 * n} variables)")]
    targets = ts.targets[:n_targets]
    rows = []
    for ptol, rtol in MINK_STOPS:
        s = MinkSolver(arm, nominal, position_tol=ptol, orientation_tol=rtol)

        def solve(T):
            try:
                legs, it, (dp, dr) = s.solve(T)
            except mink.NoSolutionFound:
                return np.full((n, 3), np.nan), s.max_iter, False
            return legs, it, dp <= ptol and dr <= rtol

        legs, times, its, claimed = timed_solves(solve, targets)
        rows.append(Row(n, "mink + daqp, hard closures", f"{fmt_tol(ptol)} m & {fmt_tol(rtol)} rad", times, its,
                        check_legs(arm, legs, targets, P).ok, claimed,
                        ok_stop=check_legs(arm, legs, targets, P, position_tol=ptol, orientation_tol=rtol).ok))
    return rows


def lsq_row(arm, nominal, ts, P):
    """The row of least_squares(dogbox) (ik_lsq.LsqSolver)."""
    from ik_lsq import XTOL, LsqSolver

    s = LsqSolver(arm, nominal)

    def solve(T):
        try:
            legs, nfev, status = s.solve(T)
        except shrm.ShrmError:
            return np.full((arm.n, 3), np.nan), s.max_nfev, False
        r = s.residual(legs.ravel())
        own = np.linalg.norm(r[:3]) <= POSITION_TOL and np.linalg.norm(r[3:]) <= ORIENTATION_TOL
        return legs, nfev, status > 0 and own

    legs, times, its, claimed = timed_solves(solve, ts.targets)
    return Row(arm.n, "scipy least_squares dogbox", f"xtol = ftol = gtol = {XTOL:g}", times, its,
               check_legs(arm, legs, ts.targets, P).ok, claimed)


def shrm_stop(arm):
    """arm_ik's default stop rule, as a table cell (shrm.tolerances)."""
    try:
        from shrm.tolerances import IK_ORIENTATION_TOL_DEFAULT, IK_POSITION_TOL_DEFAULT
    except ImportError:
        return "defaults"
    tol_p = IK_POSITION_TOL_DEFAULT * float(np.mean(arm.sizes))
    return f"{tol_p:.2g} m & {fmt_tol(IK_ORIENTATION_TOL_DEFAULT)} rad (defaults)"


def shrm_rows(arm_ik, arm, nominal, ts, P):
    """Rows of shrm's arm_ik: one target per call with the start poses given (the nominal working
    poses P, computed once, as the baselines' start mechanisms are), then with the default
    start poses (the continuation from home, in every call), then all targets in one call (the
    median of BATCH_REPEATS such calls)."""
    stop = shrm_stop(arm)
    rows = []
    for label, kw in (("start_poses given", {"start_poses": P}), ("default start_poses", {})):
        def solve(T, kw=kw):
            r = arm_ik(arm, T, start=nominal, **kw)
            return r.legs, int(np.max(r.iterations)), bool(np.all(r.status == 0))

        legs, times, its, claimed = timed_solves(solve, ts.targets)
        rows.append(Row(arm.n, f"shrm arm_ik, {label}", stop, times, its, check_legs(arm, legs, ts.targets, P).ok,
                        claimed))
    arm_ik(arm, ts.targets[:2], start=nominal, start_poses=P)  # warm-up of the batched route
    calls = []
    for _ in range(BATCH_REPEATS):  # one call takes milliseconds: a single timing is mostly noise
        t = time.perf_counter()
        r = arm_ik(arm, ts.targets, start=nominal, start_poses=P)
        calls.append(time.perf_counter() - t)
    dt = statistics.median(calls)
    N = len(ts.targets)
    rows.append(Row(arm.n, f"shrm arm_ik, start_poses given, {N} targets in one call", stop, [dt / N],
                    list(np.ravel(r.iterations)), check_legs(arm, r.legs, ts.targets, P).ok,
                    np.asarray(r.status) == 0, batch_time=dt))
    return rows


def fmt_tol(x):
    """A tolerance as 1e-10, 1e-6."""
    return f"{x:.0e}".replace("e-0", "e-")


def fmt_time(s):
    """A time (s) with 3 significant digits in µs, ms or s."""
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if s >= f or unit == "µs":
            return f"{s / f:.3g} {unit}"


def table(rows, shrm_median):
    """The markdown table of the rows; ``shrm_median`` (n -> s) of shrm.arm_ik's single solves."""
    out = ["| n | solver | stop rule | targets | median / solve | max / solve | solves/s | iterations "
           "(median) | success (exact FK, 1e-10 m & 1e-9 rad) | exact FK within stop rule | claimed | × shrm |",
           "|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if r.note:
            out.append(f"| {r.n} | {r.solver} | {r.note} | 0 | — | — | — | — | — | — | — | — |")
            continue
        N = len(r.ok)
        med = statistics.median(r.times)
        worst = "—" if r.batch_time is not None else fmt_time(max(r.times))
        rate = N / r.batch_time if r.batch_time is not None else 1.0 / med
        ratio = f"{med / shrm_median[r.n]:.3g}" if r.n in shrm_median else "—"
        at_stop = "—" if r.ok_stop is None else f"{int(r.ok_stop.sum())}/{N}"
        out.append(f"| {r.n} | {r.solver} | {r.stop} | {N} | {fmt_time(med)} | {worst} | {rate:.3g} | "
                   f"{statistics.median(r.iterations):g} | {int(r.ok.sum())}/{N} | {at_stop} | "
                   f"{int(r.claimed.sum())}/{N} | {ratio} |")
    return "\n".join(out)


def header(args):
    """The lines above the table: when, what, where."""
    cpu, nproc, versions, _ = machine()
    extra = []
    for name in ("mink", "mujoco", "daqp"):
        try:
            mod = __import__(name)
            from importlib.metadata import version
            extra.append(f"{name} {getattr(mod, '__version__', None) or version(name)}")
        except ImportError:
            extra.append(f"{name} not installed")
    return [f"IK benchmark, {datetime.date.today().isoformat()}, commit {commit()}, {cpu} ({nproc} CPUs, "
            "one thread used)", f"{versions}, {', '.join(extra)}",
            f"targets: seed {args.seed}, legs uniform within ±{LEG_SPREAD:.0%} of the nominal legs "
            "(benchmarks/ik_sets.py); every solve from the nominal legs", ""]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[4, 10, 100, 1000], help="modules of the arms")
    ap.add_argument("--targets", type=int, default=100, help="targets per arm")
    ap.add_argument("--mink-targets", type=int, default=20, help=f"mink's targets for n >= {MINK_LARGE_N}")
    ap.add_argument("--seed", type=int, default=0, help="seed of the targets")
    ap.add_argument("--only", choices=("all", "baselines", "shrm"), default="all", help="which solvers")
    args = ap.parse_args(argv)
    arm_ik, ik_name = find_arm_ik()
    has_ik = arm_ik is not None
    if args.only == "shrm" and not has_ik:
        raise SystemExit("benchmarks/ik.py: this shrm has no arm_ik (merge main); --only baselines runs without it")
    rows, shrm_median = [], {}
    for n in args.n:
        arm, nominal = bench_arm(n)
        P = working_poses(arm, nominal)
        ts = easy_targets(arm, nominal, args.targets, args.seed)
        if args.only in ("all", "shrm") and has_ik:
            got = shrm_rows(arm_ik, arm, nominal, ts, P)
            shrm_median[n] = statistics.median(got[0].times)
            rows += got
        if args.only in ("all", "baselines"):
            rows += mink_rows(arm, nominal, ts, P, args.targets if n < MINK_LARGE_N else args.mink_targets)
            rows.append(lsq_row(arm, nominal, ts, P))
    lines = header(args) + ([f"shrm's solver: {ik_name} (default options)", ""] if has_ik else []) \
        + [table(rows, shrm_median)]
    if args.only == "all" and not has_ik:
        lines.append("\nshrm.arm_ik: not in this shrm (no shrm rows, no ratios)")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
