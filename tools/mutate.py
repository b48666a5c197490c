"""Mutation testing of shrm: one deliberate bug at a time, the tests that run its line, the score.

    .venv/bin/python tools/mutate.py --mutants 160 --out docs/mutation-run.md   # about 1-3 h
    .venv/bin/python tools/mutate.py --list --mutants 160                      # the mutants only
    .venv/bin/python tools/mutate.py --files arm/statics.py --mutants 10       # one file

Not part of CI.  Needs ``coverage`` (extra ``mutate``).  What it does:

1. Copies the tracked files of the repository into a scratch folder (the working tree is never
   touched) and runs the test suite there once under coverage with per-test contexts: the map
   from each source line to the tests that execute it, and each test's duration.
2. Makes every candidate mutant of the hand-written package (``src/shrm``, the generated
   coefficient files aside) from its syntax tree: comparison operators (< <=, > >=, == !=,
   is / is not, in / not in), arithmetic (+ -, * /, ** -> *), ``and`` / ``or``, ``not x`` ->
   ``x``, unary minus dropped, numbers (0 -> 1, 1 -> 2, x -> 2x), True / False.  Docstrings,
   messages and other strings are not mutated.  A deterministic sample (``--seed``) spread over
   the files, each file at least ``--per-file`` mutants where it has them.
3. Applies each mutant in the scratch copy and runs the tests that execute its line (fastest
   first, ``-x``).  Lines inside compiled kernels (``_kernels`` folders, numba functions) are
   not seen by coverage: their mutants run the tests that execute the kernels' Python callers.
   A mutant is killed when a test fails or the run exceeds ``--timeout``; it survives when every
   selected test passes, and when no test executes its line at all ("not run").

numba's cache: shrm's guard (``shrm/_numba_cache.py``) hashes every source a kernel may depend
on and drops stale caches, so a mutant of such a file is compiled afresh; each such mutant gets
an empty cache folder of its own (``NUMBA_CACHE_DIR``), the others share one warmed on the
unmutated sources.  Results: a markdown report (score, per-file counts, every survivor with
its line) and a JSON file beside it.
"""
import argparse
import ast
import io
import json
import os
import pathlib
import random
import shutil
import subprocess
import sys
import tempfile
import time
import tokenize

ROOT = pathlib.Path(__file__).resolve().parents[1]
PKG = pathlib.Path("src") / "shrm"
SKIP_PARTS = ("_generated",)

CMP_SWAP = {ast.Lt: "<=", ast.LtE: "<", ast.Gt: ">=", ast.GtE: ">", ast.Eq: "!=", ast.NotEq: "=="}
CMP_TEXT = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==", ast.NotEq: "!="}
BIN_SWAP = {ast.Add: ("+", "-"), ast.Sub: ("-", "+"), ast.Mult: ("*", "/"), ast.Div: ("/", "*"),
            ast.Pow: ("**", "*")}


def _tokens(source):
    return list(tokenize.generate_tokens(io.StringIO(source).readline))


def _offsets(source):
    """Absolute offset of the start of each line (1-based line numbers)."""
    starts, pos = [0, 0], 0
    for line in source.splitlines(keepends=True):
        pos += len(line)
        starts.append(pos)
    return starts


def _docstring_nodes(tree):
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                out.add(id(body[0].value))
    return out


def _op_token(tokens, after, text, before):
    """(start, end) (line, col) of the first OP token ``text`` at or after position ``after`` and
    before ``before`` (the end of its node); None when there is none, e.g. inside an f-string,
    which the tokenizer of Python 3.11 keeps as one string."""
    for t in tokens:
        if t.type == tokenize.OP and t.string == text and after <= (t.start[0], t.start[1]) < before:
            return t.start, t.end
    return None


def _in_kernel(tree):
    """Line numbers inside functions compiled by numba (decorated njit / jit / vectorize)."""
    lines = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef):
            for d in node.decorator_list:
                name = ast.unparse(d)
                if any(k in name for k in ("njit", "jit", "vectorize")):
                    lines.update(range(node.lineno, node.end_lineno + 1))
    return lines


def candidates(path, rel):
    """Every mutant of one file: dicts with file, line, start, end (absolute offsets), new text."""
    source = path.read_text()
    tree = ast.parse(source)
    tokens = _tokens(source)
    off = _offsets(source)
    docs = _docstring_nodes(tree)
    kernel_lines = _in_kernel(tree)
    annotations = set()
    for node in ast.walk(tree):
        for ann in ([node.annotation] if isinstance(node, (ast.arg, ast.AnnAssign)) and node.annotation else []) + (
                [node.returns] if isinstance(node, ast.FunctionDef) and node.returns else []):
            annotations.update(id(n) for n in ast.walk(ann))
    out = []

    def add(node_line, start, end, old, new, what):
        a = off[start[0]] + start[1]
        b = off[end[0]] + end[1]
        assert source[a:b] == old, (rel, node_line, source[a:b], old)
        out.append(dict(file=rel, line=node_line, start=a, end=b, old=old, new=new, what=what,
                        kernel=node_line in kernel_lines or "_kernels" in rel,
                        line_text=source[off[start[0]]:off[start[0] + 1]], col=start[1]))

    for node in ast.walk(tree):
        if id(node) in annotations:
            continue
        if isinstance(node, ast.Compare):
            prev = node.left
            for op, right in zip(node.ops, node.comparators):
                if type(op) in CMP_SWAP:
                    pos = _op_token(tokens, (prev.end_lineno, prev.end_col_offset), CMP_TEXT[type(op)],
                                    (right.lineno, right.col_offset))
                    if pos:
                        add(node.lineno, *pos, CMP_TEXT[type(op)], CMP_SWAP[type(op)], "comparison")
                prev = right
        elif isinstance(node, ast.BinOp) and type(node.op) in BIN_SWAP:
            old, new = BIN_SWAP[type(node.op)]
            pos = _op_token(tokens, (node.left.end_lineno, node.left.end_col_offset), old,
                            (node.right.lineno, node.right.col_offset))
            if pos:
                add(node.lineno, *pos, old, new, "arithmetic")
        elif isinstance(node, ast.BoolOp):
            old, new = ("and", "or") if isinstance(node.op, ast.And) else ("or", "and")
            first = node.values[0]
            second = node.values[1]
            for t in tokens:
                if (t.type == tokenize.NAME and t.string == old
                        and (first.end_lineno, first.end_col_offset) <= t.start < (second.lineno, second.col_offset)):
                    add(node.lineno, t.start, t.end, old, new, "boolean")
                    break
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.Not, ast.USub)):
            word = "not" if isinstance(node.op, ast.Not) else "-"
            start = (node.lineno, node.col_offset)
            for t in tokens:
                if t.start == start and t.string == word:
                    # "not x" -> "x", "-x" -> "x": drop the operator token (and a space after "not")
                    end = (t.end[0], t.end[1] + (1 if word == "not" else 0))
                    add(node.lineno, t.start, end, word + (" " if word == "not" else ""), "", "unary")
                    break
        elif isinstance(node, ast.Constant) and id(node) not in docs:
            v = node.value
            start, end = (node.lineno, node.col_offset), (node.end_lineno, node.end_col_offset)
            text = source[off[start[0]] + start[1]:off[end[0]] + end[1]]
            if isinstance(v, bool):
                add(node.lineno, start, end, text, "False" if v else "True", "constant")
            elif isinstance(v, (int, float)) and not isinstance(v, bool):
                new = "1" if v == 0 else ("2" if v == 1 else f"({text} * 2)")
                add(node.lineno, start, end, text, new, "constant")
    return out


def all_candidates(files=None):
    out = []
    for path in sorted((ROOT / PKG).rglob("*.py")):
        rel = str(path.relative_to(ROOT / PKG))
        if any(p in rel for p in SKIP_PARTS):
            continue
        if files and not any(rel == f or rel.startswith(f.rstrip("/") + "/") for f in files):
            continue
        out.extend(candidates(path, rel))
    return out


def sample(cands, n, per_file, seed):
    """A deterministic sample of n mutants spread over the files (at least ``per_file`` each
    where a file has them, the rest in proportion to the files' candidate counts)."""
    rng = random.Random(seed)
    by_file = {}
    for c in cands:
        by_file.setdefault(c["file"], []).append(c)
    for v in by_file.values():
        rng.shuffle(v)
    chosen = []
    for f, v in by_file.items():
        chosen += v[:per_file]
        del v[:per_file]
    rest = [c for v in by_file.values() for c in v]
    rng.shuffle(rest)
    chosen += rest[:max(0, n - len(chosen))]
    return sorted(chosen, key=lambda c: (c["file"], c["line"], c["start"]))


def relocate(records, cands, commit=None):
    """The mutants of ``records`` (an earlier run's) among the current candidates ``cands``:
    each found by the text of its line (the line nearest its old number, where the text occurs
    more than once), its column and its mutation.  Returns (found, not found)."""
    by_key = {(c["file"], c["start"], c["new"]): c for c in cands}
    texts = {}
    found, gone = [], []
    for r in records:
        text, col = r.get("line_text"), r.get("col")
        if text is None:  # a run before line texts were recorded: its sources from git
            if commit is None:
                raise SystemExit("--rerun: this run's JSON has no line texts; give --rerun-commit")
            old = subprocess.run(["git", "show", f"{commit}:{PKG / r['file']}"], cwd=ROOT, capture_output=True,
                                 text=True, check=True).stdout
            line_start = old.rfind("\n", 0, r["start"]) + 1
            text, col = old[line_start:old.find("\n", r["start"]) + 1], r["start"] - line_start
        if r["file"] not in texts:
            path = ROOT / PKG / r["file"]
            texts[r["file"]] = path.read_text().splitlines(keepends=True) if path.exists() else []
        lines = texts[r["file"]]
        starts = [0]
        for t in lines:
            starts.append(starts[-1] + len(t))
        hits = sorted((abs(i + 1 - r["line"]), i) for i, t in enumerate(lines) if t == text)
        c = next((by_key.get((r["file"], starts[i] + col, r["new"])) for _, i in hits
                  if (r["file"], starts[i] + col, r["new"]) in by_key), None)
        (found if c is not None else gone).append(c if c is not None else r)
    return sorted(found, key=lambda c: (c["file"], c["line"], c["start"])), gone


def copy_tree(dst):
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    for f in files:
        p = dst / f
        p.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / f, p)


def _env(scratch, cache):
    env = dict(os.environ)
    env["PYTHONPATH"] = str(scratch / "src")
    env["NUMBA_CACHE_DIR"] = str(cache)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def coverage_map(scratch, cache, tests=()):
    """{file rel to src/shrm: {line: [test node ids]}}, {test node id: seconds} (of the whole
    suite, or of ``tests``)."""
    rc = scratch / ".coveragerc"
    rc.write_text("[run]\nsource = shrm\ndynamic_context = test_function\n")
    junit = scratch / "durations.xml"
    subprocess.run([sys.executable, "-m", "coverage", "run", f"--rcfile={rc}", "-m", "pytest", "-q",
                    "-p", "no:cacheprovider", f"--junitxml={junit}", *tests], cwd=scratch, env=_env(scratch, cache),
                   check=False, stdout=subprocess.DEVNULL)
    import coverage
    data = coverage.CoverageData(basename=str(scratch / ".coverage"))
    data.read()
    lines = {}
    for fname in data.measured_files():
        p = pathlib.Path(fname)
        try:
            rel = str(p.relative_to(scratch / PKG))
        except ValueError:
            continue
        per = data.contexts_by_lineno(fname)
        # (contexts that are not test functions of the suite, such as hypothesis's own
        # ConjectureRunner.test_function, are dropped: pytest cannot run them)
        lines[rel] = {int(k): sorted({n for n in map(_nodeid, v) if n and (scratch / n.split("::")[0]).exists()})
                      for k, v in per.items()}
    import xml.etree.ElementTree as ET
    durations = {}
    for tc in ET.parse(junit).getroot().iter("testcase"):
        cls = tc.get("classname", "").replace(".", "/")
        durations[f"{cls}.py::{tc.get('name')}"] = float(tc.get("time", 0))
    return lines, durations


def _nodeid(context):
    """A coverage test_function context ("tests.test_x.test_y") as a pytest node id ("" for none)."""
    if not context:
        return ""
    mod, _, func = context.rpartition(".")
    path = mod.replace(".", "/")
    if not path.startswith("tests/"):  # (the tests folder is not a package: the bare module name)
        path = "tests/" + path
    return f"{path}.py::{func}"


def kernel_callers(lines, root):
    """Tests that run the compiled kernels: those executing the lines of shrm/engine.py, and
    the test files that call kernels directly (they import a ``_kernels`` package)."""
    tests = set()
    for v in lines.get("engine.py", {}).values():
        tests.update(v)
    for p in sorted((root / "tests").glob("test_*.py")):
        if "_kernels" in p.read_text():
            tests.add(str(p.relative_to(root)))
    return sorted(tests)


def cli_test_files(root):
    """Test files that run shrm in a subprocess (``-m shrm``): coverage does not see the lines
    those runs execute, so their tests join the selection of every mutant (``--cli-tests``)."""
    out = []
    for p in sorted((root / "tests").glob("test_*.py")):
        text = p.read_text()
        if '"-m", "shrm"' in text or "'-m', 'shrm'" in text:
            out.append(str(p.relative_to(root)))
    return out


def select(m, lines, kernel_tests, durations, extra=()):
    if m["kernel"]:
        tests = kernel_tests
    else:
        per = lines.get(m["file"], {})
        tests = per.get(m["line"], [])
        if not tests and m["line"] in per:
            # run only at import (a default value, a constant, a decorator): no test context;
            # every test that runs code of the file
            tests = sorted({t for v in per.values() for t in v})
    tests = list(tests) + list(extra)
    # pytest takes test functions; parametrized ids are run whole
    tests = sorted(set(t.split("[")[0] for t in tests), key=lambda t: durations.get(t, 1.0))
    return tests


def run_mutant(m, scratch, warm_cache, tests, timeout):
    path = scratch / PKG / m["file"]
    original = path.read_text()
    path.write_text(original[:m["start"]] + m["new"] + original[m["end"]:])
    cache = pathlib.Path(tempfile.mkdtemp(prefix="numba-")) if m["kernel"] or m["file"] in KERNEL_SOURCES else warm_cache
    t0 = time.time()
    try:
        if not tests:
            return "not run", 0.0, ""
        try:
            p = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests],
                               cwd=scratch, env=_env(scratch, cache), capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return "killed (timeout)", time.time() - t0, ""
        failed = [line for line in p.stdout.splitlines() if line.startswith(("FAILED", "ERROR"))]
        text = p.stdout + p.stderr
        if p.returncode in (2, 4) and "ERROR: not found:" not in text:
            # a test module or the package fails to import or collect: the mutant breaks it
            return "killed (collection)", time.time() - t0, ""
        if p.returncode not in (0, 1):  # interrupted, internal or usage error, no tests: the tool's problem
            return f"error (pytest exit {p.returncode})", time.time() - t0, text[-300:]
        return ("killed" if p.returncode == 1 else "survived"), time.time() - t0, (failed[0] if failed else "")
    finally:
        path.write_text(original)
        if cache is not warm_cache:
            shutil.rmtree(cache, ignore_errors=True)


KERNEL_SOURCES = set()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mutants", type=int, default=160)
    ap.add_argument("--per-file", type=int, default=2)
    ap.add_argument("--seed", type=int, default=16)
    ap.add_argument("--files", nargs="*", help="files or folders under src/shrm (default: all)")
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds per mutant")
    ap.add_argument("--jobs", type=int, default=1, help="mutants run at once (each in its own scratch copy)")
    ap.add_argument("--cli-tests", action="store_true",
                    help="add the test files that run shrm in a subprocess to every mutant's selection "
                         "(coverage cannot attribute those runs to tests; slower, fewer false survivors)")
    ap.add_argument("--coverage-map", type=pathlib.Path, metavar="MAP.json",
                    help="reuse the coverage map an earlier run saved (same sources); default: make one")
    ap.add_argument("--list", action="store_true", help="print the sampled mutants and stop")
    ap.add_argument("--coverage-tests", nargs="*", default=(),
                    help="run only these tests for the coverage map (a quick trial; default: the suite)")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "docs" / "mutation-run.md")
    ap.add_argument("--rerun", type=pathlib.Path, metavar="RUN.json",
                    help="run again only the survivors of an earlier run (its JSON), keeping its kills; each "
                         "survivor is found again in the current sources by its line's text (lines may have moved)")
    ap.add_argument("--rerun-commit", metavar="SHA",
                    help="with --rerun, for a JSON without line texts: the commit whose sources the run mutated")
    a = ap.parse_args(argv)
    cands = all_candidates(a.files)
    kept = []
    if a.rerun is not None:  # the earlier run's sample: its kills kept, its survivors found again and run
        earlier = json.loads(a.rerun.read_text())
        kept = [r for r in earlier if r["status"].startswith("killed")]
        chosen, gone = relocate([r for r in earlier if not r["status"].startswith("killed")], cands, a.rerun_commit)
        for r in gone:
            print(f"not found in the current sources (its line changed): {r['file']}:{r['line']} "
                  f"{r['old']!r}->{r['new']!r}", flush=True)
        kept += [dict(r, status="not found (line changed)") for r in gone]
    else:
        chosen = sample(cands, a.mutants, a.per_file, a.seed)
    if a.list:
        for m in chosen:
            print(f"{m['file']}:{m['line']}  {m['what']}: {m['old']!r} -> {m['new']!r}")
        print(f"{len(chosen)} of {len(cands)} candidates")
        return 0
    scratch = pathlib.Path(tempfile.mkdtemp(prefix="shrm-mutate-"))
    copy_tree(scratch)
    sys.path.insert(0, str(scratch / "src"))
    from shrm._numba_cache import kernel_sources
    KERNEL_SOURCES.update(str(p.relative_to(scratch / PKG)) for p in kernel_sources())
    warm = scratch / ".numba-warm"
    t0 = time.time()
    print(f"scratch copy {scratch}; coverage run of the suite ...", flush=True)
    if a.coverage_map is not None and a.coverage_map.exists():
        saved = json.loads(a.coverage_map.read_text())
        lines = {f: {int(k): v for k, v in per.items()} for f, per in saved["lines"].items()}
        durations = saved["durations"]
    else:
        lines, durations = coverage_map(scratch, warm, a.coverage_tests)
        out_map = a.coverage_map or a.out.with_suffix(".coverage.json")
        out_map.write_text(json.dumps({"lines": lines, "durations": durations}))
    kernel_tests = kernel_callers(lines, scratch)
    cli_tests = cli_test_files(scratch) if a.cli_tests else []
    print(f"coverage map in {time.time() - t0:.0f} s; {len(chosen)} mutants of {len(cands)} candidates", flush=True)
    # one scratch copy per job (a mutant is applied in place), each with its own warm cache
    scratches = [scratch] + [pathlib.Path(tempfile.mkdtemp(prefix="shrm-mutate-")) for _ in range(a.jobs - 1)]
    for extra in scratches[1:]:
        copy_tree(extra)
    import queue
    import threading
    free = queue.Queue()
    for sc in scratches:
        free.put(sc)
    results, lock, counter = [], threading.Lock(), [0]

    def work(m):
        sc = free.get()
        try:
            tests = select(m, lines, kernel_tests, durations, cli_tests)
            status, secs, first = run_mutant(m, sc, sc / ".numba-warm", tests, a.timeout)
        finally:
            free.put(sc)
        with lock:
            counter[0] += 1
            results.append(dict(m, status=status, seconds=round(secs, 1), tests=len(tests), first_failure=first))
            with open(a.out.with_suffix(".partial.jsonl"), "a") as f:  # every result at once (a long run may be cut)
                f.write(json.dumps(results[-1]) + "\n")
            print(f"[{counter[0]}/{len(chosen)}] {status:16s} {m['file']}:{m['line']} {m['old']!r}->{m['new']!r} "
                  f"({len(tests)} tests, {secs:.0f} s)", flush=True)

    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(a.jobs) as ex:
        list(ex.map(work, chosen))
    results.sort(key=lambda r: (r["file"], r["line"], r["start"]))
    write_report(a.out, kept + results, len(cands), time.time() - t0, a)
    for sc in scratches:
        shutil.rmtree(sc, ignore_errors=True)
    return 0


def write_report(out, results, n_cands, secs, a):
    errors = [r for r in results if r["status"].startswith("error")]
    results = [r for r in results if not r["status"].startswith("error")]
    killed = sum(r["status"].startswith("killed") for r in results)
    lines = [f"# Mutation run ({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())})", "",
             f"`tools/mutate.py --mutants {a.mutants} --per-file {a.per_file} --seed {a.seed}`: "
             f"{len(results)} mutants sampled from {n_cands} candidates, {secs / 60:.0f} min.", "",
             f"**Score: {killed} / {len(results)} killed = {100 * killed / max(1, len(results)):.1f} %**", "",
             "| file | mutants | killed |", "|---|---|---|"]
    per = {}
    for r in results:
        k = per.setdefault(r["file"], [0, 0])
        k[0] += 1
        k[1] += r["status"].startswith("killed")
    lines += [f"| {f} | {n} | {k} |" for f, (n, k) in sorted(per.items())]
    if errors:
        lines += ["", f"{len(errors)} mutants not scored (the test run itself failed): "
                  + ", ".join(f"`{r['file']}:{r['line']}`" for r in errors)]
    lines += ["", "## Survivors", ""]
    for r in results:
        if not r["status"].startswith("killed"):
            lines.append(f"- `{r['file']}:{r['line']}` {r['what']}: `{r['old']}` -> `{r['new']}` ({r['status']}, "
                         f"{r['tests']} tests)")
    out.write_text("\n".join(lines) + "\n")
    out.with_suffix(".json").write_text(json.dumps(results, indent=1))
    print(f"written {out}")


if __name__ == "__main__":
    sys.exit(main())
