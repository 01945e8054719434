"""Per-run statistics (one trajectory in, one small netCDF out) and their aggregation.

Data flow: trajectory (engine) -> per-run statistics (this module) -> aggregate over the
grid (this module) -> figures (``proliferate.plots``), each step reading only the
previous one.
"""

import json

import numpy as np
import xarray as xr

from . import analysis as A
from .io import read_trajectory


def _steady_frames(traj, t_min):
    frames = [(t, f) for t, f in zip(traj.time, traj.frames) if t >= t_min - 1e-9]
    if not frames:
        raise ValueError(
            f"no frame at or after steady_state_from = {t_min} (the run ends at t = {traj.time[-1]:.4g}); "
            "lower 'steady_state_from' or raise 't_end'"
        )
    return frames


def channel_statistics(path, t_min, band, profile_bins=12, lag=0.1):
    """Channel observables of one run, as an xarray Dataset.

    Time series over the frames with ``t >= t_min``: ``Q_yy`` (central band ``|y| < band``),
    ``sigma_xx``, ``sigma_yy`` (same band), ``dvy_dy`` (frames ``lag`` apart); the
    time-averaged profile ``sigma_yy_profile(y)``; and their means as scalars
    (``*_mean``) with standard deviations over time (``*_std``).
    """
    traj = read_trajectory(path)
    cfg = traj.config
    if cfg["geometry"] != "channel":
        raise ValueError(f"{path} is a {cfg['geometry']} run, not a channel run")
    width, length = cfg["channel_width"], cfg["channel_length"]
    frames = _steady_frames(traj, t_min)
    times = np.array([t for t, _ in frames])
    q, sx, sy = [], [], []
    edges = np.linspace(-length / 2, length / 2, profile_bins + 1)
    prof = np.zeros(profile_bins)
    for _t, f in frames:
        q.append(A.channel_order(f["y"], f["theta"], band))
        s = A.channel_centre_stress(f["y"], f["sxx"], f["syy"], f["sxy"], width, band)
        sx.append(s[0])
        sy.append(s[1])
        prof += A.stress_profile(f["y"], f["sxx"], f["syy"], width, edges)[1]
    prof /= len(frames)
    grads = []
    for k0, k1 in A.lagged_pairs(traj, lag, t_min):
        v = A.frame_velocities(traj.frames[k0], traj.frames[k1], lag, period_x=width)
        grads.append(A.channel_flow(v["y0"], v["y1"], lag))
    ds = xr.Dataset(
        {
            "Q_yy_t": ("time", np.array(q), {"long_name": "channel order Q_yy in the central band", "units": "1"}),
            "sigma_xx_t": ("time", np.array(sx), {"long_name": "stress sigma_xx in the central band", "units": "1"}),
            "sigma_yy_t": ("time", np.array(sy), {"long_name": "stress sigma_yy in the central band", "units": "1"}),
            "sigma_yy_profile": ("y", prof, {"long_name": "time-averaged sigma_yy(y)", "units": "1"}),
        },
        coords={"time": ("time", times, {"units": "1", "long_name": "time [1/<gamma>]"}),
                "y": ("y", 0.5 * (edges[1:] + edges[:-1]), {"units": "1", "long_name": "position along the channel"})},
    )
    for name in ("Q_yy", "sigma_xx", "sigma_yy"):
        ds[f"{name}_mean"] = ((), float(np.mean(ds[f"{name}_t"])), {"long_name": f"time mean of {name}", "units": "1"})
        ds[f"{name}_std"] = ((), float(np.std(ds[f"{name}_t"])), {"long_name": f"standard deviation over time of {name}", "units": "1"})
    ds["dvy_dy_mean"] = ((), float(np.mean(grads)) if grads else np.nan,
                         {"long_name": "mean d v_y / d y (mean field: Lambda = 0.6836)", "units": "1"})
    ds.attrs.update(shape=cfg["shape"], aspect=float(cfg["aspect"]), seed=int(cfg["seed"]),
                    steady_state_from=float(t_min), centre_band=float(band), source_config=json.dumps(cfg, sort_keys=True))
    return ds


AGGREGATE_CHANNEL = ("Q_yy", "sigma_xx", "sigma_yy", "dvy_dy")


def aggregate_channel(paths):
    """Stack per-run channel statistics into one Dataset over (shape, a_d, seed)."""
    rows = [xr.load_dataset(p) for p in paths]
    shapes = sorted({r.attrs["shape"] for r in rows})
    aspects = sorted({float(r.attrs["aspect"]) for r in rows})
    seeds = sorted({int(r.attrs["seed"]) for r in rows})
    ny = len(rows[0]["y"])
    shape3 = (len(shapes), len(aspects), len(seeds))
    data = {name: np.full(shape3, np.nan) for name in AGGREGATE_CHANNEL}
    prof = np.full(shape3 + (ny,), np.nan)
    for r in rows:
        idx = (shapes.index(r.attrs["shape"]), aspects.index(float(r.attrs["aspect"])), seeds.index(int(r.attrs["seed"])))
        for name in AGGREGATE_CHANNEL:
            data[name][idx] = float(r[f"{name}_mean"])
        prof[idx] = r["sigma_yy_profile"].values
    dims = ("shape", "a_d", "seed")
    longs = {"Q_yy": "channel order Q_yy (central band, time mean)",
             "sigma_xx": "stress sigma_xx, channel centre (time mean; zeta = 1)",
             "sigma_yy": "stress sigma_yy, channel centre (time mean; zeta = 1)",
             "dvy_dy": "velocity gradient d v_y / d y (time mean)"}
    ds = xr.Dataset({name: (dims, data[name], {"long_name": longs[name], "units": "1"}) for name in AGGREGATE_CHANNEL},
                    coords={"shape": list(shapes), "a_d": aspects, "seed": seeds, "y": rows[0]["y"].values})
    ds["sigma_yy_profile"] = (dims + ("y",), prof, {"long_name": "time-averaged sigma_yy(y)", "units": "1"})
    ds.attrs.update(steady_state_from=rows[0].attrs["steady_state_from"], centre_band=rows[0].attrs["centre_band"])
    return ds
