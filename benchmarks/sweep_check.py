"""The sweep evaluator's values against ``shrm.solve_arm`` on the same legs (issue 15's
correctness point at full size; tests/test_sweep_fast.py checks 5 of them on every test run).

    PYTHONPATH=src .venv/bin/python benchmarks/sweep_check.py [--samples 10000]

The paper arm over its default sweep box, uniform samples of chunk 0 (as ``shrm sweep`` draws
them), the fast route (tables, numba).  For every sample the evaluator calls OK, solve_arm on
the config with those legs: end position, end rotation, the smallest translational and
rotational eigenvalues of the 6x6 stiffness and the deflection, relative to the largest entry
of solve_arm's value; every sample it flags, solve_arm must refuse (an error).  solve_arm finds
each module's working mode by its own route (all modes, then the continuation's choice among
them).  Prints the largest relative difference per field, and how many flagged samples
solve_arm refuses.
"""
import argparse
import dataclasses
import pathlib
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    from shrm import load_config, solve_arm
    from shrm.errors import ShrmError
    from shrm.arm.model import Arm
    from shrm.sweep import evaluate, sweep_settings
    from shrm.sweep.sampling import sample_chunk

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10_000)
    a = ap.parse_args()
    cfg = load_config(ROOT / "examples" / "paper.toml")
    settings = sweep_settings(cfg)
    legs = sample_chunk(settings.leg_min, settings.leg_max, settings.method, settings.seed, 0, a.samples, a.samples)
    box = (settings.leg_min, settings.leg_max)
    r = evaluate(Arm.from_config(cfg), legs, cfg.wrench, box=box, engine="numba")
    worst = dict.fromkeys(("end_position", "end_rotation", "k_trans_min", "k_rot_min", "deformation"), 0.0)
    ok = np.flatnonzero(r.ok)
    t0 = time.perf_counter()
    for i in ok:
        c = cfg.replace(modules=tuple(dataclasses.replace(m, legs=tuple(float(x) for x in new))
                                      for m, new in zip(cfg.modules, legs[i])))
        sol = solve_arm(c)
        K = sol.statics.stiffness
        ref = {"end_position": sol.frames.end_position, "end_rotation": sol.frames.end_rotation,
               "k_trans_min": np.linalg.eigvalsh(K[:3, :3])[0], "k_rot_min": np.linalg.eigvalsh(K[3:, 3:])[0],
               "deformation": sol.statics.deformation}
        for k, v in ref.items():
            d = np.max(np.abs(np.asarray(getattr(r, k)[i]) - v)) / np.max(np.abs(v))
            worst[k] = max(worst[k], float(d))
    refused = 0
    for i in np.flatnonzero(~r.ok):  # the samples the evaluator flags: solve_arm must refuse them too
        c = cfg.replace(modules=tuple(dataclasses.replace(m, legs=tuple(float(x) for x in new))
                                      for m, new in zip(cfg.modules, legs[i])))
        try:
            solve_arm(c)
        except ShrmError:
            refused += 1
    print(f"{len(ok)} of {a.samples} samples OK, each against solve_arm ({time.perf_counter() - t0:.0f} s); "
          f"of the {int((~r.ok).sum())} flagged (statuses {np.unique(r.status[~r.ok]).tolist()}), solve_arm refuses "
          f"{refused}")
    for k, v in worst.items():
        print(f"- {k}: largest relative difference {v:.2e}")


if __name__ == "__main__":
    main()
