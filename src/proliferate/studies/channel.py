"""Channel study of one run: order, stresses and flow in the central band, and the
stress profile along the channel (paper, Figure 2)."""

import numpy as np
import xarray as xr

from .. import analysis as A
from ..domains import domain
from .common import add_window_drifts, run_identity, steady_frames, window_drift


def study(traj, t_min, band, profile_bins=12, lag=0.1):
    """Channel observables of one run, as an xarray Dataset.

    Time series over the frames with ``t >= t_min``: ``Q_yy`` (central band ``|y| < band``),
    ``sigma_xx``, ``sigma_yy`` (same band), ``dvy_dy`` (frames ``lag`` apart); the
    time-averaged profile ``sigma_yy_profile(y)``; and their means as scalars
    (``*_mean``) with standard deviations over time (``*_std``).
    """
    cfg = traj.config
    dom = domain(cfg)
    if dom.radial:
        raise ValueError(f"{traj.source} is a {dom.name} run, not a channel run")
    width, length = dom.width, dom.length
    frames = steady_frames(traj, t_min)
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
        v = A.frame_velocities(traj.frames[k0], traj.frames[k1], lag, period_x=dom.period_x)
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
    with np.errstate(invalid="ignore", divide="ignore"):  # an empty band early on: NaN, not a warning
        aniso = np.array(sx) / np.array(sy)
    drift = {"Q_yy": window_drift(times, q), "stress_anisotropy": window_drift(times, aniso)}
    add_window_drifts(ds, drift)
    ds["dvy_dy_mean"] = ((), float(np.mean(grads)) if grads else np.nan,
                         {"long_name": "mean d v_y / d y (mean field: Lambda, 0.6836 for rates on [3/4, 5/4])", "units": "1"})
    ds.attrs.update(**run_identity(cfg, with_config=True), steady_state_from=float(t_min), centre_band=float(band))
    return ds
