"""Keep numba's on-disk cache of shrm's compiled kernels consistent with their sources.

numba caches a compiled function (``cache=True``) under the file that defines it and checks
only that file's time stamp: a kernel that inlines or calls a function from another file
(the leg equations of ``modules/ups_ps_rps/ik.py``, the thresholds of ``tolerances.py``, the
stage files of a ``_kernels`` folder) keeps running its old machine code after that other
file changes.  :func:`guard` closes the hole: it hashes every source file the kernels can
depend on, and when the hash differs from the one stamped beside the cache, it deletes the
package's cache files (``*.nbi``, ``*.nbc``) before anything is compiled or loaded, so the
kernels are compiled afresh from the current sources.  It runs once per process, when the
first kernel package is imported (each ``_kernels`` package and ``arm/_kernels.py`` call it).

Where the package directory is not writable (a read-only install), nothing is deleted: the
sources of such an install do not change.  With ``NUMBA_CACHE_DIR`` set, numba keeps its
cache there instead; that directory is cleaned the same way (its files for this package).
"""
import hashlib
import os
import pathlib

PACKAGE = pathlib.Path(__file__).resolve().parent

#: sub-folders whose files no kernel can depend on (plotting, engines, file formats, CLI)
_NOT_KERNEL_SOURCES = ("viz", "verify", "io")

_done = False


def kernel_sources():
    """The package's .py files a compiled kernel may depend on, sorted."""
    out = []
    for p in sorted(PACKAGE.rglob("*.py")):
        rel = p.relative_to(PACKAGE)
        if rel.parts[0] in _NOT_KERNEL_SOURCES or rel.name in ("cli.py", "__main__.py", "progress.py"):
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


def _cache_roots():
    roots = [PACKAGE]
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        # numba mirrors the source path below NUMBA_CACHE_DIR (drive/anchor dropped)
        roots.append(pathlib.Path(env) / PACKAGE.relative_to(PACKAGE.anchor))
    return roots


def guard():
    """Delete stale cache files of the kernels when their sources changed (once per process)."""
    global _done
    if _done:
        return
    _done = True
    digest = sources_digest()
    for root in _cache_roots():
        stamp = root / "__pycache__" / "numba-sources.sha256"
        try:
            if stamp.exists() and stamp.read_text().strip() == digest:
                continue
            for p in root.rglob("*.nb[ic]"):
                p.unlink()
            stamp.parent.mkdir(parents=True, exist_ok=True)
            stamp.write_text(digest + "\n")
        except OSError:  # read-only install or cache dir: its sources do not change
            continue
