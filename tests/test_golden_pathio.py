"""The path CSV of the paper arm (2-UPS/PS+RPS) is byte for byte the one recorded before the
pose columns came from each module's pose_names (tests/golden/pathio/paper_line.csv, written
by ``shrm path examples/paper.toml --line 0.5 0.5 3.5 --to 0.55 0.5 3.45 --steps 4 --engine
numpy -o ...``), and that recorded file still reads back."""
import pathlib

import numpy as np

from shrm.arm.path.io import read_path
from shrm.cli import main

ROOT = pathlib.Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "golden" / "pathio" / "paper_line.csv"
ARGV = ["path", str(ROOT / "examples" / "paper.toml"), "--line", "0.5", "0.5", "3.5", "--to", "0.55", "0.5", "3.45",
        "--steps", "4", "--engine", "numpy"]


def _without_version(text):
    return [line for line in text.splitlines() if not line.startswith("# shrm_version:")]


def test_paper_path_csv_is_byte_identical(tmp_path, capsys):
    out = tmp_path / "paper_line.csv"
    assert main([*ARGV, "-o", str(out)]) == 0
    capsys.readouterr()
    assert _without_version(out.read_text(encoding="utf-8")) == _without_version(GOLDEN.read_text(encoding="utf-8"))


def test_a_file_written_before_reads_back():
    p = read_path(GOLDEN)
    assert p.ok and p.legs.shape == (5, 4, 3) and p.poses.shape == (5, 4, 3)
    assert np.isfinite(p.poses).all()
