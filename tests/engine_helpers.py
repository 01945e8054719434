"""Small helpers to drive the numba engine directly from tests."""

import numpy as np

from proliferate.config import validate
from proliferate.engine import dynamics as D
from proliferate.engine.model import C_CONTACTS, C_WALL_CONTACTS, N_COUNTERS, Particles, build, new_work


def model_for(cfg):
    """(validated cfg, Model, Grid) of a config."""
    cfg = validate(cfg)
    model, grid = build(cfg)
    return cfg, model, grid


def state(xs, ys, ths, gs, gammas=None, cap=64):
    n = len(xs)
    out = {k: np.zeros(cap) for k in ("x", "y", "th", "g", "gam")}
    out["ids"] = np.zeros(cap, dtype=np.int64)
    out["x"][:n], out["y"][:n], out["th"][:n], out["g"][:n] = xs, ys, ths, gs
    out["gam"][:n] = 1.0 if gammas is None else gammas
    out["ids"][:n] = np.arange(n)
    out["n"] = n
    return out


def particles(st):
    return Particles(st["x"], st["y"], st["th"], st["g"], st["gam"], st["ids"])


def advance(st, t_target, model, grid, t=0.0):
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    res = D.advance(st["n"], particles(st), 100, t, t_target, model, grid, counters)
    status, n, next_id, t, i, j, val = res
    st["n"] = n
    return status, t, counters, (i, j, val)


def forces(st, model, grid):
    """Net force, torque and velocities of the current state."""
    n = st["n"]
    w = new_work(max(n, 1))
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    D.velocities(n, model, grid, st["x"], st["y"], st["th"], st["g"], w, counters, True)
    out = {k: getattr(w, k)[:n].copy() for k in ("fx", "fy", "tau", "vx", "vy", "om", "sxx", "syy", "sxy", "L")}
    out["contacts"] = (int(counters[C_CONTACTS]), int(counters[C_WALL_CONTACTS]))  # touching pairs, wall contacts
    return out
