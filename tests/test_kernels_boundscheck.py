"""The compiled kernels stay inside their arrays: numba does not check indices unless asked,
so an index past a work array's end would write into memory silently.  This runs the kernels
with NUMBA_BOUNDSCHECK=1 (every index checked, IndexError otherwise) in a fresh process
whose compile cache holds checked code only (tests/boundscheck.py), on random modules, on
modules that take the careful path (root clusters, r1 = r3, no real mode), and through
tracking, Jacobians and whole-arm frames."""
import textwrap

import pytest

from boundscheck import run_with_boundscheck

from shrm.engine import numba_available

pytestmark = pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")

SCRIPT = textwrap.dedent("""
    import numpy as np
    from numba import config
    assert config.BOUNDSCHECK, "NUMBA_BOUNDSCHECK was not taken"
    import shrm
    from conftest import random_modules
    rng = np.random.default_rng(7)
    L, l, p = random_modules(rng, 2000)
    legs = shrm.module_ik(L, l, p)
    # near-symmetric modules (small lambda: r1 close to r3) give the root clusters that take
    # the careful path; add the degenerate data of the kernel tests
    Ls, ls, ps = random_modules(rng, 300)
    ps[:, 2] *= 1e-2
    L = np.concatenate([L, Ls, [1.0, 1.0, 0.5, 1.0]])
    l = np.concatenate([l, ls, [0.8, 0.8, 0.5, 0.8]])
    legs = np.concatenate([legs, shrm.module_ik(Ls, ls, ps),
                           [[1.2, 1.2, 1.2], [1.1, 1.3, 1.1], [0.3, 0.9, 0.3], [0.1, 3.0, 0.1]]])
    res = shrm.module_fk_all(L, l, legs, engine="numba")
    assert res.valid.sum() > 0
    n = len(p)
    tr = shrm.module_fk_track(L[:n], l[:n], legs[:n], p + 1e-3, engine="numba")
    assert tr.converged.mean() > 0.9  # a sanity check that tracking ran: from 1e-3 off the
    # generating pose it fails only near singularities (benchmarks/run.py: converged 1.0000)
    J = shrm.module_jacobian(L[:50], l[:50], p[:50])
    fr = shrm.arm_fk(p[:40])
    print("ok", int(res.valid.sum()), J.shape, fr.platform2world.shape)
""")


def test_kernels_never_index_out_of_bounds(tmp_path):
    run_with_boundscheck(SCRIPT, tmp_path, timeout=900)
