"""What sets the explicit step (issue 10, item 6): the adaptive rule bounds the speed of
the fastest outline point, |v| + |omega| r_b.  In an expanding scene part of that speed
is the bulk flow (channel: v_y = Lambda y; disk: v_r = Lambda r / 2), which moves
touching particles together and costs accuracy nothing.  For default scenes grown to
t = 7 with Euler, this prints the speed bound as the engine computes it, the same bound
with the mean-field bulk flow taken out, and how much of it is rotation.  The ratio of
the first to the second is the factor a flow-invariant criterion could save on steps.

Run: python tests/bench/step_bounds.py OUT.json   (a few minutes)
"""

import json
import sys

import numpy as np

from proliferate.engine import Engine, initial_state
from proliferate.engine import dynamics as D
from proliferate.engine.model import new_work
from proliferate.growth import population_growth_rate


def bounds(cfg, t=7.0):
    eng = Engine(cfg)
    st = initial_state(eng.cfg)
    eng.advance(st, t)
    n = st.n
    w = new_work(st.x.shape[0])
    counters = np.zeros(8, dtype=np.int64)
    D.velocities(n, eng.model, eng.grid, st.x, st.y, st.theta, st.g, w, counters, False)
    vx, vy, om, rb = w.vx[:n], w.vy[:n], w.om[:n], w.rb[:n]
    lam = population_growth_rate(eng.cfg["growth_rate_min"], eng.cfg["growth_rate_max"])
    x, y = st.x[:n], st.y[:n]
    if cfg["geometry"] == "channel":
        bx, by = 0.0 * x, lam * y
    else:
        bx, by = 0.5 * lam * x, 0.5 * lam * y
    spin = np.abs(om) * rb
    total = np.hypot(vx, vy) + spin
    relative = np.hypot(vx - bx, vy - by) + spin
    k = int(np.argmax(total))
    return {"shape": cfg["shape"], "a_d": cfg["aspect"], "geometry": cfg["geometry"], "t": t, "n_particles": int(n),
            "speed_bound": float(total.max()), "speed_bound_without_bulk_flow": float(relative.max()),
            "saving_factor": float(total.max() / relative.max()),
            "fastest_particle_rotation_share": float(spin[k] / total[k]),
            "fastest_particle_bulk_speed": float(np.hypot(bx[k], by[k])),
            "median_speed": float(np.median(total)), "median_speed_without_bulk_flow": float(np.median(relative))}


def main(path):
    rows = []
    for shape, a_d in (("rod", 4.0), ("rod", 0.5), ("ellipse", 2.0)):
        for geometry in ("channel", "disk"):
            r = bounds(dict(shape=shape, aspect=a_d, geometry=geometry, seed=0))
            print(json.dumps(r), flush=True)
            rows.append(r)
    with open(path, "w") as fh:
        json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main(sys.argv[1])
