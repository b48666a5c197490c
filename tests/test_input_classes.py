"""Bad and odd input of issue 13 that has a clear answer now (the rest of the issue is open):
config files that are not UTF-8, numeric CLI options out of range, keyword options of the
FK functions.  Each gets one line ``shrm: error: ...`` naming the file, option or function,
exit 2, no traceback; valid input (a UTF-8 byte-order mark) the right answer."""
import decimal
import fractions
import pathlib
import types

import numpy as np
import pytest

import shrm
from shrm.cli import main
from shrm.errors import ShrmError

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAPER = ROOT / "examples" / "paper.toml"


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("data, what", [
    ('title = "caf\xe9"\n'.encode("latin-1"), "not UTF-8 text (byte 0xe9 at offset 12, line 1)"),
    ('title = "x"\n'.encode("utf-16"), "UTF-16"),
    (bytes(range(128, 256)), "not UTF-8 text"),
])
def test_config_not_utf8(tmp_path, capsys, data, what):
    p = tmp_path / "bad.toml"
    p.write_bytes(data)
    code, out, err = _run(capsys, "solve", p)
    assert code == 2 and out == ""
    assert err.startswith(f"shrm: error: {p}: ") and what in err and "save it as UTF-8" in err
    assert err.count("\n") == 1 and "Traceback" not in err
    with pytest.raises(ShrmError, match="UTF-8"):
        shrm.load_config(p)


def test_config_with_utf8_bom_is_read(tmp_path, capsys):
    p = tmp_path / "bom.toml"
    p.write_bytes(b"\xef\xbb\xbf" + PAPER.read_bytes())
    assert shrm.load_config(p) == shrm.load_config(PAPER)
    code, out, _ = _run(capsys, "solve", p, "--json")
    assert code == 0 and '"modules"' in out


@pytest.mark.parametrize("argv, option", [
    (["solve", PAPER, "--tol", "-1"], "--tol"), (["solve", PAPER, "--tol", "nan"], "--tol"),
    (["solve", PAPER, "--tol", "inf"], "--tol"), (["solve", PAPER, "--tol", "x"], "--tol"),
    (["plot", PAPER, "-o", "x.png", "--dpi", "inf"], "--dpi"), (["plot", PAPER, "-o", "x.png", "--dpi", "1e5"], "--dpi"),
    (["plot", PAPER, "-o", "x.png", "--dpi", "0"], "--dpi"),
    (["view", PAPER, "-o", "x.html", "--steps", "-3"], "--steps"),
    (["view", PAPER, "-o", "x.html", "--steps", "100000000"], "--steps"),
    (["verify", PAPER, "--pose-tol", "inf"], "--pose-tol"), (["verify", PAPER, "--force-tol", "-1e-3"], "--force-tol"),
])
def test_numeric_options_checked(capsys, tmp_path, monkeypatch, argv, option):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        main([str(a) for a in argv])
    _, err = capsys.readouterr()
    assert e.value.code == 2
    assert f"argument {option}: " in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())  # nothing written


@pytest.mark.parametrize("kw, name", [({"tol": np.nan}, "tol"), ({"tol": -1.0}, "tol"), ({"max_iter": -5}, "max_iter"),
                                      ({"max_iter": 2.5}, "max_iter"), ({"imag_tol": np.inf}, "imag_tol"),
                                      ({"dedupe_tol": "a"}, "dedupe_tol")])
@pytest.mark.parametrize("engine", ["numba", "numpy"])
def test_fk_all_options_checked(kw, name, engine):
    with pytest.raises(ShrmError, match=f"module_fk_all: {name} must"):
        shrm.module_fk_all(1.0, 0.8, [1.1, 1.3, 1.4], engine=engine, **kw)


@pytest.mark.parametrize("kw, name", [({"tol": np.nan}, "tol"), ({"max_iter": -1}, "max_iter"),
                                      ({"max_step": 0.0}, "max_step"), ({"sing_tol": -1.0}, "sing_tol")])
def test_fk_track_options_checked(kw, name):
    with pytest.raises(ShrmError, match=f"module_fk_track: {name} must"):
        shrm.module_fk_track(1.0, 0.8, [1.1, 1.3, 1.4], [1.0, 0.0, 0.0], **kw)


def test_valid_options_still_give_the_modes():
    a = shrm.module_fk_all(1.0, 0.8, [1.1, 1.3, 1.4])
    b = shrm.module_fk_all(1.0, 0.8, [1.1, 1.3, 1.4], tol=np.float32(1e-10), max_iter=np.int64(30))
    np.testing.assert_array_equal(a.valid, b.valid)
    np.testing.assert_array_equal(a.poses, b.poses)


# --------------------------------------------------------------------------- config values from Python
_M = {"L": 1.0, "l": 0.8, "legs": [1.0, 1.1, 1.2]}


@pytest.mark.parametrize("key, value, want", [
    ("legs", np.array([1.0, 1.1, 1.2]), (1.0, 1.1, 1.2)),
    ("legs", np.array([1, 2, 3]), (1.0, 2.0, 3.0)),
    ("legs", np.array([1.0, 1.5, 2.0], dtype=np.float32), (1.0, 1.5, 2.0)),
    ("legs", (1, 2, 3), (1.0, 2.0, 3.0)),
    ("legs", range(1, 4), (1.0, 2.0, 3.0)),
    ("legs", [np.int64(1), np.float32(1.5), np.float64(2.0)], (1.0, 1.5, 2.0)),
    ("rates", np.zeros(3, dtype=np.int32), (0.0, 0.0, 0.0)),
    ("L", np.float64(1.25), 1.25), ("L", np.float32(1.25), 1.25), ("L", np.int64(2), 2.0), ("L", 2, 2.0),
    ("L", np.uint8(2), 2.0), ("L", np.array(1.25), 1.25), ("l", fractions.Fraction(1, 2), 0.5),
    ("l", decimal.Decimal("0.75"), 0.75),
    ("mode", np.int64(0), 0), ("mode", np.uint16(0), 0), ("mode", np.array(0), 0),
    ("pose_hint", np.array([1.0, 0.0, 0.0]), (1.0, 0.0, 0.0)),
])
def test_config_takes_python_and_numpy_types(key, value, want):
    m = shrm.parse_config({"modules": [dict(_M, **{key: value})]}).modules[0]
    got = getattr(m, key)
    assert got == want
    assert type(got) is type(want)  # plain Python floats, tuples and ints, not numpy's
    assert all(type(x) is float for x in (got if isinstance(got, tuple) else ()))


def test_config_takes_mappings_and_sequences_of_tables():
    data = types.MappingProxyType({"modules": (types.MappingProxyType(_M), dict(_M, L=np.float32(0.9))),
                                   "material": types.MappingProxyType({"E": np.int64(2 * 10**11)}),
                                   "load": {"force": np.array([1, 2, 3]), "torque": range(3)},
                                   "twist_deg": np.float32(30.0)})
    cfg = shrm.parse_config(data)
    assert cfg.n == 2 and cfg.modules[1].L == pytest.approx(0.9) and cfg.material["E"] == 2e11
    assert cfg.modules[0].material["E"] == 2e11 and cfg.wrench == (1.0, 2.0, 3.0, 0.0, 1.0, 2.0)
    assert cfg.twist_deg == 30.0 and type(cfg.twist_deg) is float
    assert shrm.parse_config({"modules": np.array([_M], dtype=object)}).n == 1


@pytest.mark.parametrize("key, value, match", [
    ("L", True, r"^modules\[1\]\.L: expected a number, got True$"),
    ("L", np.bool_(True), r"^modules\[1\]\.L: expected a number"),
    ("L", "1.0", r"^modules\[1\]\.L: expected a number, got '1.0'$"),
    ("L", 1 + 0j, r"^modules\[1\]\.L: expected a number"),
    ("L", np.complex128(1.0), r"^modules\[1\]\.L: expected a number"),
    ("L", np.float64("nan"), r"^modules\[1\]\.L: must be finite"),
    ("L", np.float32("inf"), r"^modules\[1\]\.L: must be finite"),
    ("L", 10**400, r"^modules\[1\]\.L: must be finite"),
    ("L", decimal.Decimal("sNaN"), r"^modules\[1\]\.L: must be finite"),
    ("L", decimal.Decimal("1e400"), r"^modules\[1\]\.L: must be finite"),
    ("L", np.array([1.0]), r"^modules\[1\]\.L: expected a number"),
    ("L", None, r"^modules\[1\]\.L: expected a number, got None$"),
    ("legs", np.array([1.0, 1.0]), r"^modules\[1\]\.legs: expected a list of 3 numbers"),
    ("legs", np.ones((3, 3)), r"^modules\[1\]\.legs: expected a list of 3 numbers, got an array of shape \(3, 3\)$"),
    ("legs", np.ones((1, 3)), r"^modules\[1\]\.legs: expected a list of 3 numbers"),
    ("legs", np.array(1.0), r"^modules\[1\]\.legs: expected a list of 3 numbers"),
    ("legs", "abc", r"^modules\[1\]\.legs: expected a list of 3 numbers"),
    ("legs", b"abc", r"^modules\[1\]\.legs: expected a list of 3 numbers"),
    ("legs", {1: 1, 2: 2, 3: 3}, r"^modules\[1\]\.legs: expected a list of 3 numbers"),
    ("legs", np.array([True, True, True]), r"^modules\[1\]\.legs\[0\]: expected a number"),
    ("legs", np.array(["1", "1", "1"]), r"^modules\[1\]\.legs\[0\]: expected a number"),
    ("legs", [1.0, np.nan, 1.0], r"^modules\[1\]\.legs\[1\]: must be finite"),
    ("legs", np.arange(1000.0), r"^modules\[1\]\.legs: expected a list of 3 numbers, got .{0,60}$"),
    ("mode", np.float64(0.0), r"^modules\[1\]\.mode: expected a non-negative integer index"),
    ("mode", np.bool_(False), r"^modules\[1\]\.mode: expected a non-negative integer index"),
    ("mode", np.int64(-1), r"^modules\[1\]\.mode: expected a non-negative integer index"),
    ("type", np.int64(3), r"^modules\[1\]\.type: expected a string"),
])
def test_config_rejects_bad_python_values_naming_the_key(key, value, match):
    with pytest.raises(ShrmError, match=match) as e:
        shrm.parse_config({"modules": [{**_M, "rates": [0, 0, 0], key: value}]})
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("data, match", [
    ({"modules": [_M, _M, 5]}, r"^modules\[3\]: expected a table, got 5$"),
    ({"modules": [_M, _M, _M, dict(_M, legs=np.array([1.0, 1.0]))]}, r"^modules\[4\]\.legs: expected a list of 3"),
    ({"modules": np.array([1.0, 2.0])}, r"^modules\[1\]: expected a table"),
    ({"modules": "abc"}, r"^modules: expected one or more \[\[modules\]\] tables"),
    ({"modules": ()}, r"^modules: expected one or more \[\[modules\]\] tables"),
    ({"modules": [_M], 1: 2}, r"^config: unknown key 1 \(allowed: "),
    ({"modules": [dict(_M, **{"x": 1}), _M], "load": {(1, 2): 0}}, r"^load: unknown key \(1, 2\)"),
    ({"modules": [_M], "load": [1, 2, 3]}, r"^load: expected a table, got \[1, 2, 3\]$"),
    ({"modules": [_M], "material": np.ones(3)}, r"^material: expected a table"),
    ({"modules": [_M], "title": np.float64(1.0)}, r"^title: expected a string"),
    ([("modules", [_M])], r"^config: expected a table at top level"),
])
def test_config_rejects_bad_python_structures_naming_the_key(data, match):
    with pytest.raises(ShrmError, match=match) as e:
        shrm.parse_config(data)
    assert "\n" not in str(e.value)


# --------------------------------------------------------------------------- CLI: a bug is one line too
def test_cli_reports_an_internal_error_in_one_line(capsys, monkeypatch):
    import shrm.arm.solve

    def broken(*args, **kw):
        return 1 / 0

    monkeypatch.setattr(shrm.arm.solve, "solve_arm", broken)
    code, out, err = _run(capsys, "solve", PAPER, "--json")
    assert code == 2 and out == ""
    assert err.startswith("shrm: error: internal error (ZeroDivisionError at cli.py:") and "division by zero" in err
    assert "please report it" in err and err.count("\n") == 1 and "Traceback" not in err


def test_cli_error_message_with_a_line_break_is_one_line(capsys, monkeypatch):
    import shrm.io.config

    def two_lines(path):
        raise ShrmError("first\nsecond")

    monkeypatch.setattr(shrm.io.config, "load_config", two_lines)
    code, out, err = _run(capsys, "solve", PAPER)
    assert (code, out, err) == (2, "", "shrm: error: first second\n")
