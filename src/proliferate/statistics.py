"""Per-run statistics (one trajectory in, one small netCDF out) and their aggregation.

Data flow: trajectory (engine) -> per-run statistics (this module) -> aggregate over the
grid (this module) -> figures (``proliferate.plots``), each step reading only the
previous one.
"""

import json
import logging

import numpy as np
import xarray as xr

from . import analysis as A
from .domains import period_x
from .io import read_trajectory
from .growth import mean_growth_progress
from .shapes import ensemble_aspect

log = logging.getLogger("proliferate")


def _steady_frames(traj, t_min, t_max=np.inf):
    frames = [(t, f) for t, f in zip(traj.time, traj.frames) if t_min - 1e-9 <= t <= t_max + 1e-9]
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
    traj = read_trajectory(path, require_complete=True)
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
        v = A.frame_velocities(traj.frames[k0], traj.frames[k1], lag, period_x=period_x(cfg))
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
                         {"long_name": "mean d v_y / d y (mean field: Lambda, 0.6836 for rates on [3/4, 5/4])", "units": "1"})
    ds.attrs.update(shape=cfg["shape"], aspect=float(cfg["aspect"]), seed=int(cfg["seed"]),
                    steady_state_from=float(t_min), centre_band=float(band), source_config=json.dumps(cfg, sort_keys=True))
    return ds


def aggregate_channel(paths):
    """Channel statistics of the grid over (shape, a_d, seed): ``Q_yy``, ``sigma_xx``,
    ``sigma_yy``, ``dvy_dy`` (time means), ``*_time_std``, ``sigma_yy_profile(y)``."""
    ds = aggregate_runs(paths)
    names = {f"{n}_mean": n for n in ("Q_yy", "sigma_xx", "sigma_yy", "dvy_dy")}
    names.update({f"{n}_std": f"{n}_time_std" for n in ("Q_yy", "sigma_xx", "sigma_yy")})
    return ds.rename(names)


def aggregate_disk(paths):
    """Disk statistics of the grid over (shape, a_d, seed) (see :func:`disk_statistics`)."""
    return aggregate_runs(paths)


def disk_statistics(path, t_min, lag=0.2, angle_bins=18, r_edges=None, every=5, t_max=np.inf):
    """Disk observables of one run (paper, section on microdomains), as an xarray Dataset.

    ``dr_vr`` and ``v_dev`` from frames ``lag`` apart (time means over ``t >= t_min``);
    ``xi_global``, the time mean of the global scalar order; the folded angle histogram
    of touching pairs (``pair_angle_density``, density per degree on [0, 90]) and the
    orientation correlation ``corr(r)`` pooled over every ``every``-th frame, with its
    damped-oscillation fit ``corr_a``, ``corr_omega``, ``corr_mu`` (and errors).
    Frames after ``t_max`` are left out (for windowed statistics).
    """
    traj = read_trajectory(path, require_complete=True)
    cfg = traj.config
    if cfg["geometry"] != "disk":
        raise ValueError(f"{path} is a {cfg['geometry']} run, not a disk run")
    R = cfg["disk_radius"]
    if r_edges is None:
        r_edges = np.arange(0.5, 0.6 * R + 1e-9, 0.5)
    frames = _steady_frames(traj, t_min, t_max)
    xi = [A.scalar_order(f["theta"]) for _t, f in frames]
    flows = []
    for k0, k1 in A.lagged_pairs(traj, lag, t_min):
        if traj.time[k1] > t_max + 1e-9:
            continue
        v = A.frame_velocities(traj.frames[k0], traj.frames[k1], lag)
        flows.append(A.radial_flow(v["x0"], v["y0"], v["x1"], v["y1"], lag))
    flows = np.array(flows) if flows else np.full((1, 2), np.nan)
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
            "pair_angle_density": ("angle", density, {"units": "1/degree", "long_name": "folded angle density of touching pairs"}),
            "corr": ("r", corr, {**u, "long_name": "orientation correlation <cos 2(phi_i - phi_j)>"}),
            "corr_pairs": ("r", counts, {**u, "long_name": "pairs per bin, pooled"}),
        },
        coords={"angle": ("angle", 0.5 * (a_edges[1:] + a_edges[:-1]), {"units": "degree"}),
                "r": ("r", r_mid, {**u, "long_name": "pair distance"})},
    )
    ds["corr_resolved"] = ((), float(fit["resolved"]), {**u, "long_name": "1 if the fitted decay length reaches the bin spacing, else 0 (a is then an extrapolation)"})
    for key in ("a", "omega", "mu"):
        ds[f"corr_{key}"] = ((), float(fit[key]), {**u, "long_name": f"damped-oscillation fit: {key}"})
        ds[f"corr_{key}_err"] = ((), float(fit[f"{key}_err"]), {**u, "long_name": f"standard error of corr_{key}"})
    ds.attrs.update(shape=cfg["shape"], aspect=float(cfg["aspect"]), seed=int(cfg["seed"]),
                    steady_state_from=float(t_min), lag=float(lag), source_config=json.dumps(cfg, sort_keys=True))
    return ds


def aggregate_runs(paths, by_geometry=False):
    """Stack per-run statistics (any of this module's) over (shape, a_d, seed), with a
    leading ``geometry`` axis if ``by_geometry``.

    Scalars become (shape, a_d, seed) arrays, profiles gain those dimensions in front;
    missing combinations are NaN.
    """
    rows = [xr.load_dataset(p) for p in paths]
    axes = {"shape": sorted({r.attrs["shape"] for r in rows}),
            "a_d": sorted({float(r.attrs["aspect"]) for r in rows}),
            "seed": sorted({int(r.attrs["seed"]) for r in rows})}
    if by_geometry:
        axes = {"geometry": sorted({r.attrs["geometry"] for r in rows}), **axes}
    key = {"geometry": lambda r: r.attrs["geometry"], "shape": lambda r: r.attrs["shape"],
           "a_d": lambda r: float(r.attrs["aspect"]), "seed": lambda r: int(r.attrs["seed"])}
    first = rows[0]
    keep = [v for v in first.data_vars if "time" not in first[v].dims]
    out = {}
    for name in keep:
        extra = first[name].dims
        arr = np.full(tuple(len(v) for v in axes.values()) + first[name].shape, np.nan)
        for r in rows:
            idx = tuple(values.index(key[dim](r)) for dim, values in axes.items())
            arr[idx] = r[name].values
        out[name] = (tuple(axes) + extra, arr, dict(first[name].attrs))
    coords = dict(axes)
    for dim in {d for v in keep for d in first[v].dims}:
        coords[dim] = (dim, first[dim].values, dict(first[dim].attrs))
    ds = xr.Dataset(out, coords=coords)
    ds.attrs.update({k: v for k, v in first.attrs.items() if k not in ("shape", "aspect", "seed", "geometry", "source_config")})
    return ds


def aggregate_snapshots(paths):
    """Last frame of each run (positions, angles, lengths) as one ragged Dataset.

    Dimensions ``run`` and ``obs``; ``count(run)`` with ``sample_dimension = "obs"``;
    per run the shape, a_d, geometry and domain size, so a figure needs nothing else.
    """
    counts, cols = [], {k: [] for k in ("x", "y", "theta", "length")}
    meta = {}
    for p in paths:
        traj = read_trajectory(p, require_complete=True)
        f = traj.frames[-1]
        counts.append(len(f["x"]))
        for k in cols:
            cols[k].append(np.asarray(f[k], dtype=np.float64))
        for k, v in traj.scene.items():
            meta.setdefault(k, []).append(v)
    ds = xr.Dataset({k: ("obs", np.concatenate(v)) for k, v in cols.items()})
    ds["count"] = ("run", np.array(counts), {"sample_dimension": "obs", "long_name": "particles of each run's last frame"})
    for k, v in meta.items():
        ds[k] = ("run", np.array(v))
    return ds


XI_EDGES = np.linspace(0.0, 1.0, 21)
PHI_EDGES = np.linspace(0.0, 1.3, 66)  # phi may exceed 1 under compression
MAX_SAMPLES = 4000


def packing_statistics(path, t_min, box=15.0):
    """Order-dependent packing of one run: every box x frame pair (xi, phi) for t >= t_min.

    ``count(xi, phi)``: histogram on fixed bins (``XI_EDGES``, ``PHI_EDGES``);
    ``phi_sum(xi)`` and ``n(xi)`` for the mean packing per order bin; ``sample_xi``,
    ``sample_phi``: up to ``MAX_SAMPLES`` pairs (NaN-padded) for point clouds.
    """
    traj = read_trajectory(path, require_complete=True)
    cfg = traj.config
    if cfg["geometry"] == "channel":
        corners = A.boxes("channel", box, channel_width=cfg["channel_width"], channel_length=cfg["channel_length"])
    else:
        corners = A.boxes("disk", box, disk_radius=cfg["disk_radius"])
    if len(corners) == 0:
        log.warning("%s: no %g x %g packing box fits in the domain; the run adds no packing samples "
                    "(Figure 4 needs channels and disks of at least that size)", path, box, box)
    period = period_x(cfg)
    phis, xis = [], []
    for _t, f in _steady_frames(traj, t_min):
        areas = A.particle_areas(f["length"], cfg["shape"], cfg["aspect"])
        phi, xi, count = A.box_packing(f["x"], f["y"], f["theta"], areas, corners, box, period_x=period)
        ok = count > 0
        phis.append(phi[ok])
        xis.append(xi[ok])
    phi = np.concatenate(phis) if phis else np.zeros(0)
    xi = np.concatenate(xis) if xis else np.zeros(0)
    hist, _, _ = np.histogram2d(xi, phi, bins=[XI_EDGES, PHI_EDGES])
    k = np.clip(np.digitize(xi, XI_EDGES) - 1, 0, len(XI_EDGES) - 2)
    n = np.bincount(k, minlength=len(XI_EDGES) - 1)
    phi_sum = np.bincount(k, weights=phi, minlength=len(XI_EDGES) - 1)
    samples = np.full((2, MAX_SAMPLES), np.nan)
    m = min(len(phi), MAX_SAMPLES)
    samples[0, :m], samples[1, :m] = xi[:m], phi[:m]
    u = {"units": "1"}
    ds = xr.Dataset(
        {"count": (("xi", "phi"), hist, {**u, "long_name": "boxes per (order, packing) bin"}),
         "n": ("xi", n.astype(float), {**u, "long_name": "boxes per order bin"}),
         "phi_sum": ("xi", phi_sum, {**u, "long_name": "sum of packing fractions per order bin"}),
         "sample_xi": ("sample", samples[0], {**u, "long_name": "box order xi (sample)"}),
         "sample_phi": ("sample", samples[1], {**u, "long_name": "box packing fraction (sample)"})},
        coords={"xi": ("xi", 0.5 * (XI_EDGES[1:] + XI_EDGES[:-1]), {**u, "long_name": "box scalar order"}),
                "phi": ("phi", 0.5 * (PHI_EDGES[1:] + PHI_EDGES[:-1]), {**u, "long_name": "box packing fraction"})},
    )
    outside = int(np.sum((phi < PHI_EDGES[0]) | (phi > PHI_EDGES[-1])))
    if outside:
        log.warning("%s: %d boxes with packing fraction outside [%g, %g] are not in the histogram",
                    path, outside, PHI_EDGES[0], PHI_EDGES[-1])
    ds.attrs.update(shape=cfg["shape"], aspect=float(cfg["aspect"]), seed=int(cfg["seed"]), geometry=cfg["geometry"],
                    box=float(box), steady_state_from=float(t_min), n_boxes=int(len(phi)), n_outside_histogram=outside)
    return ds


def aggregate_packing(paths):
    """Packing of the grid pooled over geometries and seeds, per (shape, a_d):
    ``count(xi, phi)``, ``phi_mean(xi)`` (NaN where no box was seen), and the per-run
    samples kept with their ``geometry`` and ``seed``."""
    ds = aggregate_runs(paths, by_geometry=True)
    pooled = xr.Dataset({
        "count": ds["count"].sum(("geometry", "seed"), skipna=True),
        "n": ds["n"].sum(("geometry", "seed"), skipna=True),
    })
    pooled["phi_mean"] = (ds["phi_sum"].sum(("geometry", "seed"), skipna=True) / pooled["n"].where(pooled["n"] > 0))
    pooled["phi_mean"].attrs.update(units="1", long_name="mean packing fraction per order bin (pooled)")
    pooled["count"].attrs.update(units="1", long_name="boxes per (order, packing) bin (pooled)")
    pooled["sample_xi"] = ds["sample_xi"]
    pooled["sample_phi"] = ds["sample_phi"]
    pooled.attrs.update(ds.attrs)
    return pooled


def local_velocity_statistics(path, t_min, lag=0.1, k=20):
    """Local velocity fluctuations of one run (paper, order-dependent viscous relaxation).

    Frames ``lag`` apart from ``t >= t_min``; every particle present in both gives one
    sample (v_par, v_perp, local order) relative to the rigid motion of its ``k`` nearest
    neighbours. Stored as order-binned sums (``n``, ``v_par_sq_sum``, ``v_perp_sq_sum``,
    ``order_sum`` over ``local_order``), which add up over runs, so the aggregate takes the
    low-10% and top-1% tails of the pooled samples; plus the most ordered neighbourhood of
    the last frame pair (``sketch_*``) for the figure's sketch panels.
    """
    traj = read_trajectory(path, require_complete=True)
    cfg = traj.config
    period = period_x(cfg)
    pairs = A.lagged_pairs(traj, lag, t_min)
    if not pairs:
        raise ValueError(f"{path}: no frames {lag} apart at or after t = {t_min}; "
                         f"'snapshot_interval' ({cfg['snapshot_interval']}) must divide the lag")
    m = len(A.local_velocity.ORDER_EDGES) - 1
    sums = {key: np.zeros(m) for key in ("n", "v_par_sq", "v_perp_sq", "order")}
    sketch = None
    for k0, k1 in pairs:
        v = A.frame_velocities(traj.frames[k0], traj.frames[k1], lag, period_x=period)
        if len(v["x"]) <= k:
            continue
        args = (v["x"], v["y"], v["vx"], v["vy"], v["theta"])
        for key, val in A.order_binned_sums(*A.local_velocity_frame(*args, k=k, period_x=period)).items():
            sums[key] += val
        sketch = (args, v["length"])
    if sketch is None:
        raise ValueError(f"{path}: fewer than k + 1 = {k + 1} particles in every frame pair from t = {t_min}; "
                         "lower 'local_velocity_neighbours' or raise 'steady_state_from' / 't_end'")
    sk = A.neighbourhood_sketch(*sketch[0], sketch[1], k=k, period_x=period)
    edges = A.local_velocity.ORDER_EDGES
    u = {"units": "1"}
    ds = xr.Dataset(
        {"n": ("local_order", sums["n"], {**u, "long_name": "samples per local-order bin"}),
         "v_par_sq_sum": ("local_order", sums["v_par_sq"], {**u, "long_name": "sum of v_par^2 per bin"}),
         "v_perp_sq_sum": ("local_order", sums["v_perp_sq"], {**u, "long_name": "sum of v_perp^2 per bin"}),
         "order_sum": ("local_order", sums["order"], {**u, "long_name": "sum of local order per bin"}),
         **{f"sketch_{key}": ("member", sk[key], {**u, "long_name": f"sketch neighbourhood: {key} (director frame)"})
            for key in ("x", "y", "vx", "vy", "theta", "length")},
         "sketch_local_order": ((), sk["local_order"], {**u, "long_name": "local order of the sketch neighbourhood"}),
         "sketch_width": ((), float(traj.attrs["width"]), {**u, "long_name": "particle width W"}),
         "sketch_corner_radius": ((), float(traj.attrs["corner_radius"]), {**u, "long_name": "rod corner radius R_c"})},
        coords={"local_order": ("local_order", 0.5 * (edges[1:] + edges[:-1]), {**u, "long_name": "local scalar order"})},
    )
    ds.attrs.update(shape=cfg["shape"], aspect=float(cfg["aspect"]), seed=int(cfg["seed"]), geometry=cfg["geometry"],
                    steady_state_from=float(t_min), lag=float(lag), k=int(k),
                    mean_growth_progress=mean_growth_progress(cfg["growth_rate_min"], cfg["growth_rate_max"]))
    return ds


def _common_attr(paths, name):
    """An attribute every per-run file must share (pooling runs of different growth
    laws would be silently wrong)."""
    values = {float(xr.load_dataset(p).attrs[name]) for p in paths}
    if len(values) != 1:
        raise ValueError(f"the runs pooled here disagree on {name} ({sorted(values)}): "
                         "they were simulated with different growth-rate bounds")
    return values.pop()


def aggregate_local_velocity(paths, low=0.10, top=0.01):
    """Local-velocity statistics per (shape, a_d), pooled over geometries and seeds:
    ``v_par_sq``, ``v_perp_sq``, ``local_order``, ``velocity_ratio``, ``viscous_flux`` and
    ``n_samples`` over ``subset`` = (low10, top1), ``a_e`` over a_d, and the sketch
    neighbourhoods per geometry and seed."""
    mean_g = _common_attr(paths, "mean_growth_progress")
    ds = aggregate_runs(paths, by_geometry=True)
    summed = {key: ds[f"{key}_sum" if key != "n" else "n"].sum(("geometry", "seed"), skipna=True)
              for key in ("n", "v_par_sq", "v_perp_sq", "order")}
    names = ("v_par_sq", "v_perp_sq", "local_order", "velocity_ratio", "viscous_flux", "n")
    subsets = ("low10", "top1")
    out = {name: np.full((len(ds.shape), len(ds.a_d), 2), np.nan) for name in names}
    for i, shape in enumerate(ds.shape.values):
        for j, a_d in enumerate(ds.a_d.values):
            sums = {key: summed[key].sel(shape=shape, a_d=a_d).values for key in summed}
            if sums["n"].sum() <= 0:
                continue
            stats = A.binned_tail_statistics(sums, ensemble_aspect(float(a_d), mean_g), low=low, top=top)
            for s, subset in enumerate(subsets):
                for name in names:
                    out[name][i, j, s] = stats[subset][name]
    long = {"v_par_sq": "<v_par^2> relative to the neighbours' rigid motion",
            "v_perp_sq": "<v_perp^2> relative to the neighbours' rigid motion",
            "local_order": "mean local order", "velocity_ratio": "sqrt(<v_par^2>/<v_perp^2>)",
            "viscous_flux": "min(sqrt(<v_par^2>/a_e), sqrt(<v_perp^2> a_e))", "n": "samples in the subset"}
    agg = xr.Dataset(
        {("n_samples" if name == "n" else name): (("shape", "a_d", "subset"), out[name], {"units": "1", "long_name": long[name]})
         for name in names},
        coords={"shape": ds.shape.values, "a_d": ds.a_d.values,
                "subset": ("subset", list(subsets), {"long_name": f"lowest {low:.0%} / top {top:.0%} in local order"})},
    )
    agg["a_e"] = ("a_d", ensemble_aspect(ds.a_d.values, mean_g),
                  {"units": "1", "long_name": f"ensemble aspect (1 + <g>) a_d / 2, <g> = {mean_g:.4f} from the growth-rate bounds"})
    for key in ("x", "y", "vx", "vy", "theta", "length", "local_order", "width", "corner_radius"):
        agg[f"sketch_{key}"] = ds[f"sketch_{key}"]
    agg.attrs.update(ds.attrs)
    return agg
