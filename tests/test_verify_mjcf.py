"""The generated MJCF model: structure, qpos order, and a seed that closes the loops."""
import subprocess
import sys

import mujoco
import numpy as np

from conftest import EXAMPLES
from shrm import load_config, solve_arm
from shrm.modules.ups_ps_rps.conventions import platform_rotation
from shrm.verify import arm_mjcf, solution_mjcf
from shrm.arm.model import Arm
from shrm.modules import UpsPsRps
from shrm.modules.ups_ps_rps.quaternion import platform_quaternion
from test_verify_arms import random_arms


def _load(model):
    m = mujoco.MjModel.from_xml_string(model.xml)
    return m, mujoco.MjData(m)


def test_paper_model_sizes_and_joint_order():
    sol = solve_arm(load_config(EXAMPLES / "paper.toml"))
    model = solution_mjcf(sol)
    m, d = _load(model)
    n = sol.config.n
    # per module: 2 U joints (2 hinges each), 1 R hinge, 3 active slides, PS slide, ball
    assert (m.njnt, m.nq, m.nv, m.neq) == (10 * n, 13 * n, 12 * n, 6 * n)
    assert [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)] == \
        [name for name, _ in model.joints]
    kinds = {"hinge": mujoco.mjtJoint.mjJNT_HINGE, "slide": mujoco.mjtJoint.mjJNT_SLIDE,
             "ball": mujoco.mjtJoint.mjJNT_BALL}
    assert [int(t) for t in m.jnt_type] == [int(kinds[k]) for _, k in model.joints]
    assert m.opt.gravity.tolist() == [0.0, 0.0, 0.0]
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    mujoco.mj_fwdPosition(m, d)
    assert d.nefc == 12 * n  # square: 9 connect rows + 3 leg locks per module, nothing else
    assert model.leg_joints == tuple(f"m{i}_p{j}" for i in range(1, n + 1) for j in (1, 2, 3))


def test_keyframe_is_the_working_pose_and_closes_every_loop():
    """The closed-form seed (mjcf._base_angles) puts every leg tip on its B_ij: residual ~ 1e-15."""
    cases = [solve_arm(load_config(EXAMPLES / "paper.toml"))] + [solve_arm(c) for c, _ in random_arms()[:12]]
    for sol in cases:
        model = solution_mjcf(sol)
        m, d = _load(model)
        d.qpos[:] = m.key_qpos[0]
        mujoco.mj_fwdPosition(m, d)
        assert np.max(np.abs(d.efc_pos[: d.nefc])) < 1e-12
        for k in range(sol.config.n):
            b = m.body(f"m{k + 1}_platform").id
            np.testing.assert_allclose(d.xpos[b], sol.frames.platform2world[k, :3, 3], atol=1e-12)


def test_platform_quaternion_matches_rotation():
    rng = np.random.default_rng(1)
    for b, lam in rng.uniform(-1.5, 1.5, (20, 2)):
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, platform_quaternion(b, lam))
        np.testing.assert_allclose(R.reshape(3, 3), platform_rotation(b, lam), atol=1e-15)


def test_twist_angle_enters_the_model():
    L, l = np.array([1.0, 0.9]), np.array([0.7, 0.6])
    poses = np.array([[1.0, 0.1, -0.2], [0.9, -0.1, 0.15]])
    legs = np.ones((2, 3))
    mods = [UpsPsRps(a, b) for a, b in zip(L, l)]
    x0 = arm_mjcf(Arm(mods, [0.0, np.deg2rad(60.0)]), legs, poses).xml
    x1 = arm_mjcf(Arm(mods, [0.0, np.deg2rad(45.0)]), legs, poses).xml
    assert x0 != x1 and 'name="m2_base" quat=' in x0


def test_export_file_loads(tmp_path):
    sol = solve_arm(load_config(EXAMPLES / "paper.toml"))
    path = tmp_path / "arm.xml"
    solution_mjcf(sol).write(path)
    m = mujoco.MjModel.from_xml_path(str(path))
    assert m.nkey == 1 and m.nq == 52


def test_core_imports_no_engine():
    code = ("import sys, shrm, shrm.verify, shrm.verify.cli, shrm.cli; shrm.cli.build_parser(); "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('mujoco', 'openseespy', 'openseespylinux')]; "
            "print(bad); sys.exit(1 if bad else 0)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
