"""The module-interface members viz/ and verify/ use, checked against the type's own model.

ModuleType.rotation_quaternion (default from the matrix, UpsPsRps's closed form),
leg_beams (the frame model's beams give the type's springs), polynomial_system (its text is
the type's leg polynomials), follow_grid (the default through follow and UpsPsRps's own
continuation agree) and the text reader of verify/polynomial_text.py.
"""
from fractions import Fraction

import numpy as np
import pytest

from shrm.errors import ShrmError
from shrm.modules import UpsPsRps
from shrm.modules.base import ModuleType
from shrm.modules.ups_ps_rps.homotopy import leg_polynomials
from shrm.numerics.quaternion import matrix_quaternion
from shrm.verify.opensees_check import _releases
from shrm.verify.polynomial_text import expression

MODULE = UpsPsRps(1.1, 0.9)
POSES = np.array([[1.2, 0.1, -0.2], [0.9, -0.3, 0.25], [1.4, 0.0, 0.0], [0.5, 1.2, -1.0]])


def test_matrix_quaternion_is_scipys():
    from scipy.spatial.transform import Rotation

    R = Rotation.random(500, random_state=7)
    extra = Rotation.from_rotvec(np.pi * np.eye(3))          # half turns: the trace is -1
    for rot in (R, extra):
        q = matrix_quaternion(rot.as_matrix())
        ref = np.roll(rot.as_quat(), 1, -1)
        ref = np.where(ref[:, :1] < 0, -ref, ref)
        same = np.minimum(np.abs(q - ref).max(-1), np.abs(q + ref).max(-1))  # w = 0: either sign
        assert same.max() < 1e-15 * 4


def test_rotation_quaternion_closed_form_is_the_matrix():
    q = MODULE.rotation_quaternion(POSES)
    np.testing.assert_allclose(q, ModuleType.rotation_quaternion(MODULE, POSES), atol=1e-15)


def test_leg_beams_give_the_springs():
    """Axial springs E A / r of the actuated legs; the constraint springs 3 E I / len**3 of the
    leg each names (the PS leg: len = Z; the RPS leg: r_2), every spring row >= dof once."""
    mat = {"E": 2.11e11, "S": 0.0013, "EI": 26502.0, "G": 80e9}
    beams = MODULE.leg_beams(mat)
    layout = MODULE.legs_layout()
    assert len(beams) == len(layout)
    rows = sorted(s for b in beams for s, _ in b.springs)
    assert rows == list(range(MODULE.dof, 6))
    for p in POSES:
        legs = MODULE.ik(p)
        T = MODULE.transform(p)
        length = [np.linalg.norm(T[:3, :3] @ g.platform + T[:3, 3] - g.base) for g in layout]
        kp = MODULE.spring_stiffness(legs, p, mat)
        act = [j for j, g in enumerate(layout) if g.actuated]
        np.testing.assert_allclose([beams[j].E * beams[j].A / length[j] for j in act], kp[:3], rtol=1e-14)
        for j, b in enumerate(beams):
            for s, u in b.springs:
                assert abs(np.linalg.norm(u) - 1) < 1e-15
                np.testing.assert_allclose(3 * b.E * b.I / length[j] ** 3, kp[s], rtol=1e-12)
    assert beams[3].A == 0.0 and not layout[3].actuated   # the free P joint carries no axial force


def test_releases_follow_the_joint_letters():
    assert _releases("UPS") == ["-releasez", 3, "-releasey", 3]
    assert _releases("RPS") == ["-releasez", 3, "-releasey", 2]
    assert _releases("PS") == ["-releasez", 2, "-releasey", 2]
    assert _releases("PRP") == []


def _float_eval(text, x):
    return expression(text, x, lambda c: float(Fraction(c)), np.sqrt)


def test_polynomial_text_is_the_leg_polynomials():
    """The system's text, read with float arithmetic, is leg_polynomials (to rounding), zero at
    the poses the legs were made from; to_pose maps the solution back to the pose."""
    for p in POSES:
        legs = MODULE.ik(p)
        names, eqs, to_pose = MODULE.polynomial_system(legs)
        x = [p[0] / MODULE.L, np.cos(p[1]), np.sin(p[1]), np.cos(p[2]), np.sin(p[2])]
        got = [_float_eval(t, dict(zip(names, x))) for t in eqs]
        np.testing.assert_allclose(got, leg_polynomials(x, MODULE.L, MODULE.l, legs), atol=1e-15)
        assert np.abs(got).max() < 1e-13
        pose, real = to_pose(np.array(x, complex))
        assert real and np.abs(pose - p).max() < 1e-15


def test_polynomial_text_reads_bertini_powers_and_decimals():
    """``^`` is a power with its usual precedence; a decimal is the double it denotes."""
    got = expression("3*1.1^2 + z^2 - 2*z*0.5", {"z": Fraction(3)}, Fraction, None)
    assert got == 3 * Fraction(1.1) ** 2 + 9 - 3


@pytest.mark.parametrize("text", ["z / 2", "__import__('os')", "z ** -1", "q(1.5, 2)", "z +", "f(z)", "z.real"])
def test_polynomial_text_refuses_what_is_not_in_the_grammar(text):
    with pytest.raises(ShrmError, match="polynomial text"):
        expression(text, {"z": 1.0}, float, np.sqrt)


def test_follow_grid_default_agrees_with_the_continuation():
    """ModuleType.follow_grid's default (follow from grid point to grid point) and UpsPsRps's
    own continuation land on the same poses of the paper's module 1 path."""
    legs = np.array([[1.10, 1.30, 1.40]])
    r0 = np.full((1, 3), legs.mean())
    start = np.array([MODULE.home_pose(legs[0])])
    grid = np.linspace(0.0, 1.0, 6)
    own = MODULE.follow_grid(r0, legs, start, grid, where=["module 1"])
    stacked = UpsPsRps.stack([MODULE])
    default = ModuleType.follow_grid(stacked, r0, legs, start, grid, where=["module 1"])
    assert own.shape == default.shape == (6, 1, 3)
    np.testing.assert_allclose(default, own, atol=1e-9)
    np.testing.assert_allclose(MODULE.ik(own[-1, 0]), legs[0], atol=1e-10)
