"""The channel: open ends at y = +-length/2 (particles beyond are removed), and across
(x) either periodic sides or hard walls (``channel_walls``)."""

import numpy as np

from ..param import ConfigError
from ..param import Param as P
from .common import CHANNEL, Domain

PARAMETERS = {
    "channel_width": P(20.0, float, "channel width across (x), periodic unless channel_walls", minimum=0.0, exclusive_minimum=True),
    "channel_length": P(30.0, float, "channel length along y; particles leaving |y| > length/2 are removed", minimum=0.0, exclusive_minimum=True),
    "channel_walls": P(False, bool, "hard side walls at x = +-width/2 instead of periodic sides"),
}


class Channel(Domain):
    geometry = "channel"
    code = CHANNEL
    parameters = PARAMETERS

    @property
    def name(self):
        return "walled channel" if self.cfg.get("channel_walls") else "periodic channel"

    @property
    def width(self):
        return float(self.cfg["channel_width"])

    @property
    def length(self):
        return float(self.cfg["channel_length"])

    @property
    def period_x(self):
        return None if self.cfg.get("channel_walls") else self.width

    @property
    def wall_x(self):
        return 0.5 * self.width if self.cfg.get("channel_walls") else None

    def removal_size(self):
        return 0.5 * self.length

    def central_pressure(self, growth_rate, friction):
        # v_y = Lambda y, so dP/dy = -zeta Lambda y from P = 0 at y = +-L/2
        return friction * growth_rate * (0.5 * self.length) ** 2 / 2.0

    def cell_grid(self, cutoff):
        nx = int(np.floor(self.width / cutoff))  # >= 3 (check)
        cell = self.width / nx
        ny = int(np.ceil((self.length + 2 * cutoff) / cell))
        return -0.5 * self.width, -0.5 * self.length - cutoff, cell, nx, ny, False

    @classmethod
    def check(cls, cfg, cutoff):
        width, length = cfg["channel_width"], cfg["channel_length"]
        if cfg["seed_radius"] > 0.5 * min(width, length):
            raise ConfigError(f"config key 'seed_radius': {cfg['seed_radius']:g} places particles outside the domain; "
                              f"it must be <= {0.5 * min(width, length):g} (half the smaller side of the channel "
                              f"({width:g} x {length:g}))")
        if width < 3 * cutoff:
            raise ConfigError(f"config key 'channel_width': {width:g} is too narrow; it must be at least "
                              f"{3 * cutoff:.3g} (three interaction ranges) for {cfg['shape']}s of a_d = {cfg['aspect']:g}")

    def packing_boxes(self, box, frame=None):
        """A whole number of boxes across (from -width/2) and along (from -length/2)."""
        nx = int(np.floor(self.width / box))
        ny = int(np.floor(self.length / box))
        xs = -self.width / 2 + box * np.arange(nx)
        ys = -self.length / 2 + box * np.arange(ny)
        return np.array([(bx, by) for by in ys for bx in xs]).reshape(-1, 2)

    def draw_boundary(self, ax, frame=None):
        """The sides (thicker when they are walls) and the channel as the view."""
        w, L = self.width, self.length
        ax.set(xlim=(-w / 2, w / 2), ylim=(-L / 2, L / 2), aspect="equal", xticks=[], yticks=[])
        lw = 1.5 if self.cfg.get("channel_walls") else 0.5
        ax.axvline(-w / 2, color="0.5", lw=lw)
        ax.axvline(w / 2, color="0.5", lw=lw)
