"""The numbers of the ``shrm solve --json`` document, and the config values behind them.

Every value is checked against a source that does not go through the report: finite
differences of the arm's forward kinematics under the leg rates (end and module twists, in
the frames the README states), the OpenSees frame model (compliance, stiffness, leg and
constraint forces), the leg lengths of hand-built joint centres (tests/independent_fk.py:
residuals and the finite-difference leg Jacobian behind sigma_min), Eq. (34) written here
(spring stiffnesses), and arm_fk / arm_statics called directly.

The arm has modules of very different sizes (L = 0.37, 1.1 and 3.1 m: sigma_min scales the
Jacobian's columns by 1/L, and a module outside [0.25, 2] m is solved in its own units),
distinct leg rates and a load with a torque.
"""
import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from independent_fk import legs_by_points
from shrm import arm_fk, arm_statics, module_fk_all, module_ik, module_jacobian, parse_config, solve_arm
from shrm.io.report import solution_to_json
from shrm.verify.opensees_check import check_opensees

#: (L, l, pose) of each module (m, rad); the legs are module_ik at the pose, the mode its pose_hint
MODULES = ((0.37, 0.30, (0.45, 0.2, -0.3)), (1.1, 0.9, (1.3, -0.15, 0.25)), (3.1, 2.2, (2.9, 0.3, 0.1)))
RATES = ((0.3, -0.2, 0.5), (-0.4, 0.1, 0.25), (0.2, 0.6, -0.1))
FORCE, TORQUE = (-30.0, 12.0, -50.0), (4.0, -7.0, 2.5)
MATERIALS = ({"EI": 21000.0}, {"E": 1.9e11}, {"S": 0.002})


def _data(twist_deg=25.0, force=FORCE, torque=TORQUE, modes=None):
    mods = []
    for k, ((L, l, P), r, mat) in enumerate(zip(MODULES, RATES, MATERIALS)):
        m = {"L": L, "l": l, "legs": module_ik(L, l, P).tolist(), "rates": list(r), "material": mat}
        if modes is not None and modes[k] is not None:
            m["mode"] = modes[k]
        else:
            m["pose_hint"] = list(P)
        mods.append(m)
    return {"twist_deg": twist_deg, "load": {"force": list(force), "torque": list(torque)}, "modules": mods}


@pytest.fixture(scope="module")
def sol():
    return solve_arm(parse_config(_data()))


@pytest.fixture(scope="module")
def doc(sol):
    return json.loads(json.dumps(solution_to_json(sol)))


def _perturbed(sol, h):
    """The arm solved at legs + h rates, each module in the mode nearest its working pose."""
    mods = tuple(dataclasses.replace(m, legs=tuple(np.add(m.legs, h * np.asarray(m.rates))), mode=None,
                                     pose_hint=tuple(p)) for m, p in zip(sol.config.modules, sol.poses))
    return solve_arm(sol.config.replace(modules=mods))


def _omega(Rp, Rm, R, h):
    """Angular velocity from rotations at +h and -h about R: vee((R+ - R-) R^T / 2h)."""
    W = (Rp - Rm) @ R.T / (2 * h)
    return 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])


def test_poses_are_the_generating_poses(sol):
    np.testing.assert_allclose(sol.poses, [P for _, _, P in MODULES], atol=1e-10)


def test_end_velocity_is_v_at_o_n_then_omega_in_the_base_frame(sol, doc):
    h = 1e-6
    a, b = _perturbed(sol, h), _perturbed(sol, -h)
    v = (a.frames.end_position - b.frames.end_position) / (2 * h)
    w = _omega(a.frames.end_rotation, b.frames.end_rotation, sol.frames.end_rotation, h)
    end = doc["end"]
    np.testing.assert_allclose(end["velocity"], v, rtol=0, atol=1e-7 * np.linalg.norm(v))
    np.testing.assert_allclose(end["angular_velocity"], w, rtol=0, atol=1e-7 * np.linalg.norm(w))
    assert end["velocity"] == sol.velocity.end_twist[:3].tolist()
    assert end["angular_velocity"] == sol.velocity.end_twist[3:].tolist()
    # the two are told apart (a swap would not match)
    assert np.linalg.norm(v - w) > 0.1 * np.linalg.norm(v)
    np.testing.assert_allclose(end["position"], sol.frames.end_position, rtol=0, atol=0)
    np.testing.assert_allclose(end["rotation"], arm_fk(sol.poses, np.deg2rad(25.0)).end_rotation, atol=1e-14)


def test_module_velocity_is_v_at_o_i_and_omega_in_m_i0(sol, doc):
    """o_i = (0, 0, Z) and R = Rx(beta) Ry(lambda) in m_i0 (paper Eq. 4), so the module twist
    is v = (0, 0, dZ/dt), omega = dbeta/dt e_x + dlambda/dt Rx(beta) e_y."""
    h = 1e-6
    dP = (_perturbed(sol, h).poses - _perturbed(sol, -h).poses) / (2 * h)
    for k, m in enumerate(doc["modules"]):
        b = sol.poses[k, 1]
        v = np.array([0.0, 0.0, dP[k, 0]])
        w = dP[k, 1] * np.array([1.0, 0, 0]) + dP[k, 2] * np.array([0.0, np.cos(b), np.sin(b)])
        scale = np.linalg.norm(np.concatenate([v, w]))
        np.testing.assert_allclose(m["velocity"]["v"], v, rtol=0, atol=1e-7 * scale, err_msg=f"module {k + 1}")
        np.testing.assert_allclose(m["velocity"]["omega"], w, rtol=0, atol=1e-7 * scale, err_msg=f"module {k + 1}")
        assert m["velocity"]["v"] + m["velocity"]["omega"] == sol.velocity.module_twists[k].tolist()


@pytest.fixture(scope="module")
def fe(sol):
    return check_opensees(sol)


def test_stiffness_and_compliance_are_K_and_C(sol, doc, fe):
    K, C = np.array(doc["stiffness"]), np.array(doc["compliance"])
    np.testing.assert_allclose(K @ C, np.eye(6), atol=1e-9)
    # which is which: the frame model's compliance (displacements of o_n under unit wrenches)
    assert np.linalg.norm(C - fe.compliance_fe) <= 1e-4 * np.linalg.norm(fe.compliance_fe)
    assert np.linalg.norm(K - fe.stiffness_fe) <= 1e-4 * np.linalg.norm(fe.stiffness_fe)
    assert np.array_equal(K, sol.statics.stiffness) and np.array_equal(C, sol.statics.compliance)
    W = np.array(FORCE + TORQUE)
    np.testing.assert_allclose(doc["deformation"], C @ W, rtol=1e-12, atol=1e-15)
    assert np.linalg.norm(np.array(doc["deformation"]) - fe.deformation_fe) <= 1e-4 * np.linalg.norm(fe.deformation_fe)


def test_leg_and_constraint_forces_and_their_springs(sol, doc, fe):
    legs_fe, cons_fe = fe.leg_forces_fe, fe.constraint_forces_fe
    scale = max(np.abs(legs_fe).max(), np.abs(cons_fe).max())
    for k, m in enumerate(doc["modules"]):
        np.testing.assert_allclose(m["leg_forces"], legs_fe[k], rtol=0, atol=1e-4 * scale)
        np.testing.assert_allclose(m["constraint_forces"], cons_fe[k], rtol=0, atol=1e-4 * scale)
        # Eq. (34) with the module's material: E S / r_j, 3 EI / Z**3 (twice), 3 EI / r_2**3
        mat, legs, Z = sol.config.modules[k].material, np.array(m["legs"]), abs(m["working"]["Z"])
        ax = mat["E"] * mat["S"] / legs
        bend = 3 * mat["EI"] / np.array([Z**3, Z**3, legs[1] ** 3])
        np.testing.assert_allclose(m["spring_stiffness"], np.concatenate([ax, bend]), rtol=1e-14)
        np.testing.assert_allclose(m["leg_deformations"], np.array(m["leg_forces"]) / ax, rtol=1e-14)
        np.testing.assert_allclose(m["constraint_deformations"], np.array(m["constraint_forces"]) / bend, rtol=1e-14)
    # the constraint forces are not the leg forces
    assert np.abs(legs_fe - cons_fe).max() > 0.1 * scale


def _fd_sigma_min(L, l, pose, h=1e-6):
    """Smallest singular value of d(r/L) / d(Z/L, beta, lambda) by central differences of the
    hand-built legs (numpy's SVD): the leg Jacobian with columns scaled by (1, 1/L, 1/L)."""
    J = np.empty((3, 3))
    for c, step in enumerate((h * L, h, h)):
        d = np.zeros(3)
        d[c] = step
        J[:, c] = (legs_by_points(L, l, pose + d) - legs_by_points(L, l, pose - d)) / (2 * step)
    J[:, 1:] /= L
    return np.linalg.svd(J, compute_uv=False)[-1]


def test_assembly_modes_values_and_sigma_min(sol, doc):
    for k, m in enumerate(doc["modules"]):
        L, l, legs = m["L"], m["l"], np.array(m["legs"])
        modes = [np.array([a["Z"], a["beta"], a["lambda"]]) for a in m["assembly_modes"]]
        assert len(modes) == len(sol.modules[k].modes) >= 2
        np.testing.assert_array_equal(modes, sol.modules[k].modes)
        assert all(np.diff([p[0] for p in modes]) > 0)  # sorted by Z
        smin = []
        for a, p in zip(m["assembly_modes"], modes):
            assert np.abs(legs_by_points(L, l, p) - legs).max() <= 1e-9 * L  # a mode of these legs
            assert 0 <= a["residual"] <= 1e-9 * L
            smin.append(_fd_sigma_min(L, l, p))
        got = [a["sigma_min"] for a in m["assembly_modes"]]
        np.testing.assert_allclose(got, smin, rtol=1e-6, atol=1e-9, err_msg=f"module {k + 1}")
        # each mode's Z is a (real) root of the polynomial
        roots = np.array(m["roots_Z"])
        assert roots.shape == (24, 2)
        for p in modes:
            assert np.min(np.abs(roots[:, 0] + 1j * roots[:, 1] - p[0])) <= 1e-6 * L


def test_working_mode_frames_and_cond(sol, doc):
    F = arm_fk(sol.poses, np.deg2rad(25.0))
    for k, m in enumerate(doc["modules"]):
        w = m["working"]
        i = w["index"]
        a = m["assembly_modes"][i]
        assert (w["Z"], w["beta"], w["lambda"]) == (a["Z"], a["beta"], a["lambda"])
        np.testing.assert_allclose([w["Z"], w["beta"], w["lambda"]], MODULES[k][2], atol=1e-10)
        assert w["how"] == "pose_hint"
        np.testing.assert_allclose(m["base_frame"], F.base2world[k], atol=1e-14)
        np.testing.assert_allclose(m["platform_frame"], F.platform2world[k], atol=1e-14)
        assert m["base_frame"] == sol.frames.base2world[k].tolist()
        assert m["platform_frame"] == sol.frames.platform2world[k].tolist()
        # cond(J_i) in the module's own units: L 2**-k in [0.5, 1) m outside [0.25, 2] m
        L, l, p = m["L"], m["l"], np.array([w["Z"], w["beta"], w["lambda"]])
        s = 1.0 if 0.25 <= L <= 2.0 else 2.0 ** -np.frexp(L)[1]
        ref = np.linalg.cond(module_jacobian(L * s, l * s, p * [s, 1, 1]))
        assert m["jacobian_cond"] == pytest.approx(ref, rel=1e-8)


# -- config values ----------------------------------------------------------------------------

def test_force_and_torque_keys_are_read_as_such():
    F, T = (3.0, -11.0, 7.0), (-0.5, 2.0, 1.25)
    cfg = parse_config(_data(force=F, torque=T))
    assert cfg.force == F and cfg.torque == T and cfg.wrench == F + T
    s = solve_arm(cfg)
    mat = {key: np.array([m.material[key] for m in cfg.modules]) for key in ("E", "S", "EI")}
    ref = arm_statics(*(np.array([m.params[k] for m in s.config.modules]) for k in ("L", "l")), s.legs, s.poses, np.array(F + T), np.deg2rad(25.0), **mat)
    np.testing.assert_allclose(s.statics.deformation, ref.compliance @ np.array(F + T), rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(s.statics.forces, ref.forces, rtol=1e-10, atol=1e-10)
    d = solution_to_json(s)
    assert d["load"] == {"force": list(F), "torque": list(T)}
    # a torque alone moves the end: the torque really enters
    only_t = solve_arm(parse_config(_data(force=(0, 0, 0), torque=T)))
    np.testing.assert_allclose(only_t.statics.deformation, ref.compliance[:, 3:] @ np.array(T), rtol=1e-10,
                               atol=1e-15)


@pytest.mark.parametrize("which", ["first", "last"])
def test_mode_index_picks_that_mode(which):
    counts = [len(module_fk_all(L, l, module_ik(L, l, P)).modes()[0]) for L, l, P in MODULES]
    ks = [0 if which == "first" else c - 1 for c in counts]
    s = solve_arm(parse_config(_data(modes=ks)))
    for j, ((L, l, P), k) in enumerate(zip(MODULES, ks)):
        legs = module_ik(L, l, P)
        modes, _ = module_fk_all(L, l, legs).modes()
        ms = s.modules[j]
        assert ms.working_index == k and ms.how == "index"
        np.testing.assert_array_equal(ms.working, modes[k])
        np.testing.assert_array_equal(s.poses[j], modes[k])
        # the first mode has the smallest Z, the last the largest; both solve the legs
        Zs = modes[:, 0]
        assert s.poses[j, 0] == (Zs.min() if which == "first" else Zs.max())
        assert np.abs(legs_by_points(L, l, s.poses[j]) - legs).max() <= 1e-9 * L
    np.testing.assert_allclose(s.frames.platform2world, arm_fk(s.poses, np.deg2rad(25.0)).platform2world,
                               atol=1e-14)


def test_cli_json_equals_the_report(tmp_path, sol):
    """``shrm solve --json`` prints the document of solution_to_json (same numbers)."""
    lines = ["twist_deg = 25.0", "[load]", f"force = {list(FORCE)}", f"torque = {list(TORQUE)}"]
    for m in _data()["modules"]:
        mat = ", ".join(f"{k} = {v!r}" for k, v in m["material"].items())
        lines += ["[[modules]]", f"L = {m['L']!r}", f"l = {m['l']!r}", f"legs = {m['legs']!r}",
                  f"rates = {m['rates']!r}", f"pose_hint = {m['pose_hint']!r}", f"material = {{ {mat} }}"]
    path = tmp_path / "arm.toml"
    path.write_text("\n".join(lines) + "\n")
    p = subprocess.run([sys.executable, "-m", "shrm", "solve", str(path), "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    got = json.loads(p.stdout)
    ref = json.loads(json.dumps(solution_to_json(sol)))
    for key in ("stiffness", "compliance", "deformation"):
        np.testing.assert_allclose(got[key], ref[key], rtol=1e-12, atol=0)
    for key in ("velocity", "angular_velocity", "position"):
        np.testing.assert_allclose(got["end"][key], ref["end"][key], rtol=1e-12, atol=1e-15)
    for a, b in zip(got["modules"], ref["modules"]):
        for key in ("leg_forces", "constraint_forces", "base_frame", "platform_frame"):
            np.testing.assert_allclose(a[key], b[key], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose([m["sigma_min"] for m in a["assembly_modes"]],
                                   [m["sigma_min"] for m in b["assembly_modes"]], rtol=1e-12)


def test_choose_mode_returns_the_index_and_its_mode():
    """choose_mode's (index, mode) pair: the mode is modes[index] for every way of choosing."""
    from shrm.modules.ups_ps_rps.working_mode import choose_mode

    L, l, P = MODULES[1]
    modes, _ = module_fk_all(L, l, module_ik(L, l, P)).modes()
    for k in (0, len(modes) - 1):
        i, p = choose_mode(modes, L, how="index", index=k)
        assert i == k and np.array_equal(p, modes[k])
        i, p = choose_mode(modes, L, how="pose_hint", pose=modes[k] + [1e-3, 0, 0])
        assert i == k and np.array_equal(p, modes[k])
        i, p = choose_mode(modes, L, how="continuation", pose=modes[k] + [1e-9, 0, 0])
        assert i == k and np.array_equal(p, modes[k])
