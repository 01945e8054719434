"""Figures of the paper, each made from aggregate netCDF files only."""

from .common import save_figure
from .fig2 import figure2

__all__ = ["figure2", "save_figure"]
