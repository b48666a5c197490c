"""Bad and odd input of issue 13 that has a clear answer now (the rest of the issue is open):
config files that are not UTF-8, numeric CLI options out of range, keyword options of the
FK functions.  Each gets one line ``shrm: error: ...`` naming the file, option or function,
exit 2, no traceback; valid input (a UTF-8 byte-order mark) the right answer."""
import pathlib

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
