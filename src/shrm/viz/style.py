"""Colours and line styles shared by the static figures and the viewer (one place)."""

#: leg drawing styles: colour, line style (matplotlib), dash (plotly), label
LEG_STYLE = {
    "UPS": {"color": "#e66101", "ls": "-", "dash": "solid", "label": "UPS leg (legs 1, 3)"},
    "RPS": {"color": "#5e3c99", "ls": "-", "dash": "solid", "label": "RPS leg (leg 2)"},
    "PS": {"color": "#222222", "ls": "--", "dash": "dash", "label": "PS leg (passive, O_i to o_i)"},
}
BASE_COLOR = "#7f7f7f"
PLATFORM_COLOR = "#0a8f8f"
END_COLOR = "#c51b7d"
#: frame axes x, y, z
AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")
ELLIPSOID_COLOR = "#1f78b4"
LOAD_COLOR = "#000000"
