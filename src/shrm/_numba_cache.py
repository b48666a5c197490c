"""Keep numba's on-disk cache of shrm's compiled kernels consistent with their sources.

numba caches a compiled function (``cache=True``) under the file that defines it and checks
only that file's time stamp: a kernel that inlines or calls a function from another file
(a module type's leg equations in ``modules/<type>/``, the thresholds of ``tolerances.py``, the
stage files of a ``_kernels`` folder) keeps running its old machine code after that other
file changes.  :func:`guard` closes the hole: it hashes every source file the kernels can
depend on, and when the hash differs from the one stamped beside the cache, it deletes the
package's cache files (``*.nbi``, ``*.nbc``) before anything is compiled or loaded, so the
kernels are compiled afresh from the current sources.  It runs once per process, when the
first kernel package is imported (each ``_kernels`` package calls it).

Compiling every kernel takes about a minute; :func:`watch_compilation` tells a caller when
numba starts compiling one (numba's ``numba:compile`` event, raised on a cache miss only), so
the command line says so before it waits (:data:`COMPILE_NOTICE`) and ``shrm warmup``
(:mod:`shrm.warmup`) shows its progress.

Where the package directory is not writable (a read-only install), nothing is deleted: the
sources of such an install do not change.  With ``NUMBA_CACHE_DIR`` set, numba keeps its
cache there instead, one folder per source folder (:func:`numba_cache_subdir`); those folders
are cleaned the same way, with a stamp of their own.
"""
import contextlib
import hashlib
import os
import pathlib
import sys

PACKAGE = pathlib.Path(__file__).resolve().parent

#: sub-folders whose files no kernel can depend on (plotting, engines, file formats, the paths
#: of arm_ik calls)
_NOT_KERNEL_SOURCES = (("viz",), ("verify",), ("io",), ("arm", "path"))

#: files that no kernel can depend on (the command line, the warm-up, this guard)
_NOT_KERNEL_FILES = ("cli.py", "ik_cli.py", "cliargs.py", "__main__.py", "_entry.py", "progress.py", "warmup.py",
                     "_numba_cache.py")

#: the line the command line prints on stderr before numba compiles the first kernel of a run
COMPILE_NOTICE = ("shrm: compiling the kernels once, about a minute (numba keeps them for later runs; "
                  "'shrm warmup' compiles them all ahead)")

_done = False
#: callbacks ``(kernel name, starting)`` of :func:`watch_compilation`, and numba's listener
_watchers = []
_listener = []

#: name of the file that records the digest of the sources the caches were made from
STAMP = "numba-sources.sha256"


def kernel_sources():
    """The package's .py files a compiled kernel may depend on, sorted."""
    out = []
    for p in sorted(PACKAGE.rglob("*.py")):
        rel = p.relative_to(PACKAGE)
        if any(rel.parts[:len(f)] == f for f in _NOT_KERNEL_SOURCES) or rel.name in _NOT_KERNEL_FILES:
            continue
        out.append(p)
    return out


def sources_digest():
    """SHA-256 (hex) of the kernel sources' relative paths and contents."""
    h = hashlib.sha256()
    for p in kernel_sources():
        h.update(str(p.relative_to(PACKAGE)).encode())
        h.update(b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def numba_cache_subdir(folder):
    """The folder numba keeps the caches of ``folder``'s files in when NUMBA_CACHE_DIR is set
    (numba.core.caching._CacheLocator.get_suitable_cache_subpath: the folder's name and the
    SHA-1 of its absolute path)."""
    folder = os.path.abspath(folder)
    return f"{os.path.basename(folder)}_{hashlib.sha1(folder.encode()).hexdigest()}"


def _cache_places():
    """(stamp file, folders to clean) for each place numba may keep this package's caches."""
    places = [(PACKAGE / "__pycache__" / STAMP, [PACKAGE])]
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        root = pathlib.Path(env)
        folders = sorted({p.parent for p in kernel_sources()})
        key = hashlib.sha1(str(PACKAGE).encode()).hexdigest()
        places.append((root / f"shrm-{key}-{STAMP}", [root / numba_cache_subdir(f) for f in folders]))
    return places


def guard():
    """Delete stale cache files of the kernels when their sources changed (once per process)."""
    global _done
    if _done:
        return
    _done = True
    digest = sources_digest()
    for stamp, folders in _cache_places():
        try:
            if stamp.exists() and stamp.read_text().strip() == digest:
                continue
            for folder in folders:
                if folder.is_dir():
                    for p in folder.rglob("*.nb[ic]"):
                        p.unlink()
            stamp.parent.mkdir(parents=True, exist_ok=True)
            stamp.write_text(digest + "\n")
        except OSError:  # read-only install or cache dir: its sources do not change
            continue
    _listen()


def _listen():
    """Register (once) the numba listener that passes compile events on to the watchers."""
    if _listener:
        return
    from numba.core import event

    class _Compiles(event.Listener):
        def on_start(self, ev):
            _tell(ev, True)

        def on_end(self, ev):
            _tell(ev, False)

    _listener.append(_Compiles())
    event.register("numba:compile", _listener[0])


def _tell(ev, starting):
    func = getattr((ev.data or {}).get("dispatcher"), "py_func", None)
    name = getattr(func, "__qualname__", "a kernel")
    for callback in tuple(_watchers):
        callback(name, starting)


@contextlib.contextmanager
def watch_compilation(callback):
    """Within the block, call ``callback(name, starting)`` when numba starts (``starting`` True)
    and ends compiling a kernel of this process (``name``: its function's qualified name).
    numba raises no event for a kernel loaded from its cache."""
    _watchers.append(callback)
    if _done or "numba" in sys.modules:  # else the guard registers it, before the first kernel is made
        _listen()
    try:
        yield callback
    finally:
        _watchers.remove(callback)


def compile_notice(stream=None):
    """A :func:`watch_compilation` callback that prints :data:`COMPILE_NOTICE` on ``stream``
    (default stderr at the time) once, when the first compilation starts."""
    said = []

    def notice(name, starting):
        if starting and not said:
            said.append(name)
            print(COMPILE_NOTICE, file=stream or sys.stderr, flush=True)

    return notice
