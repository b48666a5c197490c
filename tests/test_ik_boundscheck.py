"""The compiled whole-arm IK stays inside its arrays: arm_ik (the one-call route and the
checking route, pose and point targets, targets beyond the strokes so that the active set holds
legs, restarts), its working-branch check (the compiled continuation from home) and arm_path,
run with NUMBA_BOUNDSCHECK=1 (every index checked, IndexError otherwise) in a fresh process
whose compile cache holds checked code only (tests/boundscheck.py).
tests/test_kernels_boundscheck.py does the same for the module kernels."""
import textwrap

import pytest

from boundscheck import run_with_boundscheck

from shrm.engine import numba_available

pytestmark = [pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed"),
              pytest.mark.slow]

SCRIPT = textwrap.dedent("""
    import numpy as np
    from numba import config
    assert config.BOUNDSCHECK, "NUMBA_BOUNDSCHECK was not taken"
    import shrm
    from shrm.arm.path import arm_path, line_poses
    from conftest import EXAMPLES
    sol = shrm.solve_arm(shrm.load_config(EXAMPLES / "paper_limits.toml"))
    end = sol.frames.platform2world[-1]
    rng = np.random.default_rng(3)
    T = np.repeat(end[None], 6, axis=0)
    T[:, :3, 3] += rng.normal(0.0, 0.3, (6, 3))
    T[5, :3, 3] += [0.0, 0.0, 3.0]  # beyond the strokes: legs held at their limits
    a = shrm.arm_ik(sol.arm, T, engine="numba")                                  # working, one-call route
    b = shrm.arm_ik(sol.arm, T.tolist(), sol.legs.tolist(), start_poses=sol.poses.tolist(), engine="numba")
    c = shrm.arm_ik(sol.arm, T[:, :3, 3], engine="numba", weights=np.arange(1.0, 5.0))
    assert (a.status == 0).sum() >= 3 and a.status[5] != 0 and b.at_limit[5].any()
    p = arm_path(sol.arm, line_poses(end, T[0], 4), sol.legs, start_poses=sol.poses, engine="numba")
    print("ok", a.status.tolist(), b.status.tolist(), c.status.tolist(), p.n_samples)
""")


def test_the_ik_kernels_never_index_out_of_bounds(tmp_path):
    run_with_boundscheck(SCRIPT, tmp_path, timeout=1500)
