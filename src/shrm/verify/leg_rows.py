"""The frame model's per-leg forces of an arm mixing module dofs (shrm.arm.model's layout: rows
padded with NaN to the widest module), for :mod:`.opensees_check`."""
import numpy as np


def rows_json(x):
    """An (n, m) array as nested lists, each row without its NaN padding (an arm mixing dofs)."""
    return [[v for v in row if v == v] for row in np.asarray(x, float).tolist()]


def active(x, counts):
    """The entries of x (n, m) that are not padding: row k's first counts[k] (a 1-D array)."""
    x = np.asarray(x, float)
    return x[np.arange(x.shape[1])[None, :] < np.asarray(counts)[:, None]]


def split_forces(arm, forces, n_legs, n_cons):
    """shrm's spring forces (n, 6) as leg forces (n, n_legs) and constraint forces (n, n_cons),
    module k's in its first dof_k and 6 - dof_k columns, NaN beyond (an arm mixing dofs)."""
    if not arm.mixed_dof:
        return forces[:, :n_legs], forces[:, n_legs:]
    legs, cons = np.full((arm.n, n_legs), np.nan), np.full((arm.n, n_cons), np.nan)
    for k, d in enumerate(arm.dofs):
        legs[k, :d], cons[k, :6 - d] = forces[k, :d], forces[k, d:]
    return legs, cons
