"""Charts of the speed/accuracy study: error against cost, stiffness, solver failures
against time per pair, cost against N, and scene size."""

import numpy as np
import xarray as xr
from matplotlib.ticker import NullFormatter

from ..plots.common import SHAPE_STYLE, plt, save_figure
from .integrators import OBSERVABLES

METHOD_STYLE = {("euler", "adaptive"): ("tab:blue", "o"), ("heun", "adaptive"): ("tab:orange", "s"),
                ("euler", "fixed"): ("tab:gray", "^"), ("heun", "fixed"): ("tab:brown", "v"),
                ("rkc", "fixed"): ("tab:green", "D"), ("linear_implicit", "adaptive"): ("tab:red", "P")}


def integrator_figure(paths, stem):
    """One row per shape: error of each observable against wall time per lifetime."""
    sets = [xr.load_dataset(p) for p in paths]
    fig, axes = plt.subplots(len(sets), len(OBSERVABLES), figsize=(4 * len(OBSERVABLES), 3.4 * len(sets)),
                             squeeze=False, constrained_layout=True)
    for row, ds in zip(axes, sets):
        for ax, obs in zip(row, OBSERVABLES):
            for key, (colour, marker) in METHOD_STYLE.items():
                sel = (ds["integrator"] == key[0]) & (ds["step_control"] == key[1])
                if not bool(sel.any()):
                    continue
                sub = ds.where(sel, drop=True)
                ok = ~sub["failed"].astype(bool)
                cost, err = sub["seconds_per_lifetime"].values, sub[f"{obs}_error"].values
                ax.loglog(cost[ok], np.maximum(err[ok], 1e-12), marker=marker, color=colour, ls="-",
                          label=f"{key[0]} {key[1]}")
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.set(xlabel="wall time per lifetime [s]", ylabel=f"|error| of {obs}")
            ax.set_title(f"{ds.attrs['shape']}s, a_d = {ds.attrs['aspect']:g}, N = {ds.attrs['n_particles']}", fontsize=9, loc="left")
        stopped = [str(m) for m, f in zip(ds["method"].values, ds["failed"].values) if f]
        row[0].legend(frameon=False, fontsize=7, title="stopped by the engine: " + (", ".join(stopped) or "none"),
                      title_fontsize=7)
    return save_figure(fig, stem)


def stiffness_figure(paths, stem):
    sets = [xr.load_dataset(p) for p in paths]
    panels = ("Q_yy", "stress_anisotropy", "packing_fraction", "max_overlap")
    fig, axes = plt.subplots(1, len(panels) + 1, figsize=(4 * (len(panels) + 1), 3.4), constrained_layout=True)
    for ds in sets:
        st = SHAPE_STYLE[ds.attrs["shape"]]
        f = ds["stiffness_factor"].values
        for ax, name in zip(axes, panels):
            ax.semilogx(f, ds[f"stiffness_{name}"], marker=st["marker"], color=st["color"], label=st["label"])
            ax.set(xlabel="stiffness / default", ylabel=name)
        axes[-1].loglog(f, ds["stiffness_seconds_per_lifetime"], marker=st["marker"], color=st["color"], label=st["label"])
        axes[-1].set(xlabel="stiffness / default", ylabel="wall time per lifetime [s]")
    axes[0].legend(frameon=False)
    return save_figure(fig, stem)


def contacts_figure(path, stem):
    ds = xr.load_dataset(path)
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.2), constrained_layout=True)
    cats = list(ds["category"].values)
    width = 0.8 / ds.sizes["solver"]
    for k, solver in enumerate(ds["solver"].values):
        axes[0].bar(np.arange(len(cats)) + k * width, ds["failure_rate"].sel(solver=solver), width, label=str(solver))
        axes[1].scatter(ds["ns_per_call"].sel(solver=solver).mean(), ds["failure_rate"].sel(solver=solver).mean(),
                        s=60, label=str(solver))
    axes[0].set_xticks(np.arange(len(cats)) + 0.4 - width / 2)
    axes[0].set_xticklabels(cats, rotation=40, ha="right", fontsize=8)
    axes[0].set(ylabel=f"failure rate ({ds.attrs['cases']} cases each)")
    axes[0].legend(frameon=False)
    axes[1].set(xscale="log", xlabel="time per pair, called from Python [ns]", ylabel="mean failure rate over categories")
    axes[1].legend(frameon=False)
    return save_figure(fig, stem)


def scaling_figure(path, stem):
    ds = xr.load_dataset(path)
    fig, ax = plt.subplots(figsize=(5, 3.8), constrained_layout=True)
    for shape in ds["shape"].values:
        st = SHAPE_STYLE[str(shape)]
        ax.loglog(ds["n"], ds["ns_per_particle_step"].sel(shape=shape), marker=st["marker"], color=st["color"], label=st["label"])
    ax.set(xlabel="particles N", ylabel="ns per particle-step", title=f"cost per particle-step (O(N): flat), {ds.attrs['threads']} threads")
    ax.legend(frameon=False)
    return save_figure(fig, stem)


def scene_figure(path, stem):
    """Rows: channel quantities against width and against the window's end; the same for
    the disk against its radius."""
    from .scene import QUANTITIES

    ds = xr.load_dataset(path)
    groups = [(g, size) for g, size in (("channel", "width"), ("disk", "radius")) if size in ds.coords]
    fig, axes = plt.subplots(2 * len(groups), 3, figsize=(12.6, 3.2 * 2 * len(groups)), squeeze=False,
                             constrained_layout=True)
    ends = ds["window_end"].values
    for g, (geometry, size) in enumerate(groups):
        top, bottom = axes[2 * g], axes[2 * g + 1]
        sizes = ds[size].values
        for shape in ds["shape"].values:
            st = SHAPE_STYLE[str(shape)]
            for ax, name in zip(top, QUANTITIES[geometry]):
                sub = ds.sel(shape=shape, window_end=ends[-1])
                err = sub[f"{name}_time_std"] if f"{name}_time_std" in sub else None
                ax.errorbar(sizes, sub[name], yerr=err, marker=st["marker"], color=st["color"], capsize=2,
                            label=f"{st['label']}, a_d = {float(ds['aspect'].sel(shape=shape)):g}")
                ax.set(xlabel=f"{geometry} {size}", ylabel=name, title=f"{geometry}: window ending at t = {ends[-1]:g}")
            for ax, name in zip(bottom, QUANTITIES[geometry]):
                for v in sizes:
                    ax.plot(ends, ds[name].sel(shape=shape, **{size: v}), marker=st["marker"], color=st["color"],
                            alpha=0.4 + 0.6 * v / sizes.max(), label=f"{shape}, {size} {v:g}")
                ax.set(xlabel=f"window end (span {ds.attrs['span']:g})", ylabel=name)
        top[0].legend(frameon=False, fontsize=7)
        bottom[0].legend(frameon=False, fontsize=6)
    return save_figure(fig, stem)
