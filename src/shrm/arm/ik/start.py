"""The modules' poses at arm_ik's start legs: the branches the solution stays on."""
import weakref

import numpy as np

from ...errors import ShrmError


def start_poses_of(arm, legs, start_poses, shape, where):
    """Poses (T, n, dof) of the modules at start legs (T, n, dof) (m).

    Given ``start_poses`` ((n, dof) or (..., n, dof), broadcast to the batch ``shape``): those
    (the solvers track each module from them to its start legs first, :func:`tracked`).  Not
    given: the working modes, by the continuation from each module's home pose, computed once
    per distinct start.  On an arm mixing dofs the padding (NaN, :attr:`shrm.Arm.leg_mask`) is
    NaN in the poses and never compared."""
    if start_poses is not None:
        p = arm.check_array(start_poses, "start_poses", where)
        try:
            if p.shape != shape + (arm.n, arm.dof):
                p = np.broadcast_to(p, shape + (arm.n, arm.dof))
            p = p.reshape(legs.shape)
        except ValueError:
            raise ShrmError(f"{where}: start_poses of shape {p.shape} does not broadcast to the targets' batch "
                            f"{shape}") from None
        return np.ascontiguousarray(p, dtype=float)
    if legs.shape[0] == 0:  # an empty batch of targets
        return np.empty(legs.shape)
    real = legs if not arm.mixed_dof else np.where(arm.leg_mask, legs, 0.0)  # (NaN != NaN: the padding as 0)
    if legs.shape[0] == 1 or not np.any(real != real[:1]):  # one start for all (the usual case)
        return np.ascontiguousarray(np.broadcast_to(_cached_modes(arm, legs[0], where), legs.shape))
    uniq, inv = np.unique(real.reshape(legs.shape[0], -1), axis=0, return_inverse=True)
    uniq = uniq.reshape(-1, arm.n, arm.dof)
    if arm.mixed_dof:
        uniq = np.where(arm.leg_mask, uniq, np.nan)
    poses = _working_modes(arm, uniq, where)
    return np.ascontiguousarray(poses[np.ravel(inv)])


#: working modes of the last starts: {(id(arm), legs bytes): (weakref to the arm, poses (n, dof), their
#: writeable copy (1, n, dof))}
_MODES = {}
_MODES_KEPT = 32


def _cached_modes(arm, legs, where):
    """The working modes (n, dof) at one start legs (n, dof), computed once per arm and start
    (a solve from the nominal legs in a loop pays for the continuation once)."""
    key = (id(arm), legs.tobytes())
    hit = _MODES.get(key)
    if hit is not None and hit[0]() is arm:
        return hit[1]
    poses = _working_modes(arm, legs[None], where)[0]
    poses.flags.writeable = False
    if len(_MODES) >= _MODES_KEPT:
        _MODES.clear()
    _MODES[key] = (weakref.ref(arm), poses, np.array(poses)[None])
    return poses


def known_modes(arm, legs):
    """The working modes (1, n, dof) at one start legs (n, dof) when :func:`_cached_modes`
    already holds them (computed and checked by an earlier call), else None: a writeable copy
    (the compiled routes take one array type) kept with them, which the callers only read."""
    hit = _MODES.get((id(arm), legs.tobytes()))
    return hit[2] if hit is not None and hit[0]() is arm else None


def tracked(arm, legs, poses, where):
    """Each module tracked from ``poses`` to ``legs`` (T, n, dof); a ShrmError naming the first
    module where that does not converge."""
    out = np.full_like(legs, np.nan) if arm.mixed_dof else np.empty_like(legs)  # NaN: the padding
    for mod, idx, _ in arm.groups:
        d = mod.dof
        r = mod.fk_track(legs[:, idx, :d], poses[:, idx, :d])
        bad = ~np.asarray(r.converged)
        if bad.any():
            t, k = np.argwhere(bad)[0]
            raise ShrmError(f"{where}: start_poses[{t}] of module {idx[k] + 1} is not a pose of its start legs "
                            "(tracking from it does not converge)")
        out[:, idx, :d] = r.poses
    return out


def _working_modes(arm, legs, where):
    """Working modes (U, n, dof) of the modules at legs (U, n, dof), as :attr:`shrm.Arm.working_modes`
    defines them (:func:`shrm.arm.working_mode.working_modes`)."""
    from ..working_mode import working_modes

    return working_modes(arm, legs, where)
