"""arm_ik's accuracy sets (issue: whole-arm IK): the easy set and the hard set, judged by exact FK.

    .venv/bin/python benchmarks/ik_accuracy.py                      # the acceptance sizes (minutes)
    .venv/bin/python benchmarks/ik_accuracy.py --targets 1000 --easy-n 4 --hard-n 4

- **Easy** (TRAC-IK's protocol): for each n, targets = exact FK of legs drawn uniformly within
  +-15 % of the nominal legs (each module on its working branch: the continuation from its
  home pose), solved from the nominal legs, full pose.  Counted: solved (status ok), the
  returned legs sent back through exact FK (the continuation from home at those legs, then
  arm FK: no arm_ik code) within 1e-10 m and 1e-9 rad, stroke violations (the arm has strokes
  of nominal -/+ 20 %).
- **Hard**: strokes nominal -/+ 20 %; target legs and start legs drawn uniformly over the full
  strokes, a tenth of all legs within 0.1 % of a limit; starts at random (with their working
  modes); pairs whose continuation from home meets a singularity are left out (their working
  mode is not defined).  Counted: every status, and the solved fraction judged by exact FK.

Prints one markdown table per set.
"""
import argparse
import time

import numpy as np

import shrm
from shrm.arm.ik import STATUS_NAMES
from shrm.modules.ups_ps_rps.working_mode import continuation

#: strokes of the accuracy arms: nominal legs times (1 -/+ STROKE)
STROKE = 0.2
#: easy targets: legs within nominal (1 -/+ EASY_SPREAD)
EASY_SPREAD = 0.15
#: hard set: this fraction of the legs is drawn within NEAR_LIMIT (of the stroke) of a limit
NEAR_FRACTION, NEAR_LIMIT = 0.1, 1e-3
POSITION_TOL, ORIENTATION_TOL = 1e-10, 1e-9


def accuracy_arm(n):
    """An arm of n modules cycling through examples/paper.toml's four, twist 60 deg, strokes
    nominal -/+ STROKE, nominal legs; returns (arm, L, l)."""
    cfg = shrm.load_config("examples/paper.toml")
    mods = [cfg.modules[k % 4] for k in range(n)]
    nom = np.array([m.legs for m in mods])
    arm = shrm.Arm.alternating([shrm.UpsPsRps(m.L, m.l) for m in mods],
                               strokes=np.stack([nom * (1 - STROKE), nom * (1 + STROKE)], -1), legs=nom)
    return arm, np.array([m.L for m in mods]), np.array([m.l for m in mods])


def working(L, l, legs):
    """Working modes (N, n, 3) of legs (N, n, 3) and whether each sample's continuation is regular (N,)."""
    N, n = legs.shape[:2]
    p, info = continuation(np.broadcast_to(L, (N, n)), np.broadcast_to(l, (N, n)), legs, on_failure="flag")
    return p, ~info["failed"].any(-1)


def exact_errors(arm, L, l, legs, targets):
    """Position (m) and angle (rad) errors (N,) of legs (N, n, 3) against targets by exact FK."""
    p, ok = working(L, l, legs)
    E = shrm.arm_fk_modules(arm, np.where(ok[:, None, None], p, 0.0)).platform2world[:, -1]
    dp = np.linalg.norm(E[:, :3, 3] - targets[:, :3, 3], axis=-1)
    M = targets[:, :3, :3] @ np.swapaxes(E[:, :3, :3], -1, -2)
    ang = np.arccos(np.clip((np.trace(M, axis1=-2, axis2=-1) - 1) / 2, -1, 1))
    w = np.stack([M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]], -1) / 2
    ang = np.where(ang < 1e-3, np.arcsin(np.minimum(np.linalg.norm(w, axis=-1), 1.0)), ang)  # accurate near 0
    return np.where(ok, dp, np.nan), np.where(ok, ang, np.nan)


def draw(rng, arm, N, near):
    """Legs (N, n, 3) uniform over the strokes, with a fraction ``near`` within NEAR_LIMIT of a limit."""
    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    u = rng.uniform(0, 1, (N,) + lo.shape)
    pick = rng.uniform(0, 1, u.shape) < near
    edge = np.where(rng.uniform(0, 1, u.shape) < 0.5, rng.uniform(0, NEAR_LIMIT, u.shape),
                    1 - rng.uniform(0, NEAR_LIMIT, u.shape))
    return lo + np.where(pick, edge, u) * (hi - lo)


def run_easy(n, N, seed):
    arm, L, l = accuracy_arm(n)
    rng = np.random.default_rng(seed)
    legs = arm.legs * rng.uniform(1 - EASY_SPREAD, 1 + EASY_SPREAD, (N,) + arm.legs.shape)
    p, ok = working(L, l, legs)
    T = shrm.arm_fk_modules(arm, p[ok]).platform2world[:, -1]
    t0 = time.perf_counter()
    r = shrm.arm_ik(arm, T)
    dt = time.perf_counter() - t0
    dp, dr = exact_errors(arm, L, l, r.legs, T)
    lo, hi = arm.leg_bounds[..., 0], arm.leg_bounds[..., 1]
    viol = int(((r.legs < lo) | (r.legs > hi)).any((-1, -2)).sum())
    good = (dp <= POSITION_TOL) & (dr <= ORIENTATION_TOL)
    return (f"| {n} | {len(T)} | {r.ok.sum()} ({100 * r.ok.mean():.2f} %) | {good.sum()} ({100 * good.mean():.2f} %) "
            f"| {np.nanmax(dp):.2e} | {np.nanmax(dr):.2e} | {viol} | {r.iterations.mean():.1f} / {r.iterations.max()} "
            f"| {dt / len(T) * 1e6:.0f} |")


def run_hard(n, N, seed):
    arm, L, l = accuracy_arm(n)
    rng = np.random.default_rng(seed)
    tl, sl = draw(rng, arm, N, NEAR_FRACTION), draw(rng, arm, N, NEAR_FRACTION)
    pt, okt = working(L, l, tl)
    ps, oks = working(L, l, sl)
    keep = okt & oks
    T = shrm.arm_fk_modules(arm, pt[keep]).platform2world[:, -1]
    t0 = time.perf_counter()
    r = shrm.arm_ik(arm, T, start=sl[keep], start_poses=ps[keep])
    dt = time.perf_counter() - t0
    dp, dr = exact_errors(arm, L, l, r.legs, T)
    good = r.ok & (dp <= POSITION_TOL) & (dr <= ORIENTATION_TOL)
    counts = np.bincount(r.status, minlength=len(STATUS_NAMES))
    st = ", ".join(f"{STATUS_NAMES[k]} {c}" for k, c in enumerate(counts) if c)
    return (f"| {n} | {len(T)} ({N - len(T)} left out) | {good.sum()} ({100 * good.mean():.2f} %) | {st} "
            f"| {r.restarted.sum()} | {r.iterations.mean():.1f} / {r.iterations.max()} | {dt / len(T) * 1e6:.0f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", type=int, default=10_000)
    ap.add_argument("--easy-n", type=int, nargs="*", default=[4, 10, 100])
    ap.add_argument("--hard-n", type=int, nargs="*", default=[4, 10])
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    arm, L, l = accuracy_arm(4)  # compile first
    shrm.arm_ik(arm, shrm.arm_fk_modules(arm, working(L, l, arm.legs[None])[0]).platform2world[:, -1])
    print(f"## Easy set ({a.targets} targets per n, seed {a.seed})\n")
    print("| n | targets | status ok | exact FK within 1e-10 m, 1e-9 rad | max position error (m) | max angle (rad) "
          "| stroke violations | iterations mean / max | µs per solve (batched) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n in a.easy_n:
        print(run_easy(n, a.targets, a.seed + n), flush=True)
    print(f"\n## Hard set ({a.targets} targets per n, seed {a.seed})\n")
    print("| n | targets | solved (exact FK) | statuses | reached by the restart | iterations mean / max "
          "| µs per solve (batched) |")
    print("|---|---|---|---|---|---|---|")
    for n in a.hard_n:
        print(run_hard(n, a.targets, a.seed + 100 + n), flush=True)


if __name__ == "__main__":
    main()
