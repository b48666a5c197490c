"""shrm.arm.geometry.arm_geometry_modules places every module's legs of any type (its
legs_layout and transform): the 2-UPS/PS+RPS arm as the convenience arm_geometry(L, l, ...)
gives it, a tilter arm (tests/tilter.py) by its own layout, passive legs included."""
import pathlib

import numpy as np
import pytest

import shrm
from shrm.arm.fk import arm_fk_modules
from shrm.arm.geometry import arm_geometry_modules
from shrm.modules.ups_ps_rps.geometry import arm_geometry
from shrm.arm.model import Arm
from shrm.engine import numba_available
from shrm.io.config import load_config
from tilter import Tilter

PAPER = pathlib.Path(__file__).resolve().parents[1] / "examples" / "paper.toml"


@pytest.mark.parametrize("engine", ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not numba_available(), reason="numba (extra 'fast') not installed"))])
def test_the_paper_arm_as_the_convenience_gives_it(engine):
    cfg = load_config(str(PAPER))
    arm = Arm.from_config(cfg)
    L, l = np.array([m.L for m in cfg.modules]), np.array([m.l for m in cfg.modules])
    poses = shrm.solve_arm(cfg).poses + np.random.default_rng(0).normal(0, 0.02, (5, cfg.n, 3))
    g = arm_geometry_modules(arm, poses, engine=engine)
    with shrm.use_engine(engine):
        h = arm_geometry(L, l, poses)
    for k in ("base_joints", "platform_joints", "base_centers", "platform_centers", "base2world", "platform2world"):
        np.testing.assert_allclose(getattr(g, k), getattr(h, k), rtol=0, atol=1e-15, err_msg=k)
    np.testing.assert_allclose(g.leg_lengths, shrm.module_ik(L, l, poses), rtol=1e-14)
    # the passive PS leg runs from O_i to o_i
    assert g.passive_base_joints.shape == (5, cfg.n, 1, 3)
    np.testing.assert_allclose(g.passive_base_joints[..., 0, :], g.base_centers, atol=1e-15)
    np.testing.assert_allclose(g.passive_platform_joints[..., 0, :], g.platform_centers, atol=1e-15)
    assert g[2].passive_base_joints.shape == (cfg.n, 1, 3)


def test_a_tilter_arm_by_its_own_layout():
    arm = Arm.alternating((Tilter(0.5), Tilter(0.4)))
    poses = np.array([[0.3, 0.2, -0.1], [0.2, -0.3, 0.4]])
    g = arm_geometry_modules(arm, poses, engine="numpy")
    f = arm_fk_modules(arm, poses, engine="numpy")
    for k, m in enumerate(arm.modules):
        for j, leg in enumerate(m.legs_layout()[:3]):
            a = f.base2world[k] @ np.append(leg.base, 1.0)
            b = f.platform2world[k] @ np.append(leg.platform, 1.0)
            np.testing.assert_allclose(g.base_joints[k, j], a[:3], atol=1e-15)
            np.testing.assert_allclose(g.platform_joints[k, j], b[:3], atol=1e-15)
    np.testing.assert_allclose(g.passive_platform_joints[:, 0], f.centers, atol=1e-15)
