"""Record the golden outputs of ``shrm solve`` (tables, --json, --certify, both) that
tests/test_golden_io.py compares with: ``python tests/golden/io/io_record.py`` from the repository
root, with the code to record on PYTHONPATH.  The files were recorded before module types became
generic (the round "a module type is a folder"); record again only for an intended change."""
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


def main():
    for name, path in cases():
        for variant, flags in VARIANTS.items():
            rc, out, err = run(path, flags)
            (HERE / f"{name}.{variant}.out").write_text(f"exit {rc}\n{err}---\n{out}")
            print(name, variant, rc, flush=True)


if __name__ == "__main__":
    main()
