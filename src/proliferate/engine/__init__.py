"""The simulator: numba dynamics (``dynamics``), cell lists (``neighbours``),
counter-based randomness (``rng``), the engine that steps a state (``engine``) and the
run driver that persists it (``simulation``)."""

from .engine import Engine, SimulationError, State, initial_state
from .simulation import Run, RunInterrupted, simulate

__all__ = ["Engine", "Run", "RunInterrupted", "SimulationError", "State", "initial_state", "simulate"]
