"""JSON document and human-readable tables of an :class:`~shrm.solve.ArmSolution`.

JSON keys are a public interface (README.md): later versions add keys, never rename them.
Angles are in radians in JSON; degrees appear only in the tables.
"""
import numpy as np

from ..conventions import SPRING_LABELS
from ..modules.ups_ps_rps.scale import size_exponents
from ..modules.ups_ps_rps.singularity import leg_sigma_min
from ..tolerances import DISPLAY_REAL_TOL, NEAR_SINGULAR_SIGMA


def modes_sigma_min(sol):
    """sigma_min (:func:`leg_sigma_min`) of every real mode of every module of a solution, in
    one batched call: a list of (m_k,) arrays."""
    cfg = sol.config
    counts = [len(ms.modes) for ms in sol.modules]
    if not sum(counts):
        return [np.zeros(0) for _ in counts]
    L = np.repeat([mc.L for mc in cfg.modules], counts)
    l = np.repeat([mc.l for mc in cfg.modules], counts)
    smin = leg_sigma_min(L, l, np.concatenate([ms.modes for ms in sol.modules]))
    return np.split(smin, np.cumsum(counts)[:-1])


def _mode_dict(p, res=None):
    d = {"Z": float(p[0]), "beta": float(p[1]), "lambda": float(p[2])}
    if res is not None:
        d["residual"] = float(res)
    return d


def certified_dict(cert, k):
    """The ``certified`` entry of module k (0-based) of a CertifiedFKResult of the arm's
    modules (batch shape (n,)): ``count``, ``modes`` [{"Z", "beta", "lambda", "radius"}]
    sorted by Z (radius in Z/L and rad, docs/certification.md), ``precision_bits``."""
    v = cert.valid[k]
    order = np.argsort(cert.poses[k][v][:, 0], kind="stable")
    modes = [dict(_mode_dict(p), radius=float(r)) for p, r in zip(cert.poses[k][v][order], cert.radius[k][v][order])]
    return {"count": int(cert.count[k]), "modes": modes, "precision_bits": int(cert.precision_bits[k])}


def solution_to_json(sol, certified=None):
    """The ``shrm solve --json`` document as a dict; with ``certified`` (a CertifiedFKResult
    of the modules, ``shrm solve --certify``) every module gains a ``certified`` entry."""
    cfg, st, vel = sol.config, sol.statics, sol.velocity
    certified = getattr(sol, "certified", None) if certified is None else certified
    mods = []
    sigma = modes_sigma_min(sol)
    for k, (mc, ms) in enumerate(zip(cfg.modules, sol.modules)):
        smin = sigma[k]
        working = _mode_dict(ms.working)
        working["how"] = ms.how
        working["index"] = int(ms.working_index)
        working.update({key: v for key, v in ms.info.items()})
        tw = vel.module_twists[k]
        mods.append({
            "index": ms.index, "L": mc.L, "l": mc.l, "legs": list(mc.legs), "rates": list(mc.rates),
            "material": dict(mc.material),
            "roots_Z": [[float(z.real), float(z.imag)] for z in ms.roots],
            "assembly_modes": [dict(_mode_dict(p, r), sigma_min=float(sv), near_singular=bool(ns))
                               for p, r, sv, ns in zip(ms.modes, ms.residuals, smin, ms.near_singular)],
            "count_certain": ms.count_certain,
            "working": working,
            "velocity": {"v": tw[:3].tolist(), "omega": tw[3:].tolist()},
            "leg_forces": st.forces[k, :3].tolist(),
            "constraint_forces": st.forces[k, 3:].tolist(),
            "leg_deformations": st.deflections[k, :3].tolist(),
            "constraint_deformations": st.deflections[k, 3:].tolist(),
            "spring_stiffness": st.spring_stiffness[k].tolist(),
            "jacobian_cond": float(st.cond[k]),
            "base_frame": sol.frames.base2world[k].tolist(),
            "platform_frame": sol.frames.platform2world[k].tolist(),
        })
        if certified is not None:
            mods[-1]["certified"] = certified_dict(certified, k)
    return {
        "title": cfg.title,
        "twist_deg": cfg.twist_deg,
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
    }


#: |x| from which the tables print a number as mantissa and exponent (fixed-point digits of
#: larger numbers only make the columns unreadable)
FIXED_MAX = 1e9


def _num(x, digits, flag=""):
    """x with ``digits`` decimals, fixed-point below FIXED_MAX and in exponent form from there on;
    ``flag`` " " or "+" as in format()."""
    x = float(x)
    if abs(x) >= FIXED_MAX:
        return f"{x:{flag}.{digits}e}"
    return f"{x:{flag}.{digits}f}"


def _fmt_root(z, unit=1.0):
    """A root (m) for the tables: real when |Im z| <= DISPLAY_REAL_TOL max(unit, |z|), ``unit``
    the module's unit of length (1 m, or 2**k m for a module solved at the scale 2**-k)."""
    if abs(z.imag) <= DISPLAY_REAL_TOL * max(unit, abs(z)):
        return _num(z.real, 6, " ")
    return _num(z.real, 6, " ") + _num(z.imag, 6, "+") + "i"


def _table(headers, rows):
    cols = [list(map(str, c)) for c in zip(headers, *rows)]
    widths = [max(len(x) for x in c) for c in cols]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths))
    out = [line, "  ".join("-" * w for w in widths)]
    for r in rows:
        out.append("  ".join(str(x).rjust(w) for x, w in zip(r, widths)))
    return "\n".join(out)


def solution_to_text(sol, certified=None):
    """Tables a person reads: roots, modes and working mode per module, then the arm; with
    ``certified`` (a CertifiedFKResult of the modules) the certified count of each module."""
    cfg, st, vel = sol.config, sol.statics, sol.velocity
    certified = getattr(sol, "certified", None) if certified is None else certified
    out = []
    if cfg.title:
        out += [cfg.title, "=" * len(cfg.title), ""]
    out.append(f"{cfg.n} modules, twist {cfg.twist_deg:g} deg; SI units, angles in deg in these tables")
    sigma = modes_sigma_min(sol)
    for mc, ms, smin in zip(cfg.modules, sol.modules, sigma):
        out += ["", f"Module {ms.index}: L = {mc.L:g} m, l = {mc.l:g} m, legs = {list(mc.legs)} m",
                "  24 roots Z (m) of the forward-kinematics polynomial:"]
        k = size_exponents(mc.L)
        unit = 1.0 if k is None else float(np.ldexp(1.0, int(k)))
        roots = [_fmt_root(z, unit) for z in ms.roots]
        for i in range(0, 24, 4):
            out.append("    " + "  ".join(f"{r:>22}" for r in roots[i:i + 4]))
        rows = []
        for j, (p, r, sv) in enumerate(zip(ms.modes, ms.residuals, smin)):
            mark = "<- working" if j == ms.working_index else ""
            if sv < NEAR_SINGULAR_SIGMA:
                mark = (mark + " (near-singular)").strip()
            rows.append((j, _num(p[0], 6), _num(np.rad2deg(p[1]), 4), _num(np.rad2deg(p[2]), 4), f"{r:.1e}",
                         f"{sv:.3g}", mark))
        if certified is not None:
            out.append(f"  {len(ms.modes)} real assembly modes, certified (each proven; the count is exact):")
        elif ms.count_certain:
            out.append(f"  {len(ms.modes)} real assembly modes:")
        else:
            out.append(
                f"  {len(ms.modes)} real assembly modes (count uncertain: roots nearly meet at the real axis,"
                " a near-singular module; `shrm solve --certify` proves the count):")
        out += ["    " + s for s in _table(("#", "Z (m)", "beta (deg)", "lambda (deg)", "residual (m)",
                                              "sigma_min", ""), rows).splitlines()]
        out.append(f"  working mode: #{ms.working_index} by {ms.how}")
        if certified is not None:
            k = ms.index - 1
            out.append(f"  certified: {int(certified.count[k])} real assembly modes, proven "
                       f"(max enclosure radius {np.nanmax(certified.radius[k], initial=0.0):.1e}, "
                       f"{int(certified.precision_bits[k])} bits)")
    p, R = sol.frames.end_position, sol.frames.end_rotation
    out += ["", "Terminal platform (base frame m_10)",
            f"  o_n = [{_num(p[0], 6)}, {_num(p[1], 6)}, {_num(p[2], 6)}] m",
            "  R   = " + "\n        ".join("[" + ", ".join(_num(x, 6, " ") for x in row) + "]" for row in R)]
    v = vel.end_twist
    out += ["", "Velocity (paper Sec. 3; leg rates from the config)",
            f"  v_on  = [{_num(v[0], 6)}, {_num(v[1], 6)}, {_num(v[2], 6)}] m/s",
            f"  omega = [{_num(v[3], 6)}, {_num(v[4], 6)}, {_num(v[5], 6)}] rad/s"]
    rows = [(ms.index, *[_num(x, 6) for x in vel.module_twists[k]], f"{st.cond[k]:.3g}")
            for k, ms in enumerate(sol.modules)]
    out += ["  module twists (m_i0; m/s, rad/s):"]
    out += ["    " + s for s in _table(("module", "vx", "vy", "vz", "wx", "wy", "wz", "cond J"), rows).splitlines()]
    F = cfg.force + cfg.torque
    out += ["", f"Statics under W = [{', '.join(f'{x:g}' for x in F)}] (N, N m) at o_n; tension positive (cf. Table III)"]
    rows = [(ms.index, *[_num(x, 4) for x in st.forces[k]]) for k, ms in enumerate(sol.modules)]
    out += ["    " + s for s in _table(("module", *(f"F {s} (N)" for s in SPRING_LABELS)), rows).splitlines()]
    out += ["", "Spring deflections (cf. Table IV), m"]
    rows = [(ms.index, *[f"{x:.4e}" for x in st.deflections[k]]) for k, ms in enumerate(sol.modules)]
    out += ["    " + s for s in _table(("module", *(f"d {s}" for s in SPRING_LABELS)), rows).splitlines()]
    d = st.deformation
    out += ["", "End deformation C W (cf. Table V)",
            f"  dp = [{_num(d[0] * 1e3, 6)}, {_num(d[1] * 1e3, 6)}, {_num(d[2] * 1e3, 6)}] mm",
            f"  dtheta = [{d[3]:.6e}, {d[4]:.6e}, {d[5]:.6e}] rad",
            "", "Stiffness K at o_n, base frame ([translation; rotation]; N/m, N/rad, N m/m, N m/rad)"]
    out += ["  " + " ".join(f"{x: .5e}" for x in row) for row in st.stiffness]
    return "\n".join(out)
