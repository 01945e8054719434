"""The absorbing disk: particles whose centre leaves r > disk_radius are removed."""

import numpy as np

from ..param import ConfigError
from ..param import Param as P
from .common import DISK, Domain, disk_boxes

PARAMETERS = {
    "disk_radius": P(15.0, float, "disk radius; particles leaving r > radius are removed", minimum=0.0, exclusive_minimum=True),
}


class Disk(Domain):
    geometry = "disk"
    code = DISK
    name = "disk"
    parameters = PARAMETERS
    radial = True

    @property
    def radius(self):
        return float(self.cfg["disk_radius"])

    def removal_size(self):
        return self.radius

    def central_pressure(self, growth_rate, friction):
        # v_r = Lambda r / 2, so dP/dr = -zeta Lambda r / 2 from P = 0 at r = R
        return friction * growth_rate * self.radius ** 2 / 4.0

    def cell_grid(self, cutoff):
        R = self.radius
        n = int(np.ceil((2 * R + 2 * cutoff) / cutoff))
        return -R - cutoff, -R - cutoff, cutoff, n, n, False

    @classmethod
    def check(cls, cfg, cutoff):
        if cfg["seed_radius"] > cfg["disk_radius"]:
            raise ConfigError(f"config key 'seed_radius': {cfg['seed_radius']:g} places particles outside the domain; "
                              f"it must be <= {cfg['disk_radius']:g} (disk_radius)")

    def packing_boxes(self, box, frame=None):
        return disk_boxes(self.radius, box)

    def sampling_radius(self, frame=None):
        return self.radius

    def draw_boundary(self, ax, frame=None):
        """The absorbing edge and the disk as the view."""
        import matplotlib.pyplot as plt

        R = self.radius
        ax.add_patch(plt.Circle((0, 0), R, fill=False, color="0.5", lw=0.5))
        ax.set(xlim=(-R, R), ylim=(-R, R), aspect="equal", xticks=[], yticks=[])
