"""Scene size: how the channel figures' quantities depend on domain width and run length.

One channel run per (shape, width), the channel 1.5 widths long; statistics over the
window [t_end_window - span, t_end_window] for several window ends, so one run answers
both "how wide" and "how long". Quantities: ``Q_yy``, ``stress_anisotropy``
(sigma_xx / sigma_yy of the centre band), ``dvy_dy``, each with its standard deviation
over the window's frames (the error bar the defaults are judged against).
"""

import numpy as np
import xarray as xr

from ..io import read_trajectory
from ..statistics import channel_statistics

QUANTITIES = ("Q_yy", "stress_anisotropy", "dvy_dy")


def scene_statistics(path, window_ends, span, band):
    """Dataset over ``window_end`` for one run: mean and time std of each quantity."""
    traj = read_trajectory(path)
    cfg = traj.config
    means = {q: [] for q in QUANTITIES}
    stds = {q: [] for q in QUANTITIES}
    for end in window_ends:
        ds = channel_statistics(path, t_min=end - span, band=band)
        sel = ds["time"] <= end + 1e-9
        q = ds["Q_yy_t"].where(sel, drop=True).values
        aniso = (ds["sigma_xx_t"] / ds["sigma_yy_t"]).where(sel, drop=True).values
        means["Q_yy"].append(q.mean())
        stds["Q_yy"].append(q.std())
        means["stress_anisotropy"].append(aniso.mean())
        stds["stress_anisotropy"].append(aniso.std())
        means["dvy_dy"].append(float(ds["dvy_dy_mean"]))  # whole window after t_min
        stds["dvy_dy"].append(np.nan)
    out = xr.Dataset({**{q: ("window_end", np.array(means[q])) for q in QUANTITIES},
                      **{f"{q}_time_std": ("window_end", np.array(stds[q])) for q in QUANTITIES}},
                     coords={"window_end": ("window_end", np.asarray(window_ends, dtype=float))})
    out.attrs.update(shape=cfg["shape"], aspect=float(cfg["aspect"]), channel_width=float(cfg["channel_width"]),
                     span=float(span), band=float(band))
    return out


def aggregate_scene(paths):
    """Stack per-run scene statistics over (shape, width)."""
    rows = [xr.load_dataset(p) for p in paths]
    shapes = sorted({r.attrs["shape"] for r in rows})
    widths = sorted({float(r.attrs["channel_width"]) for r in rows})
    ends = rows[0]["window_end"].values
    data = {}
    for name in rows[0].data_vars:
        arr = np.full((len(shapes), len(widths), len(ends)), np.nan)
        for r in rows:
            arr[shapes.index(r.attrs["shape"]), widths.index(float(r.attrs["channel_width"]))] = r[name].values
        data[name] = (("shape", "width", "window_end"), arr)
    ds = xr.Dataset(data, coords={"shape": shapes, "width": widths, "window_end": ends})
    ds["aspect"] = ("shape", [float(next(r.attrs["aspect"] for r in rows if r.attrs["shape"] == s)) for s in shapes])
    ds.attrs.update(span=rows[0].attrs["span"], band=rows[0].attrs["band"])
    return ds
