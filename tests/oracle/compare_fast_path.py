"""Measure shrm.module_fk_all against the certified oracle (a script, not a test).

Run from the repository root:

    PYTHONPATH=src:tests python tests/oracle/compare_fast_path.py [--seed 0]

Classes: 300 near-singular (sigma_min of the generating pose log-uniform in 1e-10..1e-3),
500 random, 100 with r1 = r3, 50 with L = l (tests/oracle/near_singular.py).  For each
engine ("numba", "numpy") and class it prints: modules whose mode count is wrong, the total
of missed (oracle mode without a shrm mode within TOL) and invented (shrm mode without an
oracle mode within TOL) modes, modules with the right count but a mode off by more than TOL,
and for the wrong modules the sigma_min (scaled leg Jacobian, dimensionless) at the missed /
invented modes and the oracle's closest |Im Z| / L among complex roots.  Then the oracle's
timing.  Distances: max(|dZ| / L, |d beta|, |d lambda|) (angles wrapped), TOL = 1e-6.

This script imports shrm (it is what is checked); the oracle package itself does not.
"""
import argparse
import math
import statistics
import time

import numpy as np

import shrm
from oracle.exact_fk import exact_modes
from oracle.near_singular import (equal_outer_legs, equal_radii, near_singular_modules,
                                  random_modules, sigma_min)

TOL = 1e-6


def _wrap(a):
    a = math.remainder(a, 2 * math.pi)
    return math.pi if a == -math.pi else a


def _dist(L, m, p):
    return max(abs(m[0] - p[0]) / L, abs(_wrap(m[1] - p[1])), abs(_wrap(m[2] - p[2])))


def _match(L, ours, theirs):
    """Greedy matching within TOL; returns (missed oracle modes, invented shrm modes)."""
    left = list(theirs)
    missed = []
    for m in ours:
        j = min(range(len(left)), key=lambda k: _dist(L, m, left[k]), default=None)
        if j is not None and _dist(L, m, left[j]) < TOL:
            left.pop(j)
        else:
            missed.append(m)
    return missed, left


def _classes(seed):
    ns = near_singular_modules(300, seed)
    out = {"near-singular": ns[:3]}
    for name, gen, n in (("random", random_modules, 500), ("r1 = r3", equal_outer_legs, 100),
                         ("L = l", equal_radii, 50)):
        out[name] = gen(n, seed + 1)[:3]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    classes = _classes(args.seed)
    oracle, times = {}, []
    for name, (L, l, legs) in classes.items():
        oracle[name] = []
        for i in range(len(L)):
            t = time.perf_counter()
            oracle[name].append(exact_modes(L[i], l[i], *legs[i]))
            times.append(time.perf_counter() - t)
    print("| engine | class | modules | wrong count | missed | invented | right count, mode off |"
          " sigma_min at missed (min, med) | missed: gap to nearest other oracle mode (min, med) |"
          " missed with gap > 1e-7 |"
          " sigma_min at invented (min, med) | invented: oracle min abs(Im Z)/L (min, med) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    examples = []
    for engine in ("numba", "numpy"):
        for name, (L, l, legs) in classes.items():
            fk = shrm.module_fk_all(L, l, legs, engine=engine)
            wrong = missed = invented = off = 0
            s_mi, gap, s_inv, ims = [], [], [], []
            for i in range(len(L)):
                ours = [tuple(p) for p in fk.poses[i][fk.valid[i]]]
                res = oracle[name][i]
                mi, inv = _match(L[i], res.modes, ours)
                if len(ours) != res.count:
                    wrong += 1
                    examples.append((engine, name, len(ours), res.count,
                                     (float(L[i]), float(l[i])) + tuple(map(float, legs[i]))))
                elif mi or inv:
                    off += 1
                missed += len(mi)
                invented += len(inv)
                s_mi += [sigma_min(L[i], l[i], m) for m in mi]
                gap += [min((_dist(L[i], m, q) for q in res.modes if q != m), default=math.inf)
                        for m in mi]
                s_inv += [sigma_min(L[i], l[i], m) for m in inv]
                if inv:
                    ims.append(res.complex_im_min / L[i])
            fmt = lambda v: "%.1e, %.1e" % (min(v), statistics.median(v)) if v else "-"
            print("| %s | %s | %d | %d | %d | %d | %d | %s | %s | %d | %s | %s |" % (
                engine, name, len(L), wrong, missed, invented, off, fmt(s_mi), fmt(gap),
                sum(g > 1e-7 for g in gap),
                fmt(s_inv), fmt(ims)))
    print()
    print("oracle: %d modules, median %.1f ms, max %.1f ms, total %.1f s" % (
        len(times), 1e3 * statistics.median(times), 1e3 * max(times), sum(times)))
    if examples:
        print("\nwrong counts (engine, class, shrm count, oracle count, (L, l, r1, r2, r3)):")
        seen = set()
        for e in examples:
            if len(seen) >= 12 or (e[0], e[2], e[3]) in seen:
                continue
            seen.add((e[0], e[2], e[3]))
            print("  %s | %s | %d | %d | %r" % e)


if __name__ == "__main__":
    main()
