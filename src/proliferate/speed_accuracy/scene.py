"""Scene size: how the figures' quantities depend on domain size and run length.

One run per (shape, geometry, size): channels of width ``size`` (1.5 widths long) and
disks of radius ``size``. Statistics over windows ``(end - span, end]`` for several
window ends, so one run answers both "how large" and "how long". Quantities:

- channel (Figure 2): ``Q_yy``, ``stress_anisotropy`` (sigma_xx / sigma_yy of the centre
  band), ``dvy_dy``;
- disk (Figure 3): ``v_dev``, ``xi_global``, ``decay_length`` = 1/(omega mu) of the
  correlation fit (NaN where the fit is not resolved).

Channel quantities carry their standard deviation over the window's frames
(``*_time_std``), the error bar the defaults are judged against; v_dev and xi_global
theirs over frame pairs and frames (since session 15).
"""

import numpy as np
import xarray as xr

from ..domains import domain
from ..io import read_trajectory
from ..studies import channel, disk

QUANTITIES = {"channel": ("Q_yy", "stress_anisotropy", "dvy_dy"), "disk": ("v_dev", "xi_global", "decay_length")}
SIZE_KEY = {"channel": "channel_width", "disk": "disk_radius"}


def _channel_window(traj, end, span, band):
    ds = channel.study(traj, t_min=end - span, band=band)
    sel = ds["time"] <= end + 1e-9
    q = ds["Q_yy_t"].where(sel, drop=True).values
    aniso = (ds["sigma_xx_t"] / ds["sigma_yy_t"]).where(sel, drop=True).values
    # dvy_dy: time mean over every frame pair after the window's start
    return ({"Q_yy": q.mean(), "stress_anisotropy": aniso.mean(), "dvy_dy": float(ds["dvy_dy_mean"])},
            {"Q_yy": q.std(), "stress_anisotropy": aniso.std(), "dvy_dy": np.nan})


def _disk_window(traj, end, span):
    ds = disk.study(traj, t_min=end - span, t_max=end)
    resolved = bool(ds["corr_resolved"]) if "corr_resolved" in ds else True
    decay = 1.0 / float(ds["corr_omega"] * ds["corr_mu"]) if resolved else np.nan
    means = {"v_dev": float(ds["v_dev"]), "xi_global": float(ds["xi_global"]), "decay_length": decay}
    return means, {"v_dev": float(ds["v_dev_time_std"]), "xi_global": float(ds["xi_global_time_std"]), "decay_length": np.nan}


def scene_statistics(run, window_ends, span, band, require_complete=True):
    """Dataset over ``window_end`` for one run (a path or a read trajectory): mean
    (and, in the channel, time std) of each quantity of its geometry."""
    traj = read_trajectory(run, require_complete=require_complete) if isinstance(run, str) else run  # once
    cfg = traj.config
    geometry = cfg["geometry"]
    names = QUANTITIES[geometry]
    means = {q: [] for q in names}
    stds = {q: [] for q in names}
    for end in window_ends:
        m, sd = _disk_window(traj, end, span) if domain(cfg).radial else _channel_window(traj, end, span, band)
        for q in names:
            means[q].append(m[q])
            stds[q].append(sd[q])
    out = xr.Dataset({**{q: ("window_end", np.array(means[q])) for q in names},
                      **{f"{q}_time_std": ("window_end", np.array(stds[q])) for q in names}},
                     coords={"window_end": ("window_end", np.asarray(window_ends, dtype=float))})
    out.attrs.update(shape=cfg["shape"], aspect=float(cfg["aspect"]), geometry=geometry,
                     size=float(cfg[SIZE_KEY[geometry]]), span=float(span), band=float(band))
    return out


def aggregate_scene(paths):
    """Stack per-run scene statistics: channel quantities over (shape, width,
    window_end), disk quantities over (shape, radius, window_end)."""
    rows = [xr.load_dataset(p) for p in paths]
    shapes = sorted({r.attrs["shape"] for r in rows})
    ends = rows[0]["window_end"].values
    data, coords = {}, {"shape": shapes, "window_end": ends}
    for geometry, size_dim in (("channel", "width"), ("disk", "radius")):
        mine = [r for r in rows if r.attrs["geometry"] == geometry]
        if not mine:
            continue
        sizes = sorted({float(r.attrs["size"]) for r in mine})
        coords[size_dim] = sizes
        for name in mine[0].data_vars:
            arr = np.full((len(shapes), len(sizes), len(ends)), np.nan)
            for r in mine:
                arr[shapes.index(r.attrs["shape"]), sizes.index(float(r.attrs["size"]))] = r[name].values
            data[name] = (("shape", size_dim, "window_end"), arr)
    ds = xr.Dataset(data, coords=coords)
    ds["aspect"] = ("shape", [float(next(r.attrs["aspect"] for r in rows if r.attrs["shape"] == s)) for s in shapes])
    ds.attrs.update(span=rows[0].attrs["span"], band=rows[0].attrs["band"])
    return ds
