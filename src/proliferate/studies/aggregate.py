"""Aggregates over the grid: per-run study datasets stacked over (shape, a_d, seed), and
the pooled packing and local-velocity statistics; the last frames of runs as one
snapshot dataset.

Data flow: trajectory (engine) -> per-run study (``studies.channel`` ...) -> aggregate
(this module) -> figures (``proliferate.plots``), each step reading only the previous one.
"""

import numpy as np
import xarray as xr

from .. import analysis as A
from ..io import read_trajectory
from ..seeds import seed_count, seed_spread
from ..shapes import ensemble_aspect

def _load(runs):
    """Datasets of per-run files (paths) or the datasets themselves."""
    return [r if isinstance(r, xr.Dataset) else xr.load_dataset(r) for r in runs]


def aggregate_runs(paths, by_geometry=False):
    """Stack per-run study datasets (any of ``studies``) over (shape, a_d, seed), with a
    leading ``geometry`` axis if ``by_geometry``.

    Scalars become (shape, a_d, seed) arrays, profiles gain those dimensions in front;
    missing combinations are NaN.
    """
    rows = _load(paths)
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


def with_seed_spread(ds, names=None):
    """Add ``{name}_seed_std`` for every variable with a ``seed`` axis (or ``names``)."""
    for name in names or [v for v in ds.data_vars if "seed" in ds[v].dims]:
        attrs = dict(ds[name].attrs, long_name=f"spread between seeds of {name} (standard deviation, ddof 1; NaN with one seed)")
        ds[f"{name}_seed_std"] = seed_spread(ds[name]).assign_attrs(attrs)
    return ds


def aggregate_channel(paths):
    """Channel statistics of the grid over (shape, a_d, seed): ``Q_yy``, ``sigma_xx``,
    ``sigma_yy``, ``dvy_dy`` (time means), ``*_time_std``, ``sigma_yy_profile(y)``, the
    ratio ``stress_anisotropy`` and the spread between seeds ``*_seed_std``."""
    ds = aggregate_runs(paths)
    names = {f"{n}_mean": n for n in ("Q_yy", "sigma_xx", "sigma_yy", "dvy_dy")}
    names.update({f"{n}_std": f"{n}_time_std" for n in ("Q_yy", "sigma_xx", "sigma_yy")})
    ds = ds.rename(names)
    ds["stress_anisotropy"] = (ds["sigma_xx"] / ds["sigma_yy"]).assign_attrs(
        units="1", long_name="sigma_xx / sigma_yy at the centre (time means)")
    return with_seed_spread(ds, ["Q_yy", "sigma_xx", "sigma_yy", "dvy_dy", "stress_anisotropy"])


def aggregate_disk(paths):
    """Disk statistics of the grid over (shape, a_d, seed) (see ``studies.disk.study``),
    their spread between seeds (``*_seed_std``), and the fit of the seed-pooled
    correlation: ``corr_pooled(shape, a_d, r)`` (pair-weighted mean over seeds) and its
    damped-oscillation fit ``fit_a``, ``fit_omega``, ``fit_mu`` with standard errors,
    ``fit_mu``'s profile interval ``fit_mu_low``, ``fit_mu_high``, ``fit_mu_at_bound``,
    ``fit_decay_length`` = 1/(omega mu) and ``fit_resolved`` (Figure 3E/F)."""
    ds = aggregate_runs(paths)
    ds = with_seed_spread(ds, ["dr_vr", "v_dev", "xi_global", "corr_a", "corr_omega", "corr_mu"])
    pairs = ds["corr_pairs"].fillna(0.0)
    total = pairs.sum("seed")
    ds["corr_pooled"] = ((ds["corr"].fillna(0.0) * pairs).sum("seed") / total.where(total > 0)).assign_attrs(
        units="1", long_name="orientation correlation pooled over seeds (pair-weighted)")
    ds["corr_pooled_pairs"] = total.assign_attrs(units="1", long_name="pairs per bin, pooled over frames and seeds")
    keys = ("a", "omega", "mu", "a_err", "omega_err", "mu_err", "mu_low", "mu_high", "mu_at_bound", "resolved")
    fits = {k: np.full((ds.sizes["shape"], ds.sizes["a_d"]), np.nan) for k in keys}
    for i, shape in enumerate(ds["shape"].values):
        for j, a_d in enumerate(ds["a_d"].values):
            c = ds["corr_pooled"].sel(shape=shape, a_d=a_d).values
            w = ds["corr_pooled_pairs"].sel(shape=shape, a_d=a_d).values
            try:
                fit = A.fit_damped_oscillation(ds["r"].values, c, weights=w)
            except ValueError:
                continue  # fewer than four bins: no fit, NaN
            for k in keys:
                fits[k][i, j] = float(fit[k])
    long = {"a": "amplitude a", "omega": "wavenumber omega", "mu": "relative damping mu"}
    for k in ("a", "omega", "mu"):
        ds[f"fit_{k}"] = (("shape", "a_d"), fits[k], {"units": "1", "long_name": f"fit of the pooled c(r): {long[k]}"})
        ds[f"fit_{k}_err"] = (("shape", "a_d"), fits[f"{k}_err"], {"units": "1", "long_name": f"standard error of fit_{k}"})
    ds["fit_mu_low"] = (("shape", "a_d"), fits["mu_low"], {"units": "1", "long_name": "lower end of fit_mu's one-standard-error profile interval"})
    ds["fit_mu_high"] = (("shape", "a_d"), fits["mu_high"], {"units": "1", "long_name": "upper end of fit_mu's one-standard-error profile interval"})
    ds["fit_mu_at_bound"] = (("shape", "a_d"), fits["mu_at_bound"], {"units": "1", "long_name": "1 if fit_mu's interval reaches the bound mu = 1 (fit_mu_high is then the bound)"})
    ds["fit_mu_err"].attrs["long_name"] = "larger distance from fit_mu to an end of its profile interval (one-sided at the bound)"
    ds["fit_decay_length"] = (1.0 / (ds["fit_omega"] * ds["fit_mu"])).assign_attrs(
        units="1", long_name="decay length 1/(omega mu) of the pooled fit")
    ds["fit_resolved"] = (("shape", "a_d"), fits["resolved"], {"units": "1", "long_name": "1 if the pooled fit's decay length reaches the bin spacing"})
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


def _common_attr(rows, name):
    """An attribute every per-run dataset must share (pooling runs of different growth
    laws would be silently wrong)."""
    values = {float(r.attrs[name]) for r in rows}
    if len(values) != 1:
        raise ValueError(f"the runs pooled here disagree on {name} ({sorted(values)}): "
                         "they were simulated with different growth-rate bounds")
    return values.pop()


def _tail_statistics_grid(ds, pool, names, subsets, mean_g, low, top):
    """``binned_tail_statistics`` of the runs' binned sums pooled over the dims ``pool``:
    per name an array over (shape, a_d, [seed unless pooled], subset), NaN where the
    pool has no samples.  One function for the pooled values and the per-seed ones."""
    summed = {key: ds[f"{key}_sum" if key != "n" else "n"].sum(pool, skipna=True)
              for key in ("n", "v_par_sq", "v_perp_sq", "order")}
    lead = ("shape", "a_d") + (() if "seed" in pool else ("seed",))
    size = tuple(len(ds[d]) for d in lead)
    out = {name: np.full(size + (len(subsets),), np.nan) for name in names}
    for idx in np.ndindex(*size):
        at = {d: ds[d].values[k] for d, k in zip(lead, idx)}
        sums = {key: summed[key].sel(at).values for key in summed}
        if sums["n"].sum() <= 0:
            continue
        stats = A.binned_tail_statistics(sums, ensemble_aspect(float(at["a_d"]), mean_g), low=low, top=top)
        for s, subset in enumerate(subsets):
            for name in names:
                out[name][idx + (s,)] = stats[subset][name]
    return out


def aggregate_local_velocity(paths, low=0.10, top=0.01):
    """Local-velocity statistics per (shape, a_d), pooled over geometries and seeds:
    ``v_par_sq``, ``v_perp_sq``, ``local_order``, ``velocity_ratio``, ``viscous_flux`` and
    ``n_samples`` over ``subset`` = (low10, top1), ``a_e`` over a_d, and the sketch
    neighbourhoods per geometry and seed."""
    rows = _load(paths)
    mean_g = _common_attr(rows, "mean_growth_progress")
    ds = aggregate_runs(rows, by_geometry=True)
    names = ("v_par_sq", "v_perp_sq", "local_order", "velocity_ratio", "viscous_flux", "n")
    subsets = ("low10", "top1")
    out = _tail_statistics_grid(ds, ("geometry", "seed"), names, subsets, mean_g, low, top)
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
    # the same statistics seed by seed (geometries pooled), for their spread
    per_seed = _tail_statistics_grid(ds, ("geometry",), names, subsets, mean_g, low, top)
    for name in names[:-1]:
        values = xr.DataArray(per_seed[name], dims=("shape", "a_d", "seed", "subset"))
        spread = seed_spread(values)
        agg[f"{name}_seed_std"] = (("shape", "a_d", "subset"), spread.values,
                                   {"units": "1", "long_name": f"spread between seeds of {name} (each seed's runs pooled; NaN with one seed)"})
        # the pooled file has no seed axis, so the seeds behind each point (fewer than
        # the grid's where a run was lost) are recorded for the error's degrees of freedom
        agg[f"{name}_n_seeds"] = (("shape", "a_d", "subset"), seed_count(values).values.astype(np.int64),
                                  {"units": "1", "long_name": f"seeds with a finite {name} (those behind {name}_seed_std)"})
    for key in ("x", "y", "vx", "vy", "theta", "length", "local_order", "width", "corner_radius"):
        agg[f"sketch_{key}"] = ds[f"sketch_{key}"]
    agg.attrs.update(ds.attrs)
    return agg


def aggregate_overlap(paths):
    """Overlap statistics of every run over (geometry, shape, a_d, seed)
    (``studies.overlap``); ``flagged`` lists the runs outside the criterion."""
    ds = with_seed_spread(aggregate_runs(paths, by_geometry=True), ["overlap_median", "overlap_p95", "overlap_max", "overlap_max_settled", "overlap_max_newborn"])
    bad = (ds["overlap_ok"] == 0).stack(run=ds["overlap_ok"].dims)  # NaN (no run) is not 0
    ds.attrs["flagged"] = "; ".join(f"{g}/{s}/a_d={a:g}/seed={k}" for g, s, a, k in bad.run.values[bad.values])
    return ds
