"""The report of a 3-RPS module names its univariate's roots for what they are: t1 = tan(theta_1 / 2)
of leg 1's angle (a pure number), not the first pose coordinate Z (m).  Each upright mode's own
theta_1 (from its platform joint B_1 in m_i0, by the type's layout and transform) gives one of the
reported real roots."""
import json

import numpy as np

from shrm.cli import main
from shrm.io.config import load_config

from conftest import EXAMPLES


def test_the_roots_are_t1_and_each_mode_has_its_root(capsys):
    path = EXAMPLES / "rps3.toml"
    assert main(["solve", str(path), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert main(["solve", str(path)]) == 0
    assert "roots t1 = tan(theta_1 / 2) of the forward-kinematics polynomial" in capsys.readouterr().out
    cfg = load_config(path)
    for m, mc in zip(doc["modules"], cfg.modules):
        assert "roots_Z" not in m
        roots = np.array(m["roots_t1"])
        real = roots[np.abs(roots[:, 1]) < 1e-9, 0]
        mod = mc.module
        leg1 = mod.legs_layout()[0]
        u1 = np.asarray(leg1.base, float) / np.linalg.norm(leg1.base)
        for mode in m["assembly_modes"]:
            pose = np.array([mode[k] for k in mod.pose_names])
            T = np.asarray(mod.transform(pose), float)
            B1 = T[:3, :3] @ np.asarray(leg1.platform, float) + T[:3, 3] - np.asarray(leg1.base, float)
            theta1 = np.arctan2(B1[2], B1 @ u1)  # from +u_1 toward +z
            assert np.min(np.abs(real - np.tan(theta1 / 2))) < 1e-9, (m["index"], mode, theta1)
