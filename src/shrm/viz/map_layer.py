"""A sweep's map as a layer of the HTML viewer (``shrm view CONFIG --map MAP.zarr``): a plotly
scatter3d trace of the OK end positions o_n in the base frame m_10 (m), the frame of the arm
the viewer draws, coloured by a field (:mod:`shrm.sweep.fields`).

At most :data:`CLOUD_POINTS_MAX` points are drawn: the k OK samples evenly strided (the samples
round(j (k - 1) / (P - 1)), j = 0 .. P - 1, deterministic), the count stated in the trace name.
"""
import json

import numpy as np

from ..errors import ShrmError
from .map_figure import uses_log

#: the most points of the map's cloud in the viewer (a WebGL scatter of 2e4 points stays fluid)
CLOUD_POINTS_MAX = 20000


def subsample(k, most=CLOUD_POINTS_MAX):
    """(P,) int: P = min(k, most) evenly strided, increasing indices of 0 .. k - 1."""
    if k <= most:
        return np.arange(k)
    return np.round(np.linspace(0, k - 1, most)).astype(np.int64)


def _geometry(cfg):
    """What fixes the base frame and the end point of an arm: each module's type and size
    parameters (its type's ``config_keys``), and the twist between modules (a dict of the
    parsed config, :meth:`ArmConfig.as_dict`; a module's own ``twist_deg`` too)."""
    from ..modules import module_type

    return ([(m["type"], *(m.get(k) for k, _ in module_type(m["type"]).config_keys), m.get("twist_deg"))
             for m in cfg["modules"]],
            cfg.get("twist_deg"))


def check_same_arm(cfg, m):
    """ShrmError unless the map ``m`` was swept on an arm of the geometry of ``cfg``."""
    try:
        swept = _geometry(json.loads(m.attrs["config"]))
    except (KeyError, TypeError, ValueError) as e:
        raise ShrmError(f"{m.path}: the map holds no readable config ({type(e).__name__})") from None
    if swept != _geometry(cfg.as_dict()):
        raise ShrmError(f"{m.path}: the map was swept on another arm (module types, sizes or twist_deg "
                        "differ from the config's); its cloud is not in this arm's frame")


def map_trace(f, *, most=CLOUD_POINTS_MAX):
    """The plotly scatter3d trace dict of a MapField's cloud (m, m_10), coloured by its values.

    Parameters
    ----------
    f : MapField
        The field on the map's ok samples.
    most : int
        The most points drawn.

    Returns
    -------
    dict
        A trace whose name says how many of the ok samples it draws and the field.
    """
    idx = subsample(len(f.values), most)
    p, v = f.positions[idx], f.values[idx]
    log = uses_log(v)
    c = np.log10(v) if log else v
    unit = f"log10({f.unit})" if log else f.unit
    name = f"sweep map: {len(idx)} of {len(f.values)} ok end positions, colour {f.name} ({f.unit})"
    text = [f"sample {int(i)}: {f.name} = {x:.4g} {f.unit}" for i, x in zip(f.index[idx], v)]
    return dict(type="scatter3d", mode="markers", name=name,
                x=p[:, 0].tolist(), y=p[:, 1].tolist(), z=p[:, 2].tolist(), text=text,
                hovertemplate="%{text}<br>o_n = (%{x:.3f}, %{y:.3f}, %{z:.3f}) m<extra></extra>",
                marker=dict(size=1.5, color=c.tolist(), colorscale="Viridis", opacity=0.6,
                            colorbar=dict(title=dict(text=f"{f.name}<br>({unit})"), x=1.0, len=0.6)))
