"""Figure 1 (panels B-E): channel snapshots coloured by nematic orientation.

Each particle is drawn with its true outline (rounded rectangle or ellipse) and
coloured by the angle of its axis modulo pi on a cyclic colour map, shown as a colour
wheel.  Panel A of the paper is a sketch of the contact laws, not data.
"""

import numpy as np
import xarray as xr
from matplotlib.collections import PolyCollection

from .common import plt, save_figure

CMAP = "twilight_shifted"


def rounded_rectangle(x, y, theta, length, width, rc, n_arc=6):
    """Polygon (k, 2) of a rounded rectangle outline."""
    hx, hy = max(length / 2 - rc, 0.0), max(width / 2 - rc, 0.0)
    pts = []
    for cx, cy, a0 in ((hx, hy, 0.0), (-hx, hy, np.pi / 2), (-hx, -hy, np.pi), (hx, -hy, 1.5 * np.pi)):
        a = a0 + np.linspace(0, np.pi / 2, n_arc)
        pts.append(np.column_stack([cx + rc * np.cos(a), cy + rc * np.sin(a)]))
    p = np.concatenate(pts)
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack([x + c * p[:, 0] - s * p[:, 1], y + s * p[:, 0] + c * p[:, 1]])


def ellipse(x, y, theta, length, width, n=24):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    px, py = 0.5 * length * np.cos(t), 0.5 * width * np.sin(t)
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack([x + c * px - s * py, y + s * px + c * py])


def outlines(shape, x, y, theta, length, width, rc):
    if shape == "rod":
        return [rounded_rectangle(*v, width, rc) for v in zip(x, y, theta, length)]
    return [ellipse(*v, width) for v in zip(x, y, theta, length)]


def draw_snapshot(ax, run):
    """Draw one run of a snapshot aggregate (a Dataset sliced to its particles)."""
    polys = outlines(str(run["shape"]), run["x"], run["y"], run["theta"], run["length"],
                     float(run["width"]), float(run["corner_radius"]))
    hue = np.mod(run["theta"], np.pi) / np.pi
    coll = PolyCollection(polys, array=hue, cmap=CMAP, clim=(0, 1), edgecolors="k", linewidths=0.15)
    ax.add_collection(coll)
    w, L = float(run["channel_width"]), float(run["channel_length"])
    ax.set(xlim=(-w / 2, w / 2), ylim=(-L / 2, L / 2), aspect="equal", xticks=[], yticks=[])
    ax.axvline(-w / 2, color="0.5", lw=0.5)
    ax.axvline(w / 2, color="0.5", lw=0.5)


def colour_wheel(fig, rect):
    ax = fig.add_axes(rect, projection="polar")
    t = np.linspace(0, 2 * np.pi, 361)
    r = np.linspace(0.6, 1.0, 2)
    T, Rr = np.meshgrid(t, r)
    ax.pcolormesh(T, Rr, np.mod(T, np.pi) / np.pi, cmap=CMAP, vmin=0, vmax=1, shading="auto")
    ax.set(yticks=[], xticks=[0, np.pi / 2], xticklabels=["0", r"$\pi/2$"])
    ax.tick_params(labelsize=7)
    ax.set_ylim(0, 1)
    ax.spines["polar"].set_visible(False)
    return ax


def figure1(snapshots_nc, stem):
    ds = xr.load_dataset(snapshots_nc)
    edges = np.concatenate([[0], np.cumsum(ds["count"].values)])
    runs = []
    for k in range(ds.sizes["run"]):
        sel = slice(int(edges[k]), int(edges[k + 1]))
        runs.append({**{v: ds[v].values[sel] for v in ("x", "y", "theta", "length")},
                     **{v: ds[v].values[k] for v in ("shape", "a_d", "width", "corner_radius", "channel_width", "channel_length")}})
    order = sorted(range(len(runs)), key=lambda k: (runs[k]["shape"] != "rod", -runs[k]["a_d"]))
    fig, axes = plt.subplots(1, len(runs), figsize=(2.6 * len(runs) + 0.8, 5.2), squeeze=False)
    for ax, k, letter in zip(axes[0], order, "BCDEFGH"):
        r = runs[k]
        draw_snapshot(ax, r)
        kind = "prolate" if r["a_d"] > 4 / 3 else "oblate"
        ax.set_title(f"({letter}) {kind} {r['shape']}, $a_\\mathrm{{d}}$ = {r['a_d']:g}", fontsize=9, loc="left")
    fig.subplots_adjust(left=0.02, right=0.86, top=0.92, bottom=0.03, wspace=0.08)
    colour_wheel(fig, [0.875, 0.42, 0.11, 0.16])
    return save_figure(fig, stem)
