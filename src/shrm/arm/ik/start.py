"""The modules' poses at arm_ik's start legs: the branches the solution stays on."""
import weakref

import numpy as np

from ...errors import ShrmError
from ...modules.ups_ps_rps.module import UpsPsRps
from ...tolerances import CONTINUATION_STEPS_DEFAULT


def start_poses_of(arm, legs, start_poses, shape, where):
    """Poses (T, n, dof) of the modules at start legs (T, n, dof) (m).

    Given ``start_poses`` ((n, dof) or (..., n, dof), broadcast to the batch ``shape``): those
    (the solvers track each module from them to its start legs first, :func:`tracked`).  Not
    given: the working modes, by the continuation from each module's home pose, computed once
    per distinct start."""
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
    if legs.shape[0] == 1 or not np.any(legs != legs[:1]):  # one start for all (the usual case)
        return np.ascontiguousarray(np.broadcast_to(_cached_modes(arm, legs[0], where), legs.shape))
    uniq, inv = np.unique(legs.reshape(legs.shape[0], -1), axis=0, return_inverse=True)
    poses = _working_modes(arm, uniq.reshape(-1, arm.n, arm.dof), where)
    return np.ascontiguousarray(poses[np.ravel(inv)])


#: working modes of the last starts: {(id(arm), legs bytes): (weakref to the arm, poses (n, dof))}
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
    _MODES[key] = (weakref.ref(arm), poses)
    return poses


def known_modes(arm, legs):
    """The working modes (n, dof) at one start legs (n, dof) when :func:`_cached_modes` already
    holds them (computed and checked by an earlier call), else None."""
    hit = _MODES.get((id(arm), legs.tobytes()))
    return hit[1] if hit is not None and hit[0]() is arm else None


def tracked(arm, legs, poses, where):
    """Each module tracked from ``poses`` to ``legs`` (T, n, dof); a ShrmError naming the first
    module where that does not converge."""
    out = np.empty_like(legs)
    for mod, idx, _ in arm.groups:
        r = mod.fk_track(legs[:, idx], poses[:, idx])
        bad = ~np.asarray(r.converged)
        if bad.any():
            t, k = np.argwhere(bad)[0]
            raise ShrmError(f"{where}: start_poses[{t}] of module {idx[k] + 1} is not a pose of its start legs "
                            "(tracking from it does not converge)")
        out[:, idx] = r.poses
    return out


def _working_modes(arm, legs, where):
    """Working modes (U, n, dof) of the modules at legs (U, n, dof), as :attr:`shrm.Arm.working_modes`
    defines them (:mod:`shrm.arm.branch`): a module with a mode index or a pose hint gets that
    mode; the others the continuation from home (:func:`shrm.arm.working_mode.continuation`)
    for 2-UPS/PS+RPS modules, equal steps of the module's own tracking from its home pose for
    other types."""
    from ..working_mode import continuation

    out = np.empty_like(legs)
    _chosen_modes(arm, legs, out, where)
    for mod, idx, _ in arm.groups:
        keep = np.array([arm.working_modes[i] is None for i in idx])
        if not keep.all():
            if not keep.any():
                continue
            mod, idx = type(mod).stack([arm.modules[i] for i in idx[keep]]), idx[keep]
        r = legs[:, idx]
        names = [f"{where}: module {k + 1}" for k in idx] * r.shape[0]
        if isinstance(mod, UpsPsRps):
            out[:, idx] = continuation(np.broadcast_to(mod.L, r.shape[:-1]), np.broadcast_to(mod.l, r.shape[:-1]),
                                       r, where=names)[0]
        else:
            out[:, idx] = _stepped(mod, r, idx, where)
    return out


def _chosen_modes(arm, legs, out, where):
    """The modules with a mode index or a pose hint: their modes at legs (U, n, dof) into out."""
    from ..branch import chosen_poses

    for i, how in enumerate(arm.working_modes):
        if how is None:
            continue
        p = chosen_poses(arm.modules[i], how, legs[:, i])
        if np.isnan(p).any():
            u = int(np.argwhere(np.isnan(p).any(-1))[0, 0])
            what = f"mode {how}" if isinstance(how, int) else f"a mode near pose_hint {list(how)}"
            raise ShrmError(f"{where}: module {i + 1} has no {what} at legs {legs[u, i].tolist()} m "
                            f"({'too few real modes' if isinstance(how, int) else 'no real mode'})")
        out[:, i] = p


def _stepped(mod, legs, idx, where):
    """Poses (U, k, dof) of a stacked module at legs (U, k, dof) by CONTINUATION_STEPS_DEFAULT
    equal steps of its fk_track from its home pose."""
    x = np.empty_like(legs)
    for u in range(legs.shape[0]):
        for k in range(legs.shape[1]):
            x[u, k] = _one(mod, k, legs[u, k], f"{where}: module {idx[k] + 1}")
    return x


def _one(mod, k, legs, where):
    """The pose of module k of the stacked ``mod`` at legs (dof,), from its home pose."""
    single = type(mod)(**{f: np.ravel(getattr(mod, f))[k] for f in mod.__dataclass_fields__})
    pose = np.asarray(single.home_pose(legs), dtype=float)
    r0 = np.asarray(single.ik(pose), dtype=float)
    for s in np.linspace(0.0, 1.0, CONTINUATION_STEPS_DEFAULT + 1)[1:]:
        r = single.fk_track(r0 + s * (legs - r0), pose)
        if not bool(np.all(r.converged)):
            raise ShrmError(f"{where}: tracking from the home pose to the start legs fails at {s:.3g} of the way")
        pose = np.asarray(r.poses, dtype=float)
    return pose
