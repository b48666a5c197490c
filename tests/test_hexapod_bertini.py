"""The 6-UPS type's polynomial system (shrm.modules.hexapod.system) for Bertini: its equations
vanish at a pose's Study parameters (no Bertini needed), and ``shrm verify --engine bertini``
counts the same real modes as shrm on one module of examples/hexapods.toml (Bertini: about
10-20 s for its 128 paths on a loaded two-core machine, so one module only)."""
import json

import numpy as np
import pytest

from conftest import EXAMPLES
from hexapod_fixtures import assembler, dietmaier, random_poses
from shrm.cli import main
from shrm.io.config import load_config
from shrm.modules.hexapod.geometry import quaternion
from shrm.modules.hexapod.system import CHART, pose_of_study
from shrm.verify.polynomial_text import expression


def _study(pose):
    """(e, g) (8,) of a pose, scaled to the chart CHART . e = 1 (independent of the solver:
    g = p e / 2 written out)."""
    e = quaternion(pose[3:])
    e = e / float(np.dot([float(c) for c in CHART], e))
    p = pose[:3]
    g = 0.5 * np.array([-p @ e[1:], *(e[0] * p + np.cross(p, e[1:]))])
    return np.concatenate([e, g])


@pytest.mark.parametrize("module", [assembler(), dietmaier()], ids=["assembler", "dietmaier"])
def test_the_equations_vanish_at_a_pose_and_map_back_to_it(module, rng):
    pose = random_poses(rng, 1, 0.27 if module.size < 0.5 else 1.0)[0]
    names, eqs, to_pose = module.polynomial_system(module.ik(pose))
    x = _study(pose)
    values = {n: complex(v) for n, v in zip(names, x)}
    res = [expression(t, values, complex, np.sqrt) for t in eqs]
    assert len(eqs) == len(names) == 8 and np.max(np.abs(res)) < 1e-13
    back, real = to_pose(x)
    assert real and np.allclose(back, pose, atol=1e-13, rtol=0)


@pytest.mark.slow
def test_shrm_verify_bertini_counts_the_modes_of_a_hexapod(tmp_path, capsys):
    text = (EXAMPLES / "hexapods.toml").read_text()
    one = text[:text.index("[[modules]]", text.index("[[modules]]") + 1)]  # the first module only
    (tmp_path / "one.toml").write_text(one)
    assert len(load_config(tmp_path / "one.toml").modules) == 1
    assert main(["verify", str(tmp_path / "one.toml"), "--engine", "bertini", "--json"]) == 0
    bt = json.loads(capsys.readouterr().out)["bertini"]
    assert bt["mode_count_mismatch"] == 0 and bt["pose_error_max"] < 1e-9
    assert bt["modules"][0]["count_bertini"] == bt["modules"][0]["count_shrm"] > 0
