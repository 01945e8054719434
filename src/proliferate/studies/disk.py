"""Disk study of one run: expansion flow and its deviations, global order, angles of
touching pairs and the orientation correlation with its fit (paper, Figure 3)."""

import numpy as np
import xarray as xr

from .. import analysis as A
from ..domains import domain
from .common import add_window_drifts, run_identity, steady_frames, window_drift


def study(traj, t_min, lag=0.2, angle_bins=18, r_edges=None, every=5, t_max=np.inf):
    """Disk observables of one run (paper, section on microdomains), as an xarray Dataset.

    ``dr_vr`` and ``v_dev`` from frames ``lag`` apart (time means over ``t >= t_min``);
    ``xi_global``, the time mean of the global scalar order; the folded angle histogram
    of touching pairs (``pair_angle_density``, density per degree on [0, 90]) and the
    orientation correlation ``corr(r)`` pooled over every ``every``-th frame, with its
    damped-oscillation fit ``corr_a``, ``corr_omega``, ``corr_mu`` (and errors).
    Frames after ``t_max`` are left out (for windowed statistics).
    """
    cfg = traj.config
    dom = domain(cfg)
    if not dom.radial:
        raise ValueError(f"{traj.source} is a {dom.name} run, not a disk run")
    frames = steady_frames(traj, t_min, t_max)
    if r_edges is None:
        R = dom.sampling_radius(frames[-1][1])
        r_edges = np.arange(0.5, 0.6 * R + 1e-9, 0.5)
    xi = [A.scalar_order(f["theta"]) for _t, f in frames]
    flows, flow_times = [], []
    for k0, k1 in A.lagged_pairs(traj, lag, t_min):
        if traj.time[k1] > t_max + 1e-9:
            continue
        v = A.frame_velocities(traj.frames[k0], traj.frames[k1], lag)
        flows.append(A.radial_flow(v["x0"], v["y0"], v["x1"], v["y1"], lag))
        flow_times.append(traj.time[k0])
    flows = np.array(flows) if flows else np.full((1, 2), np.nan)
    drift = {"v_dev": window_drift(flow_times, flows[:len(flow_times), 1]),
             "xi_global": window_drift([t for t, _ in frames], xi)}
    angles = []
    nb = len(r_edges) - 1
    sums = np.zeros(nb)
    counts = np.zeros(nb)
    for _t, f in frames[::every]:
        i, j = A.touching_pairs(f["x"], f["y"], f["theta"], f["length"], cfg["shape"], cfg["aspect"])
        angles.append(A.folded_angle_deg(f["theta"][i], f["theta"][j]))
        c, cnt = A.orientation_correlation(f["x"], f["y"], f["theta"], r_edges)
        ok = cnt > 0
        sums[ok] += c[ok] * cnt[ok]
        counts += cnt
    angles = np.concatenate(angles) if angles else np.zeros(0)
    density, a_edges = A.pair_angle_histogram(angles, bins=angle_bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)
    r_mid = 0.5 * (r_edges[1:] + r_edges[:-1])
    try:
        fit = A.fit_damped_oscillation(r_mid, corr, weights=counts)
    except ValueError:
        fit = {k: np.nan for k in ("a", "omega", "mu", "a_err", "omega_err", "mu_err")}
        fit["resolved"] = False
    u = {"units": "1"}
    ds = xr.Dataset(
        {
            "dr_vr": ((), float(np.nanmean(flows[:, 0])), {**u, "long_name": "radial velocity gradient (mean field Lambda/2)"}),
            "v_dev": ((), float(np.nanmean(flows[:, 1])), {**u, "long_name": "mean deviation from the radial mean-field flow"}),
            "xi_global": ((), float(np.mean(xi)), {**u, "long_name": "time mean of the global scalar order"}),
            "v_dev_time_std": ((), float(np.nanstd(flows[:, 1])), {**u, "long_name": "spread of v_dev over its frame pairs"}),
            "xi_global_time_std": ((), float(np.std(xi)), {**u, "long_name": "spread of the global scalar order over frames"}),
            "pair_angle_density": ("angle", density, {"units": "1/degree", "long_name": "folded angle density of touching pairs"}),
            "corr": ("r", corr, {**u, "long_name": "orientation correlation <cos 2(phi_i - phi_j)>"}),
            "corr_pairs": ("r", counts, {**u, "long_name": "pairs per bin, pooled"}),
        },
        coords={"angle": ("angle", 0.5 * (a_edges[1:] + a_edges[:-1]), {"units": "degree"}),
                "r": ("r", r_mid, {**u, "long_name": "pair distance"})},
    )
    add_window_drifts(ds, drift)
    ds["corr_resolved"] = ((), float(fit["resolved"]), {**u, "long_name": "1 if the fitted decay length reaches the bin spacing, else 0 (a is then an extrapolation)"})
    for key in ("a", "omega", "mu"):
        ds[f"corr_{key}"] = ((), float(fit[key]), {**u, "long_name": f"damped-oscillation fit: {key}"})
        ds[f"corr_{key}_err"] = ((), float(fit[f"{key}_err"]), {**u, "long_name": f"standard error of corr_{key}"})
    ds.attrs.update(**run_identity(cfg, with_config=True), steady_state_from=float(t_min), lag=float(lag))
    return ds
