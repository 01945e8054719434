"""What the rods' contact-point rule costs each integrator: the default channel's rods
(a_d 4) grown to t = 7 with Euler (closest-point rule), then 0.2 time units with
explicit Euler (adaptive) and Runge-Kutta-Chebyshev (fixed steps 1e-3, 2e-3) under each
rule.  Force evaluations are deterministic; wall times are for ratios within one run.

Run: python tests/bench/rod_rule_steps.py OUT.json   (about two minutes)
docs/speed_accuracy.md (section 7) quotes docs/rod_rule_steps.json.
"""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
import rkc_vs_euler as B  # noqa: E402


def main(path):
    cfg, st = B.grown("rod", 4.0)
    rows = []
    for rule in ("load_centroid", "closest"):
        for extra in (dict(), dict(integrator="rkc", step_control="fixed", dt_fixed=1e-3),
                      dict(integrator="rkc", step_control="fixed", dt_fixed=2e-3)):
            r = {"rod_contact_point": rule, "integrator": "euler", **extra,
                 **B.measure(dict(cfg, rod_contact_point=rule, **extra), st, 0.2)}
            print(json.dumps(r), flush=True)
            rows.append(r)
    with open(path, "w") as fh:
        json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main(sys.argv[1])
