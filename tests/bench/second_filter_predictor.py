"""Would a per-particle test pick the second filters that help?  The linearised step
filters a failed estimate again through the end state's J when the number of contacts
changed anywhere (``LinearImplicitStepper._estimate``).  For every such second filter of a
window this tallies whether it passed, against whether the particle with the largest
first-filtered error, or any particle whose error fails the bound (the first 20), gained
or lost a touching partner within the attempt.  A cheaper trigger would take the second
filter only where a failing particle's partners changed; it pays if few of the passing
second filters lie outside that set.

The scene is implicit_rejections.py's (smoothed rods grown to t = 7, then WINDOW at the
stiffness FACTOR and step_error 1e-3, one thread).  Counts are deterministic.

Run: python tests/bench/second_filter_predictor.py OUT.json [FACTOR [WINDOW]]
"""

import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from implicit_rejections import MODEL, partners  # noqa: E402
from implicit_vs_euler import grown  # noqa: E402

from proliferate.config import validate  # noqa: E402
from proliferate.engine import Engine  # noqa: E402
from proliferate.engine.implicit import LinearImplicitStepper  # noqa: E402
from proliferate.engine.stepper import PoseStepper  # noqa: E402
from proliferate.shapes import shape as shape_of  # noqa: E402


def tally(cfg, st, window):
    eng = Engine(cfg)
    sp = eng.stepper
    solve = sp._solve
    last = {}
    counts = {}

    def watched(n, qn, g0, g1, dt, scale, w, v0):
        out = solve(n, qn, g0, g1, dt, scale, w, v0)
        last.update(qn=qn.copy(), q=out[0].copy(), g1=g1.copy(), w=w)
        return out

    def estimate(dt, scale, dv, n):
        first = PoseStepper._estimate(sp, dt, scale, dv, n)
        if first <= sp.step_error or sp._end_state is None:
            return LinearImplicitStepper._estimate(sp, dt, scale, dv, n)  # no second filter here
        e = np.abs(scale * sp._error_change(dv))
        per_particle = 0.5 * dt * (e[:n] + e[n:2 * n] + e[2 * n:])

        def changed(i):
            return (partners(sp, n, last["qn"], last["g1"], last["w"], i)
                    != partners(sp, n, last["q"], last["g1"], last["w"], i))

        worst = changed(int(np.argmax(per_particle)))
        failing = any(changed(int(i)) for i in np.nonzero(per_particle > sp.step_error)[0][:20])
        err = LinearImplicitStepper._estimate(sp, dt, scale, dv, n)
        key = (f"worst particle's partners changed: {worst}; a failing particle's changed: {failing}; "
               f"second filter passed: {err <= sp.step_error}")
        counts[key] = counts.get(key, 0) + 1
        return err

    sp._solve = watched
    sp._estimate = estimate
    s = st.copy()
    status, *_ = eng.advance(s, st.t + window)
    return {"status": int(status), "steps": eng.steps, "rejected": sp.rejected, "second_filters": counts}


def main(path, factor=16.0, window=0.05):
    base, st = grown("rod", 4.0, extra=MODEL)
    key = shape_of("rod").stiffness_key
    k0 = validate(dict(shape="rod", aspect=4.0))[key]
    cfg = dict(base, threads=1, integrator="linear_implicit", step_error=1e-3, **{key: k0 * factor})
    out = {"scene": "rod 4, rod_contact_smoothing = 0.1", "factor": factor, "window": window, **tally(cfg, st, window)}
    print(json.dumps(out, indent=1), flush=True)
    with open(path, "w") as fh:
        json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main(sys.argv[1], *(float(v) for v in sys.argv[2:4]))
