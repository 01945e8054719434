"""The free colony: no boundary in reach.  Nothing is removed, there are no walls, and
the engine's cell grid is rebuilt around the particles at every force evaluation (it
grows with the colony instead of clamping far particles into edge cells).  A run ends at
``t_end`` or, stopped, at ``max_particles``.  Analysed radially about the origin, over
the colony's current extent."""

import numpy as np

from .common import Domain, disk_boxes

COLONY = 2  # the integer of the numba switch; kernels.keeps keeps every particle


class Colony(Domain):
    geometry = "colony"
    code = COLONY
    name = "free colony"
    parameters = {}
    radial = True

    def cell_grid(self, cutoff):
        return 0.0, 0.0, cutoff, 1, 1, True

    def sampling_radius(self, frame=None):
        """The colony's radius: the farthest particle centre of the frame."""
        if frame is None or len(frame["x"]) == 0:
            return 0.0
        return float(np.sqrt(np.max(np.asarray(frame["x"], float) ** 2 + np.asarray(frame["y"], float) ** 2)))

    def packing_boxes(self, box, frame=None):
        return disk_boxes(self.sampling_radius(frame), box)

    def draw_boundary(self, ax, frame=None):
        """No boundary: the view is the colony's extent."""
        R = max(self.sampling_radius(frame), 1.0) * 1.05
        ax.set(xlim=(-R, R), ylim=(-R, R), aspect="equal", xticks=[], yticks=[])
