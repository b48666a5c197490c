"""Record the golden outputs of ``shrm solve`` (tables, --json, --certify, both) that
tests/test_golden_io.py compares with: ``python tests/golden/io/io_record.py`` from the repository
root, with the code to record on PYTHONPATH.  The files were recorded before module types became
generic (the round "a module type is a folder"); record again only for an intended change.

The bits of the certified radii depend on the CPU as well as the code (numpy's SIMD loops:
tests/golden/record.py's ``platform``): ``io_record.py --platform`` writes, into
``<platform>/`` here, this machine's outputs that differ from the recorded ones, made by the
code on PYTHONPATH (the recording's code: its commit in the commit message)."""
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]
VARIANTS = {"text": [], "json": ["--json"], "certify": ["--certify"], "json_certify": ["--json", "--certify"]}


def cases():
    """(name, config path) of every golden case: the examples, then this folder's configs."""
    # the examples of the recording's time (examples added since, of other module types, have
    # no recorded output: they are tested by their own tests)
    out = [(name, ROOT / "examples" / f"{name}.toml") for name in ("paper", "paper_limits")]
    return out + [(p.stem, p) for p in sorted((HERE / "configs").glob("*.toml"))]


def run(path, flags):
    """(exit code, stdout, stderr without numba's compile notice) of ``shrm solve``."""
    p = subprocess.run([sys.executable, "-m", "shrm", "solve", *flags, str(path)], capture_output=True, text=True)
    err = "".join(line for line in p.stderr.splitlines(True) if "compiling the kernels" not in line)
    return p.returncode, p.stdout, err


#: the JSON keys added since the recording (every mode's m_i1 -> m_i0, shrm.io.report)
ADDED_KEYS = {"transform"}


def without(x, keys):
    """``x`` (parsed JSON) without the dict entries named in ``keys``, at any depth."""
    if isinstance(x, dict):
        return {k: without(v, keys) for k, v in x.items() if k not in keys}
    if isinstance(x, list):
        return [without(v, keys) for v in x]
    return x


def normalised_json(text):
    """``shrm solve --json`` output as tests/test_golden_io.py compares it: without ADDED_KEYS,
    written by shrm's own JSON writer."""
    import json

    from shrm.io.jsontext import dumps

    return dumps(without(json.loads(text), ADDED_KEYS)) + "\n"


def platform_dir():
    """This machine's folder of outputs: <platform> (tests/golden/record.py's ``platform``)."""
    sys.path.insert(0, str(HERE.parent))
    import record

    return HERE / record.platform()


def main(platform=False):
    where = platform_dir() if platform else HERE
    for name, path in cases():
        for variant, flags in VARIANTS.items():
            rc, out, err = run(path, flags)
            if platform and "json" in variant and rc == 0:  # (as the test compares it: without the keys added since)
                out = normalised_json(out)
            text = f"exit {rc}\n{err}---\n{out}"
            if platform and (HERE / f"{name}.{variant}.out").read_text() == text:
                continue  # (a platform keeps only the outputs that differ)
            where.mkdir(exist_ok=True)
            (where / f"{name}.{variant}.out").write_text(text)
            print(where.name, name, variant, rc, flush=True)


if __name__ == "__main__":
    main(platform="--platform" in sys.argv[1:])
