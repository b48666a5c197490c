"""Colours, line styles and labels shared by the static figures and the viewer (one place)."""
import numpy as np

#: leg drawing styles by the leg's joints (base to platform): colour, line style (matplotlib),
#: dash (plotly); a passive leg is dashed
LEG_STYLE = {
    "UPS": {"color": "#e66101", "ls": "-", "dash": "solid"},
    "RPS": {"color": "#5e3c99", "ls": "-", "dash": "solid"},
    "PS": {"color": "#222222", "ls": "--", "dash": "dash"},
}
#: colours of the leg kinds LEG_STYLE does not name, in turn
EXTRA_LEG_COLORS = ("#1b9e77", "#d95f02", "#e7298a", "#66a61e", "#a6761d")
BASE_COLOR = "#7f7f7f"
PLATFORM_COLOR = "#0a8f8f"
END_COLOR = "#c51b7d"
#: frame axes x, y, z
AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")
ELLIPSOID_COLOR = "#1f78b4"
LOAD_COLOR = "#000000"
#: Greek letters of pose coordinates named by their English names (labels)
GREEK = {"alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "theta": "θ", "phi": "φ", "psi": "ψ",
         "lambda": "λ"}


def leg_kinds(layouts):
    """(kind, actuated) of the legs of ``layouts`` (module layouts), first appearance first."""
    seen = []
    for layout in layouts:
        for g in layout:
            if (g.joints, g.actuated) not in seen:
                seen.append((g.joints, g.actuated))
    return seen


def leg_style(kind, layouts=None):
    """Style of the legs with joints ``kind`` (a string, or (joints, actuated)); with the arm's
    ``layouts`` also its legend label, e.g. "UPS leg (legs 1, 3)", "PS leg (passive, O_i to o_i)"."""
    joints, actuated = kind if isinstance(kind, tuple) else (kind, True)
    if joints in LEG_STYLE:
        st = dict(LEG_STYLE[joints])
    else:
        names = sorted({g.joints for layout in layouts or () for g in layout} - set(LEG_STYLE))
        i = names.index(joints) if joints in names else 0
        st = {"color": EXTRA_LEG_COLORS[i % len(EXTRA_LEG_COLORS)], "ls": "-" if actuated else "--",
              "dash": "solid" if actuated else "dash"}
    if layouts:
        first = next(lay for lay in layouts if any(g.joints == joints and g.actuated == actuated for g in lay))
        legs = [j for j, g in enumerate(first, start=1) if g.joints == joints and g.actuated == actuated]
        if actuated:
            st["label"] = f"{joints} leg ({'legs' if len(legs) > 1 else 'leg'} {', '.join(map(str, legs))})"
        else:
            g = first[legs[0] - 1]
            centre = not np.any(g.base) and not np.any(g.platform)
            st["label"] = f"{joints} leg (passive, O_i to o_i)" if centre else f"{joints} leg (passive)"
    return st


def plate_shape(m):
    """The word for a plate through m joints: "triangle", "quadrilateral" or "polygon"."""
    return {3: "triangle", 4: "quadrilateral"}.get(m, "polygon")


def plate_label(name, letter, m):
    """Legend label of a plate through m joints, e.g. "base triangle A_i1 A_i2 A_i3"."""
    return f"{name} {plate_shape(m)} " + " ".join(f"{letter}_i{j}" for j in range(1, m + 1))


def pose_text(module, pose):
    """A module's pose as a label, e.g. "Z = 1.2000 m, β = 3.00°, λ = -1.50°" (lengths in m to
    4 decimals, angles in degrees to 2)."""
    parts = []
    for name, unit, v in zip(module.pose_names, module.pose_units, pose):
        sym = GREEK.get(name, name)
        parts.append(f"{sym} = {np.rad2deg(v):.2f}°" if unit == "rad" else f"{sym} = {v:.4f} {unit}")
    return ", ".join(parts)
