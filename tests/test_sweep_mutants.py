"""The sweep's compiled kernels (shrm.modules.ups_ps_rps._kernels.sweep) stay inside their arrays.  numba does not
check indices unless asked, so a loop one past a work array's end reads and writes other memory
silently: the results may even stay right, and the harm shows later as a corrupted heap (a loop
of 12 over the 6 rows of the compliance C was one: tests/test_sweep_fast.py passed its first
tests, then the process aborted).  This runs the compiled route of shrm.sweep.evaluate (tables
of working modes and the per-sample kernel) with NUMBA_BOUNDSCHECK=1 (every index checked,
IndexError otherwise) in a fresh process whose compile cache holds checked code only
(tests/boundscheck.py), on the paper's arm and on a one-module box across a fold
(tests/test_sweep_fast.py's FOLD_BOX), so that regular samples, singular paths and the
statics all run.  And the kernel finishes the statics of regular samples itself: the arm functions (shrm.modules.ups_ps_rps.sweep's fallback) get only the samples it refers (a spring
stiffness, C or K not finite or not positive), none of the paper's.  Both were written against
mutants of _kernels.py that the other sweep tests let through or killed by chance (docs/testing.md,
"sweep/ (issue 24)")."""
import textwrap

import numpy as np
import pytest

from boundscheck import run_with_boundscheck

from conftest import EXAMPLES
from shrm import load_config
from shrm.arm.model import Arm
from shrm.engine import numba_available
from shrm.sweep import OK, evaluate, sweep_settings
from shrm.sweep.sampling import sample_chunk

pytestmark = pytest.mark.skipif(not numba_available(), reason="numba (extra 'fast') not installed")

SCRIPT = textwrap.dedent("""
    import dataclasses
    import numpy as np
    from numba import config
    assert config.BOUNDSCHECK, "NUMBA_BOUNDSCHECK was not taken"
    from conftest import EXAMPLES
    from shrm import load_config
    from shrm.arm.model import Arm
    from shrm.sweep import OK, evaluate, sweep_settings
    from shrm.sweep.sampling import sample_chunk
    cfg = load_config(EXAMPLES / "paper.toml")
    s = sweep_settings(cfg)
    legs = sample_chunk(s.leg_min, s.leg_max, "uniform", 5, 0, 60, 60)
    paper = evaluate(Arm.from_config(cfg), legs, cfg.wrench, box=(s.leg_min, s.leg_max))
    assert (paper.status == OK).sum() > 0 and np.isfinite(paper.k_trans_min).any()
    one = cfg.replace(modules=(dataclasses.replace(cfg.modules[0], module=type(cfg.modules[0].module)(1.0, 0.8)),))
    lo, hi = np.array([[1.41, 0.62, 1.38]]), np.array([[1.61, 0.82, 1.58]])
    fold = evaluate(Arm.from_config(one), sample_chunk(lo, hi, "uniform", 7, 0, 200, 200), cfg.wrench,
                    box=(lo, hi))
    assert (fold.status == OK).any() and (fold.status != OK).any()
    print("ok", int((paper.status == OK).sum()), int((fold.status == OK).sum()))
""")


def test_sweep_kernels_never_index_out_of_bounds(tmp_path):
    run_with_boundscheck(SCRIPT, tmp_path, timeout=1200)


def test_the_kernel_finishes_the_statics_of_regular_samples(monkeypatch):
    from shrm.modules.ups_ps_rps import sweep as fast

    referred = []
    real = fast.reference_statics

    def spy(arm, legs, poses, wrench, ok, *a, **kw):
        referred.extend(np.asarray(ok).tolist())
        return real(arm, legs, poses, wrench, ok, *a, **kw)

    monkeypatch.setattr(fast, "reference_statics", spy)
    cfg = load_config(EXAMPLES / "paper.toml")
    s = sweep_settings(cfg)
    legs = sample_chunk(s.leg_min, s.leg_max, "uniform", 5, 0, 50, 50)
    out = evaluate(Arm.from_config(cfg), legs, cfg.wrench, box=(s.leg_min, s.leg_max))
    assert out.route == "table" and (out.status == OK).all()
    assert np.isfinite(out.k_trans_min).all() and np.isfinite(out.deformation).all()
    assert referred == []
