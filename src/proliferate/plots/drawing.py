"""Drawing particles and domains: true outlines coloured by nematic orientation on a
cyclic colour map, the colour wheel, one run's snapshot in its domain.  Every figure
and animation draws through here; each shape supplies its outline
(``Shape.outline``), each domain its boundary (``Domain.draw_boundary``).
"""

import numpy as np
import xarray as xr
from matplotlib.collections import PolyCollection

from ..domains import DOMAINS, domain
from ..shapes import shape as shape_of

CMAP = "twilight_shifted"
DOMAIN_KEYS = tuple(k for d in DOMAINS.values() for k in d.parameters)


def outlines(shape, x, y, theta, length, width, rc):
    """True outline polygons of the particles (each shape draws its own)."""
    outline = shape_of(shape).outline
    return [outline(*v, width, rc) for v in zip(x, y, theta, length)]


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
    """Draw one run of a snapshot aggregate (a dict of its particles and metadata) in
    its domain, which draws its own boundary."""
    draw_particles(ax, run["shape"], run["x"], run["y"], run["theta"], run["length"], run["width"], run["corner_radius"])
    domain(run).draw_boundary(ax, run)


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
                                                       *DOMAIN_KEYS) if v in ds}})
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
