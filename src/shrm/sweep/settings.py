"""The settings of a sweep: stroke limits, method and seed, from the config's [sweep] table and
the caller's overrides (an override wins), with documented defaults (docs/maps.md).

Defaults: without ``leg_min`` / ``leg_max`` (each on its own) every leg sweeps its module's
``stroke`` from the config, and a module without one its config length
-/+ :data:`STROKE_FRACTION_DEFAULT` of it; the method is ``uniform`` and the seed 0.

An arm mixing dofs: the limits are (n, D) as its legs (:mod:`shrm.arm.model`), NaN beyond a
module's dof; a module's entry of ``leg_min`` / ``leg_max`` is a number or its dof numbers.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from ..modules import module_type
from .sampling import METHODS

#: the default stroke of a leg: its config length times 1 -/+ this fraction (pure number)
STROKE_FRACTION_DEFAULT = 0.2
#: the default seed of ``uniform`` and ``sobol``
SEED_DEFAULT = 0


@dataclass(frozen=True)
class SweepSettings:
    """What a sweep samples.

    leg_min, leg_max : (n, dof) stroke limits of every actuated leg (m), module order, legs in
                                each type's leg_names order
    method : str                one of :data:`~shrm.sweep.sampling.METHODS`
    seed : int                  seed of ``uniform`` and ``sobol`` (>= 0)
    """

    leg_min: np.ndarray
    leg_max: np.ndarray
    method: str
    seed: int


def _limits(value, name, n, dof, dofs=None):
    """A leg limit (m) as given (a number; n entries, each a number or dof numbers; n x dof)
    broadcast to (n, dof); ``dofs`` (n,): an arm mixing dofs, module k's row its dofs[k] numbers
    padded with NaN to dof."""
    if dofs is not None:
        return _mixed_limits(value, name, n, dof, dofs)
    shape_error = ShrmError(f"sweep.{name}: expected one number, {n} (one per module, each a number "
                            f"or {dof} numbers) or an {n} x {dof} array (m)")
    try:
        if isinstance(value, (list, tuple)) or np.ndim(value) > 0:
            if len(value) != n:
                raise shape_error
            a = np.array([np.broadcast_to(np.asarray(row, dtype=float), (dof,)) for row in value])
        else:
            a = np.full((n, dof), float(value))
    except (TypeError, ValueError):
        raise shape_error from None
    if not (np.isfinite(a).all() and (a > 0).all()):
        raise ShrmError(f"sweep.{name}: leg limits must be finite and positive (m)")
    return a


def _mixed_limits(value, name, n, dof, dofs):
    """:func:`_limits` of an arm mixing dofs: (n, dof), module k's first dofs[k] entries, NaN beyond."""
    shape_error = ShrmError(f"sweep.{name}: expected one number, or {n} (one per module, each a number or its "
                            f"own legs' numbers: {', '.join(map(str, dofs))}) (m)")
    out = np.full((n, dof), np.nan)
    try:
        if isinstance(value, (list, tuple)) or np.ndim(value) > 0:
            if len(value) != n:
                raise shape_error
            for k, (row, d) in enumerate(zip(value, dofs)):
                r = np.asarray(row, dtype=float)
                if r.ndim == 1 and r.shape[0] == dof and d < dof:  # (a padded row: its own entries)
                    r = r[:d]
                out[k, :d] = np.broadcast_to(r, (d,))
        else:
            for k, d in enumerate(dofs):
                out[k, :d] = float(value)
    except (TypeError, ValueError):
        raise shape_error from None
    own = np.arange(dof)[None, :] < np.asarray(dofs)[:, None]
    if not (np.isfinite(out[own]).all() and (out[own] > 0).all()):
        raise ShrmError(f"sweep.{name}: leg limits must be finite and positive (m)")
    return out


def _default_limits(cfg):
    """(n, dof, 2) default [leg_min, leg_max] (m): each module's stroke, else its config legs
    times 1 -/+ :data:`STROKE_FRACTION_DEFAULT` (NaN beyond a module's dof on an arm mixing dofs)."""
    f = STROKE_FRACTION_DEFAULT
    rows = [np.array(m.stroke if m.stroke is not None else [(r * (1 - f), r * (1 + f)) for r in m.legs], dtype=float)
            for m in cfg.modules]
    if len({r.shape for r in rows}) == 1:
        return np.array(rows)
    out = np.full((len(rows), max(len(r) for r in rows), 2), np.nan)
    for k, r in enumerate(rows):
        out[k, :len(r)] = r
    return out


def _modules(cfg):
    """The module objects of the config's modules (each by its type, :mod:`shrm.modules`)."""
    return [module_type(m.type, f"modules[{k}].type").from_config(m) for k, m in enumerate(cfg.modules, start=1)]


def _check_scale(mods, lo, hi):
    """ShrmError unless every leg limit (m) of module i lies within size_i / SIZE_RATIO_MAX ..
    size_i SIZE_RATIO_MAX (size: :attr:`~shrm.modules.base.ModuleType.size`, the lengths the
    module's arithmetic holds in the double range)."""
    from ..tolerances import SIZE_RATIO_MAX

    size = np.array([float(m.size) for m in mods])[:, None]
    for name, a in (("leg_min", lo), ("leg_max", hi)):
        bad = np.argwhere(~((a >= size / SIZE_RATIO_MAX) & (a <= size * SIZE_RATIO_MAX)) & ~np.isnan(a))  # (NaN: padding)
        if bad.size:
            i, j = bad[0]
            raise ShrmError(f"sweep: {name} {a[i, j]:g} m of module {i + 1} leg {mods[i].leg_names[j]} is out of "
                            f"scale: leg lengths must lie within size / {SIZE_RATIO_MAX:g} .. size x "
                            f"{SIZE_RATIO_MAX:g} (the module's size {size[i, 0]:g} m)")


def sweep_settings(cfg, *, leg_min=None, leg_max=None, method=None, seed=None):
    """The settings of a sweep of ``cfg``: the overrides, else its [sweep] table, else defaults.

    Parameters
    ----------
    cfg : ArmConfig
        The arm; ``cfg.sweep`` its checked [sweep] table (maybe empty).
    leg_min, leg_max : float or array-like, shape (n,) or (n, dof), optional
        Sweep limits (m) that replace the config's [sweep] table (default: the config's
        strokes, else each config leg -/+ 20 %).
    method : {None, "uniform", "sobol", "grid"}
        The sampling method that replaces the config's.
    seed : int, optional
        The seed (>= 0) that replaces the config's.

    Returns
    -------
    SweepSettings
        Checked: 0 < leg_min < leg_max, finite, for every leg; a known method.
    """
    table = cfg.sweep
    default = _default_limits(cfg)
    lo = leg_min if leg_min is not None else table.get("leg_min", default[..., 0])
    hi = leg_max if leg_max is not None else table.get("leg_max", default[..., 1])
    mods = _modules(cfg)
    dof, dofs = max(m.dof for m in mods), [m.dof for m in mods]
    dofs = dofs if len(set(dofs)) > 1 else None  # (an arm mixing dofs: padded limits)
    lo, hi = _limits(lo, "leg_min", cfg.n, dof, dofs), _limits(hi, "leg_max", cfg.n, dof, dofs)
    bad = np.argwhere(~(lo < hi) & ~np.isnan(lo))
    if bad.size:
        i, j = bad[0]
        raise ShrmError(f"sweep: leg_min must be below leg_max; module {i + 1} leg {mods[i].leg_names[j]} has "
                        f"{lo[i, j]:g} m >= {hi[i, j]:g} m")
    _check_scale(mods, lo, hi)
    method = method if method is not None else table.get("method", METHODS[0])
    if method not in METHODS:
        raise ShrmError(f"sweep.method: unknown method {method!r} (use {', '.join(METHODS)})")
    seed = seed if seed is not None else table.get("seed", SEED_DEFAULT)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ShrmError(f"sweep.seed: expected a non-negative integer, got {seed!r}")
    return SweepSettings(leg_min=lo, leg_max=hi, method=str(method), seed=int(seed))
