"""Why the linearly implicit step rejects attempts: for every rejected attempt of a window,
whether it is the first step after a division or removal, and whether the particle with
the largest filtered error gained a touching partner within the attempt (a contact the
Jacobian taken at q^n does not have).

The scene is stiffness_cost.py's smoothed rods (the default channel grown to t = 7 with
Euler), then WINDOW time units at the stiffness FACTOR with ``step_error`` 1e-3, one
thread.  Counts are deterministic.

Run: python tests/bench/implicit_rejections.py OUT.json [FACTOR [WINDOW]]
"""

import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from implicit_vs_euler import grown  # noqa: E402

from proliferate.config import validate  # noqa: E402
from proliferate.engine import Engine  # noqa: E402
from proliferate.engine import dynamics as D  # noqa: E402
from proliferate.engine.jacobian import force_jacobian  # noqa: E402
from proliferate.engine.model import C_DIVISIONS, C_REMOVED  # noqa: E402
from proliferate.shapes import shape as shape_of  # noqa: E402

MODEL = {"rod_contact_smoothing": 0.1}


def partners(stepper, n, q, g, w, i):
    """The particles touching particle i at poses q (from the Jacobian's pattern)."""
    x, y, th = stepper._poses(n, q)
    D.particle_bodies(n, stepper.model, g, th, w)
    rows, cols, _vals = force_jacobian(n, stepper.model, stepper.grid, x, y, th, w)
    r, c = rows % n, cols % n
    return set(c[(r == i) & (c != i)].tolist())


def attribute(cfg, st, window):
    """Runs the window, classifying each rejected attempt."""
    eng = Engine(cfg)
    stepper = eng.stepper
    counts = {"attempts": 0, "rejected": 0, "rejected_after_division_or_removal": 0,
              "rejected_worst_particle_gained_a_partner": 0, "rejected_failed_solve": 0}
    last_changes = [0]
    solve = stepper._solve

    def watched(n, qn, g0, g1, dt, scale, w, v0):
        q, v1, ok = solve(n, qn, g0, g1, dt, scale, w, v0)
        counts["attempts"] += 1
        if not ok:
            counts["rejected_failed_solve"] += 1
            return q, v1, ok
        err = stepper._estimate(dt, scale, v1 - v0, n)  # as the step control takes it
        if err > stepper.step_error:
            counts["rejected"] += 1
            changes = int(eng.counters[C_DIVISIONS] + eng.counters[C_REMOVED])
            counts["rejected_after_division_or_removal"] += changes != last_changes[0]
            e = np.abs(scale * stepper._error_change(v1 - v0))
            worst = int(np.argmax(e[:n] + e[n:2 * n] + e[2 * n:]))
            if partners(stepper, n, q, g1, w, worst) - partners(stepper, n, qn, g1, w, worst):
                counts["rejected_worst_particle_gained_a_partner"] += 1
        return q, v1, ok

    def step(*args):
        out = adaptive(*args)
        last_changes[0] = int(eng.counters[C_DIVISIONS] + eng.counters[C_REMOVED])
        return out

    stepper._solve = watched
    adaptive = stepper._adaptive_step
    stepper._adaptive_step = step
    s = st.copy()
    status, *_ = eng.advance(s, st.t + window)
    counts.update(status=int(status), steps=eng.steps, stepper_rejected=stepper.rejected)
    return counts


def main(path, factor=16.0, window=0.05):
    base, st = grown("rod", 4.0, extra=MODEL)
    key = shape_of("rod").stiffness_key
    k0 = validate(dict(shape="rod", aspect=4.0))[key]
    cfg = dict(base, threads=1, integrator="linear_implicit", step_error=1e-3, **{key: k0 * factor})
    out = {"scene": "rod 4, rod_contact_smoothing = 0.1", "factor": factor, "window": window,
           **attribute(cfg, st, window)}
    print(json.dumps(out), flush=True)
    with open(path, "w") as fh:
        json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main(sys.argv[1], *(float(v) for v in sys.argv[2:4]))
