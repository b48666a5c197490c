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
cache there instead, one folder per source folder (:func:`numba_cache_subdir`); those folders
are cleaned the same way, with a stamp of their own.
"""
import hashlib
import os
import pathlib

PACKAGE = pathlib.Path(__file__).resolve().parent

#: sub-folders whose files no kernel can depend on (plotting, engines, file formats, CLI)
_NOT_KERNEL_SOURCES = ("viz", "verify", "io")

_done = False

#: name of the file that records the digest of the sources the caches were made from
STAMP = "numba-sources.sha256"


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
