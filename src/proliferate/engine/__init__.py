"""The simulator: numba dynamics (``dynamics``), cell lists (``neighbours``),
counter-based randomness (``rng``) and the run driver (``simulation``)."""

from .simulation import Run, SimulationError, simulate

__all__ = ["Run", "SimulationError", "simulate"]
