"""Scale invariance of the whole solution (FK alone: tests/test_scale_invariance.py).

An arm whose lengths (L, l, legs) are all multiplied by s, with leg rates times s and the
load's torque times s (force unchanged), is the same arm in other units.  Dimensional
analysis, written here, says what every output does:

- working poses: Z times s, angles unchanged; sigma_min of every mode unchanged (it is the
  Jacobian d(r/L)/d(Z/L, beta, lambda), a pure number); frames: positions times s;
- twists [v; omega]: v times s, omega unchanged;
- springs (E, S, EI fixed): axial E S / r times 1/s, bending 3 EI / len**3 times 1/s**3;
  deflection maps G: translation rows unchanged, rotation rows times 1/s; spring forces
  G^T W unchanged, deflections = force / stiffness;
- compliance C = sum G K_p^-1 G^T from those (fixed material), and with EI times s**2 (every
  spring times 1/s) the blocks scale as C_tt s, C_tr 1, C_rr 1/s and K_tt 1/s, K_tr 1, K_rr s.

s = 2**3 (every module leaves the unit band [0.25, 2] m: solved in its own units) and s = 3.7
(some leave it, some stay), modules of 0.3 .. 1.1 m.
"""
import numpy as np
import pytest

from shrm import module_ik, parse_config, solve_arm
from shrm.io.report import modes_sigma_min

L0 = np.array([1.1, 0.6, 0.3])
l0 = L0 * np.array([0.8, 0.7, 0.9])
P0 = np.array([[1.25, 0.2, -0.3], [0.7, -0.35, 0.15], [0.4, 0.1, 0.25]])
RATES = np.array([[0.3, -0.2, 0.5], [-0.4, 0.1, 0.25], [0.2, 0.6, -0.1]])
FORCE, TORQUE = np.array([-30.0, 12.0, -50.0]), np.array([4.0, -7.0, 2.5])
MATERIAL = {"E": 2.11e11, "S": 0.0013, "EI": 26502.0}  # the paper's (Sec. 5)
SCALES = (2.0**3, 3.7)


def _solve(s, ei_power=0):
    legs = module_ik(L0, l0, P0)
    mods = [{"L": float(L0[k] * s), "l": float(l0[k] * s), "legs": (legs[k] * s).tolist(),
             "rates": (RATES[k] * s).tolist()} for k in range(3)]
    mat = {**MATERIAL, "EI": MATERIAL["EI"] * s**ei_power}
    return solve_arm(parse_config({"twist_deg": 25.0, "material": mat, "modules": mods,
                                   "load": {"force": FORCE.tolist(), "torque": (TORQUE * s).tolist()}}))


@pytest.fixture(scope="module")
def ref():
    sol = _solve(1.0)
    assert all(m.how == "continuation" for m in sol.modules)
    np.testing.assert_allclose(sol.poses, P0, atol=1e-10)
    return sol


def _close(a, b, rtol=1e-9, what=""):
    a, b = np.asarray(a), np.asarray(b)
    np.testing.assert_allclose(a, b, rtol=0, atol=rtol * np.abs(b).max(), err_msg=what)


@pytest.mark.parametrize("s", SCALES)
def test_kinematics_and_sigma_min(ref, s):
    sol = _solve(s)
    assert [m.working_index for m in sol.modules] == [m.working_index for m in ref.modules]
    _close(sol.poses, ref.poses * [s, 1, 1], what="poses")
    for a, b in zip(sol.modules, ref.modules):
        _close(a.modes, b.modes * [s, 1, 1], what="modes")
        assert a.info["sigma_min"] == pytest.approx(b.info["sigma_min"], rel=1e-8)
    for a, b in zip(modes_sigma_min(sol), modes_sigma_min(ref)):
        np.testing.assert_allclose(a, b, rtol=1e-8)
    Pa, Pb = sol.frames.platform2world, ref.frames.platform2world
    _close(Pa[..., :3, 3], Pb[..., :3, 3] * s, what="positions")
    np.testing.assert_allclose(Pa[..., :3, :3], Pb[..., :3, :3], rtol=0, atol=1e-10)


@pytest.mark.parametrize("s", SCALES)
def test_twists(ref, s):
    sol = _solve(s)
    scale = np.array([s, s, s, 1, 1, 1])
    _close(sol.velocity.end_twist, ref.velocity.end_twist * scale, what="end twist")
    for k in range(3):
        _close(sol.velocity.module_twists[k], ref.velocity.module_twists[k] * scale, what=f"module {k + 1}")


@pytest.mark.parametrize("s", SCALES)
def test_springs_maps_forces_and_compliance(ref, s):
    sol = _solve(s)
    a, b = sol.statics, ref.statics
    power = np.array([-1, -1, -1, -3, -3, -3], float)
    _close(a.spring_stiffness, b.spring_stiffness * s**power, rtol=1e-12, what="springs")
    D = np.diag([1, 1, 1, 1 / s, 1 / s, 1 / s])
    _close(a.G, D @ b.G, what="G")
    _close(a.forces, b.forces, what="forces")
    _close(a.deflections, b.deflections * s ** -power, what="deflections")
    # C from the unscaled maps and springs, each spring's compliance scaled by its power of s
    C = sum(D @ b.G[k] @ np.diag(s ** -power / b.spring_stiffness[k]) @ b.G[k].T @ D for k in range(3))
    _close(a.compliance, C, what="compliance")
    _close(a.stiffness, np.linalg.inv(C), rtol=1e-8, what="stiffness")
    W = np.concatenate([FORCE, TORQUE * s])
    _close(a.deformation, C @ W, what="deformation")
    # the rotation rows of G really shrink (the test can tell the powers apart)
    assert np.abs(a.G[..., 3:, :]).max() < 0.5 * np.abs(b.G[..., 3:, :]).max()


@pytest.mark.parametrize("s", SCALES)
def test_stiffness_blocks_with_uniformly_scaled_springs(ref, s):
    """EI times s**2: every spring times 1/s, so C_tt s, C_tr 1, C_rr 1/s and K the inverse powers."""
    sol = _solve(s, ei_power=2)
    _close(sol.statics.spring_stiffness, ref.statics.spring_stiffness / s, rtol=1e-12, what="springs")
    Ca, Cb = sol.statics.compliance, ref.statics.compliance
    Ka, Kb = sol.statics.stiffness, ref.statics.stiffness
    t, r = slice(0, 3), slice(3, 6)
    for i, j, p in ((t, t, 1), (t, r, 0), (r, t, 0), (r, r, -1)):
        _close(Ca[i, j], Cb[i, j] * s**p, rtol=1e-8, what="C block")
        _close(Ka[i, j], Kb[i, j] * s**-p, rtol=1e-7, what="K block")
    dev = sol.statics.deformation
    _close(dev[:3], ref.statics.deformation[:3] * s, rtol=1e-8, what="dp")
    _close(dev[3:], ref.statics.deformation[3:], rtol=1e-8, what="dtheta")


def test_pose_proportions_hold_at_their_bounds():
    """check_pose_proportions: l = SIZE_RATIO_MAX L, l = L / SIZE_RATIO_MAX and |Z| = SIZE_RATIO_MAX L
    are in proportion (the bounds are inclusive); the next float beyond each is not."""
    from shrm.errors import ShrmError
    from shrm.modules.ups_ps_rps.scale import SIZE_RATIO_MAX, check_pose_proportions
    L = np.array([1.0])
    pose = np.array([[1.0, 0.0, 0.0]])
    for l in (SIZE_RATIO_MAX, 1.0 / SIZE_RATIO_MAX):
        check_pose_proportions(L, np.array([l]), pose, "t")
    check_pose_proportions(L, np.array([1.0]), np.array([[-SIZE_RATIO_MAX, 0.0, 0.0]]), "t")
    for l, Z in ((np.nextafter(SIZE_RATIO_MAX, np.inf), 1.0), (np.nextafter(1.0 / SIZE_RATIO_MAX, 0.0), 1.0),
                 (1.0, np.nextafter(SIZE_RATIO_MAX, np.inf))):
        with pytest.raises(ShrmError, match="out of proportion"):
            check_pose_proportions(L, np.array([l]), np.array([[Z, 0.0, 0.0]]), "t")
    # the message names what is out of proportion: Z, where l is at a bound
    for l in (SIZE_RATIO_MAX, 1.0 / SIZE_RATIO_MAX):
        with pytest.raises(ShrmError, match=r"^t \(row 0\): Z = "):
            check_pose_proportions(L, np.array([l]), np.array([[2 * SIZE_RATIO_MAX, 0.0, 0.0]]), "t")
