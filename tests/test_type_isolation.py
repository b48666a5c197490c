"""A module type is a folder: outside ``src/shrm/modules/`` no file of the package imports
a type's folder or names a concrete type (its folder, its class, its registry name), except the
one file of documented convenience entries, ``src/shrm/__init__.py``; and no ``isinstance`` on a
concrete type anywhere in the package.

The concrete types are read from the registry, so a type added later is covered by this test."""
import pathlib
import re

import pytest

import shrm
from shrm.modules import MODULE_TYPES

PACKAGE = pathlib.Path(shrm.__file__).resolve().parent
MODULES = PACKAGE / "modules"
#: The one file that may name the types (shrm.module_fk_all(L, l, legs) and the like).
CONVENIENCE = PACKAGE / "__init__.py"


def _types():
    out = []
    for name, cls in MODULE_TYPES.items():
        folder = pathlib.Path(__import__(cls.__module__, fromlist=["_"]).__file__).resolve().parent
        if MODULES not in folder.parents:  # a type registered by a test (tests/toytype)
            continue
        out.append((name, cls.__name__, folder.relative_to(MODULES).parts[0]))
    return out


def _patterns(types):
    pats = []
    for name, cls, folder in types:
        pats.append(re.compile(r"modules[./]%s\b" % re.escape(folder)))
        pats.append(re.compile(r"\b%s\b" % re.escape(cls)))
        pats.append(re.compile(re.escape(name)))
    return pats


def _outside_files():
    for p in sorted(PACKAGE.rglob("*.py")):
        if p != CONVENIENCE and MODULES not in p.parents:
            yield p


def test_registry_knows_the_package_types():
    assert len(_types()) >= 2


def test_no_file_outside_a_types_folder_names_a_type():
    pats = _patterns(_types())
    found = []
    for p in _outside_files():
        text = p.read_text()
        for pat in pats:
            for m in pat.finditer(text):
                found.append(f"{p.relative_to(PACKAGE)}:{text[:m.start()].count(chr(10)) + 1}: {m.group(0)}")
    assert found == []


@pytest.mark.parametrize("bad", ["from .modules.{folder}.module import X\n",
                                 "x = isinstance(m, {cls})\n", "name = '{name}'\n"])
def test_the_check_finds_a_type_named(tmp_path, bad):
    name, cls, folder = _types()[0]
    text = bad.format(name=name, cls=cls, folder=folder)
    assert any(p.search(text) for p in _patterns(_types()))


def test_no_isinstance_on_a_concrete_type():
    classes = [cls for _, cls, _ in _types()]
    pat = re.compile(r"isinstance\([^)]*\b(%s)\b" % "|".join(map(re.escape, classes)))
    found = [str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py") if pat.search(p.read_text())]
    assert found == []
