"""What every domain shares: the record the engine and the analysis both take.

A :class:`Domain` is built from a validated config (``domains.domain(cfg)``) and owns
what the engine and the analysis must agree on: the period across (x), the side walls,
the removal rule, the cell grid of the engine, the sampling regions of the analysis
(packing boxes, radial extent) and how its boundary is drawn.  The numba side sees
only ``code`` and the numbers of :meth:`Domain.kernel_numbers` (``domains.kernels``).
"""

import numpy as np

# the integer of the one numba switch (domains.kernels)
CHANNEL, DISK, COLONY = 0, 1, 2


class Domain:
    geometry = ""  # the config value that selects it
    code = -1
    name = ""  # for people: "periodic channel", ...
    parameters = {}  # config keys the domain owns
    radial = False  # analysed about the origin (disk-like) rather than along y

    def __init__(self, cfg):
        self.cfg = cfg

    # -- engine ------------------------------------------------------------------
    @property
    def period_x(self):
        """Period across the domain (x), or None."""
        return None

    @property
    def wall_x(self):
        """Half the distance between hard side walls at x = +-wall_x, or None."""
        return None

    def removal_size(self):
        """The number of the removal rule (channel: half length, disk: radius)."""
        return 0.0

    def cell_grid(self, cutoff):
        """(x0, y0, cell, nx, ny, grows) of the engine's cell list; ``grows``: rebuilt
        around the particles at every force evaluation instead of fixed."""
        raise NotImplementedError

    def central_pressure(self, growth_rate, friction):
        """Mean-field pressure at the centre of a full, steadily growing domain: the
        friction of the outflow integrated from the boundary, ``zeta Lambda s^2 / 2``
        along a channel (``s`` its half length), ``zeta Lambda R^2 / 4`` in a disk."""
        raise ValueError(f"a {self.name} has no boundary to set a central pressure; use stiffness_scaling: fixed")

    # -- config ------------------------------------------------------------------
    @classmethod
    def check(cls, cfg, cutoff):
        """Raise ConfigError for a config this domain cannot run (seed region, size)."""

    # -- analysis ----------------------------------------------------------------
    def packing_boxes(self, box, frame=None):
        """Lower-left corners (k, 2) of the square boxes wholly inside the domain."""
        raise NotImplementedError

    def centre_mask(self, x, y, band):
        """Particles or points within ``band`` of the centre: of the middle line y = 0
        along a channel, of the origin in a radial domain."""
        x, y = np.asarray(x), np.asarray(y)
        return np.hypot(x, y) < band if self.radial else np.abs(y) < band

    def sampling_radius(self, frame=None):
        """Radius of the region radial statistics may use (radial domains)."""
        raise NotImplementedError

    # -- drawing -----------------------------------------------------------------
    def draw_boundary(self, ax, frame=None):
        """Draw the boundary and set the view (``frame``: the particles drawn, for
        domains whose extent follows them)."""
        raise NotImplementedError


def disk_boxes(R, box):
    """Boxes of a grid with one box centred on the origin (it holds more whole boxes
    than one aligned on it) whose corners lie within R."""
    k = int(np.ceil(R / box)) + 1
    edges = box * np.arange(-k, k) - box / 2
    out = []
    for by in edges:
        for bx in edges:
            corners = [(bx, by), (bx + box, by), (bx, by + box), (bx + box, by + box)]
            if all(cx * cx + cy * cy <= R * R for cx, cy in corners):
                out.append((bx, by))
    return np.array(out).reshape(-1, 2)
