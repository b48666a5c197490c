"""JSON document of an :class:`~shrm.arm.solve.ArmSolution` (the tables: :mod:`shrm.io.tables`).

JSON keys are a public interface (README.md): later versions add keys, never rename them.
Angles are in radians in JSON; degrees appear only in the tables.  A module's entries come
from its type (:class:`shrm.modules.base.ModuleType`): its own parameters (``config_keys``), its
pose coordinates (``pose_names``) in every mode, and with every mode its ``transform``, the
4 x 4 m_i1 -> m_i0 (:meth:`ModuleType.transform`), so that a reader needs to know nothing of a
type's pose coordinates: the frames chain as ``platform_frame = base_frame @ working.transform``
(m_i1 -> m_10) and ``base_frame[i] = platform_frame[i-1] @ Rz(twist of module i)``.
"""
import numpy as np


def modes_sigma_min(sol):
    """sigma_min (:meth:`ModuleType.sigma_min`) of every real mode of every module of a
    solution, one batched call per type of module: a list of (m_k,) arrays."""
    counts = [len(ms.modes) for ms in sol.modules]
    if not sum(counts):
        return [np.zeros(0) for _ in counts]
    mods = [mc.module for mc in sol.config.modules]
    out = [np.zeros(0)] * len(mods)
    for cls in dict.fromkeys(type(m) for m in mods):
        idx = [k for k, m in enumerate(mods) if type(m) is cls and counts[k]]
        if not idx:
            continue
        stacked = cls.stack([mods[k] for k in idx for _ in range(counts[k])])
        smin = stacked.sigma_min(np.concatenate([sol.modules[k].modes for k in idx]))
        for k, part in zip(idx, np.split(smin, np.cumsum([counts[k] for k in idx])[:-1])):
            out[k] = part
    return out


def mode_dict(module, p, res=None):
    """One mode as JSON: the type's pose coordinates (``pose_names``: value, in its
    ``pose_units``), then ``residual`` (m) when given."""
    d = {name: float(x) for name, x in zip(module.pose_names, p)}
    if res is not None:
        d["residual"] = float(res)
    return d


def _transforms(module, poses):
    """m_i1 -> m_i0 (m, 4, 4) of ``module`` at poses (m, dof), as nested lists."""
    poses = np.asarray(poses, dtype=float).reshape(-1, module.dof)
    if not len(poses):
        return []
    return np.asarray(module.transform(poses)).reshape(len(poses), 4, 4).tolist()


def certified_dict(cert, k, module):
    """The ``certified`` entry of module k (0-based) of a certified result of modules of
    ``module``'s type (batch shape (n,)): ``count``, ``modes`` [{pose_names..., "radius",
    "transform"}]
    sorted by the first pose coordinate (radius as the type's certificate states it,
    docs/certification.md), ``precision_bits``."""
    v = cert.valid[k]
    order = np.argsort(cert.poses[k][v][:, 0], kind="stable")
    poses = cert.poses[k][v][order]
    modes = [dict(mode_dict(module, p), radius=float(r), transform=t)
             for p, r, t in zip(poses, cert.radius[k][v][order], _transforms(module, poses))]
    return {"count": int(cert.count[k]), "modes": modes, "precision_bits": int(cert.precision_bits[k])}


def _certified_slots(sol, certified):
    """(certified result, index) of every module, or None for each without certification."""
    from ..arm.solve import _slots

    if certified is None:
        return [None] * len(sol.modules)
    return _slots(certified, sol.config.modules)


def _module_json(k, mc, ms, smin, sol):
    """The JSON entry of module k (0-based): config ``mc``, solution ``ms``, sigma_min ``smin``."""
    st, vel, module = sol.statics, sol.velocity, mc.module
    working = mode_dict(module, ms.working)
    working["how"] = ms.how
    working["index"] = int(ms.working_index)
    working.update({key: v for key, v in ms.info.items()})
    working["transform"] = _transforms(module, ms.working)[0]
    tw = vel.module_twists[k]
    near = ms.near_singular if ms.near_singular is not None else [False] * len(ms.modes)
    d = {"index": ms.index, **mc.params, "legs": list(mc.legs), "rates": list(mc.rates),
         "material": dict(mc.material)}
    if ms.roots is not None:
        d[f"roots_{module.root_name or module.pose_names[0]}"] = [[float(z.real), float(z.imag)] for z in ms.roots]
    d.update({
        "assembly_modes": [dict(mode_dict(module, p, r), sigma_min=float(sv), near_singular=bool(ns), transform=t)
                           for p, r, sv, ns, t in zip(ms.modes, ms.residuals, smin, near,
                                                      _transforms(module, ms.modes))],
        "count_certain": ms.count_certain,
        "working": working,
        "velocity": {"v": tw[:3].tolist(), "omega": tw[3:].tolist()},
        "leg_forces": st.forces[k, :module.dof].tolist(),
        "constraint_forces": st.forces[k, module.dof:].tolist(),
        "leg_deformations": st.deflections[k, :module.dof].tolist(),
        "constraint_deformations": st.deflections[k, module.dof:].tolist(),
        "spring_stiffness": st.spring_stiffness[k].tolist(),
        "jacobian_cond": float(st.cond[k]),
        "base_frame": sol.frames.base2world[k].tolist(),
        "platform_frame": sol.frames.platform2world[k].tolist(),
    })
    if mc.type != sol.config.type:
        d["type"] = mc.type
    return d


def solution_to_json(sol, certified=None):
    """The ``shrm solve --json`` document as a dict; with ``certified`` (the certified results
    of the modules, ``shrm solve --certify``; default the solution's own) every module gains a
    ``certified`` entry.  A module of another type than the config's ``type`` gains ``type``."""
    cfg, st, vel = sol.config, sol.statics, sol.velocity
    certified = getattr(sol, "certified", None) if certified is None else certified
    slots = _certified_slots(sol, certified)
    mods = []
    for k, (mc, ms, smin) in enumerate(zip(cfg.modules, sol.modules, modes_sigma_min(sol))):
        mods.append(_module_json(k, mc, ms, smin, sol))
        if slots[k] is not None:
            mods[-1]["certified"] = certified_dict(*slots[k], mc.module)
    doc = {"title": cfg.title, "twist_deg": cfg.twist_deg}
    if any(mc.twist_deg is not None for mc in cfg.modules):
        doc["twist_angles"] = list(sol.arm.twist_angles)
    doc.update({
        "load": {"force": list(cfg.force), "torque": list(cfg.torque)},
        "modules": mods,
        "end": {
            "position": sol.frames.end_position.tolist(),
            "rotation": sol.frames.end_rotation.tolist(),
            "velocity": vel.end_twist[:3].tolist(),
            "angular_velocity": vel.end_twist[3:].tolist(),
        },
        "stiffness": st.stiffness.tolist(),
        "compliance": st.compliance.tolist(),
        "deformation": st.deformation.tolist(),
        "units": "SI (m, s, N, Pa); angles in rad; twists [v; omega], wrenches [F; T] at o_n in the base frame",
    })
    return doc


def solution_to_text(sol, certified=None):
    """The tables of :func:`shrm.io.tables.solution_to_text` (kept here for its callers)."""
    from .tables import solution_to_text as text

    return text(sol, certified=certified)
