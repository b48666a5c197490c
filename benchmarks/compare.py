"""Two or more versions of shrm's compiled kernels in one process, timed alternately.

    git worktree add /tmp/before <commit>
    .venv/bin/python benchmarks/compare.py /tmp/before/src/shrm src/shrm [--rounds 13]

Each tree is imported under its own package name; the all-modes and tracking kernels of every
tree run on the same modules, round after round, in alternating order, and the table gives
each tree's fastest round per module and its ratio to the first tree.  On a shared machine
whose speed drifts by tens of percent over minutes, this is the comparison that means
something (a back-to-back pair of benchmarks/run.py runs can land in different phases); the
spread of repeated comparisons is still a few percent.  numba compiles every tree afresh into
a temporary cache (a minute or so per tree).  Trees of the layout before 0.2 (``shrm._kernels``)
and after (``shrm.modules.ups_ps_rps._kernels``) both work.
"""
import argparse
import importlib
import importlib.util
import os
import sys
import tempfile
import time

import numpy as np


def load(name, path):
    """The package at ``path`` (a src/shrm folder) imported as ``name``."""
    spec = importlib.util.spec_from_file_location(name, os.path.join(path, "__init__.py"),
                                                  submodule_search_locations=[path])
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def kernels(name):
    """The kernel module of package ``name`` (either layout)."""
    for sub in (".modules.ups_ps_rps._kernels", "._kernels"):
        try:
            return importlib.import_module(name + sub)
        except ImportError:
            continue
    raise SystemExit(f"{name}: no compiled kernels found")


def _fk_all(k, L, l, legs, out, flags):
    """k.fk_all on the benchmark's modules with the default tolerances, in either signature
    (from 0.3 the kernel also takes the count margin and writes the count ``flags``)."""
    roots, poses, valid, resid, status = out
    if k.fk_all.py_func.__code__.co_argcount == 14:  # before the count flags
        return k.fk_all(L, l, legs, 1e-10, 1e-4, 1e-3, 10.0, 1e-7, 30, *out)
    return k.fk_all(L, l, legs, 1e-10, 1e-4, 1e-3, 10.0, 1e-7, 30, 1e-4, roots, poses, valid, resid, *flags, status)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("trees", nargs="+", help="src/shrm folders; the first is the reference")
    p.add_argument("--rounds", type=int, default=13)
    p.add_argument("--modules", type=int, default=50_000)
    p.add_argument("--public", action="store_true",
                   help="also time the public module_fk_all and module_fk_track (input checks, result assembly)")
    a = p.parse_args()
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="shrm-compare-")
    pkgs = [load(f"shrm_v{i}", os.path.abspath(t)) for i, t in enumerate(a.trees)]
    kern = [kernels(f"shrm_v{i}") for i in range(len(pkgs))]
    rng = np.random.default_rng(20250601)
    n = a.modules
    L = rng.uniform(0.3, 2.0, n)
    l = L * rng.uniform(0.2, 1.2, n)
    P = np.stack([L * rng.uniform(0.3, 2.0, n), *np.deg2rad(rng.uniform(-80, 80, (2, n)))], -1)
    legs = pkgs[0].module_ik(L, l, P)
    start = P + rng.normal(scale=1e-3, size=P.shape) * np.stack([L, np.ones_like(L), np.ones_like(L)], -1)
    track_out = (np.empty((n, 3)), np.empty(n, bool), np.empty(n), np.empty(n))
    fk_out = (np.empty((n, 24), complex), np.empty((n, 24, 3)), np.empty((n, 24), bool), np.empty((n, 24)),
              np.empty(n, np.int64))
    fk_flags = (np.empty(n, bool), np.empty((n, 24), bool))
    cases = {
        "all-modes FK (fk_all)": (lambda k: _fk_all(k, L, l, legs, fk_out, fk_flags), 2),
        "tracking FK (fk_track)": (lambda k: k.fk_track(L, l, legs, start, 1e-10, 20, 0.2, 1e-8, *track_out), 10),
    }
    if a.public:  # the public functions, with their checks and (from 0.3) the count flags
        cases["shrm.module_fk_all (public)"] = (lambda k: pkgs[kern.index(k)].module_fk_all(L, l, legs), 2)
        cases["shrm.module_fk_track (public)"] = (
            lambda k: pkgs[kern.index(k)].module_fk_track(L, l, legs, start), 10)
    for f, _ in cases.values():  # compile (or load) every tree first
        for k in kern:
            f(k)
    best = {c: [np.inf] * len(kern) for c in cases}
    for r in range(a.rounds):
        order = range(len(kern)) if r % 2 == 0 else range(len(kern) - 1, -1, -1)
        for c, (f, reps) in cases.items():
            for i in order:
                t0 = time.perf_counter()
                for _ in range(reps):
                    f(kern[i])
                best[c][i] = min(best[c][i], (time.perf_counter() - t0) / reps / n)
    print(f"{n} modules, fastest of {a.rounds} alternating rounds, per module; ratio to {a.trees[0]}\n")
    print("| kernel | " + " | ".join(a.trees) + " |")
    print("|---|" + "---|" * len(a.trees))
    for c, ts in best.items():
        print(f"| {c} | " + " | ".join(f"{t * 1e6:.4g} µs ({t / ts[0]:.3f})" for t in ts) + " |")


if __name__ == "__main__":
    main()
