"""House rules the tests enforce (docs/architecture.md, STYLE habits 4, 6 and 7): small functions,
no hand-typed scratch offsets in the kernels, no threshold literals outside shrm/tolerances.py."""
import ast
import io
import pathlib
import re
import tokenize

from conftest import ROOT

SRC = ROOT / "src" / "shrm"
#: generated code is exempt
HAND_WRITTEN = [p for p in sorted(SRC.rglob("*.py")) if "_generated" not in p.parts]
KERNELS = [p for p in HAND_WRITTEN if "_kernels" in p.parts or p.name == "_kernels.py"]
MAX_FUNCTION_LINES = 80


def _code_lines(node):
    """Lines of a function without its docstring."""
    n = node.end_lineno - node.lineno + 1
    body = node.body
    if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
            and isinstance(body[0].value.value, str):
        n -= body[0].end_lineno - body[0].lineno + 1
    return n


def test_no_function_is_longer_than_80_lines():
    long = []
    for p in HAND_WRITTEN:
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and _code_lines(node) > MAX_FUNCTION_LINES:
                long.append(f"{p.relative_to(SRC)}:{node.lineno} {node.name} ({_code_lines(node)} lines)")
    assert not long, long


def test_kernels_slice_their_scratch_space_by_declared_names():
    # a literal slice like wk[64:88] is an offset typed by hand (workspace.py declares them)
    bad = []
    for p in KERNELS:
        for i, line in enumerate(p.read_text().splitlines(), 1):
            code = line.split("#")[0]
            if re.search(r"\w\[\s*\d+\s*:\s*\d+\s*\]", code):
                bad.append(f"{p.relative_to(SRC)}:{i}: {line.strip()}")
    assert not bad, bad


def _small_float_literals(path):
    """Float literals below 1 in exponent form (1e-9, 2.5e-3) in the code of a file (not in
    strings, comments or docstrings)."""
    out = []
    for tok in tokenize.generate_tokens(io.StringIO(path.read_text()).readline):
        if tok.type == tokenize.NUMBER and re.fullmatch(r"\d*\.?\d*e-\d+", tok.string, re.I):
            out.append((tok.start[0], tok.string))
    return out


def test_thresholds_live_in_tolerances():
    # machine epsilon is a constant of the arithmetic, not a threshold
    allowed = {"2.220446049250313e-16"}
    bad = []
    for p in HAND_WRITTEN:
        if p.name in ("tolerances.py", "conventions.py"):  # conventions: the paper's material, not thresholds
            continue
        for line, lit in _small_float_literals(p):
            if lit not in allowed:
                bad.append(f"{p.relative_to(SRC)}:{line}: {lit}")
    assert not bad, bad


def test_the_rules_can_fail(tmp_path):
    f = tmp_path / "k.py"
    f.write_text("x = wk[64:88]\ny = 1e-9 * z\ns = '1e-7 in a string'\n")
    assert _small_float_literals(f) == [(2, "1e-9")]
    node = ast.parse("def f():\n" + "    x = 1\n" * 81).body[0]
    assert _code_lines(node) == 82  # the def line and 81 statements
    assert re.search(r"\w\[\s*\d+\s*:\s*\d+\s*\]", "x = wk[64:88]")
