"""Human-readable tables of an :class:`~shrm.arm.solve.ArmSolution` (``shrm solve``).

Every module's rows use its type's names (:class:`shrm.modules.base.ModuleType`): its own
parameters (``config_keys``), pose coordinates (``pose_names``, ``pose_units``: lengths in m,
angles shown in deg), roots (``max_modes``) and springs (``spring_labels``).
"""
import numpy as np

from ..tolerances import DISPLAY_REAL_TOL, NEAR_SINGULAR_SIGMA
from .report import _certified_slots, modes_sigma_min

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
    """A root for the tables: real when |Im z| <= DISPLAY_REAL_TOL max(unit, |z|), ``unit`` the
    module's unit of length (1 m, or 2**k m for a module solved at the scale 2**-k)."""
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


def _pose_columns(module):
    """(headers, formatter of a pose) of a module's pose coordinates: lengths in m with 6
    decimals, angles in deg with 4."""
    heads = [f"{n} ({'m' if u == 'm' else 'deg'})" for n, u in zip(module.pose_names, module.pose_units)]
    lengths = module.pose_is_length

    def cells(p):
        return [_num(x, 6) if is_len else _num(np.rad2deg(x), 4) for x, is_len in zip(p, lengths)]
    return heads, cells


def _header(mc, mixed):
    """The first line of a module's section: its parameters and legs (and type when mixed)."""
    units = dict(type(mc.module).config_keys)
    own = ", ".join(f"{k} = {v:g} {units[k]}" for k, v in mc.params.items())
    return f"{own}, legs = {list(mc.legs)} m" + (f" ({mc.type})" if mixed else "")


def _roots(mc, ms):
    """The lines of a module's roots (none when its type gives none), four to a line."""
    if ms.roots is None:
        return []
    m = mc.module
    unit = float(m.length_unit)
    roots = [_fmt_root(z, unit) for z in ms.roots]
    label = m.root_label or f"{m.pose_names[0]} ({m.pose_units[0]})"
    out = [f"  {len(roots)} roots {label} of the forward-kinematics polynomial:"]
    for i in range(0, len(roots), 4):
        out.append("    " + "  ".join(f"{r:>22}" for r in roots[i:i + 4]))
    return out


def _modes(mc, ms, smin, certified):
    """The lines of a module's real modes and its working mode."""
    heads, cells = _pose_columns(mc.module)
    rows = []
    for j, (p, r, sv) in enumerate(zip(ms.modes, ms.residuals, smin)):
        mark = "<- working" if j == ms.working_index else ""
        if sv < NEAR_SINGULAR_SIGMA:
            mark = (mark + " (near-singular)").strip()
        rows.append((j, *cells(p), f"{r:.1e}", f"{sv:.3g}", mark))
    if certified is not None and ms.count_certain:
        out = [f"  {len(ms.modes)} real assembly modes, certified (each proven; the count is exact):"]
    elif certified is not None:
        out = [f"  {len(ms.modes)} real assembly modes, certified (each proven; the count is a proven lower bound: "
               "not every solution of the module's system was proven, e.g. solutions at infinity):"]
    elif ms.count_certain:
        out = [f"  {len(ms.modes)} real assembly modes:"]
    else:
        out = [f"  {len(ms.modes)} real assembly modes (count uncertain: roots nearly meet at the real axis,"
               " a near-singular module; `shrm solve --certify` proves the count):"]
    out += ["    " + s for s in _table(("#", *heads, "residual (m)", "sigma_min", ""), rows).splitlines()]
    out.append(f"  working mode: #{ms.working_index} by {ms.how}")
    if certified is not None:
        cert, k = certified
        out.append(f"  certified: {int(cert.count[k])} real assembly modes, proven "
                   f"(max enclosure radius {np.nanmax(cert.radius[k], initial=0.0):.1e}, "
                   f"{int(cert.precision_bits[k])} bits)")
    return out


def _spring_labels(cfg):
    """The spring labels of the statics tables: the modules' type's, or s1.. when types differ."""
    labels = {tuple(mc.module.spring_labels) for mc in cfg.modules}
    return labels.pop() if len(labels) == 1 else tuple(f"s{j + 1}" for j in range(6))


def _twist_line(cfg, sol):
    """The line under the title: modules, twist (per module when a module gives its own)."""
    line = f"{cfg.n} modules, twist {cfg.twist_deg:g} deg; SI units, angles in deg in these tables"
    if any(mc.twist_deg is not None for mc in cfg.modules):
        line += "\n  twist angles (deg): " + ", ".join(f"{np.rad2deg(a):g}" for a in sol.arm.twist_angles)
    return line


def _arm_lines(sol):
    """The arm's end frame, velocity, statics and stiffness."""
    cfg, st, vel = sol.config, sol.statics, sol.velocity
    p, R = sol.frames.end_position, sol.frames.end_rotation
    out = ["", "Terminal platform (base frame m_10)",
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
    F, labels = cfg.force + cfg.torque, _spring_labels(cfg)
    out += ["", f"Statics under W = [{', '.join(f'{x:g}' for x in F)}] (N, N m) at o_n; tension positive (cf. Table III)"]
    rows = [(ms.index, *[_num(x, 4) for x in st.forces[k]]) for k, ms in enumerate(sol.modules)]
    out += ["    " + s for s in _table(("module", *(f"F {s} (N)" for s in labels)), rows).splitlines()]
    out += ["", "Spring deflections (cf. Table IV), m"]
    rows = [(ms.index, *[f"{x:.4e}" for x in st.deflections[k]]) for k, ms in enumerate(sol.modules)]
    out += ["    " + s for s in _table(("module", *(f"d {s}" for s in labels)), rows).splitlines()]
    d = st.deformation
    out += ["", "End deformation C W (cf. Table V)",
            f"  dp = [{_num(d[0] * 1e3, 6)}, {_num(d[1] * 1e3, 6)}, {_num(d[2] * 1e3, 6)}] mm",
            f"  dtheta = [{d[3]:.6e}, {d[4]:.6e}, {d[5]:.6e}] rad",
            "", "Stiffness K at o_n, base frame ([translation; rotation]; N/m, N/rad, N m/m, N m/rad)"]
    out += ["  " + " ".join(f"{x: .5e}" for x in row) for row in st.stiffness]
    return out


def solution_to_text(sol, certified=None):
    """Tables a person reads: roots, modes and working mode per module, then the arm; with
    ``certified`` (the certified results of the modules; default the solution's own) the
    certified count of each module."""
    cfg = sol.config
    certified = getattr(sol, "certified", None) if certified is None else certified
    slots = _certified_slots(sol, certified)
    mixed = len({mc.type for mc in cfg.modules} | {cfg.type}) > 1
    out = []
    if cfg.title:
        out += [cfg.title, "=" * len(cfg.title), ""]
    out.append(_twist_line(cfg, sol))
    for k, (mc, ms, smin) in enumerate(zip(cfg.modules, sol.modules, modes_sigma_min(sol))):
        out += ["", f"Module {ms.index}: {_header(mc, mixed)}", *_roots(mc, ms), *_modes(mc, ms, smin, slots[k])]
    return "\n".join(out + _arm_lines(sol))
