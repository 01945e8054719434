"""Order-dependent packing fraction (paper: boxes of 15 x 15).

For each square box wholly inside the domain: packing fraction
``phi = (sum of the areas of the particles whose centres lie in the box) / box^2``
(it may exceed 1 under compression) and the scalar order ``xi`` of those particles.
"""

import numpy as np

from ..shapes import ROD, SHAPES, ellipse_area, rod_area, rod_corner_radius, width_from_aspect
from .order import scalar_order


def particle_areas(length, shape, a_d):
    """Areas of particles of the given lengths (the engine's own area formulas)."""
    W = width_from_aspect(a_d)
    length = np.asarray(length, dtype=float)
    if SHAPES[shape] == ROD:
        return rod_area(length, W, rod_corner_radius(a_d, W))
    return ellipse_area(length, W)


def boxes(geometry, box=15.0, channel_width=None, channel_length=None, disk_radius=None):
    """Lower-left corners (x0, y0) of the boxes wholly inside the domain.

    Channel: a whole number of boxes across (from -width/2) and along (from
    -length/2); disk: a grid with one box centred on the origin (it holds more whole
    boxes than one aligned on it), keeping boxes whose corners lie within R.
    """
    if geometry == "channel":
        nx = int(np.floor(channel_width / box))
        ny = int(np.floor(channel_length / box))
        xs = -channel_width / 2 + box * np.arange(nx)
        ys = -channel_length / 2 + box * np.arange(ny)
        return np.array([(bx, by) for by in ys for bx in xs]).reshape(-1, 2)
    R = disk_radius
    k = int(np.ceil(R / box)) + 1
    edges = box * np.arange(-k, k) - box / 2
    out = []
    for by in edges:
        for bx in edges:
            corners = [(bx, by), (bx + box, by), (bx, by + box), (bx + box, by + box)]
            if all(cx * cx + cy * cy <= R * R for cx, cy in corners):
                out.append((bx, by))
    return np.array(out).reshape(-1, 2)


def box_packing(x, y, theta, areas, corners, box=15.0, period_x=None):
    """(phi, xi, count) per box; ``xi`` NaN for an empty box."""
    x = np.asarray(x, dtype=float)
    if period_x:
        x = x - period_x * np.floor(x / period_x + 0.5)
    y = np.asarray(y, dtype=float)
    theta = np.asarray(theta, dtype=float)
    areas = np.asarray(areas, dtype=float)
    phi = np.empty(len(corners))
    xi = np.empty(len(corners))
    count = np.empty(len(corners), dtype=int)
    for k, (bx, by) in enumerate(corners):
        sel = (x >= bx) & (x < bx + box) & (y >= by) & (y < by + box)
        phi[k] = areas[sel].sum() / box**2
        xi[k] = scalar_order(theta[sel]) if sel.any() else np.nan
        count[k] = sel.sum()
    return phi, xi, count
