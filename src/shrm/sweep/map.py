"""Reading a sweep's store: :func:`open_map` gives its arrays by name with their units, and
the attributes that say how it was made (store layout: :mod:`.store`, docs/maps.md).

The store is plain Zarr v3: ``zarr.open_group(path, mode="r")`` reads it as well.
"""
import numpy as np

from ..errors import ShrmError
from .integrity import check_layout, done_flags
from .store import DONE, FIELDS, FORMAT, _zarr


class SweepMap:
    """A sweep's store, read only: ``m["k_trans_min"]`` is that array (numpy, read on first
    use), ``m.units["k_trans_min"]`` its unit, ``m.attrs`` how the map was made (config,
    method, seed, chunk size, N, engine, shrm version, leg limits).

    names : tuple of str      the arrays (:data:`~.store.FIELDS`, then ``done``)
    units : dict              {name: unit}
    meanings : dict           {name: what it holds, in which frame}
    attrs : dict              the store's attributes
    path : str                the store's directory
    """

    def __init__(self, group, path):
        self._group = group
        self._cache = {}
        self.path = str(path)
        self.attrs = dict(group.attrs)
        self.names = tuple(FIELDS) + (DONE,)
        self._n_chunks = check_layout(group, path, FIELDS, self.attrs)[2]
        self.units = {k: group[k].attrs.get("unit", "") for k in self.names}
        self.meanings = {k: group[k].attrs.get("meaning", "") for k in self.names}

    def __getitem__(self, name):
        if name not in self.names:
            raise KeyError(f"{name!r}: not an array of the map (arrays: {', '.join(self.names)})")
        if name not in self._cache:
            a = self.done_flags().astype(np.uint8) if name == DONE else self._read(name)
            a.flags.writeable = False
            self._cache[name] = a
        return self._cache[name]

    def _read(self, name):
        try:
            return np.asarray(self._group[name][...])
        except Exception as e:  # a truncated or corrupt chunk: whatever zarr or its codec raises
            raise ShrmError(f"{self.path}: array {name!r} cannot be read, a chunk is damaged "
                            f"({type(e).__name__}: {' '.join(str(e).split())[:120]}); "
                            "shrm sweep ... --resume recomputes it") from None

    def done_flags(self):
        """(n_chunks,) bool: the chunks done, reading only the flag files that exist (quick on
        any store, :func:`~.integrity.done_flags`)."""
        return done_flags(self.path, self._n_chunks)

    def __contains__(self, name):
        return name in self.names

    def keys(self):
        """The arrays' names (tuple of str)."""
        return self.names

    @property
    def complete(self):
        """bool: every chunk is done (its flag set; ``--resume`` checks their data)."""
        return bool(self.done_flags().all())

    def __repr__(self):
        return (f"SweepMap({self.path!r}, N={self.attrs.get('n_samples')}, method={self.attrs.get('method')!r}, "
                f"chunks done {int(np.sum(self.done_flags()))}/{self._n_chunks})")


def open_map(path):
    """Open the store of a sweep (``shrm sweep``) for reading.

    Parameters
    ----------
    path : path
        The store's directory (``map.zarr``).

    Returns
    -------
    SweepMap
        Its arrays by name with units and meanings, and its attributes.
    """
    zarr = _zarr()
    try:
        group = zarr.open_group(str(path), mode="r")
    except Exception as e:  # missing, or not zarr: whatever zarr raises
        raise ShrmError(f"{path}: cannot open it as a shrm map: {type(e).__name__}: {e}") from None
    if dict(group.attrs).get("format") != FORMAT:
        raise ShrmError(f"{path}: not a shrm map (format {group.attrs.get('format')!r}, expected {FORMAT!r})")
    return SweepMap(group, path)
