"""Figures of the paper, each made from aggregate netCDF files only."""

from .common import save_figure
from .fig2 import figure2
from .fig3 import figure3

__all__ = ["figure2", "figure3", "save_figure"]
