"""The Zarr v3 store of a sweep (a directory): one array per :class:`~.evaluator.ArmSamples`
field plus the legs, chunked along the samples exactly by the sweep's chunk size, and the
``done`` flags of the chunks (docs/maps.md "Store layout").

A task writes whole chunks of every array (no two tasks share a chunk file, so no locks; each
file is written to a temporary name and renamed, zarr's LocalStore), then sets its chunk's
``done`` flag, last: a chunk whose flag is not set may be half written and is recomputed by a
resumed sweep.  Writing a chunk again writes the same bytes (the tasks are pure), so a task
that Dask runs twice (a killed worker, a retry) leaves the same store.

zarr is imported inside the functions; without it they raise a MissingExtraError naming the
``sweep`` extra.
"""
import json
import os
from pathlib import Path

import numpy as np

from ..errors import MissingExtraError, ShrmError
from .evaluator import STATUS_NAMES

#: the value of the store's ``format`` attribute
FORMAT = "shrm-map/1"
#: status of a sample not computed yet (the fill value of ``status``)
NOT_COMPUTED = -1
#: the flags of the chunks: 1 once every array of the chunk is written
DONE = "done"
#: the arrays of a map: name -> (dtype, trailing shape (for n modules of dof legs), unit, meaning
#: and frame); {legs}, {poses} and {units} stand for the module type's leg_names, pose_names and
#: pose_units (:func:`field_text`)
FIELDS = {
    "legs": ("float64", lambda n, dof: (n, dof), "m", "leg lengths ({legs}) of every module"),
    "poses": ("float64", lambda n, dof: (n, dof), "{units}",
              "working pose ({poses}) of every module, each in its own base frame m_i0"),
    "status": ("int8", lambda n, dof: (), "code",
               ", ".join(f"{k} {v}" for k, v in STATUS_NAMES.items()) + f", {NOT_COMPUTED} not computed"),
    "end_position": ("float64", lambda n, dof: (3,), "m", "o_n in the arm's base frame m_10"),
    "end_rotation": ("float64", lambda n, dof: (3, 3), "1", "R(m_10 <- m_n1)"),
    "sigma_min": ("float64", lambda n, dof: (n,), "1",
                  "smallest singular value of each module's scaled leg Jacobian"),
    "cond": ("float64", lambda n, dof: (), "1", "2-norm condition number of the 6 x {legs_n}n leg-to-end Jacobian"),
    "k_trans_min": ("float64", lambda n, dof: (), "N/m", "smallest eigenvalue of K[:3, :3], K the end stiffness at o_n in m_10"),
    "k_rot_min": ("float64", lambda n, dof: (), "N m/rad", "smallest eigenvalue of K[3:, 3:]"),
    "deformation": ("float64", lambda n, dof: (6,), "m, m, m, rad, rad, rad",
                    "C W = [dp; dtheta] in m_10 under the config's load"),
}
#: attributes that say what a store holds: a resumed sweep must agree on every one
IDENTITY = ("config", "n_samples", "chunk_size", "method", "seed", "leg_min", "leg_max", "engine")


def _zarr():
    try:
        import zarr
    except ImportError:
        raise MissingExtraError("zarr", "sweep") from None
    return zarr


def check_output(path, resume):
    """Whether a sweep may write ``path``: True when it resumes an existing store.

    Parameters
    ----------
    path : path
        The store's directory.
    resume : bool
        Whether an existing store is to be continued (a missing one is then made).

    Returns
    -------
    bool
        True: ``path`` is a store to resume; False: a new store is to be made.
    """
    p = Path(path)
    if p.exists():
        if not resume:
            raise ShrmError(f"{path}: already exists (use --resume to continue that sweep, or remove it)")
        if not (p / "zarr.json").is_file():
            raise ShrmError(f"{path}: exists and is not a shrm map (no zarr.json)")
        return True
    parent = p.absolute().parent
    if not parent.exists():
        raise ShrmError(f"{path}: directory {parent} does not exist")
    if not parent.is_dir():
        raise ShrmError(f"{path}: {parent} is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ShrmError(f"{path}: directory {parent} is not writable")
    return False


def field_text(text, module):
    """A unit or meaning of :data:`FIELDS` for an arm whose modules are of ``module``'s type, or
    of the types of ``module``, a sequence of module types (an arm of several types: each type's
    names after its name, and NaN beyond a module's dof where their dofs differ)."""
    if not isinstance(module, (list, tuple)):
        return text.format(legs=", ".join(module.leg_names), poses=", ".join(module.pose_names),
                           units=", ".join(module.pose_units), legs_n=module.dof)
    types = list(dict.fromkeys(module))
    if len(types) == 1:
        return field_text(text, types[0])
    pad = "; NaN beyond a module's dof" if len({t.dof for t in types}) > 1 else ""

    def each(names):
        return "; ".join(f"{t.type_name}: {', '.join(names(t))}" for t in types) + pad

    text = text.replace("{legs_n}n", str(sum(t.dof for t in module)))  # (the arm's legs, all modules)
    return text.format(legs=each(lambda t: t.leg_names[:t.dof]), poses=each(lambda t: t.pose_names),
                       units=each(lambda t: t.pose_units))


def create_store(path, attrs, n_modules, module):
    """Make the store of a sweep: every array full of its fill value, no chunk done.

    The store is made in a hidden sibling directory and renamed to ``path`` when whole, so an
    interruption (Ctrl-C, a kill) never leaves a half-made store at ``path``; every chunk is
    zstd with a checksum of its content (a damaged chunk is seen, docs/maps.md).

    Parameters
    ----------
    path : path
        The new store's directory (must not exist).
    attrs : dict
        The sweep's attributes (JSON values), with at least ``n_samples`` and ``chunk_size``.
    n_modules : int
        n, the arm's modules.
    module : ModuleType or sequence of ModuleType
        One of its modules (their type's dof, leg and pose names and units describe the arrays),
        or the type of every module (arrays (..., n, D), D the largest dof).

    Returns
    -------
    None
    """
    import shutil

    p = Path(path)
    tmp = p.with_name(f".{p.name}.making-{os.getpid()}")
    try:
        _make(tmp, attrs, n_modules, module)
        os.rename(tmp, p)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        raise ShrmError(f"{path}: cannot create the store: {e}") from None
    except BaseException:  # Ctrl-C, a bug: nothing half made is left
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _make(path, attrs, n_modules, module):
    zarr = _zarr()
    from zarr.codecs import ZstdCodec

    N, M = int(attrs["n_samples"]), int(attrs["chunk_size"])
    group = zarr.open_group(str(path), mode="w-", zarr_format=3)
    codec = ZstdCodec(level=0, checksum=True)
    for name, (dtype, tail, unit, meaning) in FIELDS.items():
        shape = tail(n_modules, max(m.dof for m in module) if isinstance(module, (list, tuple)) else module.dof)
        fill = NOT_COMPUTED if dtype == "int8" else np.nan
        a = group.create_array(name, shape=(N,) + shape, chunks=(min(M, N),) + shape, dtype=dtype,
                               fill_value=fill, compressors=codec)
        a.attrs.update({"unit": field_text(unit, module), "meaning": field_text(meaning, module)})
    n_chunks = -(-N // M)
    d = group.create_array(DONE, shape=(n_chunks,), chunks=(1,), dtype="uint8", fill_value=0)
    d.attrs.update({"unit": "flag", "meaning": "1 once every array of chunk c (samples c M ..) is written"})
    group.attrs.update({"format": FORMAT, "n_chunks": n_chunks, **attrs})


def _differs(a, b):
    return json.dumps(a, sort_keys=True) != json.dumps(b, sort_keys=True)


def chunks_to_do(path, attrs):
    """The chunks of an existing store to compute, after checking that it was made by the same
    sweep: those not done, and those done whose data are damaged (:mod:`.integrity`).

    Parameters
    ----------
    path : path
        The store's directory.
    attrs : dict
        The attributes the sweep would write (:data:`IDENTITY` compared).

    Returns
    -------
    todo : ndarray of int, shape (k,)
        The chunks to compute, ascending.
    damaged : ndarray of int, shape (j,)
        Those of them whose ``done`` flag was set but whose data are missing or unreadable.
    """
    from .integrity import check_layout, damaged_chunks, done_flags

    zarr = _zarr()
    try:
        group = zarr.open_group(str(path), mode="r")
        old = dict(group.attrs)
    except Exception as e:  # a broken or foreign store: whatever zarr raises
        raise ShrmError(f"{path}: cannot read it as a shrm map: {type(e).__name__}: {e}") from None
    if old.get("format") != FORMAT:
        raise ShrmError(f"{path}: not a shrm map (format {old.get('format')!r}, expected {FORMAT!r})")
    for key in IDENTITY:
        if _differs(old.get(key), attrs[key]):
            raise ShrmError(f"{path}: made with another {key} ({_short(old.get(key))}, now {_short(attrs[key])}); "
                            "--resume needs the same config, samples, chunk, method, seed, leg limits and engine")
    N, M, C = check_layout(group, path, FIELDS, old)
    flags = done_flags(path, C)
    damaged = damaged_chunks(path, group, np.flatnonzero(flags), M, N, tuple(FIELDS))
    flags[damaged] = False
    return np.flatnonzero(~flags), damaged


def clear_done(path, chunks):
    """Unset the ``done`` flags of ``chunks`` (damaged chunks, before they are recomputed)."""
    if len(chunks):
        _zarr().open_group(str(path), mode="r+")[DONE].oindex[np.asarray(chunks, np.int64)] = 0


def _short(v, limit=40):
    text = json.dumps(v)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def write_chunk(path, chunk_index, start, legs, samples):
    """Write chunk ``chunk_index`` of every array, then set its ``done`` flag.

    Parameters
    ----------
    path : path
        The store's directory.
    chunk_index : int
        c, 0-based.
    start : int
        c M, the chunk's first sample.
    legs : ndarray, shape (m, n, 3)
        The chunk's leg lengths (m).
    samples : ArmSamples
        Their evaluation (m samples).

    Returns
    -------
    None
    """
    zarr = _zarr()
    stop = start + legs.shape[0]
    with zarr.config.set({"array.write_empty_chunks": True}):  # a chunk of NaN has its file too
        group = zarr.open_group(str(path), mode="r+")
        for name in FIELDS:
            group[name][start:stop] = legs if name == "legs" else getattr(samples, name)
        group[DONE][chunk_index] = 1


def status_counts(path):
    """How many samples of a store have each status.

    Parameters
    ----------
    path : path
        The store's directory.

    Returns
    -------
    dict
        {status name: count}, with ``"not computed"`` for the samples of chunks not done.
    """
    status = _zarr().open_group(str(path), mode="r")["status"][:]
    names = {**STATUS_NAMES, NOT_COMPUTED: "not computed"}
    return {names[k]: int(np.count_nonzero(status == k)) for k in names if np.any(status == k)}
