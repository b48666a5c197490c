"""The 3-RPS type through the verification engines: OpenSees (its leg_beams), MuJoCo (its
legs_layout) and Bertini (its polynomial_system), on examples/rps3.toml (four 3-RPS modules),
on an arm mixing 3-RPS and 2-UPS/PS+RPS modules, and on random 3-RPS modules.

The arms' poses are the types' own working modes (ModuleType.continuation), their frames,
velocities and statics shrm's arm functions: an ArmSolution made here, not by solve_arm.
Bertini counts every real mode, the twisted family's too (its to_pose with family="any");
each of its modes is put in a family by the chart whose IK gives the legs, and both families
are compared with fk_all's (``valid`` and ``twisted``).
"""
import numpy as np
import pytest

from shrm.arm.fk import arm_fk_modules
from shrm.arm.model import Arm
from shrm.arm.solve import ArmSolution
from shrm.arm.statics import arm_statics_modules
from shrm.arm.velocity import arm_velocity_modules
from shrm.errors import ShrmError
from shrm.io.config import load_config, parse_config
from shrm.modules.rps3 import geometry
from shrm.modules.rps3.module import Rps3

from conftest import EXAMPLES

#: the acceptance bounds: K of OpenSees' frame model against shrm's (relative, Frobenius),
#: every platform frame of MuJoCo against shrm's (m and rad), the twists (relative), and a
#: Bertini mode against fk_all's (Z in m, angles in rad)
STIFFNESS_TOL, FRAME_TOL, TWIST_TOL, MODE_TOL = 1e-6, 1e-9, 1e-7, 1e-9
MATERIAL = {"E": 2.11e11, "S": 0.0013, "EI": 26502.0, "G": 80e9}

#: 2-UPS/PS+RPS (the paper's Table I modules 1 and 3) and 3-RPS modules, alternating
MIXED = {"title": "mixed arm", "twist_deg": 60.0, "material": {"E": 2.11e11, "S": 0.0013, "EI": 26502.0},
         "load": {"force": [-30.0, 20.0, -50.0], "torque": [3.0, -2.0, 1.0]},
         "modules": [{"L": 1.1, "l": 0.9, "legs": [1.10, 1.30, 1.40], "rates": [0.5, -0.2, 0.3]},
                     {"type": "3-RPS", "L": 1.0, "l": 0.8, "legs": [1.0, 1.2, 1.3], "rates": [0.5, 0.5, -0.4]},
                     {"L": 0.9, "l": 0.7, "legs": [0.90, 1.10, 1.20], "rates": [-0.3, 0.5, 0.1]},
                     {"type": "3-RPS", "L": 0.8, "l": 0.6, "legs": [0.9, 0.8, 1.05], "rates": [0.2, 0.4, 0.6]}]}


def _config(name):
    return load_config(EXAMPLES / "rps3.toml") if name == "rps3" else parse_config(MIXED)


def working_solution(cfg):
    """An ArmSolution of the config at each module's working mode (its type's continuation
    from the home pose), with shrm's frames, velocity and statics there."""
    arm = Arm.from_config(cfg)
    legs = np.array([m.legs for m in cfg.modules])
    rates = np.array([m.rates for m in cfg.modules])
    poses = np.array([m.continuation(r, where=f"module {k + 1}")[0]
                      for k, (m, r) in enumerate(zip(arm.modules, legs))])
    return ArmSolution(config=cfg, modules=(), poses=poses, frames=arm_fk_modules(arm, poses),
                       velocity=arm_velocity_modules(arm, poses, rates),
                       statics=arm_statics_modules(arm, legs, poses, np.array(cfg.wrench)), arm=arm)


@pytest.fixture(scope="module", params=["rps3", "mixed"])
def solution(request):
    return working_solution(_config(request.param))


def test_the_configs_hold_the_types_they_are_meant_to():
    assert {m.type_name for m in Arm.from_config(_config("rps3")).modules} == {"3-RPS"}
    assert [m.type_name for m in Arm.from_config(_config("mixed")).modules] == ["2-UPS/PS+RPS", "3-RPS"] * 2


def test_leg_beams_give_the_springs(rng):
    """Per leg: E A / r_j is the axial spring, 3 E I / r_j^3 the spring c_j it names, along its
    R axis w_j (the section's z, normal to the leg) -- at every pose (the leg lengths r_j)."""
    m = Rps3(1.1, 0.7)
    beams, layout = m.leg_beams(MATERIAL), m.legs_layout()
    assert len(beams) == len(layout) == 3
    assert sorted(s for b in beams for s, _ in b.springs) == [3, 4, 5]
    for _ in range(5):
        p = np.array([rng.uniform(0.6, 1.6), *rng.uniform(-0.5, 0.5, 2)])
        legs = m.ik(p)
        T = m.transform(p)
        kp = m.spring_stiffness(legs, p, MATERIAL)
        for j, (b, g) in enumerate(zip(beams, layout)):
            d = T[:3, :3] @ g.platform + T[:3, 3] - g.base
            r = np.linalg.norm(d)
            assert r == pytest.approx(legs[j], rel=1e-14)
            assert b.E * b.A / r == pytest.approx(kp[j], rel=1e-14)
            (s, u), = b.springs
            assert s == 3 + j and 3 * b.E * b.I / r**3 == pytest.approx(kp[s], rel=1e-12)
            np.testing.assert_array_equal(u, g.axis)
            np.testing.assert_array_equal(b.z_axis, g.axis)
            assert abs(u @ d) < 1e-14 * r and abs(np.linalg.norm(u) - 1) < 1e-15


def test_opensees_frame_model_is_shrms_stiffness(solution):
    pytest.importorskip("openseespy")
    from shrm.verify.opensees_check import check_opensees

    chk = check_opensees(solution)
    assert chk.stiffness_error_rel <= STIFFNESS_TOL
    assert chk.compliance_error_rel <= STIFFNESS_TOL and chk.deformation_error_rel <= STIFFNESS_TOL
    assert chk.leg_force_error_rel <= STIFFNESS_TOL and chk.constraint_force_error_rel <= STIFFNESS_TOL
    assert chk.constraint_forces_fe.shape == (4, 3)


def test_mujoco_settles_on_every_platform_frame(solution):
    pytest.importorskip("mujoco")
    from shrm.verify.mujoco_check import check_mujoco

    chk = check_mujoco(solution)
    assert chk.initial_residual > 1e3 * chk.closure_residual        # MuJoCo, not the seed, closed the loops
    assert chk.position_error.shape == (4,)
    assert chk.pose_error_max <= FRAME_TOL and max(chk.end_position_error, chk.end_rotation_error) <= FRAME_TOL
    assert chk.twist_error_rel <= TWIST_TOL and chk.module_twist_error_rel <= TWIST_TOL


class AllModes:
    """A 3-RPS module as module_modes_bertini sees it when every real mode is a pose (the
    twisted family's in the chart of l -> -l)."""

    dof = 3

    def __init__(self, module):
        self.module = module

    def polynomial_system(self, legs):
        return self.module.polynomial_system(legs, family="any")


def bertini_against_fk_all(L, l, legs):
    """((upright, twisted) counts of Bertini, the same of fk_all, the largest pose distance
    between the two sets of each family, Bertini's failed paths) of one module (m)."""
    from shrm.verify.bertini_check import compare_modes, module_modes_bertini

    m = Rps3(L, l)
    res = m.fk_all(legs)
    bm = module_modes_bertini(AllModes(m), legs)
    gap = [np.abs(geometry.ik(L, s * l, bm.poses) - legs).max(-1) if len(bm.poses) else np.zeros(0) for s in (1, -1)]
    twisted = gap[1] < gap[0]
    assert np.all(np.minimum(*gap) < 1e-9 * L)                       # each pose gives the legs in its chart
    up = compare_modes(bm.poses[~twisted], res.poses[res.valid])
    tw = compare_modes(bm.poses[twisted], res.twisted_poses[res.twisted])
    return (up[0], tw[0]), (up[1], tw[1]), max(up[2], tw[2]), bm.failed


def random_modules(n, seed=2525, grid=1024):
    """n modules L in [0.5, 2] m, l in [0.2, 1.2] L, legs in [0.5, 2.5] L (multiples of 2^-10 L)."""
    rng = np.random.default_rng(seed)
    L = rng.integers(grid // 2, 2 * grid, n) / grid
    l = L * rng.integers(200, 1200, n) / grid
    legs = L[:, None] * rng.integers(grid // 2, 5 * grid // 2, (n, 3)) / grid
    return list(zip(L, l, legs))


RANDOM_MODULES = random_modules(24)
#: the fast subset: examples/rps3.toml's first module (8 upright modes) and a random module with
#: 8 upright and 4 twisted ones; the slow test takes 20 other random modules (0 to 16 modes)
FAST_MODULES = [(1.1, 0.9, np.array([1.1, 1.3, 1.4])), RANDOM_MODULES[7]]
SLOW_MODULES = RANDOM_MODULES[:7] + RANDOM_MODULES[8:20] + RANDOM_MODULES[21:22]


@pytest.mark.parametrize("L, l, legs", FAST_MODULES)
def test_bertini_counts_every_mode_of_both_families(L, l, legs):
    pytest.importorskip("bertini")
    b, s, dist, failed = bertini_against_fk_all(L, l, legs)
    assert b == s and dist <= MODE_TOL and failed == 0


@pytest.mark.slow
def test_bertini_counts_on_twenty_random_modules():
    pytest.importorskip("bertini")
    assert len(SLOW_MODULES) == 20
    rows = [bertini_against_fk_all(*m) for m in SLOW_MODULES]
    assert [b for b, *_ in rows] == [s for _, s, *_ in rows]
    assert max(d for *_, d, _ in rows) <= MODE_TOL and sum(f for *_, f in rows) == 0
    seen = {s for _, s, *_ in rows}
    assert {(0, 0), (8, 0), (0, 4), (8, 8)} <= seen          # none, one family, both: 16 modes


def test_the_system_family_selects_the_real_solutions():
    """fk_all's upright and twisted modes, as solutions (cos, sin theta_j) of the system: real
    poses in their own family and in "any", not in the other; a bad family is one ShrmError."""
    L, l, legs = FAST_MODULES[1]
    m = Rps3(L, l)
    res = m.fk_all(legs)
    assert res.valid.any() and res.twisted.any()
    for s, poses, own, other in ((1, res.poses[res.valid], "upright", "twisted"),
                                 (-1, res.twisted_poses[res.twisted], "twisted", "upright")):
        th = geometry.leg_angles(L, s * l, poses)
        for theta, pose in zip(th, poses):
            sol = np.ravel(np.stack([np.cos(theta), np.sin(theta)], -1))
            for family, real in ((own, True), ("any", True), (other, False)):
                p, ok = m.polynomial_system(legs, family)[2](sol)
                assert ok is real and np.allclose(p, pose, atol=1e-9)
    with pytest.raises(ShrmError, match="family must be one of"):
        m.polynomial_system(legs, "both")
