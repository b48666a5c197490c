"""Random arms for the verification tests (issue 4's acceptance), and a check of the generator.

An arm of n modules: L in [0.5, 1.5] m, l / L in [0.5, 0.9], poses near home (Z in
[0.7, 1.5] L, |beta|, |lambda| <= 30 deg), leg lengths from shrm.module_ik at those poses,
the mode picked by ``pose_hint`` = the generating pose, leg rates in [-1, 1] m/s, a random
load (|F_k| <= 100 N, |T_k| <= 50 N m) and a per-module material within +-30 % of the paper's.
"""
import numpy as np

from shrm import parse_config, solve_arm
from shrm.modules.ups_ps_rps.conventions import MATERIAL_DEFAULT
from shrm.modules.ups_ps_rps.ik import module_ik

#: the random arms of the acceptance: 24 arms, n = 1..6 four times each
N_RANDOM_ARMS = 24
RANDOM_SEED = 4004


def random_arm(rng, n):
    """(config, generating poses (n, 3)) of a random n-module arm."""
    L = rng.uniform(0.5, 1.5, n)
    l = L * rng.uniform(0.5, 0.9, n)
    Z = L * rng.uniform(0.7, 1.5, n)
    ang = np.deg2rad(rng.uniform(-30.0, 30.0, (n, 2)))
    poses = np.column_stack([Z, ang])
    legs = module_ik(L, l, poses)
    modules = []
    for k in range(n):
        mat = {key: float(v * rng.uniform(0.7, 1.3)) for key, v in MATERIAL_DEFAULT.items()}
        modules.append({"L": float(L[k]), "l": float(l[k]), "legs": legs[k].tolist(),
                        "rates": rng.uniform(-1.0, 1.0, 3).tolist(), "pose_hint": poses[k].tolist(),
                        "material": mat})
    data = {"title": f"random {n}-module arm", "twist_deg": 60.0,
            "load": {"force": rng.uniform(-100, 100, 3).tolist(), "torque": rng.uniform(-50, 50, 3).tolist()},
            "modules": modules}
    return parse_config(data), poses


def random_arms():
    """The acceptance's random arms as a list of (config, poses); deterministic."""
    rng = np.random.default_rng(RANDOM_SEED)
    return [random_arm(rng, 1 + k % 6) for k in range(N_RANDOM_ARMS)]


def test_random_arms_solve_to_their_generating_poses():
    arms = random_arms()
    assert len(arms) >= 20 and {cfg.n for cfg, _ in arms} == set(range(1, 7))
    for cfg, poses in arms:
        sol = solve_arm(cfg)
        np.testing.assert_allclose(sol.poses, poses, atol=1e-9)
