"""viz/ and verify/ with a module type they have never seen: a minimal 3-RPS defined here.

Its legs_layout has three RPS legs (R joints at the base about z x u_j, actuated P, S at the
platform) and no passive leg; its transform solves the three R-plane constraints by Newton.
The MJCF built from the layout must hold the right joints, and MuJoCo, settled from a
perturbed seed, must put every platform where the type's transforms do; the arm figure and
the viewer draw its legs.
"""
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest

from shrm.arm.model import Arm
from shrm.modules.base import LegLayout, ModuleType

ANGLES = np.deg2rad([90.0, 210.0, 330.0])
U = np.stack([np.cos(ANGLES), np.sin(ANGLES), np.zeros(3)], -1)   # radial unit vectors (m_i0)
W = np.cross([0.0, 0.0, 1.0], U)                                   # the R axes z x u_j


def _rot(a, b, c):
    """Rx(a) Ry(b) Rz(c)."""
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    Rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    Ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    Rz = np.array([[cc, -sc, 0], [sc, cc, 0], [0, 0, 1]])
    return Rx @ Ry @ Rz


@dataclass(frozen=True)
class FakeRps3(ModuleType):
    """A 3-RPS module: base radius a, platform radius b (m); pose (z [m], alpha, beta [rad]),
    the platform's x, y and spin gamma following from the R joints' planes."""

    a: float
    b: float

    type_name = "fake 3-RPS"
    dof = 3
    pose_names = ("z", "alpha", "beta")
    pose_units = ("m", "rad", "rad")
    leg_names = ("r1", "r2", "r3")
    spring_names = spring_labels = ("r1", "r2", "r3", "c1", "c2", "c3")
    material_keys = ("E",)
    material_default = {"E": 1.0}
    max_modes = 8
    config_keys = (("a", "m"), ("b", "m"))

    def _T(self, pose, b):
        z, al, be = pose
        q = np.zeros(3)   # x, y, gamma: the plane of leg j holds its platform joint, (p + R b_j) . w_j = 0
        def f(q):
            R = _rot(al, be, q[2])
            return np.array([(q[0] * W[j, 0] + q[1] * W[j, 1]) + (R @ (b * U[j])) @ W[j] for j in range(3)])
        for _ in range(50):
            r = f(q)
            if np.abs(r).max() < 1e-15:
                break
            J = np.column_stack([(f(q + h) - f(q - h)) / 2e-7 for h in np.eye(3) * 1e-7])
            q = q - np.linalg.solve(J, r)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = _rot(al, be, q[2]), [q[0], q[1], z]
        return T

    def transform(self, poses):
        poses = np.asarray(poses, float)   # (..., 3), or (..., k, 3) for k modules stacked
        b = np.broadcast_to(np.asarray(self.b, float), poses.shape[:-1]).reshape(-1)
        T = [self._T(p, bb) for p, bb in zip(poses.reshape(-1, 3), b)]
        return np.array(T).reshape(poses.shape[:-1] + (4, 4))

    def legs_layout(self):
        return tuple(LegLayout(f"r{j + 1}", "RPS", True, self.a * U[j], self.b * U[j], W[j]) for j in range(3))

    def ik(self, poses):
        T = self.transform(poses)
        B = np.einsum("...ab,jb->...ja", T[..., :3, :3], self.b * U) + T[..., None, :3, 3]
        return np.linalg.norm(B - self.a * U, axis=-1)

    @property
    def size(self):
        return self.a

    @classmethod
    def from_config(cls, module_config):
        raise NotImplementedError

    def home_pose(self, legs):
        raise NotImplementedError

    def fk_all(self, legs, **kw):
        raise NotImplementedError

    def fk_track(self, legs, start, **kw):
        raise NotImplementedError

    def jacobian(self, poses, *, engine=None):
        raise NotImplementedError

    def spring_stiffness(self, legs, poses, material):
        raise NotImplementedError

    def pose_distance(self, a, b):
        raise NotImplementedError


POSES = np.array([[0.9, 0.12, -0.08], [0.8, -0.1, 0.15]])


@pytest.fixture
def arm():
    return Arm([FakeRps3(0.5, 0.3), FakeRps3(0.45, 0.3)], [0.0, np.deg2rad(40.0)])


def _world(arm, poses):
    """Platform frames m_i1 -> m_10 (n, 4, 4) chained from the type's transforms."""
    T, out = np.eye(4), []
    for k, (m, p) in enumerate(zip(arm.modules, poses)):
        c, s = np.cos(arm.twist_angles[k]), np.sin(arm.twist_angles[k])
        Rz = np.eye(4)
        Rz[:2, :2] = [[c, -s], [s, c]]
        T = T @ Rz @ m.transform(p)
        out.append(T)
    return np.array(out)


def test_fake_type_closes_its_own_constraints(arm):
    """The transform puts every platform joint in its R joint's plane (the type is a 3-RPS)."""
    for m, p in zip(arm.modules, POSES):
        T = m.transform(p)
        for g in m.legs_layout():
            assert abs((T[:3, :3] @ g.platform + T[:3, 3] - g.base) @ g.axis) < 1e-14


def test_mjcf_of_a_3rps_has_its_joints(arm):
    from shrm.verify.mjcf import arm_mjcf

    legs = np.array([m.ik(p) for m, p in zip(arm.modules, POSES)])
    model = arm_mjcf(arm, legs, POSES)
    kinds = [k for _, k in model.joints]
    assert kinds == ["hinge", "slide", "hinge", "slide", "hinge", "slide", "ball"] * 2
    assert [n for n, _ in model.joints][:7] == ["m1_r1", "m1_p1", "m1_r2", "m1_p2", "m1_r3", "m1_p3", "m1_s"]
    assert model.leg_joints == tuple(f"m{i}_p{j}" for i in (1, 2) for j in (1, 2, 3))
    # two connects (the third leg carries the platform on its ball) and three locks per module
    assert model.xml.count("<connect ") == 4 and model.xml.count('polycoef="') == 6


def test_mujoco_reproduces_the_type_kinematics(arm):
    """Settled from a perturbed seed, MuJoCo's platforms are the type's to 1e-9 (m, and in R)."""
    mujoco = pytest.importorskip("mujoco")
    from shrm.verify.mjcf import arm_mjcf
    from shrm.verify.mujoco_check import settle

    legs = np.array([m.ik(p) for m, p in zip(arm.modules, POSES)])
    model = arm_mjcf(arm, legs, POSES)
    m = mujoco.MjModel.from_xml_string(model.xml)
    d = mujoco.MjData(m)
    assert (m.nq, m.nv, m.neq) == (20, 18, 10)
    for j, (name, _) in enumerate(model.joints[:5:2]):   # the R hinges' axes are the layout's
        np.testing.assert_allclose(m.jnt_axis[m.joint(name).id], W[j], atol=1e-15)
    d.qpos[:] = m.key_qpos[0]
    mujoco.mj_fwdPosition(m, d)
    assert np.abs(d.efc_pos[: d.nefc]).max() < 1e-12       # the seed closes every loop
    q = np.array(m.key_qpos[0])
    mujoco.mj_integratePos(m, q, np.random.default_rng(3).uniform(-2e-3, 2e-3, m.nv), 1.0)
    _, r1, it = settle(m, d, q, tol=1e-13)
    assert r1 <= 1e-13 and it > 0
    ref = _world(arm, POSES)
    for k in range(2):
        b = m.body(f"m{k + 1}_platform").id
        np.testing.assert_allclose(d.xpos[b], ref[k, :3, 3], atol=1e-9)
        np.testing.assert_allclose(d.xmat[b].reshape(3, 3), ref[k, :3, :3], atol=1e-9)


def _sol(arm):
    legs = np.array([m.ik(p) for m, p in zip(arm.modules, POSES)])
    return SimpleNamespace(arm=arm, poses=POSES, legs=legs, config=SimpleNamespace(title="", force=(0, 0, 0)))


def test_arm_figure_draws_the_3rps_legs(arm):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from shrm.viz.arm_figure import plot_arm
    from shrm.viz.style import LEG_STYLE

    fig = plot_arm(_sol(arm))
    ax = fig.axes[0]
    legs = [ln for ln in ax.get_lines() if ln.get_color() == LEG_STYLE["RPS"]["color"]]
    assert len(legs) == 6
    ref = _world(arm, POSES)
    for k, m in enumerate(arm.modules):
        T0 = ref[k] @ np.linalg.inv(m.transform(POSES[k]))
        for j, g in enumerate(m.legs_layout()):
            x, y, z = legs[3 * k + j].get_data_3d()
            np.testing.assert_allclose([x[0], y[0], z[0]], T0[:3, :3] @ g.base + T0[:3, 3], atol=1e-12)
            np.testing.assert_allclose([x[1], y[1], z[1]], ref[k, :3, :3] @ g.platform + ref[k, :3, 3], atol=1e-12)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0] == "RPS leg (legs 1, 2, 3)" and "base triangle A_i1 A_i2 A_i3" in labels


def test_viewer_draws_the_3rps_legs(arm):
    pytest.importorskip("plotly")
    from shrm.viz.viewer import viewer_figure

    fig = viewer_figure(_sol(arm), steps=0)
    names = [t.name for t in fig.data]
    assert names[:3] == ["base triangles", "platform triangles", "RPS leg (legs 1, 2, 3)"]
    assert len([v for v in fig.data[2].x if v is None]) == 6     # six leg segments
    assert "z = 0.9000 m" in fig.data[3].text[0] and "α = 0.1200 rad" in fig.data[3].text[0]


def test_a_type_without_beams_or_polynomials_is_one_clear_error(arm):
    """The fake type declares no leg_beams and no polynomial_system: the OpenSees and Bertini
    checks say so in one ShrmError (no traceback of a NotImplementedError)."""
    from shrm.errors import ShrmError
    from shrm.verify.bertini_check import module_modes_bertini
    from shrm.verify.opensees_check import check_opensees

    pytest.importorskip("openseespy")
    sol = SimpleNamespace(**vars(_sol(arm)), statics=SimpleNamespace(stiffness=np.eye(6), compliance=np.eye(6),
                                                                     deformation=np.zeros(6), forces=np.zeros((2, 6))))
    with pytest.raises(ShrmError, match=r"^OpenSees check: fake 3-RPS: no frame model of its legs"):
        check_opensees(sol)
    pytest.importorskip("bertini")
    with pytest.raises(ShrmError, match=r"^Bertini check: fake 3-RPS: no polynomial system"):
        module_modes_bertini(arm.modules[0], [1.0, 1.0, 1.0])
