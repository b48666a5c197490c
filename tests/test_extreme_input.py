"""Extreme but finite input, overflow in derived quantities, odd hints: each gets the right
answer or one line ``shrm: error: ...`` naming the module or quantity, exit 2, no traceback,
and strict JSON when it succeeds."""
import json
import pathlib
import re

import numpy as np
import pytest

import shrm
from shrm.cli import main
from shrm.errors import ShrmError

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAPER = (ROOT / "examples" / "paper.toml").read_text()


def _strict(text):
    def no_constant(name):
        raise ValueError(f"non-strict JSON constant {name}")
    return json.loads(text, parse_constant=no_constant)


def _config(tmp_path, text, name="arm.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _scaled_paper(s):
    out = []
    for line in PAPER.splitlines():
        if line.startswith(("L =", "l =", "legs =")):
            line = re.sub(r"\d+\.\d+", lambda m: repr(float(m.group(0)) * s), line)
        out.append(line)
    return "\n".join(out) + "\n"


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _one_error_line(code, out, err, *parts):
    assert code == 2 and out == "", (code, out, err)
    assert err.startswith("shrm: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    for p in parts:
        assert p in err, (p, err)


@pytest.mark.parametrize("s", [1e-6, 1e6])
def test_scaled_paper_arm_solves(tmp_path, capsys, s):
    code, out, err = _run(capsys, "solve", _config(tmp_path, _scaled_paper(s)), "--json")
    assert code == 0 and err == ""
    doc = _strict(out)
    ref = _strict(_run(capsys, "solve", ROOT / "examples" / "paper.toml", "--json")[1])
    for a, b in zip(doc["modules"], ref["modules"]):
        assert len(a["assembly_modes"]) == len(b["assembly_modes"]) == 8
        assert a["working"]["index"] == b["working"]["index"]
        assert abs(a["working"]["Z"] / s - b["working"]["Z"]) <= 1e-11


@pytest.mark.parametrize("s", [1e-150, 1e150])
def test_arm_beyond_the_double_range_of_its_springs(tmp_path, capsys, s):
    """The kinematics of the paper's arm at 1e+-150 m is fine; its springs (3 EI / Z**3 with the
    paper's material) leave the double range: one line naming the module and the spring."""
    code, out, err = _run(capsys, "solve", _config(tmp_path, _scaled_paper(s)))
    _one_error_line(code, out, err, "module 1", "spring PS-X", "check the material")
    L = np.array([1.1, 1.0, 0.9, 0.8]) * s
    res = shrm.module_fk_all(L, L * 0.8, np.array([[1.1, 1.3, 1.4]] * 4) * s)
    assert (res.valid.sum(-1) > 0).all()


def test_huge_material_gives_an_error_not_a_negative_stiffness(tmp_path, capsys):
    text = PAPER.replace("E = 2.11e11", "E = 1e308").replace("S = 0.0013", "S = 1e308")
    for extra in ([], ["--json"]):
        code, out, err = _run(capsys, "solve", _config(tmp_path, text), *extra)
        _one_error_line(code, out, err, "module 1", "stiffness", "check the material")


def test_huge_load_is_an_error_or_finite(tmp_path, capsys):
    text = PAPER.replace("force = [-30.0, -30.0, -50.0]", "force = [1e308, -1e308, 1e308]")
    code, out, err = _run(capsys, "solve", _config(tmp_path, text), "--json")
    _one_error_line(code, out, err, "load", "the spring forces are not finite (they overflow)")


def test_huge_rates_print_readably(tmp_path, capsys):
    text = PAPER.replace("rates = [0.5, 0.5, 0.5]", "rates = [1e300, 1e300, -1e300]")
    code, out, err = _run(capsys, "solve", _config(tmp_path, text))
    if code == 2:
        _one_error_line(code, out, err, "rates")
    else:
        assert err == "" and max(len(line) for line in out.splitlines()) < 200
        assert "e+" in out


def test_zero_free_length_names_the_module_and_what_to_do():
    L, l = np.array([1.0, 1.0]), np.array([0.8, 0.8])
    poses = np.array([[1.0, 0.1, 0.1], [0.0, 0.2, 0.1]])
    legs = shrm.module_ik(L, l, poses)
    with pytest.raises(ShrmError, match=r"module 2: Z = 0 .* choose another assembly mode \('mode' or 'pose_hint'\)"):
        shrm.arm_statics(L, l, legs, poses, np.ones(6))


def test_home_pose_error_says_what_to_do():
    from shrm.modules.ups_ps_rps.working_mode import continuation
    with pytest.raises(ShrmError, match=r"module 3: home pose does not exist.*'mode' or 'pose_hint'"):
        continuation(1.0, 0.2, [0.5, 0.5, 0.5], where="module 3")


def test_pose_hint_out_of_proportion_and_ties(tmp_path, capsys):
    text = PAPER.replace("rates = [0.5, 0.5, 0.5]\n", "rates = [0.5, 0.5, 0.5]\npose_hint = [1e308, 1e308, 1e308]\n", 1)
    code, out, err = _run(capsys, "solve", _config(tmp_path, text))
    _one_error_line(code, out, err, "module 1", "pose_hint", "out of proportion")
    # an exact tie in the max-distance goes to the mode nearer in the other coordinates
    from shrm.modules.ups_ps_rps.working_mode import choose_mode
    # (all three at max-distance 0.5 from the hint; sums 0.8, 0.6, 0.5)
    modes = np.array([[1.0, 0.5, 0.3], [1.0, 0.5, 0.1], [1.0, -0.5, 0.0]])
    k, _ = choose_mode(modes, 1.0, how="pose_hint", pose=[1.0, 0.0, 0.0])
    assert k == 2
    k, _ = choose_mode(modes[:2], 1.0, how="pose_hint", pose=[1.0, 0.0, 0.0])
    assert k == 1


def test_json_is_strict_and_names_a_non_finite_value():
    from shrm.io.jsontext import dumps
    doc = {"a": [1.0, 2.5e-300, -0.0], "b": {"c": [[1.0, 2.0]], "d": "x\u00e9", "e": None, "f": True, "g": 3}}
    assert dumps(doc) == json.dumps(doc, indent=1, allow_nan=False)
    assert _strict(dumps(doc)) == doc
    for bad in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(ShrmError, match=r"b\.c\[0\]\[1\] is"):
            dumps({"a": [1.0], "b": {"c": [[1.0, bad]]}})


def test_batch_rows_are_named():
    legs = np.ones((2, 3, 3))
    legs[1, 2, 0] = np.nan
    with pytest.raises(ShrmError, match=r"legs must be finite \(row \(1, 2\) holds nan\)"):
        shrm.module_fk_all(1.0, 0.8, legs)
    legs = np.ones((2, 3, 3))
    legs[1, 2, 1] = -1.0
    with pytest.raises(ShrmError, match=r"legs must be positive \(row \(1, 2\) holds -1.0\)"):
        shrm.module_fk_all(1.0, 0.8, legs)


@pytest.mark.parametrize("call, message", [
    (lambda: shrm.module_ik(1.0, 0.8, [1.0, 0.0, 0.0, 0.0]), r"module_ik: poses must have shape \(\.\.\., 3\), got \(4,\)"),
    (lambda: shrm.module_ik(-1.0, 0.8, [1.0, 0.0, 0.0]), "module_ik: L must be positive"),
    (lambda: shrm.module_ik(1.0, 0.8, 1.0), r"module_ik: poses must have shape \(\.\.\., 3\), got \(\)"),
    (lambda: shrm.module_ik(1.0, 0.8, [1.0, 0.0]), r"got \(2,\)"),
    (lambda: shrm.module_ik(1.0, 0.8, [1e200, 0.0, 0.0]), "module_ik: the leg lengths overflow"),
    (lambda: shrm.arm_fk(np.zeros((0, 3))), "arm_fk: an arm needs at least one module"),
    (lambda: shrm.arm_fk([[1.0, np.inf, 0.0]]), "arm_fk: poses must be finite"),
    (lambda: shrm.arm_fk([[1e308, 0.0, 0.0], [1e308, 0.0, 0.0]]), "arm_fk: the frames overflow"),
    (lambda: shrm.module_fk_all(1.0, 0.8, [1.1, 1.3, 1.4], tol=float("nan")), "module_fk_all: tol must be finite"),
    (lambda: shrm.module_fk_all(1.0, 0.8, [1.1, 1.3, 1.4], tol=-1), "module_fk_all: tol must be positive"),
    (lambda: shrm.module_fk_all(1.0, 0.8, [1.1, 1.3, 1.4], max_iter=-5), "module_fk_all: max_iter must be at least 0"),
    (lambda: shrm.module_fk_all(1.0, 0.8, [1.1, 1.3, 1.4], max_iter=1e300), "max_iter must be at most"),
    (lambda: shrm.module_ik(np.array([1.0 + 1j]), 0.8, [1.0, 0.0, 0.0]), "L must be real numbers, got complex"),
    (lambda: shrm.module_ik(True, 0.8, [1.0, 0.0, 0.0]), "L must be real numbers, got booleans"),
    (lambda: shrm.module_ik([10**400], 1.0, [1.0, 0.0, 0.0]), "L must be an array of real numbers"),
    (lambda: shrm.arm_velocity(1.0, 0.8, [[1.0, 0.1, 0.1]], [[0, 0, 0]], cond_max="1"), "arm_velocity: cond_max"),
    (lambda: shrm.arm_velocity(1.0, 0.8, [[1.0, 0.1, 0.1]], [[0, 0, 0]], np.inf), "arm_velocity: twist_angle must be finite"),
    (lambda: shrm.arm_velocity(1.0, 0.8, [[1.0, 0.1, 0.1]] * 2, [[1e308] * 3] * 2), "velocities are not finite"),
    (lambda: shrm.arm_statics([1.0], [0.8], [[1.1, 1.3, 1.4]], [[1.0, 0.1, 0.1]], np.zeros(6), E=[1.0, 2.0]),
     r"arm_statics: E of shape \(2,\) does not fit"),
    (lambda: shrm.arm_statics([1.0], [0.8], [[1.1, 1.3, 1.4]], [[1.0, 0.1, 0.1]], np.zeros(6), E=1e-308),
     "compliance C is not finite"),
])
def test_api_shapes_and_values_checked(call, message):
    with pytest.raises(ShrmError, match=message):
        call()


def test_empty_batches_are_empty_answers():
    st = shrm.arm_statics(np.ones((0, 1)), np.ones((0, 1)), np.ones((0, 1, 3)), np.ones((0, 1, 3)), np.ones((0, 6)))
    assert st.stiffness.shape == (0, 6, 6)
    assert shrm.module_fk_all(np.ones(0), np.ones(0), np.ones((0, 3))).poses.shape == (0, 24, 3)
