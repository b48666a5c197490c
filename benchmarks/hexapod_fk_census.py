"""The 6-UPS all-solutions forward kinematics on many random platforms (run once; the figures
are in docs/hexapod-fk.md).  One thread.

    PYTHONPATH=src .venv/bin/python benchmarks/hexapod_fk_census.py [--general 1000] [--planar 200]
        [--semi 200] [--starts 200] [--seed 0]

Per platform: legs from a random pose (so the pose must come back), fk_all, and the independent
lower bound of tests/hexapod_independent_fk.py (random Newton starts in Cayley parameters, no
shared code): every pose it finds must be among fk_all's real ones.  Printed: the distribution
of the number of finite / at-infinity solutions, complete and uncertain counts, retries, pose
recovered, the independent agreement (equal real counts; independent found one fk_all missed),
and the time per platform.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import collections  # noqa: E402
import pathlib  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
import hexapod_independent_fk as independent  # noqa: E402
from test_hexapod_fk import legs_of, random_design, random_pose  # noqa: E402

from shrm.modules.hexapod.fk import fk_all  # noqa: E402


def one(rng, kind, starts):
    base, platform = random_design(rng, kind)
    q, p = random_pose(rng)
    legs = legs_of(base, platform, q, p)
    t0 = time.perf_counter()
    res = fk_all(base, platform, legs)
    dt = time.perf_counter() - t0
    qr, pr = res.real_quaternion[res.is_real], res.real_position[res.is_real]
    found = len(qr) and (np.abs(qr - q).max(1) + np.abs(pr - p).max(1)).min() < 1e-9
    row = dict(dt=dt, finite=int(res.n_finite), inf=int(res.n_at_infinity), real=int(res.n_real),
               complete=bool(res.complete), uncertain=bool(res.uncertain), attempts=int(res.attempts),
               found=bool(found), err=float(np.nanmax(res.leg_error[res.is_real])) if res.n_real else 0.0)
    if starts:
        qi, pi = independent.real_solutions(base, platform, legs, n_starts=starts)
        missed = sum((np.abs(qr - a).max(1) + np.abs(pr - b).max(1)).min() > 1e-6 for a, b in zip(qi, pi))
        row.update(ind=len(qi), missed=int(missed))
    return row


def report(kind, rows):
    t = np.array([r["dt"] for r in rows]) * 1e3
    c = lambda k: collections.Counter(r[k] for r in rows)  # noqa: E731
    print(f"\n{kind}: {len(rows)} platforms; time per platform median {np.median(t):.1f} ms, p90 "
          f"{np.percentile(t, 90):.1f} ms, max {t.max():.1f} ms")
    print(f"  finite solutions {dict(sorted(c('finite').items()))}; at infinity {dict(sorted(c('inf').items()))}")
    print(f"  real solutions {dict(sorted(c('real').items()))}")
    print(f"  complete {sum(r['complete'] for r in rows)}, uncertain {sum(r['uncertain'] for r in rows)}, "
          f"attempts {dict(sorted(c('attempts').items()))}, pose recovered {sum(r['found'] for r in rows)}, "
          f"worst leg error {max(r['err'] for r in rows):.1e}")
    if "ind" in rows[0]:
        eq = sum(r["ind"] == r["real"] for r in rows)
        print(f"  independent lower bound: equal real count {eq}/{len(rows)}, fewer {sum(r['ind'] < r['real'] for r in rows)}"
              f", more {sum(r['ind'] > r['real'] for r in rows)}; poses it found that fk_all missed: "
              f"{sum(r['missed'] for r in rows)}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--general", type=int, default=1000)
    ap.add_argument("--planar", type=int, default=200)
    ap.add_argument("--semi", type=int, default=200)
    ap.add_argument("--starts", type=int, default=200, help="independent random starts per platform (0: none)")
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    one(rng, "general", 0)                       # compile
    for kind, n in (("general", a.general), ("planar", a.planar), ("semi-regular", a.semi)):
        if n:
            report(kind, [one(rng, kind, a.starts) for _ in range(n)])


if __name__ == "__main__":
    main()
