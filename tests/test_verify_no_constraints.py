"""``shrm verify --engine opensees`` on an arm whose type has no constraint wrenches (the 6-UPS
hexapod: six actuated legs): the constraint-force check has nothing to compare and is left out
(it ended in an internal error before: a maximum over an empty array)."""
import json
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_opensees_check_of_hexapods_has_no_constraint_force_row():
    pytest.importorskip("openseespy")
    pytest.importorskip("numba")
    r = subprocess.run([sys.executable, "-m", "shrm", "verify", str(ROOT / "examples" / "hexapods.toml"),
                        "--engine", "opensees", "--json"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["opensees"]["constraint_force_error_rel"] is None
    assert doc["opensees"]["stiffness_error_rel"] < 1e-6
    assert not any(c.get("name") == "constraint_force_error_rel" for c in doc.get("checks", []))
