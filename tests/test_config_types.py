"""Configs of module types other than the default: a [[modules]] table read by its type (its own
keys by ``from_table``, the generic keys with its dof and leg names), solved and reported with
its names, mixed with the default type; every mode's ``transform`` in --json chains the frames;
a module's own ``twist_deg``.  The type is tests/faketype.py's (registered for each test)."""
import json
import re

import numpy as np
import pytest

from conftest import EXAMPLES
from faketype import NAME, FakeTranslate, registered
from shrm import parse_config, solve_arm
from shrm.cli import main
from shrm.errors import ShrmError
from shrm.io.report import solution_to_json
from shrm.io.report import solution_to_text

FAKE = {"type": NAME, "a": 0.5, "legs": [0.75, 0.25, 1.25], "rates": [0.1, 0.0, -0.2], "mode": 1}
UPS = {"L": 1.0, "l": 0.8, "legs": [1.0, 1.1, 1.2]}


@pytest.fixture
def fake():
    with registered() as cls:
        yield cls


def _toml(path, text):
    path.write_text(text)
    return str(path)


FAKE_TOML = f"""title = "fake arm"
twist_deg = 30.0
[material]
k = 2.0e6
[load]
force = [0.0, 0.0, -10.0]
[[modules]]
type = "{NAME}"
a = 0.5
legs = [0.75, 0.25, 1.25]
mode = 1
[[modules]]
type = "{NAME}"
a = 0.25
legs = [0.25, 0.3, 0.9]
pose_hint = [0.0, 0.0, -1.0]
twist_deg = -90.0
"""


def test_a_module_of_another_type_is_read_by_its_type(fake):
    cfg = parse_config({"material": {"k": 3.0}, "modules": [FAKE]})
    m = cfg.modules[0]
    assert (m.type, m.params, m.module, m.dof) == (NAME, {"a": 0.5}, FakeTranslate(0.5), 3)
    assert (m.legs, m.rates, m.mode, m.material) == ((0.75, 0.25, 1.25), (0.1, 0.0, -0.2), 1, {"k": 3.0})


@pytest.mark.parametrize("change, message", [
    ({"L": 1.0}, r"^modules\[1\]: unknown key 'L' \(allowed: a, inertia, leg_radius, legs, material, mode"),
    ({"a": None}, r"^modules\[1\]: missing key 'a'$"),
    ({"a": -1.0}, r"^modules\[1\]\.a: must be positive, got -1.0$"),
    ({"legs": [0.7, 0.4]}, r"^modules\[1\]\.legs: expected a list of 3 numbers"),
    ({"material": {"E": 1.0}}, r"^modules\[1\]\.material: unknown key 'E' \(allowed: k\)$"),
    ({"stroke": [[0.1, 1.0], [0.1, 1.0], [0.1, 0.5]]}, r"^modules\[1\]\.legs: leg p3 = 1.25 m is outside"),
    ({"twist_deg": 10.0}, r"^modules\[1\]\.twist_deg: module 1 has no previous module"),
])
def test_bad_keys_of_a_type_are_one_line_naming_them(fake, change, message):
    table = {k: v for k, v in {**FAKE, **change}.items() if v is not None}
    with pytest.raises(ShrmError, match=message) as e:
        parse_config({"modules": [table]})
    assert "\n" not in str(e.value)


def test_the_default_type_refuses_the_other_types_keys(fake):
    with pytest.raises(ShrmError, match=r"^modules\[1\]: unknown key 'a' \(allowed: L, inertia, l, leg_radius, legs, "):
        parse_config({"modules": [{**UPS, "a": 0.5}]})


def test_solve_cli_of_a_bad_fake_config_is_exit_2_and_one_line(fake, tmp_path, capsys):
    path = _toml(tmp_path / "bad.toml", FAKE_TOML.replace("a = 0.25", "L = 0.25"))
    assert main(["solve", path]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == ["shrm: error: modules[2]: unknown key 'L' (allowed: a, inertia, leg_radius, legs, "
                                "material, mode, platform_radius, pose_hint, rate_max, rates, stroke, twist_deg, type)"]


def test_solve_tables_use_the_types_names(fake, tmp_path, capsys):
    assert main(["solve", _toml(tmp_path / "fake.toml", FAKE_TOML)]) == 0
    out = capsys.readouterr().out
    assert "Module 1: a = 0.5 m, legs = [0.75, 0.25, 1.25] m (fake-translate)" in out
    assert "  2 roots x (m) of the forward-kinematics polynomial:" in out
    assert re.search(r"#\s+x \(m\)\s+y \(m\)\s+z \(m\)\s+residual \(m\)", out)
    assert "F P1 (N)" in out and "d RZ" in out
    assert "twist angles (deg): 0, -90" in out
    for word in ("Z (m)", "beta", "L =", "24 roots", "r1"):
        assert word not in out


def _chain(doc, twist_angles):
    """Check the frames of --json: platform = base @ working.transform, base[k] = platform[k-1]
    @ Rz(twist k), and every mode's transform is the working one for the working mode."""
    prev = np.eye(4)
    for k, mod in enumerate(doc["modules"]):
        c, s = np.cos(twist_angles[k]), np.sin(twist_angles[k])
        rz = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
        base, plat = np.array(mod["base_frame"]), np.array(mod["platform_frame"])
        np.testing.assert_allclose(base, prev @ rz, atol=1e-12)
        np.testing.assert_allclose(plat, base @ np.array(mod["working"]["transform"]), atol=1e-12)
        assert mod["assembly_modes"][mod["working"]["index"]]["transform"] == mod["working"]["transform"]
        prev = plat


def test_solve_json_of_a_fake_arm_carries_transforms(fake, tmp_path, capsys):
    assert main(["solve", "--json", _toml(tmp_path / "fake.toml", FAKE_TOML)]) == 0
    doc = json.loads(capsys.readouterr().out)
    m1, m2 = doc["modules"]
    assert (m1["a"], m1["material"], m1["roots_x"]) == (0.5, {"k": 2.0e6}, [[0.25, 0.0], [0.25, 0.0]])
    assert [sorted(m) for m in m1["assembly_modes"]] == [["near_singular", "residual", "sigma_min", "transform",
                                                          "x", "y", "z"]] * 2
    # mode 1 of module 1: z = +1.25 m; its transform the translation by (0.25, -0.25, 1.25) m
    want = np.eye(4)
    want[:3, 3] = [0.25, -0.25, 1.25]
    np.testing.assert_array_equal(m1["working"]["transform"], want)
    assert m2["working"]["how"] == "pose_hint" and m2["working"]["z"] == -0.9
    assert doc["twist_angles"] == [0.0, float(np.deg2rad(-90.0))]
    _chain(doc, doc["twist_angles"])


def test_a_mixed_arm_solves_and_chains(fake):
    cfg = parse_config({"twist_deg": 45.0, "material": {"E": 2.0e11, "k": 5.0},
                        "modules": [UPS, FAKE, {**UPS, "twist_deg": 10.0}]})
    sol = solve_arm(cfg)
    assert [m.type for m in cfg.modules] == ["2-UPS/PS+RPS", NAME, "2-UPS/PS+RPS"]
    assert cfg.modules[1].material == {"k": 5.0} and cfg.modules[0].material["E"] == 2.0e11
    np.testing.assert_array_equal(sol.arm.twist_angles, [0.0, np.deg2rad(45.0), np.deg2rad(10.0)])
    assert sol.modules[1].how == "index" and sol.poses[1].tolist() == [0.25, -0.25, 1.25]
    alone = solve_arm(parse_config({"modules": [UPS]}))  # the 2-UPS module gets the bits it gets alone
    np.testing.assert_array_equal(sol.modules[0].modes, alone.modules[0].modes)
    doc = solution_to_json(sol)
    assert doc["modules"][1]["type"] == NAME and "type" not in doc["modules"][0]
    _chain(doc, sol.arm.twist_angles)
    text = solution_to_text(sol)
    assert "F s1 (N)" in text and "(fake-translate)" in text and "(2-UPS/PS+RPS)" in text


def test_json_transforms_of_the_paper_arm_chain_its_frames():
    from shrm import load_config

    sol = solve_arm(load_config(EXAMPLES / "paper.toml"))
    doc = solution_to_json(sol)
    _chain(doc, sol.arm.twist_angles)
    for mc, mod in zip(sol.config.modules, doc["modules"]):
        poses = np.array([[m[k] for k in mc.module.pose_names] for m in mod["assembly_modes"]])
        np.testing.assert_array_equal([m["transform"] for m in mod["assembly_modes"]], mc.module.transform(poses))


def test_a_modules_twist_replaces_the_alternating_rule():
    mods = [UPS, {**UPS, "twist_deg": 15.0}, UPS, {**UPS, "twist_deg": 0}]
    sol = solve_arm(parse_config({"twist_deg": 60.0, "modules": mods}))
    np.testing.assert_array_equal(sol.arm.twist_angles, [0.0, np.deg2rad(15.0), np.deg2rad(-60.0), 0.0])
    assert parse_config({"modules": [{**UPS, "twist_deg": 0.0}]}).modules[0].twist_deg == 0.0
    with pytest.raises(ShrmError, match=r"^modules\[2\]\.twist_deg: expected a number"):
        parse_config({"modules": [UPS, {**UPS, "twist_deg": "x"}]})


def test_the_fake_type_is_gone_after_the_test():
    from shrm.modules import MODULE_TYPES
    assert NAME not in MODULE_TYPES
    with pytest.raises(ShrmError, match=r"^modules\[1\]\.type: unknown module type 'fake-translate'"):
        parse_config({"modules": [FAKE]})


def test_certified_modes_carry_their_transform():
    pytest.importorskip("flint")
    from shrm import load_config

    sol = solve_arm(load_config(EXAMPLES / "paper.toml"), certify=True)
    doc = solution_to_json(sol)
    for mc, mod in zip(sol.config.modules, doc["modules"]):
        modes = mod["certified"]["modes"]
        poses = np.array([[m[k] for k in mc.module.pose_names] for m in modes])
        np.testing.assert_array_equal([m["transform"] for m in modes], mc.module.transform(poses))
        assert [m["transform"] for m in modes] == [m["transform"] for m in mod["assembly_modes"]]


def test_the_config_as_data_keeps_the_layout_of_the_stores():
    """ArmConfig.as_dict (a sweep store's config identity, a map's arm check) has the layout
    dataclasses.asdict gave before module objects: a store swept before still resumes."""
    from shrm import load_config

    d = load_config(EXAMPLES / "paper_limits.toml").as_dict()
    assert list(d["modules"][0]) == ["L", "l", "legs", "rates", "mode", "pose_hint", "material", "type", "stroke",
                                     "rate_max"]
    assert d["modules"][0]["type"] == "2-UPS/PS+RPS" and d["modules"][3]["L"] == 0.8
    assert sorted(d) == ["force", "material", "modules", "sweep", "title", "torque", "twist_deg", "type"]
    assert parse_config({"modules": [UPS, {**UPS, "twist_deg": 5.0}]}).as_dict()["modules"][1]["twist_deg"] == 5.0
