"""``shrm solve`` gives the outputs recorded before module types became generic (tests/golden/io,
recorded by its record.py from the code of that time): the tables bit for bit, the JSON bit for
bit once the keys added since are taken out (every mode's ``transform``, docs in
:mod:`shrm.io.report`), the errors' one line and exit code the same.  The bits of the certified
radii depend on the CPU (tests/golden/record.py's ``platform``): an output passes when it equals
the main recording or one platform's (tests/golden/io/<platform>/, io_record.py --platform: the
outputs that differ, of the code recorded, on that platform), as tests/test_golden.py does."""
import json
import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parent / "golden" / "io"))
import io_record as record  # noqa: E402  (not "record": tests/golden/record.py is that)

CASES = [(name, path, variant) for name, path in record.cases() for variant in record.VARIANTS]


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
    got = record.normalised_json(cap.out) if "json" in variant and rc == 0 else cap.out
    recorded = [p for p in (record.HERE / f"{name}.{variant}.out", *record.HERE.glob(f"*/{name}.{variant}.out"))
                if p.exists()]
    assert any((f"exit {rc}", err, got) == _split(p.read_text()) for p in recorded), (
        f"{name}.{variant} on {record.platform_dir().name}: not the recorded output ({', '.join(p.parent.name + '/' + p.name for p in recorded)})")
    if "json" in variant and rc == 0:
        assert all("transform" in m for mod in json.loads(cap.out)["modules"] for m in mod["assembly_modes"])
