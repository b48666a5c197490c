"""Whether a sweep's store holds what its ``done`` flags say (docs/maps.md "Damaged stores").

A done flag is a promise: every array of the chunk is written and readable.  Two checks keep it:

- :func:`done_flags` reads the flags quickly on any store: only the flag files that exist are
  read (a store of 10^7 chunks with a few done lists a few files), and their bytes are decoded
  once per distinct content (every set flag is the same few bytes);
- :func:`damaged_chunks`, run by ``--resume``, checks every done chunk: each array's chunk file
  exists and decodes (zstd, with a checksum of the content in the stores this version makes),
  and its statuses are known codes (none "not computed").  A damaged chunk is recomputed.

zarr (and its numcodecs) are imported inside the functions.
"""
import os
from pathlib import Path

import numpy as np

from ..errors import ShrmError
from .evaluator import STATUS_NAMES

#: the samples decoded at once when checking done chunks (a block of consecutive chunks; a
#: block that fails is checked chunk by chunk): bounds the memory of the check (~400 B/sample)
CHECK_BLOCK_SAMPLES = 200_000


def chunk_file(path, name, chunk_index, ndim):
    """The file of chunk ``chunk_index`` of array ``name`` (zarr v3 default keys: c/i/0/..)."""
    return Path(path, name, "c", str(int(chunk_index)), *("0",) * (ndim - 1))


def _present(path, name, n_chunks):
    """The chunk indices (ascending) of the 1-D array ``name`` whose chunk file exists."""
    try:
        with os.scandir(Path(path, name, "c")) as it:
            idx = [int(e.name) for e in it if e.name.isdigit() and e.is_file()]
    except FileNotFoundError:
        return np.zeros(0, np.int64)
    idx = np.array(sorted(i for i in idx if i < n_chunks), dtype=np.int64)
    return idx


def _flag_value(raw, decode):
    try:
        out = decode(raw)
    except Exception:  # truncated or foreign bytes: whatever the codec raises
        return False
    return bytes(out) == b"\x01"


def done_flags(path, n_chunks):
    """The done flags of a store, reading only the flag files that exist.

    Parameters
    ----------
    path : path
        The store's directory.
    n_chunks : int
        Its chunks.

    Returns
    -------
    ndarray of bool, shape (n_chunks,)
        True where the flag file exists and decodes to 1 (a missing, truncated or foreign one
        is False: not done).
    """
    from numcodecs import Zstd

    flags = np.zeros(int(n_chunks), dtype=bool)
    decode, seen = Zstd().decode, {}
    for c in _present(path, "done", n_chunks):
        try:
            raw = Path(path, "done", "c", str(c)).read_bytes()
        except OSError:
            continue
        if raw not in seen:
            seen[raw] = _flag_value(raw, decode)
        flags[c] = seen[raw]
    return flags


def _runs(chunks, most):
    """Runs of consecutive chunk indices, each at most ``most`` long."""
    run = []
    for c in chunks:
        if run and (c != run[-1] + 1 or len(run) >= most):
            yield run
            run = []
        run.append(int(c))
    if run:
        yield run


def _readable(group, run, chunk_size, n_samples, names):
    """Whether every array of the consecutive chunks ``run`` decodes, with known status codes."""
    start, stop = run[0] * chunk_size, min((run[-1] + 1) * chunk_size, n_samples)
    codes = np.array(sorted(STATUS_NAMES), dtype=np.int8)
    try:
        for name in names:
            block = group[name][start:stop]
            if name == "status" and not np.isin(block, codes).all():
                return False
    except Exception:  # a truncated or corrupt chunk: whatever zarr or the codec raises
        return False
    return True


def damaged_chunks(path, group, done, chunk_size, n_samples, names):
    """The done chunks whose data are missing, unreadable, or hold a status "not computed".

    Parameters
    ----------
    path : path
        The store's directory.
    group : zarr.Group
        The store, open.
    done : array-like of int
        The chunks whose flag is set.
    chunk_size, n_samples : int
        M and N of the store.
    names : sequence of str
        The arrays of a chunk (every one must have its file).

    Returns
    -------
    ndarray of int64
        Those chunks, ascending.
    """
    bad = set()
    for name in names:
        ndim = group[name].ndim
        bad.update(int(c) for c in done if not chunk_file(path, name, c, ndim).is_file())
    left = [int(c) for c in done if int(c) not in bad]
    for run in _runs(left, max(1, CHECK_BLOCK_SAMPLES // chunk_size)):
        if not _readable(group, run, chunk_size, n_samples, names):
            bad.update(c for c in run if not _readable(group, [c], chunk_size, n_samples, names))
    return np.array(sorted(bad), dtype=np.int64)


def check_layout(group, path, names, attrs):
    """ShrmError unless the store has every array ``names`` and ``done`` with N rows and
    chunks of M (the attributes ``n_samples``, ``chunk_size``, ``n_chunks``)."""
    try:
        N, M, C = (int(attrs[k]) for k in ("n_samples", "chunk_size", "n_chunks"))
    except (KeyError, TypeError, ValueError) as e:
        raise ShrmError(f"{path}: a damaged shrm map: attribute {e} missing or not an integer; "
                        "remove it and run the sweep again") from None
    for name in tuple(names) + ("done",):
        try:
            a = group[name]
            shape, chunks = a.shape, a.chunks
        except Exception as e:  # a missing or unreadable zarr.json: whatever zarr raises
            raise ShrmError(f"{path}: a damaged or incomplete shrm map: array {name!r} missing or unreadable "
                            f"({type(e).__name__}); remove it and run the sweep again") from None
        want = (C, 1) if name == "done" else (N, min(M, N))
        if (shape[0], chunks[0]) != want:
            raise ShrmError(f"{path}: a damaged shrm map: array {name!r} has {shape[0]} rows in chunks of "
                            f"{chunks[0]}, expected {want[0]} in chunks of {want[1]}")
    return N, M, C
