"""Property-based fuzzing (hypothesis) of everything a user hands to shrm: config files (random
TOML documents, mutations of examples/paper.toml, bytes that are not UTF-8), the Python config
mapping, the ``shrm solve`` command line, and the public array API with random shapes, dtypes
and values.  The property everywhere: an answer that is finite (NaN only where a docstring says
so) or a one-line :class:`~shrm.errors.ShrmError`; never another exception, never a NaN or an
infinity in a JSON document.

CI size by default (the file runs in well under a minute); ``SHRM_FUZZ_EXAMPLES=N`` runs N
examples per test instead, e.g. ``SHRM_FUZZ_EXAMPLES=2000 pytest tests/test_fuzz.py
--hypothesis-show-statistics`` for a long run.  The examples are derandomized: a run is
reproducible, and a failure prints the falsifying example (``SHRM_FUZZ_SHRINK=1``: shrunk to a
small one first).
"""
import contextlib
import copy
import io
import json
import math
import os
import re
import tomllib
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, assume, event, given, settings
from hypothesis import strategies as st

import shrm
from conftest import EXAMPLES
from shrm.cli import main
from shrm.errors import ShrmError
from shrm.io.config import _LOAD, _MATERIAL, _MODULE, _TOP

PAPER_TEXT = (EXAMPLES / "paper.toml").read_text()
PAPER = tomllib.loads(PAPER_TEXT)


def fuzz_settings(ci_examples):
    """Settings of one fuzz test: ``ci_examples`` examples, or ``SHRM_FUZZ_EXAMPLES``; a failing
    example is shrunk only with ``SHRM_FUZZ_SHRINK=1`` (shrinking can take minutes)."""
    n = int(os.environ.get("SHRM_FUZZ_EXAMPLES") or ci_examples)
    phases = [Phase.explicit, Phase.reuse, Phase.generate]
    if os.environ.get("SHRM_FUZZ_SHRINK") == "1":
        phases.append(Phase.shrink)
    return settings(max_examples=n, deadline=None, derandomize=True, database=None, phases=phases,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much])


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


def check_error(e):
    """A ShrmError's message: one line that says something."""
    msg = str(e)
    kind = re.sub(r"\S*/\S*", "<file>", msg)  # the path of a config file
    event("ShrmError " + re.sub(r"\[\d+\]", "[i]", re.sub(r"(, got|\(| [-\d.'\[]).*", "", kind))[:48])
    assert msg.strip() and "\n" not in msg and "\r" not in msg, repr(msg)


# --------------------------------------------------------------------------- values
#: floats at the edges: NaN, infinities, zeros, subnormal, tiny, huge, negative
SPECIAL = [math.nan, math.inf, -math.inf, 0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1e-308, 1e-300, 1e-150,
           1e150, 1e300, 1e308, 1.7976931348623157e308, -1.0, -1e-308, -1e308]
KEYS = sorted(_TOP | _MODULE | _MATERIAL | _LOAD) + ["x", "legz", "Modules", ""]

keys = st.one_of(st.sampled_from(KEYS), st.text(max_size=6))
numbers = st.one_of(st.sampled_from(SPECIAL), st.floats(), st.floats(0.2, 3.0), st.integers(-3, 30),
                    st.integers(), st.integers(-2**80, 2**80), st.sampled_from([10**400, -10**400]))
scalars = st.one_of(numbers, st.booleans(), st.text(max_size=8), st.datetimes(), st.dates(), st.times())
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(keys, inner, max_size=4),
                      max_leaves=12)


def maybe(good, bad=values, bad_one_in=4):
    """``good`` mostly, ``bad`` about once in ``bad_one_in`` draws."""
    return st.integers(0, bad_one_in - 1).flatmap(lambda k: bad if k == 0 else good)


lengths = st.floats(0.3, 2.0)
vec3 = st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3)
module_tables = st.fixed_dictionaries({}, optional={
    "L": maybe(lengths), "l": maybe(lengths), "legs": maybe(st.lists(lengths, min_size=3, max_size=3)),
    "rates": maybe(vec3), "mode": maybe(st.integers(0, 9)), "pose_hint": maybe(vec3),
    "type": maybe(st.just("2-UPS/PS+RPS")), "material": maybe(st.dictionaries(st.sampled_from(sorted(_MATERIAL)),
                                                                                 st.floats(1e-8, 1e12))),
    "x": values})
#: documents shaped like the schema, each part sometimes wrong
schema_documents = st.fixed_dictionaries({}, optional={
    "title": maybe(st.text(max_size=20)), "type": maybe(st.just("2-UPS/PS+RPS")), "twist_deg": maybe(st.floats(-360, 360)),
    "material": maybe(st.dictionaries(st.sampled_from(sorted(_MATERIAL)), st.floats(1e-8, 1e12))),
    "load": maybe(st.fixed_dictionaries({}, optional={"force": maybe(vec3), "torque": maybe(vec3)})),
    "modules": maybe(st.lists(module_tables, min_size=1, max_size=4), bad_one_in=8), "junk": values})
random_documents = st.dictionaries(keys, values, max_size=6)


# --------------------------------------------------------------------------- TOML text
def toml_string(s):
    """A TOML basic string (quotes, backslashes and control characters escaped)."""
    return '"' + "".join("\\" + c if c in '"\\' else f"\\u{ord(c):04x}" if ord(c) < 0x20 or ord(c) == 0x7f else c
                         for c in s) + '"'


def toml_key(k):
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else toml_string(k)


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    return v.isoformat()  # datetime, date, time


def toml_document(data):
    """TOML text of a mapping: scalars first, then [tables] and [[arrays of tables]]."""
    plain = [k for k, v in data.items() if not isinstance(v, dict)
             and not (isinstance(v, list) and v and all(isinstance(x, dict) for x in v))]
    lines = [f"{toml_key(k)} = {toml_value(data[k])}" for k in plain]
    for k, v in data.items():
        if k in plain:
            continue
        for table in ([v] if isinstance(v, dict) else v):
            lines += ["", f"[{toml_key(k)}]" if isinstance(v, dict) else f"[[{toml_key(k)}]]"]
            lines += [f"{toml_key(kk)} = {toml_value(vv)}" for kk, vv in table.items()]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- mutations of the paper's config
def _paths(node, prefix=()):
    yield prefix
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in items:
        yield from _paths(v, prefix + (k,))


def _at(data, path):
    for k in path:
        data = data[k]
    return data


def _retype(v, k):
    """``v`` as a value of another TOML type (the ``k``-th choice for a number)."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return [str(v), [v], v != 0, {"v": v}, int(v) if math.isfinite(v) else 0][k]
    if isinstance(v, list):
        return v[0] if v else "[]"
    if isinstance(v, dict):
        return list(v.values())
    return 1.0


def _scale(v, factor):
    if isinstance(v, bool) or isinstance(v, str):
        return v
    if isinstance(v, (int, float)):
        return v * factor if abs(v) < 2**1000 else v
    if isinstance(v, list):
        return [_scale(x, factor) for x in v]
    if isinstance(v, dict):
        return {k: _scale(x, factor) for k, x in v.items()}
    return v


LENGTH_KEYS = ("L", "l", "legs", "rates")
OPS = ["drop", "replace", "retype", "scale", "special", "add_key", "scale_lengths", "modules", "mode"]


@st.composite
def paper_mutations(draw, max_ops=3):
    data = copy.deepcopy(PAPER)
    for _ in range(draw(st.integers(1, max_ops))):
        op = draw(st.sampled_from(OPS))
        paths = [p for p in _paths(data) if p]
        path = draw(st.sampled_from(paths)) if paths else ()
        parent, key = (_at(data, path[:-1]), path[-1]) if path else (None, None)
        if op == "drop" and parent is not None:
            del parent[key]
        elif op == "replace" and parent is not None:
            parent[key] = draw(values)
        elif op == "retype" and parent is not None:
            parent[key] = _retype(parent[key], draw(st.integers(0, 4)))
        elif op == "scale" and parent is not None:
            sign = draw(st.sampled_from([1.0, 1.0, -1.0, 0.0]))
            parent[key] = _scale(parent[key], sign * 10.0 ** draw(st.integers(-300, 300)))
        elif op == "special" and parent is not None and isinstance(parent[key], (int, float)):
            parent[key] = draw(st.sampled_from(SPECIAL))
        elif op == "add_key" and isinstance(_at(data, path), dict):
            _at(data, path)[draw(keys)] = draw(values)
        elif op == "scale_lengths" and isinstance(data.get("modules"), list):
            # the whole arm (sizes, legs, rates) by one factor: a valid arm of another size
            factor = 10.0 ** draw(st.integers(-300, 300))
            for m in data["modules"]:
                if isinstance(m, dict):
                    m.update({k: _scale(m[k], factor) for k in LENGTH_KEYS if k in m})
        elif op == "modules" and isinstance(data.get("modules"), list) and data["modules"]:
            mods = data["modules"]
            data["modules"] = mods[:draw(st.integers(0, len(mods)))] + [
                copy.deepcopy(draw(st.sampled_from(mods))) for _ in range(draw(st.integers(0, 3)))]
        elif op == "mode" and isinstance(data.get("modules"), list) and data["modules"]:
            m = draw(st.sampled_from(data["modules"]))
            if isinstance(m, dict):
                m.update(draw(st.sampled_from([{"mode": draw(st.integers(0, 12))}, {"pose_hint": draw(vec3)},
                                               {"mode": draw(st.integers(-1, 2**70))}])))
    return data


# --------------------------------------------------------------------------- documents as bytes
@st.composite
def text_edits(draw, text):
    """``text`` with a few characters deleted, inserted or replaced (mostly invalid TOML)."""
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(text)))
        j = min(len(text), i + draw(st.integers(0, 4)))
        text = text[:i] + draw(st.text(alphabet=st.sampled_from('[]{}="\'.,#\n=0123456789e+-x \\'), max_size=3)) + text[j:]
    return text


@st.composite
def config_bytes(draw, documents):
    """The bytes of a config file: a document as UTF-8 TOML text, sometimes edited, with a
    byte-order mark, in another encoding, or random bytes."""
    form = draw(st.sampled_from(["utf8"] * 6 + ["edited", "bom", "utf16", "latin1", "binary", "nul"]))
    if form == "binary":
        return draw(st.binary(max_size=200))
    text = toml_document(draw(documents))
    if form == "edited":
        text = draw(text_edits(text))
    if form == "nul":
        text = text.replace("=", "=\x00", 1)
    if form == "utf16":
        return text.encode("utf-16")
    if form == "latin1":
        return (text + '# caf\xe9\n').encode("latin-1", errors="replace")
    raw = text.encode("utf-8", errors="surrogatepass")
    return b"\xef\xbb\xbf" + raw if form == "bom" else raw


any_document = st.one_of(paper_mutations(), schema_documents, random_documents)


def check_config(cfg):
    """What a returned ArmConfig holds: plain finite floats, positive sizes and material."""
    event("config returned")
    assert isinstance(cfg, shrm.ArmConfig) and cfg.n >= 1
    for x in (cfg.twist_deg, *cfg.force, *cfg.torque, *cfg.material.values()):
        assert type(x) is float and math.isfinite(x)
    for m in cfg.modules:
        for x in (m.L, m.l, *m.legs, *m.rates, *(m.pose_hint or ()), *m.material.values()):
            assert type(x) is float and math.isfinite(x)
        assert min(m.L, m.l, *m.legs, *m.material.values()) > 0
        assert m.mode is None or (type(m.mode) is int and m.mode >= 0)


# --------------------------------------------------------------------------- (a) config files and mappings
@fuzz_settings(300)
@given(raw=config_bytes(any_document))
def test_fuzz_load_config(workdir, raw):
    p = workdir / "config.toml"
    p.write_bytes(raw)
    try:
        cfg = shrm.load_config(p)
    except ShrmError as e:
        check_error(e)
    else:
        check_config(cfg)


def _pythonize(v, draw):
    """``v`` with lists as tuples or numpy arrays and numbers as numpy scalars or 0-d arrays, at random."""
    if isinstance(v, dict):
        return {k: _pythonize(x, draw) for k, x in v.items()}
    if isinstance(v, list):
        items = [_pythonize(x, draw) for x in v]
        form = draw(st.sampled_from(["list", "tuple", "array", "array", "object_array"]))
        if form == "tuple":
            return tuple(items)
        if form.endswith("array"):
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                try:
                    return np.array(items, dtype=object if form == "object_array" else None)
                except (ValueError, TypeError, OverflowError):
                    return items
        return items
    if isinstance(v, float):
        with np.errstate(all="ignore"):
            return draw(st.sampled_from([v, np.float64(v), np.float32(v), np.array(v), np.longdouble(v)]))
    if isinstance(v, int) and not isinstance(v, bool) and -2**63 <= v < 2**63:
        return draw(st.sampled_from([v, np.int64(v), np.array(v)]))
    return v


@fuzz_settings(300)
@given(data=st.data(), doc=any_document)
def test_fuzz_parse_config_python_values(data, doc):
    doc = _pythonize(doc, data.draw)
    try:
        cfg = shrm.parse_config(doc)
    except ShrmError as e:
        check_error(e)
    else:
        check_config(cfg)


# --------------------------------------------------------------------------- (b) the command line
def run_cli(argv):
    """``shrm.cli.main(argv)`` in-process: (how, code, stdout, stderr), how "return" or "exit"."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            how, code = "return", main(argv)
        except SystemExit as e:
            how, code = "exit", e.code
    return how, code, out.getvalue(), err.getvalue()


def _no_constant(name):
    raise AssertionError(f"JSON document holds {name}")


def check_cli(how, code, out, err, *, json_doc, config=None):
    """The contract of ``shrm solve``: 0 with a document, or 2 with one line on stderr."""
    assert code in (0, 2), (how, code, err)
    event(f"{how} {code}")
    if code == 2:
        assert err.startswith("shrm: error: ") and err.endswith("\n") and err.count("\n") == 1, err
        assert not err.startswith("shrm: error: internal error"), err
        assert out == "" or how == "exit", out
        return
    if how == "exit":  # --help
        assert out.startswith("usage: ")
        return
    assert "Traceback" not in err
    if json_doc:
        doc = json.loads(out, parse_constant=_no_constant)
        assert isinstance(doc, dict) and len(doc["modules"]) == shrm.load_config(config).n
    else:
        title = shrm.load_config(config).title
        assert out.strip() and not re.search(r"(?i)\b(nan|inf|infinity)\b", out.replace(title, "")), out


cli_documents = st.one_of(paper_mutations(max_ops=2), paper_mutations(max_ops=1), schema_documents)



@fuzz_settings(60)
@given(raw=config_bytes(cli_documents), json_doc=st.booleans(), certify=st.integers(0, 9))
def test_fuzz_cli_solve(workdir, raw, json_doc, certify):
    p = workdir / "cli.toml"
    p.write_bytes(raw)
    argv = ["solve", str(p)] + ["--json"] * json_doc + ["--certify"] * (certify == 0)
    check_cli(*run_cli(argv), json_doc=json_doc, config=p)


tol_texts = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "0", "-0", "1e-400", "1e309", "5e-324", "1e308", "1e-308", "0x10", "1_0",
                     " 1e-6 ", "", "-", "--", "1e-10", "+1e-3", "infinity", "NaN", "1e", "\x00", "١"]),
    st.floats().map(repr), st.floats(1e-14, 1e-2).map(repr), st.text(max_size=8))
other_args = st.lists(st.sampled_from(["--json", "--certify", "--tol", "-h", "--bogus", "extra.toml", "--"]),
                      max_size=2)


@fuzz_settings(60)
@given(tol=tol_texts, form=st.sampled_from(["split", "equals"]), extra=other_args,
       doc=st.sampled_from([PAPER_TEXT, PAPER_TEXT.replace("[[modules]]", "", 3)]))
def test_fuzz_cli_options(workdir, tol, form, extra, doc):
    p = workdir / "options.toml"
    p.write_text(doc)
    argv = ["solve", str(p)] + (["--tol", tol] if form == "split" else [f"--tol={tol}"]) + extra
    json_doc = "--json" in extra
    check_cli(*run_cli(argv), json_doc=json_doc, config=p)


# --------------------------------------------------------------------------- (c) the public array API
batch_shapes = st.lists(st.integers(0, 3), max_size=2).map(tuple)
FORMS = ["float64"] * 8 + ["float32", "float16", "longdouble", "int", "pyint", "complex0", "complex", "object",
                           "object_junk", "bool", "str", "list", "tuple", "ragged", "scalar", "junk", "fortran",
                           "reversed", "broadcast"]
JUNK = [None, "abc", "1.0", {"a": 1}, b"\x00", [], [[1.0], [1.0, 2.0]], object]


class Arg:
    """One generated argument: the value passed and what the oracle needs to know of it."""

    def __init__(self, value, floats, imaginary=False):
        self.value = value          # what the function gets
        self.floats = floats        # the float64 array it was made from
        self.imaginary = imaginary  # a complex value with a non-zero imaginary part


def _entry(good):
    return st.sampled_from(["good"] * 6 + ["special", "any"]).flatmap(
        lambda k: good if k == "good" else st.sampled_from(SPECIAL) if k == "special" else st.floats())


@st.composite
def array_args(draw, batch, tail, good):
    """An argument of shape batch + tail (sometimes another shape) of entries mostly from
    ``good``, in one of FORMS (dtypes, containers, memory layouts)."""
    if draw(st.integers(0, 11)) == 0:
        batch = draw(batch_shapes)
    if tail and draw(st.integers(0, 11)) == 0:
        tail = tail[:-1] + (draw(st.sampled_from([0, 1, 2, 4])),)
    shape = batch + tail
    n = math.prod(shape)
    a = np.array(draw(st.lists(_entry(good), min_size=n, max_size=n)), dtype=float).reshape(shape)
    form = draw(st.sampled_from(FORMS))
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        value = _form(a, form, draw)
    return Arg(value, a, imaginary=form == "complex" and a.size > 0)


def _form(a, form, draw):
    if form in ("float32", "float16", "longdouble"):
        return a.astype(getattr(np, form))
    if form == "int":
        return np.nan_to_num(a, nan=0.0, posinf=2**62, neginf=-2**62).clip(-2**62, 2**62).astype(np.int64)
    if form == "pyint":
        big = draw(st.sampled_from([1, 2**64, 10**400]))
        return [int(x) * big if math.isfinite(x) else 0 for x in a.ravel()] if a.ndim == 1 else a.tolist()
    if form == "complex0":
        return a.astype(complex)
    if form == "complex":
        return a + 1j * draw(st.sampled_from([1.0, 1e-300, -2.0]))
    if form in ("object", "object_junk"):
        o = a.astype(object)
        if form == "object_junk" and o.size:
            o.flat[draw(st.integers(0, o.size - 1))] = draw(st.sampled_from(JUNK))
        return o
    if form == "bool":
        return a != 0
    if form == "str":
        return a.astype(str)
    if form == "list":
        return a.tolist()
    if form == "tuple":
        return tuple(map(tuple, a)) if a.ndim == 2 else tuple(a.tolist()) if a.ndim == 1 else a.tolist()
    if form == "ragged":
        rows = a.tolist()
        return rows[:1] + [rows[-1][:-1]] if a.ndim >= 2 and a.shape[0] and a.shape[-1] else rows
    if form == "scalar":
        return float(a.flat[0]) if a.size else 1.0
    if form == "junk":
        return draw(st.sampled_from(JUNK))
    if form == "fortran":
        return np.asfortranarray(a)
    if form == "reversed":
        return a[..., ::-1] if a.ndim else a
    if form == "broadcast":
        return np.broadcast_to(a, (2,) + a.shape)
    return a


@st.composite
def scales(draw):
    """A length scale 10**k (m): 1 mostly, down to 1e-300 and up to 1e300 at times."""
    return 10.0 ** draw(st.sampled_from([0] * 6 + [-300, -150, -20, -3, 3, 20, 150, 300]))


def sizes(scale):
    return st.floats(0.3, 2.0).map(lambda x: x * scale)


def poses_entries(scale):
    """Entries of poses (Z, beta, lambda) in random order: Z in (0.3, 2) * scale, angles in +-1.4 rad."""
    return st.one_of(sizes(scale), st.floats(-1.4, 1.4))


def options(**choices):
    """Some of the keyword options, each a good value or junk."""
    return st.fixed_dictionaries({}, optional={k: st.one_of(st.just(v), st.sampled_from(SPECIAL), st.sampled_from(JUNK))
                                               for k, v in choices.items()})


def call(f, *args, **kw):
    """``f(*args, **kw)``: the result, or None after a checked ShrmError.  A complex input with
    an imaginary part must not be taken as its real part (a real one may)."""
    imaginary = [k for k, a in [*enumerate(args), *kw.items()] if isinstance(a, Arg) and a.imaginary]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error" if imaginary else "ignore", np.exceptions.ComplexWarning)
            out = f(*[a.value if isinstance(a, Arg) else a for a in args],
                    **{k: a.value if isinstance(a, Arg) else a for k, a in kw.items()})
    except ShrmError as e:
        check_error(e)
        return None
    except np.exceptions.ComplexWarning:
        raise AssertionError(f"{f.__name__}: complex arguments {imaginary} cast to float "
                             "(imaginary part dropped)") from None
    event("returned")
    assert not imaginary, f"{f.__name__}: complex arguments {imaginary} taken without their imaginary parts"
    return out


def all_finite(*arrays):
    return all(np.isfinite(np.asarray(a)).all() for a in arrays)  # (complex roots: both parts)


ENGINES = st.sampled_from([None, None, "numpy", "numba", "auto", "bogus", 3])



@fuzz_settings(150)
@given(data=st.data(), scale=scales(), batch=batch_shapes, engine=ENGINES,
       kw=options(tol=1e-10, imag_tol=1e-4, dedupe_tol=1e-7, max_iter=30))
def test_fuzz_module_fk_all(data, scale, batch, engine, kw):
    L, l = (data.draw(array_args(batch, (), sizes(scale))) for _ in range(2))
    legs = data.draw(array_args(batch, (3,), sizes(scale)))
    r = call(shrm.module_fk_all, L, l, legs, engine=engine, **kw)
    if r is None:
        return
    shape = np.broadcast_shapes(np.shape(L.value), np.shape(l.value), np.shape(legs.value)[:-1])
    assert r.roots.shape == shape + (24,) and r.poses.shape == shape + (24, 3) and r.valid.shape == shape + (24,)
    # documented: the poses and residuals of the slots without a mode are NaN, of the modes finite
    assert all_finite(r.poses[r.valid], r.residual[r.valid]), "a mode with a non-finite pose or residual"
    assert np.isnan(r.poses[~r.valid]).all() and np.isnan(r.residual[~r.valid]).all()
    assert all_finite(r.roots), "non-finite roots"



@fuzz_settings(150)
@given(data=st.data(), scale=scales(), batch=batch_shapes, engine=ENGINES,
       kw=options(tol=1e-10, max_iter=20, max_step=0.2, sing_tol=1e-8))
def test_fuzz_module_fk_track(data, scale, batch, engine, kw):
    L, l = (data.draw(array_args(batch, (), sizes(scale))) for _ in range(2))
    legs = data.draw(array_args(batch, (3,), sizes(scale)))
    start = data.draw(array_args(batch, (3,), poses_entries(scale)))
    r = call(shrm.module_fk_track, L, l, legs, start, engine=engine, **kw)
    if r is None:
        return
    c = np.asarray(r.converged)
    assert c.dtype == bool and r.poses.shape == c.shape + (3,)
    assert all_finite(r.poses[c], r.residual[c], r.sigma_min[c]), "a converged pose that is not finite"
    # documented: a non-finite start does not converge
    start_finite = np.broadcast_to(np.isfinite(np.asarray(start.value, dtype=float)).all(-1), c.shape)
    assert not c[~start_finite].any()



@fuzz_settings(150)
@given(data=st.data(), scale=scales(), batch=batch_shapes)
def test_fuzz_module_ik(data, scale, batch):
    L, l = (data.draw(array_args(batch, (), sizes(scale))) for _ in range(2))
    poses = data.draw(array_args(batch, (3,), poses_entries(scale)))
    legs = call(shrm.module_ik, L, l, poses)
    if legs is None:
        return
    p = np.asarray(poses.value, dtype=float)
    assert legs.shape == np.broadcast_shapes(np.shape(L.value), np.shape(l.value), p.shape[:-1]) + (3,)
    rows = np.broadcast_to(p, legs.shape)
    finite = np.isfinite(rows).all(-1)
    assert all_finite(legs[finite]) and (legs[finite] >= 0).all(), "finite poses with non-finite legs"
    # documented: a NaN pose gives NaN legs (leg 2 does not depend on lambda: a pose with only
    # lambda NaN has a finite r2)
    assert np.isnan(legs[np.isnan(rows).all(-1)]).all()
    assert not np.isfinite(legs[np.isnan(rows).any(-1)]).all(-1).any()


TWISTS = st.one_of(st.floats(-7.0, 7.0), st.sampled_from(SPECIAL), st.sampled_from(JUNK), st.just(np.float32(1.0)),
                   st.just(np.array(1.0)), st.just(np.array([1.0, 2.0])))


@st.composite
def arms(draw, scale):
    """(batch, n, L, l, legs, poses) of an arm: poses mostly valid, legs their IK."""
    batch, n = draw(batch_shapes), draw(st.integers(1, 4))
    L = draw(array_args(batch + (n,), (), sizes(scale)))
    l = draw(array_args(batch + (n,), (), sizes(scale)))
    poses = draw(array_args(batch + (n,), (3,), poses_entries(scale)))
    with np.errstate(all="ignore"):
        try:
            ik = shrm.module_ik(L.floats, l.floats, poses.floats) if draw(st.booleans()) else None
        except ShrmError:
            ik = None
    legs = Arg(ik, ik) if ik is not None else draw(array_args(batch + (n,), (3,), sizes(scale)))
    return batch, n, L, l, legs, poses



@fuzz_settings(150)
@given(data=st.data(), scale=scales(), twist=TWISTS, engine=ENGINES)
def test_fuzz_arm_fk(data, scale, twist, engine):
    batch, n = data.draw(batch_shapes), data.draw(st.integers(1, 5))
    poses = data.draw(array_args(batch + (n,), (3,), poses_entries(scale)))
    r = call(shrm.arm_fk, poses, twist, engine=engine)
    if r is None:
        return
    # NaN is a missing pose (documented: NaN frames); arms of finite poses have finite frames
    p = np.asarray(poses.value if isinstance(poses, Arg) else poses, dtype=float)
    fin = np.isfinite(p).all((-1, -2))
    assert np.isfinite(r.platform2world[fin]).all() and np.isfinite(r.base2world[fin]).all(), "non-finite frames"



@fuzz_settings(150)
@given(data=st.data(), scale=scales(), twist=TWISTS, engine=ENGINES, kw=options(cond_max=1e10))
def test_fuzz_arm_velocity(data, scale, twist, engine, kw):
    batch, n, L, l, _, poses = data.draw(arms(scale))
    rates = data.draw(array_args(batch + (n,), (3,), st.floats(-1.0, 1.0).map(lambda x: x * scale)))
    r = call(shrm.arm_velocity, L, l, poses, rates, twist, engine=engine, **kw)
    if r is None:
        return
    assert all_finite(r.module_twists, r.end_twist, r.cond), "non-finite velocities"



@fuzz_settings(150)
@given(data=st.data(), scale=scales(), twist=TWISTS, engine=ENGINES, kw=options(cond_max=1e10),
       load=st.sampled_from([0, 0, 0, 3, -3, 150, 300]))
def test_fuzz_arm_statics(data, scale, twist, engine, kw, load):
    batch, n, L, l, legs, poses = data.draw(arms(scale))
    wrench = data.draw(array_args(batch, (6,), st.floats(-100.0, 100.0).map(lambda x: x * 10.0 ** load)))
    material = {k: data.draw(array_args(batch + (n,), (), st.floats(0.5, 2.0).map(lambda x: x * v)))
                for k, v in (("E", 2.11e11), ("S", 0.0013), ("EI", 26502.0)) if data.draw(st.booleans())}
    r = call(shrm.arm_statics, L, l, legs, poses, wrench, twist, engine=engine, **material, **kw)
    if r is None:
        return
    assert all_finite(r.G, r.spring_stiffness, r.forces, r.deflections, r.compliance, r.stiffness,
                      r.deformation, r.cond), "non-finite statics"


@st.composite
def regular_modules(draw):
    """(L, l, legs) of a module: one of the paper's, or the IK of a random pose (from a seed:
    generic modules, not hypothesis' favourite edges, which are symmetric)."""
    if draw(st.booleans()):
        m = draw(st.sampled_from(PAPER["modules"]))
        return m["L"], m["l"], m["legs"]
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    L = rng.uniform(0.3, 2.0)
    l, Z = L * rng.uniform(0.3, 1.2), L * rng.uniform(0.6, 1.6)
    return L, l, shrm.module_ik(L, l, [Z, rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7)]).tolist()



@fuzz_settings(100)
@given(module=regular_modules(), k=st.integers(-300, 300), engine=st.sampled_from(["numba", "numpy"]))
def test_fuzz_modes_do_not_depend_on_the_unit_of_length(module, k, engine):
    # a module 10**k times as large has the same modes, Z 10**k times as large, and the tracker
    # converges at them as at size 1: no tolerance or intermediate quantity may depend on the
    # size in metres
    L, l, legs = module
    s, unit = 10.0 ** k, np.array([10.0 ** k, 1.0, 1.0])
    ref = shrm.module_fk_all(L, l, legs, engine=engine)
    assume(bool(ref.count_certain))
    poses, _ = ref.modes()
    r = call(shrm.module_fk_all, s * L, s * l, [s * x for x in legs], engine=engine)
    assert r is not None
    got, _ = r.modes()
    event(f"{len(poses)} modes")
    assert len(got) == len(poses), f"{len(got)} modes at 1e{k} m, {len(poses)} at 1 m"
    np.testing.assert_allclose(got / unit, poses, rtol=1e-6, atol=1e-6)
    m = len(poses)
    L, l, legs = np.full(m, L), np.full(m, l), np.tile(legs, (m, 1))
    converged = shrm.module_fk_track(L, l, legs, poses, engine=engine).converged
    track = call(shrm.module_fk_track, s * L, s * l, s * legs, poses * unit, engine=engine)
    assert track is not None and (track.converged == converged).all(), "the tracker converges otherwise"
