"""OpenSees frame model against shrm's spring model: K, C W, leg and constraint forces.

Bounds (1e-4 relative) are issue 4's acceptance; the measured agreement (engine runs, see
docs/verification.md) is ~1e-12 to 1e-10: the same structure, modelled two ways.
"""
import dataclasses

import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import arm_fk, arm_statics, load_config, solve_arm
from shrm.modules.ups_ps_rps.geometry import arm_geometry
from shrm.verify.geometry import independent_arm_geometry
from shrm.verify.opensees_check import check_opensees
from test_verify_arms import random_arms

TOL = 1e-4


@pytest.fixture(scope="module")
def paper():
    return solve_arm(load_config(EXAMPLES / "paper.toml"))


def _assert_within(c):
    assert c.stiffness_error_rel <= TOL
    assert c.compliance_error_rel <= TOL
    assert c.deformation_error_rel <= TOL
    assert c.leg_force_error_rel <= TOL
    assert c.constraint_force_error_rel <= TOL


def test_paper_arm(paper):
    c = check_opensees(paper)
    _assert_within(c)
    K = c.stiffness_fe
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-9 * np.abs(K).max())
    assert np.all(np.linalg.eigvalsh(K) > 0)  # positive definite, unlike the paper's printed K
    assert (c.n_nodes, c.n_elements) == (1 + 7 * 4, 16)


@pytest.mark.parametrize("k", range(len(random_arms())))
def test_random_arms(k):
    cfg, _ = random_arms()[k]
    _assert_within(check_opensees(solve_arm(cfg)))


def test_check_detects_a_wrong_spring(paper):
    """A spring model with the constraint legs twice as stiff in bending is caught."""
    mat = {key: np.array([m.material[key] for m in paper.config.modules]) for key in ("E", "S", "EI")}
    mat["EI"] = 2 * mat["EI"]
    st = arm_statics(_key(paper, "L"), _key(paper, "l"), paper.legs, paper.poses, np.array(paper.config.wrench), **mat)
    c = check_opensees(dataclasses.replace(paper, statics=st))
    assert c.stiffness_error_rel > 1e-2 and c.deformation_error_rel > 1e-2


def test_torsion_constants_do_not_enter(paper):
    """Every leg ends in an S joint: no leg carries torsion, so G and J change nothing."""
    mods = tuple(dataclasses.replace(m, material={**m.material, "G": 1e3 * m.material["G"], "J": 7.0})
                 for m in paper.config.modules)
    other = solve_arm(paper.config.replace(modules=mods))
    a, b = check_opensees(paper), check_opensees(other)
    np.testing.assert_allclose(a.stiffness_fe, b.stiffness_fe, rtol=1e-12, atol=0)


def test_geometric_stiffness_is_a_designed_difference(paper):
    """P-Delta (leg forces stiffen/soften bending) is outside the linear spring model: at the
    paper's load it moves the deformation by ~0.7 % (engine run, docs/verification.md)."""
    c = check_opensees(paper, transformation="PDelta")
    assert 1e-3 < c.deformation_error_rel < 3e-2


def test_geometry_matches_arm_fk(paper):
    g = independent_arm_geometry(paper.arm, paper.poses)
    F = arm_fk(paper.poses)
    np.testing.assert_allclose(g.platform2world, F.platform2world, atol=1e-14)
    np.testing.assert_allclose(g.base2world, F.base2world, atol=1e-14)
    lengths = np.array([np.linalg.norm(b - a, axis=-1) for a, b in zip(g.base_joints, g.platform_joints)])
    np.testing.assert_allclose(lengths[:, :3], paper.legs, atol=1e-12)   # the actuated legs
    np.testing.assert_allclose(lengths[:, 3], paper.poses[:, 0], atol=1e-12)  # the PS leg: |Z|
    # the same joints as the drawing geometry built from arm_fk
    ref = arm_geometry(_key(paper, "L"), _key(paper, "l"), paper.poses, np.deg2rad(60.0))
    np.testing.assert_allclose(np.array(g.base_joints)[:, :3], ref.base_joints, atol=1e-14)
    np.testing.assert_allclose(np.array(g.platform_joints)[:, :3], ref.platform_joints, atol=1e-14)


def _key(sol, key):
    """The 2-UPS/PS+RPS parameter ``key`` ("L" or "l", m) of each module of a solved arm, (n,)."""
    return np.array([m.params[key] for m in sol.config.modules])
