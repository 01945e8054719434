"""Figures of the paper, each made from aggregate netCDF files only."""

from .common import save_figure
from .fig1 import figure1
from .fig2 import figure2
from .fig3 import figure3
from .fig4 import figure4

__all__ = ["figure1", "figure2", "figure3", "figure4", "save_figure"]
