"""Small helpers to drive the numba engine directly from tests."""

import numpy as np

from proliferate.config import validate
from proliferate.engine import dynamics as D
from proliferate.engine.engine import model_arrays


def arrays_for(cfg):
    cfg = validate(cfg)
    ip, fp = model_arrays(cfg)
    return cfg, ip, fp


def state(xs, ys, ths, gs, gammas=None, cap=64):
    n = len(xs)
    out = {k: np.zeros(cap) for k in ("x", "y", "th", "g", "gam")}
    out["ids"] = np.zeros(cap, dtype=np.int64)
    out["x"][:n], out["y"][:n], out["th"][:n], out["g"][:n] = xs, ys, ths, gs
    out["gam"][:n] = 1.0 if gammas is None else gammas
    out["ids"][:n] = np.arange(n)
    out["n"] = n
    return out


def advance(st, t_target, ip, fp, t=0.0):
    counters = np.zeros(D.N_COUNTERS, dtype=np.int64)
    res = D.advance(st["n"], st["x"], st["y"], st["th"], st["g"], st["gam"], st["ids"], 100, t,
                    t_target, ip, fp, counters)
    status, n, next_id, t, i, j, val = res
    st["n"] = n
    return status, t, counters, (i, j, val)


def forces(st, ip, fp):
    """Net force, torque and velocities of the current state."""
    n = st["n"]
    w = D.work_arrays(max(n, 1))
    counters = np.zeros(D.N_COUNTERS, dtype=np.int64)
    D._velocities(n, ip, fp, st["x"], st["y"], st["th"], st["g"], w, counters, True)
    L, c, s, hx, hy, rb, mut, mur, fx, fy, tau, sxx, syy, sxy, vx, vy, om = w
    return {k: v[:n].copy() for k, v in dict(fx=fx, fy=fy, tau=tau, vx=vx, vy=vy, om=om, sxx=sxx, syy=syy, sxy=sxy, L=L).items()}
