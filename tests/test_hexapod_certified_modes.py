"""The hexapod's ``fk_all(certify=True)``: the solver's 40 solutions each proven
(:func:`shrm.modules.hexapod.certify.certify_solutions`), the modes the proven real poses.

Dietmaier's platform (P. Dietmaier 1998, data in tests/hexapod_fixtures.py) has 40 real poses:
all 40 proven, the count certain.  A semi-regular design has 28 finite solutions only (12 of
the solver's paths end at infinity): fewer than the generic 40 are proven, so the count is a
proven lower bound and is flagged uncertain (docs/hexapod-certify.md)."""
import numpy as np
import pytest

from hexapod_fixtures import assembler, dietmaier
from shrm.modules.hexapod.designs import DIETMAIER_LEGS
from shrm.errors import ShrmError
from shrm.modules.hexapod.geometry import ik

pytest.importorskip("numba")


def test_dietmaier_has_40_proven_real_modes():
    m = dietmaier()
    res = m.fk_all(DIETMAIER_LEGS, certify=True)
    assert res.engine == "certified"
    assert int(res.count) == 40 and bool(res.count_certain)
    legs = ik(m.base, m.platform, res.poses[res.valid])
    assert np.abs(legs - DIETMAIER_LEGS).max() <= 1e-12 * DIETMAIER_LEGS.max()


def test_a_semi_regular_design_is_a_proven_lower_bound_flagged_uncertain():
    m = assembler()
    legs = np.full(6, 0.30)
    fast = m.fk_all(legs)
    res = m.fk_all(legs, certify=True)
    assert not bool(res.count_certain)
    assert int(res.count) == int(fast.count) > 0
    home = m.home_pose(legs)
    assert np.min(np.abs(res.poses[res.valid] - home).max(-1)) < 1e-9   # the pose the legs came from


def test_a_batch_is_each_module_alone():
    m = dietmaier()
    legs = np.stack([DIETMAIER_LEGS, DIETMAIER_LEGS * 1.01])
    res = m.fk_all(legs, certify=True)
    for k in range(2):
        one = m.fk_all(legs[k], certify=True)
        assert int(res.count[k]) == int(one.count) and bool(res.count_certain[k]) == bool(one.count_certain)
        np.testing.assert_array_equal(res.poses[k], one.poses)


def test_certify_must_be_a_bool():
    with pytest.raises(ShrmError, match="certify must be True or False"):
        dietmaier().fk_all(DIETMAIER_LEGS, certify="yes")


def _dietmaier_config(tmp_path):
    """A one-module arm of Dietmaier's platform (its joints and legs as published), mode 0."""
    from shrm.modules.hexapod.designs import DIETMAIER_BASE, DIETMAIER_PLATFORM

    rows = lambda a: "[" + ", ".join("[" + ", ".join(repr(float(x)) for x in r) + "]" for r in a) + "]"
    path = tmp_path / "dietmaier.toml"
    path.write_text('title = "Dietmaier"\ntype = "6-UPS"\n\n[[modules]]\n'
                    f"base = {rows(DIETMAIER_BASE)}\nplatform = {rows(DIETMAIER_PLATFORM)}\n"
                    f"legs = {[float(x) for x in DIETMAIER_LEGS]}\nmode = 0\n")
    return path


def test_shrm_solve_certify_on_hexapod_arms_text_and_json(tmp_path, capsys):
    """``shrm solve --certify`` on hexapod arms (it raised an AttributeError: the tables and the
    JSON read the certificate's radius and precision): Dietmaier's platform, 40 proven real modes,
    the count exact; the semi-regular hexapods of examples/hexapods.toml, their real modes proven
    but the count only a lower bound (28 of 40 solutions), and the text says so."""
    import json
    from pathlib import Path

    from shrm.cli import main

    assert main(["solve", str(_dietmaier_config(tmp_path)), "--json", "--certify"]) == 0
    m = json.loads(capsys.readouterr().out)["modules"][0]
    assert m["count_certain"] is True and m["certified"]["count"] == len(m["certified"]["modes"]) == 40
    assert m["certified"]["precision_bits"] == 53
    assert all(0 < c["radius"] < 1e-6 for c in m["certified"]["modes"])
    assert main(["solve", str(_dietmaier_config(tmp_path)), "--certify"]) == 0
    text = capsys.readouterr().out
    assert "40 real assembly modes, certified (each proven; the count is exact)" in text
    hexapods = Path(__file__).resolve().parents[1] / "examples" / "hexapods.toml"
    assert main(["solve", str(hexapods), "--certify", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert main(["solve", str(hexapods), "--json"]) == 0
    plain = json.loads(capsys.readouterr().out)
    for m, f in zip(doc["modules"], plain["modules"]):
        assert m["count_certain"] is False and m["certified"]["count"] == len(f["assembly_modes"]) == 8
    assert main(["solve", str(hexapods), "--certify"]) == 0
    text = capsys.readouterr().out
    assert text.count("certified (each proven; the count is a proven lower bound") == 4
    assert "the count is exact" not in text
