"""Figure 3: disk statistics against the division aspect a_d.

(B) mean deviation from the radial mean-field flow v_dev; (C) global scalar order
xi = sqrt(-det Q); (D) folded angle density of touching pairs, one line per a_d, rods
and ellipses apart; (E) orientation correlation c(r) pooled over seeds (markers) with
its damped-oscillation fit (lines); (F) the pooled fit's a, omega and mu as in the
paper, and the decay length 1/(omega mu); (A) last frames of the disk runs at the
smallest and largest a_d, drawn as in Figure 1.  Error bars: B, C the spread between
seeds (none with one seed); F the pooled fit's standard errors.
"""

import numpy as np
import xarray as xr

from ..analysis.correlation import damped_oscillation
from .common import SHAPE_STYLE, aspect_axis, plt, save_figure, seed_mean_and_spread
from .drawing import colour_wheel, draw_snapshot, snapshot_runs, snapshot_title


def figure3(disk_nc, snapshots_nc, stem):
    ds = xr.load_dataset(disk_nc)
    fig = plt.figure(figsize=(18, 10.4), constrained_layout=True)
    top, bottom = fig.subfigures(2, 1, height_ratios=[1.0, 1.6])
    runs = snapshot_runs(snapshots_nc, "disk")[:4]
    snap_axes = top.subplots(1, 5, width_ratios=[1, 1, 1, 1, 0.35])
    for k, ax in enumerate(snap_axes[:4]):
        if k < len(runs):
            draw_snapshot(ax, runs[k])
            ax.set_title(snapshot_title(runs[k], "A" if k == 0 else None), fontsize=9, loc="left")
        else:
            ax.axis("off")
    colour_wheel(top, [0.0, 0.3, 1.0, 0.4], parent=snap_axes[4])
    axes = bottom.subplots(2, 5)
    aspects = ds["a_d"].values
    cmap = plt.get_cmap("viridis")
    colours = {a: cmap(k / max(len(aspects) - 1, 1)) for k, a in enumerate(aspects)}
    for ax, name, label, tag in ((axes[0, 0], "v_dev", r"$v_\mathrm{dev}$", "(B)"),
                                 (axes[0, 1], "xi_global", r"global order $\xi$", "(C)")):
        for shape in ds["shape"].values:
            st = SHAPE_STYLE[str(shape)]
            m, e = seed_mean_and_spread(ds[name].sel(shape=shape))
            ax.errorbar(aspects, m, yerr=e, color=st["color"], marker=st["marker"], label=st["label"], capsize=2)
        aspect_axis(ax, aspects)
        ax.set(ylabel=label)
        ax.set_title(tag, loc="left")
        ax.legend(frameon=False, fontsize=8)
    for col, shape in ((2, "rod"), (3, "ellipse")):
        ax = axes[0, col]
        ax.set_title(f"(D) {shape}s: touching pairs", loc="left")
        ax.set(xlabel=r"relative angle $|\varphi_i - \varphi_j|$ [deg]", ylabel="density [1/deg]", xlim=(0, 90))
        ax2 = axes[1, col - 2]
        ax2.set_title(f"(E) {shape}s: orientation correlation", loc="left")
        ax2.set(xlabel=r"distance $r$", ylabel=r"$c(r)$")
        if shape not in ds["shape"].values:
            continue
        for a in aspects:
            sub = ds.sel(shape=shape, a_d=a)
            ax.plot(ds["angle"], sub["pair_angle_density"].mean("seed"), color=colours[a], label=f"{a:g}")
            c = sub["corr_pooled"]
            ax2.plot(ds["r"], c, "o", ms=3, color=colours[a], label=f"{a:g}")
            p = [float(sub[f"fit_{k}"]) for k in ("a", "omega", "mu")]
            if np.all(np.isfinite(p)):
                ax2.plot(ds["r"], damped_oscillation(ds["r"].values, *p), color=colours[a], lw=1)
        ax.legend(title=r"$a_\mathrm{d}$", frameon=False, fontsize=7)
        ax2.axhline(0, color="0.6", lw=0.8)
        ax2.legend(title=r"$a_\mathrm{d}$", frameon=False, fontsize=7)
    panels = ((axes[1, 2], "fit_a", r"amplitude $a$"), (axes[1, 3], "fit_omega", r"$\omega$"),
              (axes[1, 4], "fit_mu", r"relative damping $\mu$"), (axes[0, 4], "fit_decay_length", r"decay length $1/(\omega\mu)$"))
    for ax, name, label in panels:
        for shape in ds["shape"].values:
            st = SHAPE_STYLE[str(shape)]
            sub = ds.sel(shape=shape)
            m = sub[name].values
            e = sub[f"{name}_err"].values if f"{name}_err" in sub else None
            if name == "fit_mu" and "fit_mu_low" in sub:  # its profile interval, one-sided at mu = 1
                e = np.vstack([m - sub["fit_mu_low"].values, sub["fit_mu_high"].values - m])
            ax.errorbar(aspects, m, yerr=e, color=st["color"], marker=st["marker"], label=st["label"], capsize=2)
            # open markers: c(r) died within one bin, the fit is only a bound
            unresolved = sub["fit_resolved"].values < 1
            ax.plot(aspects[unresolved], m[unresolved], st["marker"], color="white", ms=3.5, zorder=4, label="_nolegend_")
        aspect_axis(ax, aspects)
        ax.set(ylabel=label)
        ax.set_title("(F) pooled fit", loc="left")
        ax.legend(frameon=False, fontsize=8, title="open: decay within one bin", title_fontsize=7)
    return save_figure(fig, stem)
