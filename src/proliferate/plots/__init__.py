"""Figures of the paper, each made from aggregate netCDF files only."""

from .animation import animate_run
from .common import save_figure
from .diagnostics import overlap_figure
from .fig1 import figure1
from .fig2 import figure2
from .fig3 import figure3
from .fig4 import figure4
from .fig5 import figure5

__all__ = ["animate_run", "figure1", "figure2", "figure3", "figure4", "figure5", "overlap_figure", "save_figure"]
