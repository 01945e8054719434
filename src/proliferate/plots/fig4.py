"""Figure 4: order-dependent packing fraction.

(A) packing fraction against the box order xi, one colour per a_d (rods and ellipses
apart); (B) ellipses, (C) rods: mean packing fraction per (a_d, xi) cell as a heatmap,
white where no box was seen, with the channel's average order |Q_yy| of Figure 2 in red.
"""

import numpy as np
import xarray as xr

from .common import plt, save_figure


def figure4(packing_nc, channel_nc, stem):
    ds = xr.load_dataset(packing_nc)
    ch = xr.load_dataset(channel_nc) if channel_nc else None
    aspects = ds["a_d"].values
    cmap = plt.get_cmap("viridis")
    colours = {a: cmap(k / max(len(aspects) - 1, 1)) for k, a in enumerate(aspects)}
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.6), constrained_layout=True)
    for ax, shape in zip(axes[:2], ("rod", "ellipse")):
        ax.set_title(f"(A) {shape}s", loc="left")
        ax.set(xlabel=r"box order $\xi$", ylabel=r"packing fraction $\varphi$", xlim=(0, 1))
        if shape not in ds["shape"].values:
            continue
        for a in aspects:
            x = ds["sample_xi"].sel(shape=shape, a_d=a).values.ravel()
            y = ds["sample_phi"].sel(shape=shape, a_d=a).values.ravel()
            ax.plot(x, y, ".", ms=2, alpha=0.6, color=colours[a], label=f"{a:g}")
        ax.legend(title=r"$a_\mathrm{d}$", frameon=False, fontsize=7, markerscale=4)
    im = None
    lo, hi = np.nanpercentile(ds["phi_mean"].values, [2, 98]) if np.isfinite(ds["phi_mean"].values).any() else (0.8, 1.0)
    for ax, shape, tag in ((axes[2], "ellipse", "(B) ellipses"), (axes[3], "rod", "(C) rods")):
        ax.set_title(tag, loc="left")
        ax.set(xlabel=r"division aspect $a_\mathrm{d}$", ylabel=r"box order $\xi$")
        if shape not in ds["shape"].values:
            continue
        grid = ds["phi_mean"].sel(shape=shape).values.T  # (xi, a_d)
        k = np.arange(len(aspects))
        im = ax.pcolormesh(np.arange(len(aspects) + 1) - 0.5, np.linspace(0, 1, grid.shape[0] + 1),
                           np.ma.masked_invalid(grid), cmap="magma", vmin=lo, vmax=hi, shading="flat")
        ax.set_xticks(k)
        ax.set_xticklabels([f"{a:g}" for a in aspects])
        if ch is not None and shape in ch["shape"].values:
            q = np.abs(ch["Q_yy"].sel(shape=shape).mean("seed")).reindex(a_d=aspects)
            ax.plot(k, q, "o-", color="red", label=r"channel $|Q_{yy}|$")
            ax.legend(frameon=False, fontsize=7, loc="lower right")
    if im is not None:
        fig.colorbar(im, ax=axes[2:], label=r"mean packing fraction $\varphi$", shrink=0.9)
    return save_figure(fig, stem)
