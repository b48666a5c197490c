"""Every public callable documents itself (python-control's docstrings test, adapted).

For each name in ``shrm.__all__``:
- a function has numpydoc ``Parameters`` and ``Returns`` sections (``Parameters`` may be absent
  only when it takes no parameter); every parameter of its signature is documented there;
  every array-like parameter states its shape, and every parameter states its unit or its kind
  (a unit in parentheses such as (m), (rad), (m/s), (N), "pure number" or "1", or a non-array
  kind: bool, int, str, callable, a set of choices, an object type);
- a class (a result or config type) documents every field in its docstring.
"""
import dataclasses
import inspect
import re

import pytest

import shrm

#: a unit or kind in a parameter's entry
UNIT = re.compile(r"\((?:[^()]*\b(?:m|rad|s|N|Pa|m/s|rad/s|N m|m\^2|m\*\*2|N m\^2|1|deg)\b[^()]*)\)"
                  r"|pure number|dimensionless|\bbool\b|\bint\b|\bstr\b|callable|\{|ModuleType|Arm\b|ArmConfig"
                  r"|Result|ArmFrames|path|mapping|dict|sequence of|tuple of|\bfloat\b")
ARRAY = re.compile(r"array|ndarray")


def _public():
    out = []
    for name in shrm.__all__:
        obj = getattr(shrm, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            out.append((name, obj))
    return out


def _sections(doc):
    """numpydoc sections of a docstring: {title: text}."""
    doc = inspect.cleandoc(doc)
    parts = re.split(r"\n(\w[\w ]*)\n-{3,}\n", "\n" + doc)
    return {parts[i].strip(): parts[i + 1] for i in range(1, len(parts) - 1, 2)}


def _entries(text):
    """Parameter entries of a numpydoc section: {name: its header and description}."""
    out = {}
    current = None
    for line in text.splitlines():
        m = re.match(r"^(\**[A-Za-z_][\w, *]*?)\s*:\s*(.*)$", line) if not line.startswith(" ") else None
        if m:
            names = [n.strip().lstrip("*") for n in m.group(1).split(",")]
            current = names
            for n in names:
                out[n] = m.group(2)
        elif current is not None:
            for n in current:
                out[n] += " " + line.strip()
    return out


FUNCTIONS = [(n, o) for n, o in _public() if inspect.isfunction(o)]
CLASSES = [(n, o) for n, o in _public() if inspect.isclass(o) and dataclasses.is_dataclass(o)]


@pytest.mark.parametrize("name,fn", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_function_documents_parameters_and_returns(name, fn):
    doc = fn.__doc__ or ""
    sec = _sections(doc)
    params = [p for p in inspect.signature(fn).parameters.values()
              if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    assert "Returns" in sec or "Yields" in sec, f"{name}: no Returns section"
    if not params:
        return
    assert "Parameters" in sec, f"{name}: no Parameters section"
    entries = _entries(sec["Parameters"])
    for p in params:
        assert p.name in entries, f"{name}: parameter {p.name!r} not documented"
        text = entries[p.name]
        if ARRAY.search(text):
            assert "shape" in text, f"{name}: parameter {p.name!r} is an array without a shape"
        assert UNIT.search(text), f"{name}: parameter {p.name!r} states no unit or kind: {text!r}"


@pytest.mark.parametrize("name,cls", CLASSES, ids=[n for n, _ in CLASSES])
def test_class_documents_fields(name, cls):
    doc = cls.__doc__ or ""
    for f in dataclasses.fields(cls):
        assert re.search(rf"\b{re.escape(f.name)}\b", doc), f"{name}: field {f.name!r} not documented"


def test_the_checks_can_fail():
    def undocumented(x, y=1):
        """Does things.

        Parameters
        ----------
        x : array-like, shape (3,)
            A length (m).

        Returns
        -------
        None
        """

    def no_shape(x):
        """Does things.

        Parameters
        ----------
        x : array-like
            A length (m).

        Returns
        -------
        None
        """

    with pytest.raises(AssertionError, match="'y' not documented"):
        test_function_documents_parameters_and_returns("undocumented", undocumented)
    with pytest.raises(AssertionError, match="without a shape"):
        test_function_documents_parameters_and_returns("no_shape", no_shape)
