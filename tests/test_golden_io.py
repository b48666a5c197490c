"""``shrm solve`` gives the outputs recorded before module types became generic (tests/golden/io,
recorded by its record.py from the code of that time): the tables bit for bit, the JSON bit for
bit once the keys added since are taken out (every mode's ``transform``, docs in
:mod:`shrm.io.report`), the errors' one line and exit code the same."""
import json
import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parent / "golden" / "io"))
import io_record as record  # noqa: E402  (not "record": tests/golden/record.py is that)

from shrm.io.jsontext import dumps  # noqa: E402

#: the JSON keys added since the recording (every mode's m_i1 -> m_i0, shrm.io.report)
ADDED_KEYS = {"transform"}
CASES = [(name, path, variant) for name, path in record.cases() for variant in record.VARIANTS]


def _without(x, keys):
    """``x`` (parsed JSON) without the dict entries named in ``keys``, at any depth."""
    if isinstance(x, dict):
        return {k: _without(v, keys) for k, v in x.items() if k not in keys}
    if isinstance(x, list):
        return [_without(v, keys) for v in x]
    return x


def _split(text):
    """(exit line, stderr, stdout) of a recorded or fresh run."""
    head, out = text.split("---\n", 1)
    code, err = head.split("\n", 1)
    return code, err, out


@pytest.mark.parametrize("name, path, variant", CASES, ids=[f"{n}-{v}" for n, _, v in CASES])
def test_solve_output_is_the_recorded_one(name, path, variant, capsys):
    if "certify" in variant:
        pytest.importorskip("flint")
    from shrm.cli import main

    rc = main(["solve", *record.VARIANTS[variant], str(path)])
    cap = capsys.readouterr()
    err = "".join(line for line in cap.err.splitlines(True) if "compiling the kernels" not in line)
    code, golden_err, golden_out = _split((record.HERE / f"{name}.{variant}.out").read_text())
    assert (f"exit {rc}", err) == (code, golden_err)
    if "json" in variant and rc == 0:
        doc = json.loads(cap.out)
        assert dumps(_without(doc, ADDED_KEYS)) + "\n" == golden_out
        assert all("transform" in m for mod in doc["modules"] for m in mod["assembly_modes"])
    else:
        assert cap.out == golden_out
