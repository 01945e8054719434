"""Diagnostics figure: the overlaps every run of the grid had, against the stiffness
criterion (``studies.overlap``).

One panel per domain: per shape the median overlap depth at the centre (markers), its
95th percentile (bar top), the largest depth anywhere between settled particles (small
filled marker) and with a partner just born (small open marker), against a_d; grey
lines: the criterion's bounds (dashed: median; dotted: largest; thin, per shape: the
bound with a newborn partner where it differs); a cross marks a run outside it.
"""

import numpy as np
import xarray as xr

from .common import SHAPE_STYLE, aspect_axis, plt, save_figure


def overlap_figure(overlap_nc, stem):
    ds = xr.load_dataset(overlap_nc)
    geometries = list(ds["geometry"].values)
    fig, axes = plt.subplots(1, len(geometries), figsize=(5.2 * len(geometries), 4.0), squeeze=False, constrained_layout=True)
    aspects = ds["a_d"].values
    offsets = {"rod": 0.97, "ellipse": 1.03}  # side by side on the log axis
    for ax, geometry in zip(axes[0], geometries):
        for shape in ds["shape"].values:
            st = SHAPE_STYLE[str(shape)]
            sub = ds.sel(geometry=geometry, shape=shape)
            for seed in sub["seed"].values:
                s = sub.sel(seed=seed)
                x = aspects * offsets.get(str(shape), 1.0)
                med, p95 = (s[k].values for k in ("overlap_median", "overlap_p95"))
                ax.errorbar(x, med, yerr=[np.zeros_like(med), np.maximum(p95 - med, 0)], color=st["color"],
                            marker=st["marker"], ls="none", capsize=2, label=st["label"] if seed == sub["seed"].values[0] else None)
                if "overlap_max_settled" in s:
                    ax.plot(x, s["overlap_max_settled"].values, st["marker"], color=st["color"], ms=3, alpha=0.6)
                    ax.plot(x, s["overlap_max_newborn"].values, st["marker"], mfc="none", color=st["color"], ms=4, alpha=0.6)
                else:  # aggregates of before the split
                    ax.plot(x, s["overlap_max"].values, st["marker"], color=st["color"], ms=3, alpha=0.6)
                bad = s["overlap_ok"].values == 0
                ax.plot(x[bad], med[bad], "x", color="k", ms=9, label=None)
        ax.axhline(ds.attrs.get("median_bound", 0.02), color="0.4", ls="--", lw=0.8)
        ax.axhline(ds.attrs.get("largest_bound", 0.10), color="0.4", ls=":", lw=0.8)
        if "newborn_bound" in ds:
            for shape in ds["shape"].values:
                nb = ds["newborn_bound"].sel(geometry=geometry, shape=shape).max("seed").values
                if np.nanmax(nb) > ds.attrs.get("largest_bound", 0.10):
                    ax.plot(aspects * offsets.get(str(shape), 1.0), nb, color=SHAPE_STYLE[str(shape)]["color"], lw=0.6, alpha=0.5)
        aspect_axis(ax, aspects)
        ax.set_yscale("log")
        ax.set(ylabel="overlap depth / W")
        ax.set_title(f"{geometry}: median at the centre, p95 (bar),\nlargest settled (dot) and with a newborn (ring)", fontsize=8, loc="left")
        ax.legend(frameon=False, fontsize=8, title="x: outside the criterion", title_fontsize=7, loc="lower right")
    return save_figure(fig, stem)
