"""The README's Python example runs (scikit-fem habit: documented examples are executed)."""
import re

import numpy as np

from conftest import ROOT


def test_readme_python_example_runs(monkeypatch):
    text = (ROOT / "README.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(ROOT)
    ns = {}
    exec(compile(code, "README.md", "exec"), ns)
    sol = ns["sol"]
    assert np.linalg.eigvalsh(sol.statics.stiffness).min() > 0
    assert ns["track"].converged
    modes = ns["modes"]
    assert np.min(np.abs(modes - [1.2, 0.05, 0.2]).max(-1)) < 1e-9


def test_readme_opens_with_the_two_commands():
    text = (ROOT / "README.md").read_text()
    block = re.search(r"```bash\n(.*?)```", text, re.S).group(1).strip().splitlines()
    assert block[0].endswith("shrm solve examples/paper.toml")
    assert block[1] == "bash tools/test.sh"
    assert "bash tools/test.sh" in (ROOT / ".ci" / "run").read_text()


def test_the_first_command_and_the_tests_compile_the_kernels_first():
    """`shrm warmup` before the paper's solve (one line says it compiles, then the tables come at
    once) and before pytest (no test pays the compilation)."""
    text = (ROOT / "README.md").read_text()
    first = re.search(r"```bash\n(.*?)```", text, re.S).group(1).strip().splitlines()[0]
    steps = [c.strip() for c in first.split("&&")]
    assert steps[-2:] == [".venv/bin/shrm warmup", ".venv/bin/shrm solve examples/paper.toml"], steps
    script = (ROOT / "tools" / "test.sh").read_text()
    assert script.index("-m shrm warmup") < script.index("-m pytest")
