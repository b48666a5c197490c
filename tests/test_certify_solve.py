"""``shrm solve --certify`` / ``solve_arm(..., certify=True)``: the certified modes ARE the modes
(tables, JSON, working mode), on modules where the fast path's real count differs from the
proven one.  The modules were found by a search of tests/oracle/near_singular.py's modules
(seed 0, 300 modules): the fast path's count differs from the certified one on 126 (numpy) and
136 (numba) of them; the three below differ on both engines, and the exact oracle
(tests/oracle/exact_fk.py) gives the certified counts."""
import json

import numpy as np
import pytest

import shrm

pytest.importorskip("flint")
from shrm.arm.solve import solve_arm, solve_modules  # noqa: E402
from shrm.cli import main  # noqa: E402
from shrm.io.config import load_config  # noqa: E402
from shrm.io.report import solution_to_json, solution_to_text  # noqa: E402

#: (L, l, legs) m; the fast path's count on both engines, the certified count
SIX_OF_EIGHT = (1.0526798088103533, 1.1905990922823548, [0.1391541226580815, 1.036638248240769, 0.37948078872270896])
TWO_OF_NONE = (1.7154950508847833, 1.6933622611686587, [5.12218823023785, 1.7711932573350133, 4.167863714072078])
SIX_OF_FOUR = (1.2968432027846575, 1.5022752722725272, [1.4546976068028632, 3.6277823675484107, 1.4561292414421996])
TEN_OF_TWELVE = (0.3432923527434468, 0.14257031586021185, [0.45075115750715283, 0.4292048850258537, 0.46425501891916515])
PAPER = (1.0, 0.8, [1.0, 1.2, 1.3])  # examples/paper.toml module 2


def _config(tmp_path, modules, extra=None):
    """A config file of the given (L, l, legs) modules; extra: per-module TOML lines."""
    text = "title = 't'\ntwist_deg = 60.0\n[material]\nE = 2.11e11\nS = 0.0013\nEI = 26502.0\n"
    text += "[load]\nforce = [0.0, 0.0, -10.0]\ntorque = [0.0, 0.0, 0.0]\n"
    for i, (L, l, legs) in enumerate(modules):
        text += f"[[modules]]\nL = {L!r}\nl = {l!r}\nlegs = {[float(x) for x in legs]!r}\n"
        text += (extra or {}).get(i, "")
    p = tmp_path / "arm.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_the_inputs_are_ones_where_the_fast_count_differs(engine):
    for (L, l, legs), fast, proven in ((SIX_OF_EIGHT, 6, 8), (TWO_OF_NONE, 2, 0), (SIX_OF_FOUR, 6, 4),
                                       (TEN_OF_TWELVE, 10, 12)):
        assert int(shrm.module_fk_all(L, l, legs, engine=engine).valid.sum()) == fast
        assert int(shrm.module_fk_all(L, l, legs, certify=True).count) == proven


def test_certified_modes_are_the_modes_of_the_solution(tmp_path):
    # SIX_OF_EIGHT by index (its continuation ends between two modes 3e-8 apart, on either path)
    cfg = load_config(_config(tmp_path, [PAPER, SIX_OF_EIGHT, TEN_OF_TWELVE], {1: "mode = 7\n"}))
    sol = solve_arm(cfg, certify=True)
    cert = sol.certified
    assert cert is not None and cert.engine == "certified"
    for k, ms in enumerate(sol.modules):
        modes, resid = cert.modes(k)
        np.testing.assert_array_equal(ms.modes, modes)
        np.testing.assert_array_equal(ms.residuals, resid)
        np.testing.assert_array_equal(ms.roots, cert.roots[k])
        assert ms.count_certain
        # the working mode is one of the certified modes, and the solution's pose is it
        assert 0 <= ms.working_index < len(modes)
        np.testing.assert_array_equal(sol.poses[k], modes[ms.working_index])
    assert [len(ms.modes) for ms in sol.modules[1:]] == [8, 12]
    assert [ms.how for ms in sol.modules] == ["continuation", "index", "continuation"]
    assert sol.modules[2].working_index == 11  # the highest of 12; of the fast path's 10 it was #9
    fast = solve_arm(load_config(_config(tmp_path, [PAPER, SIX_OF_EIGHT, TEN_OF_TWELVE], {1: "mode = 5\n"})),
                     certify=False)  # the float solution of the same arm
    assert [len(ms.modes) for ms in fast.modules[1:]] == [6, 10] and fast.modules[2].working_index == 9
    assert fast.certified is None


def test_json_and_tables_show_the_certified_modes(tmp_path, capsys):
    path = _config(tmp_path, [PAPER, SIX_OF_EIGHT], {1: "mode = 7\n"})
    assert main(["solve", str(path), "--json", "--certify"]) == 0
    doc = json.loads(capsys.readouterr().out)
    m = doc["modules"][1]
    assert len(m["assembly_modes"]) == m["certified"]["count"] == len(m["certified"]["modes"]) == 8
    for a, c in zip(m["assembly_modes"], m["certified"]["modes"]):
        assert (a["Z"], a["beta"], a["lambda"]) == (c["Z"], c["beta"], c["lambda"])
    assert m["working"]["index"] == 7
    w = m["working"]
    assert any((w["Z"], w["beta"], w["lambda"]) == (c["Z"], c["beta"], c["lambda"]) for c in m["certified"]["modes"])
    assert main(["solve", str(path), "--certify"]) == 0
    text = capsys.readouterr().out
    assert "8 real assembly modes, certified" in text and "6 real assembly modes" not in text
    assert "working mode: #7 by index" in text
    sol = solve_arm(load_config(path), certify=True)
    assert solution_to_text(sol) == text.rstrip("\n")  # the solution carries its certificate
    assert solution_to_json(sol)["modules"][1]["certified"]["count"] == 8


def test_a_module_without_a_proven_mode_is_refused_clearly(tmp_path, capsys):
    path = _config(tmp_path, [PAPER, TWO_OF_NONE], {1: "mode = 1\n"})
    assert main(["solve", str(path)]) == 0  # the float path reports 2 modes there
    capsys.readouterr()
    assert main(["solve", str(path), "--certify"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "module 2" in err and "no real assembly mode" in err and "0 proven real assembly modes" in err


def test_a_configured_mode_index_beyond_the_certified_modes_says_so(tmp_path, capsys):
    path = _config(tmp_path, [SIX_OF_FOUR], {0: "mode = 4\n"})
    assert main(["solve", str(path)]) == 0  # six float modes: index 4 exists
    capsys.readouterr()
    assert main(["solve", str(path), "--certify"]) == 2
    err = capsys.readouterr().err
    assert "mode index 4 out of range" in err and "4 proven real assembly modes" in err
    assert "not among them" in err and err.count("\n") == 1


def test_pose_hint_chooses_among_the_certified_modes(tmp_path):
    # the hint is the certified mode that the fast path misses: it must be chosen exactly
    L, l, legs = SIX_OF_EIGHT
    cert = shrm.module_fk_all(L, l, legs, certify=True)
    fast = shrm.module_fk_all(L, l, legs, engine="numpy")
    cm, fm = cert.modes()[0], fast.modes()[0]
    d = np.array([np.min(np.abs(fm - c).max(-1)) for c in cm])
    missing = cm[int(np.argmax(d))]
    hint = f"pose_hint = {[float(x) for x in missing]!r}\n"
    cfg = load_config(_config(tmp_path, [SIX_OF_EIGHT], {0: hint}))
    (ms,) = solve_modules(cfg.modules, certify=True)  # (the arm's statics are singular at that mode)
    assert ms.how == "pose_hint" and len(ms.modes) == 8
    np.testing.assert_array_equal(ms.working, missing)


@pytest.mark.parametrize("bad", ["no", 1, None, np.array([True])])
def test_solve_arm_certify_is_a_bool(tmp_path, bad):
    cfg = load_config(_config(tmp_path, [PAPER]))
    with pytest.raises(shrm.ShrmError, match="certify must be True or False"):
        solve_arm(cfg, certify=bad)
