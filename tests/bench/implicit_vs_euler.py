"""Explicit Euler against the implicit integrator on the default channel scene, in one
run: wall time per unit of simulated time, steps, force evaluations, Jacobians and
rejected steps, for rods (a_d 4) and ellipses (a_d 2) grown to t = 7 with Euler.

Run: python tests/bench/implicit_vs_euler.py OUT.json [DURATION]   (a few minutes)
The figures quoted in docs/speed_accuracy.md ("Implicit integrator") are this script's
output (docs/implicit_bench.json).
"""

import json
import sys
import time

from proliferate.engine import Engine, initial_state


def grown(shape, a_d, t=7.0, extra=None):
    cfg = dict(shape=shape, aspect=a_d, geometry="channel", seed=0, **(extra or {}))
    # one thread, like the measurements after it: after this grow had run on two
    # threads, a one-thread 16x window of the linearised step took 55.6 s on a loaded
    # machine against 4.8 s from the same state grown in another process (session 15;
    # alone the two agree).  The state is the same for any thread count.
    eng = Engine(dict(cfg, threads=1))
    st = initial_state(eng.cfg)
    eng.advance(st, t)
    return cfg, st


def measure(cfg, st, duration):
    eng = Engine(cfg)
    warm = st.copy()
    eng.advance(warm, warm.t + 1e-3)  # compile outside the timing
    eng.counters[:] = 0
    if eng.stepper is not None:
        eng.stepper.force_evaluations = eng.stepper.jacobians = eng.stepper.rejected = 0
    s = st.copy()
    t0 = time.perf_counter()
    status, *_ = eng.advance(s, st.t + duration)
    sec = time.perf_counter() - t0
    out = {"integrator": cfg.get("integrator", "euler"), "status": int(status), "seconds": sec,
           "seconds_per_unit_time": sec / duration, "steps": eng.steps, "n_particles": int(s.n)}
    if eng.stepper is not None:
        out.update(step_error=cfg["step_error"], force_evaluations=eng.stepper.force_evaluations,
                   jacobians=eng.stepper.jacobians, rejected=eng.stepper.rejected)
    return out


SCENES = (("rod", 4.0), ("ellipse", 2.0))


def main(path, duration=0.05):
    rows = []
    for shape, a_d in SCENES:
        base, st = grown(shape, a_d)
        for extra in ({}, dict(integrator="implicit", step_error=1e-2), dict(integrator="implicit", step_error=3e-2)):
            r = {"shape": shape, "a_d": a_d, "t_start": 7.0, "duration": duration, **measure(dict(base, **extra), st, duration)}
            print(json.dumps(r), flush=True)
            rows.append(r)
    with open(path, "w") as fh:
        json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main(sys.argv[1], *(float(v) for v in sys.argv[2:3]))
