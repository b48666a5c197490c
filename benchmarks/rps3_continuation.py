"""The 3-RPS working-mode continuation (RPS3_CONTINUATION_STEPS steps, shrm.modules.rps3.continuation,
numpy and compiled) against a fine reference: 1024 equal steps of fk_track from the home pose
(the former definition, 64 such steps, refined), with det J watched along the way.

    PYTHONPATH=src .venv/bin/python benchmarks/rps3_continuation.py [--random 10000] [--near 500]

Targets: modules like examples/rps3.toml's (L in [0.8, 1.1] m, l = L - 0.2 m), legs within
+/- 30 % of the example's nominal ones (r = L, L + 0.2, L + 0.3 m); and near-fold targets: on a
leg ray of constant mean from the home legs, the point s* where the fine continuation fails
(two modes meet), bisected, then s*(1 - eps) and s*(1 + eps), eps log-uniform in [1e-6, 1e-2].
Printed per route: both ok and the same mode (agree), both ok and another mode (WRONG), ok where
the reference fails (WRONG: an ok the reference cannot confirm), failed where the reference is
ok (flagged: singular/uncertain, never a wrong ok), both failed.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from shrm.modules.rps3 import geometry  # noqa: E402
from shrm.modules.rps3.jacobian import leg_jacobian  # noqa: E402
from shrm.modules.rps3.module import Rps3  # noqa: E402
from shrm.modules.rps3.track import fk_track  # noqa: E402
from shrm.tolerances import MODE_MATCH_TOL_DEFAULT  # noqa: E402

REF_STEPS = 1024


def reference(L, l, legs, n_steps=REF_STEPS):
    """Poses (m, 3) and ok (m,) of n_steps equal steps of fk_track from the home pose, ok False
    where a step does not converge or det J changes sign."""
    x = geometry.home_pose(L, l, legs)
    a = geometry.ik(L, l, x)
    sign0 = np.sign(np.linalg.det(leg_jacobian(L, l, x)))
    ok = np.all(np.isfinite(x), -1)
    for j in range(1, n_steps + 1):
        res = fk_track(L, l, a + (j / n_steps) * (legs - a), x)
        x = np.asarray(res.poses, float)
        with np.errstate(invalid="ignore"):
            ok &= np.asarray(res.converged, bool) & (np.sign(np.linalg.det(leg_jacobian(L, l, x))) == sign0)
    return x, ok


def random_targets(rng, n):
    """Modules (L, l (n,) m) like examples/rps3.toml's and legs (n, 3) m within +/- 30 % of nominal."""
    L = rng.uniform(0.8, 1.1, n)
    nominal = L[:, None] + np.array([0.0, 0.2, 0.3])
    return L, L - 0.2, nominal * rng.uniform(0.7, 1.3, (n, 3))


def near_fold_targets(rng, n, bisections=40):
    """Modules and legs (n, 3) at s*(1 -/+ eps) on rays h + s d of constant mean leg from the
    home legs h, s* where the fine continuation (the compiled one at REF_STEPS steps) first
    fails, and (h, s*, d)."""
    from shrm.modules.rps3._arm_ik.branch import follow_kernel

    L, l, _ = random_targets(rng, n)
    h = (L + 0.15)[:, None] * np.ones(3)
    d = rng.normal(size=(n, 3))
    d -= d.mean(-1, keepdims=True)
    d *= (L / np.linalg.norm(d, axis=-1))[:, None]
    x0 = geometry.home_pose(L, l, h)
    a = geometry.ik(L, l, x0)
    lo, hi = np.zeros(n), np.full(n, 4.0)
    p, ok = np.empty((n, 3)), np.empty(n, bool)
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        follow_kernel(L, l, a, h + mid[:, None] * d, x0, REF_STEPS, p, ok)
        lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
    eps = 10.0 ** rng.uniform(-6, -2, n) * np.where(np.arange(n) % 2 == 0, -1.0, 1.0)
    return L, l, h + (lo * (1 + eps))[:, None] * d, (h, lo, d)


def tally(name, ok, poses, ref_ok, ref, L):
    """One line of counts (module docstring)."""
    with np.errstate(invalid="ignore"):
        same = Rps3(L, L).pose_distance(poses, ref) <= MODE_MATCH_TOL_DEFAULT
    c = dict(agree=int(np.sum(ok & ref_ok & same)), WRONG_mode=int(np.sum(ok & ref_ok & ~same)),
             WRONG_ok=int(np.sum(ok & ~ref_ok)), flagged=int(np.sum(~ok & ref_ok)), both_failed=int(np.sum(~ok & ~ref_ok)))
    print(f"  {name:34s} " + "  ".join(f"{k} {v}" for k, v in c.items()))
    return c


def routes(L, l, legs):
    """(name, ok, poses) of the routes compared: the new continuation numpy and compiled, the
    compiled check's codes, and the former 64 steps of fk_track."""
    mod = Rps3(L, l)
    out = []
    for eng in ("numpy", "numba"):
        p, failed = mod.continuation(legs, engine=eng, on_failure="flag")
        out.append((f"continuation ({eng})", ~failed, p))
    p64, ok64 = reference(L, l, legs, 64)
    out.append(("former: 64 steps of fk_track", ok64, p64))
    return out


def run(label, L, l, legs):
    t = time.perf_counter()
    ref, ref_ok = reference(L, l, legs)
    print(f"{label}: {len(L)} targets, reference ({REF_STEPS} steps) ok {int(ref_ok.sum())} "
          f"({time.perf_counter() - t:.1f} s)")
    result = {}
    for name, ok, p in routes(L, l, legs):
        result[name] = tally(name, ok, p, ref_ok, ref, L)
    codes = Rps3(L, l).working_mode_codes(legs, np.where(ref_ok[:, None], ref, 0.0), engine="numba")
    result["check"] = tally("working_mode_codes (numba) == ON", codes == 0, ref, ref_ok, ref, L)
    return result


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--random", type=int, default=10_000)
    ap.add_argument("--near", type=int, default=500)
    ap.add_argument("--seed", type=int, default=2026)
    a = ap.parse_args(argv)
    rng = np.random.default_rng(a.seed)
    run("random", *random_targets(rng, a.random))
    L, l, legs, _ = near_fold_targets(rng, a.near)
    run("near fold", L, l, legs)


if __name__ == "__main__":
    main()
