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


def draw_particles(ax, shape, x, y, theta, length, width, rc, linewidth=0.15, facecolor=None):
    """True outlines coloured by the axis angle modulo pi (the colour wheel's map), or
    all in ``facecolor``."""
    polys = outlines(str(shape), x, y, theta, length, float(width), float(rc))
    if facecolor is not None:
        coll = PolyCollection(polys, facecolors=facecolor, edgecolors="k", linewidths=linewidth)
        ax.add_collection(coll)
        return coll
    hue = np.mod(theta, np.pi) / np.pi
    coll = PolyCollection(polys, array=hue, cmap=CMAP, clim=(0, 1), edgecolors="k", linewidths=linewidth)
    ax.add_collection(coll)
    return coll


def draw_snapshot(ax, run):
    """Draw one run of a snapshot aggregate (a dict of its particles and metadata):
    the channel with its periodic sides, or the disk with its absorbing edge."""
    draw_particles(ax, run["shape"], run["x"], run["y"], run["theta"], run["length"], run["width"], run["corner_radius"])
    if run["geometry"] == "disk":
        R = float(run["disk_radius"])
        ax.add_patch(plt.Circle((0, 0), R, fill=False, color="0.5", lw=0.5))
        ax.set(xlim=(-R, R), ylim=(-R, R), aspect="equal", xticks=[], yticks=[])
        return
    w, L = float(run["channel_width"]), float(run["channel_length"])
    ax.set(xlim=(-w / 2, w / 2), ylim=(-L / 2, L / 2), aspect="equal", xticks=[], yticks=[])
    ax.axvline(-w / 2, color="0.5", lw=0.5)
    ax.axvline(w / 2, color="0.5", lw=0.5)


def snapshot_runs(snapshots_nc, geometry):
    """The runs of a snapshot aggregate in one geometry, rods first, by falling a_d."""
    ds = xr.load_dataset(snapshots_nc)
    edges = np.concatenate([[0], np.cumsum(ds["count"].values)])
    runs = []
    for k in range(ds.sizes["run"]):
        if str(ds["geometry"].values[k]) != geometry:
            continue
        sel = slice(int(edges[k]), int(edges[k + 1]))
        runs.append({**{v: ds[v].values[sel] for v in ("x", "y", "theta", "length")},
                     **{v: ds[v].values[k] for v in ("shape", "a_d", "geometry", "width", "corner_radius",
                                                       "channel_width", "channel_length", "disk_radius")}})
    return sorted(runs, key=lambda r: (r["shape"] != "rod", -r["a_d"]))


def snapshot_title(run, letter=None):
    kind = "prolate" if run["a_d"] > 4 / 3 else "oblate"
    return ("" if letter is None else f"({letter}) ") + f"{kind} {run['shape']}, $a_\\mathrm{{d}}$ = {run['a_d']:g}"


def colour_wheel(fig, rect, parent=None):
    """The orientation colour wheel, in figure coordinates ``rect``, or inside the axes
    ``parent`` (axes coordinates; the parent's own frame is hidden)."""
    if parent is None:
        ax = fig.add_axes(rect, projection="polar")
    else:
        parent.axis("off")
        ax = parent.inset_axes(rect, projection="polar")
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
    runs = snapshot_runs(snapshots_nc, "channel")
    if not runs:
        raise ValueError(f"{snapshots_nc} holds no channel run")
    fig, axes = plt.subplots(1, len(runs), figsize=(2.6 * len(runs) + 0.8, 5.2), squeeze=False)
    for ax, r, letter in zip(axes[0], runs, "BCDEFGH"):
        draw_snapshot(ax, r)
        ax.set_title(snapshot_title(r, letter), fontsize=9, loc="left")
    fig.subplots_adjust(left=0.02, right=0.86, top=0.92, bottom=0.03, wspace=0.08)
    colour_wheel(fig, [0.875, 0.42, 0.11, 0.16])
    return save_figure(fig, stem)
