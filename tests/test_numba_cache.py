"""The numba cache guard (shrm/_numba_cache.py): stale kernel caches are deleted when any source a
kernel may depend on changes, and kept otherwise."""
import pathlib

from shrm import _numba_cache


def _tree(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "__pycache__").mkdir(parents=True)
    (pkg / "sub" / "__pycache__").mkdir(parents=True)
    (pkg / "viz").mkdir()
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    (pkg / "viz" / "plot.py").write_text("z = 3\n")
    return pkg


def _cache_files(pkg):
    return sorted(p.name for p in pkg.rglob("*.nb[ic]"))


def _guard(monkeypatch, pkg):
    monkeypatch.setattr(_numba_cache, "PACKAGE", pkg)
    monkeypatch.setattr(_numba_cache, "_done", False)
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    _numba_cache.guard()


def _touch_cache(pkg):
    (pkg / "sub" / "__pycache__" / "b.k-1.py311.nbi").write_text("index")
    (pkg / "sub" / "__pycache__" / "b.k-1.py311.1.nbc").write_text("code")


def test_guard_deletes_caches_only_when_a_kernel_source_changed(tmp_path, monkeypatch):
    pkg = _tree(tmp_path)
    _touch_cache(pkg)
    _guard(monkeypatch, pkg)  # no stamp yet: caches of unknown provenance are dropped
    assert _cache_files(pkg) == []
    stamp = pkg / "__pycache__" / "numba-sources.sha256"
    assert stamp.read_text().strip() == _numba_cache.sources_digest()
    _touch_cache(pkg)
    _guard(monkeypatch, pkg)  # nothing changed: the caches stay
    assert len(_cache_files(pkg)) == 2
    (pkg / "viz" / "plot.py").write_text("z = 4\n")  # not a kernel source: the caches stay
    _guard(monkeypatch, pkg)
    assert len(_cache_files(pkg)) == 2
    (pkg / "a.py").write_text("x = 2\n")  # another file than the kernel's own: dropped
    _guard(monkeypatch, pkg)
    assert _cache_files(pkg) == []


def test_guard_runs_once_per_process(tmp_path, monkeypatch):
    pkg = _tree(tmp_path)
    _guard(monkeypatch, pkg)
    _touch_cache(pkg)
    (pkg / "a.py").write_text("x = 5\n")
    _numba_cache.guard()  # already done in this process
    assert len(_cache_files(pkg)) == 2


def test_kernel_sources_are_the_packages_own():
    names = {str(p.relative_to(_numba_cache.PACKAGE)) for p in _numba_cache.kernel_sources()}
    assert "tolerances.py" in names and "modules/ups_ps_rps/ik.py" in names
    assert "modules/ups_ps_rps/_kernels/modes.py" in names
    assert not any(n.startswith(("viz/", "verify/", "io/")) for n in names)
    assert all(pathlib.Path(_numba_cache.PACKAGE, n).is_file() for n in names)


def test_guard_cleans_numba_cache_dir_too(tmp_path, monkeypatch):
    pkg = _tree(tmp_path / "src")
    cache = tmp_path / "cache"
    sub = cache / _numba_cache.numba_cache_subdir(pkg / "sub")
    sub.mkdir(parents=True)
    (sub / "b.k-1.py311.nbi").write_text("index")
    other = cache / "elsewhere_0123"  # another project's cache: untouched
    other.mkdir()
    (other / "x.f-1.py311.nbi").write_text("index")
    monkeypatch.setattr(_numba_cache, "PACKAGE", pkg)
    monkeypatch.setattr(_numba_cache, "_done", False)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(cache))
    _numba_cache.guard()
    assert not list(sub.glob("*.nbi")) and list(other.glob("*.nbi"))
    (sub / "b.k-1.py311.nbi").write_text("index")
    monkeypatch.setattr(_numba_cache, "_done", False)
    _numba_cache.guard()  # unchanged sources: kept
    assert list(sub.glob("*.nbi"))


def test_every_compiled_function_is_cached_on_disk():
    """Every numba function in shrm's kernel modules (the shared arithmetic compiled by
    numerics/_kernels/bind.py included) has numba's disk cache: a new process loads the machine
    code instead of compiling it again (about a minute for the whole set)."""
    import importlib
    import pkgutil

    import pytest
    pytest.importorskip("numba")
    from numba.core.dispatcher import Dispatcher
    import shrm
    found = {}
    for info in pkgutil.walk_packages(shrm.__path__, "shrm."):
        if "_kernels" not in info.name:
            continue
        mod = importlib.import_module(info.name)
        for name, obj in vars(mod).items():
            if isinstance(obj, Dispatcher):
                found[id(obj)] = (f"{info.name}.{name}", type(obj._cache).__name__)
    assert len(found) > 50
    uncached = sorted(n for n, kind in found.values() if kind != "FunctionCache")
    assert not uncached, uncached


def test_files_no_kernel_depends_on_are_left_out_of_the_digest():
    """Editing the command line, the path files, the warm-up or this guard keeps the compiled
    kernels (a developer's edit there would otherwise cost a full recompilation); no file left
    out compiles anything, nor is imported by name by a file that uses numba."""
    sources = set(_numba_cache.kernel_sources())
    left_out = sorted(set(_numba_cache.PACKAGE.rglob("*.py")) - sources)
    rel = {str(p.relative_to(_numba_cache.PACKAGE)) for p in left_out}
    assert {"cli.py", "arm/ik_cli.py", "arm/path/io.py", "arm/path/cli.py", "cliargs.py", "warmup.py", "_entry.py",
            "_numba_cache.py"} <= rel
    assert "arm/_kernels.py" not in rel and "arm/ik/_kernels.py" not in rel and "tolerances.py" not in rel
    kernels = [p for p in sources if "numba" in p.read_text()]
    for p in left_out:
        text = p.read_text()
        assert not any(w in text for w in ("njit", "@jit", "vectorize", "cfunc")), p  # compiles nothing
        module = ".".join(p.relative_to(_numba_cache.PACKAGE).with_suffix("").parts)
        for k in kernels:
            assert f"shrm.{module} import" not in k.read_text(), (k, module)
