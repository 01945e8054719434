"""Figure 2: channel order Q_yy and centre stresses against the division aspect a_d.

(A) Q_yy for both models, the paper's transition a_d = 4/3 dashed; (B) ellipses and
(C) rods: |sigma_xx| and |sigma_yy| at the channel centre, normalised by the largest
|sigma_yy| over a_d of that model.  Error bars: standard deviation between seeds.
"""

import numpy as np
import xarray as xr

from .common import SHAPE_STYLE, aspect_axis, plt, save_figure, seed_mean_and_spread


def figure2(channel_nc, stem):
    ds = xr.load_dataset(channel_nc)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4), constrained_layout=True)
    ax = axes[0]
    for shape in ds["shape"].values:
        st = SHAPE_STYLE[str(shape)]
        m, e = seed_mean_and_spread(ds["Q_yy"].sel(shape=shape))
        ax.errorbar(ds["a_d"], m, yerr=e, color=st["color"], marker=st["marker"], label=st["label"], capsize=2)
    ax.axvline(4 / 3, color="k", ls="--", lw=1, label=r"$a_\mathrm{d} = 4/3$")
    ax.axhline(0, color="0.6", lw=0.8)
    aspect_axis(ax, ds["a_d"].values)
    ax.set(ylabel=r"channel order $Q_{yy}$", ylim=(-1.05, 1.05))
    ax.set_title("(A)", loc="left")
    ax.legend(frameon=False, fontsize=8)
    for ax, shape, tag in ((axes[1], "ellipse", "(B) ellipses"), (axes[2], "rod", "(C) rods")):
        ax.set_title(tag, loc="left")
        aspect_axis(ax, ds["a_d"].values)
        ax.set(ylabel=r"$|\sigma| / \max_{a_\mathrm{d}} |\sigma_{yy}|$")
        if shape not in ds["shape"].values:
            ax.text(0.5, 0.5, "not in this run's grid", transform=ax.transAxes, ha="center")
            continue
        sub = ds.sel(shape=shape)
        norm = float(np.nanmax(np.abs(sub["sigma_yy"].mean("seed", skipna=True))))
        for name, ls, label in (("sigma_xx", "-", r"$|\sigma_{xx}|$"), ("sigma_yy", ":", r"$|\sigma_{yy}|$")):
            m, e = seed_mean_and_spread(np.abs(sub[name]) / norm)
            ax.errorbar(ds["a_d"], m, yerr=e, color=SHAPE_STYLE[shape]["color"], ls=ls,
                        marker=SHAPE_STYLE[shape]["marker"], label=label, capsize=2)
        ax.axvline(4 / 3, color="k", ls="--", lw=1)
        ax.legend(frameon=False, fontsize=8)
    return save_figure(fig, stem)
