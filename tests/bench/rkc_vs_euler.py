"""Runge-Kutta-Chebyshev against explicit Euler on the default channel scene, in one run:
each method evolves the same state (grown to t = 7 with Euler) for DURATION and the
observables are averaged over snapshots every 0.05 (channel centre |y| < 5): Q_yy, the
stress anisotropy, the packing fraction, the largest contact measure; plus wall time per
unit simulated time, force evaluations and the spectral radius the RKC steps saw.
Errors are against Euler with a fixed step of 1e-5.  The trajectories are chaotic: the
rows ``nudge`` (the default method from the same state moved by 1e-9 W and 1e-4 W)
measure how far two equally good runs end apart: after 1e-9 W they are still close
(the floor for methods that stay on the reference's trajectory), after 1e-4 W they have
decorrelated like any method with a different step (the floor for those).

Run: python tests/bench/rkc_vs_euler.py OUT.json [DURATION] [--scenes rod:4,ellipse:2] [--set KEY=VALUE ...]
     (about 15 minutes; writes OUT.md too; --set changes the scene's model for every
     method, the reference and the growth included, e.g. rod_contact_smoothing=0.1)
     python tests/bench/rkc_vs_euler.py --table OUT.json      (the markdown again)
docs/speed_accuracy.md ("Runge-Kutta-Chebyshev") quotes this script's output.
"""

import json
import os
import sys
import time

import numpy as np

from proliferate.engine import Engine
from proliferate.speed_accuracy.integrators import observables

sys.path.insert(0, os.path.dirname(__file__))
from implicit_vs_euler import grown  # noqa: E402  (the same grown scene)

SCENES = (("rod", 4.0), ("ellipse", 2.0))
METHODS = (
    dict(step_control="fixed", dt_fixed=1e-5),  # reference
    dict(),                                     # the default: Euler, adaptive
    dict(nudge=1e-9),                           # the same from a state moved by 1e-9 W: the noise floor
    dict(nudge=1e-4),                           # ... moved by 1e-4 W: decorrelated within the window
    dict(integrator="rkc", step_control="fixed", dt_fixed=1e-3),
    dict(integrator="rkc", step_control="fixed", dt_fixed=2e-3),
    dict(integrator="rkc", step_control="fixed", dt_fixed=5e-3),
    dict(integrator="rkc", step_error=1e-2),
)
SAMPLE = 0.05
BAND = 5.0


def measure(cfg, st0, duration):
    cfg = dict(cfg)
    nudge = cfg.pop("nudge", 0.0)
    if nudge:
        st0 = st0.copy()
        st0.x[: st0.n] += nudge * np.cos(np.arange(st0.n))  # a deterministic displacement
    eng = Engine(cfg)
    eng.advance(st0.copy(), st0.t + 2e-4)  # compile outside the timing
    eng = Engine(cfg)
    s = st0.copy()
    samples, seconds = [], 0.0
    for k in range(1, int(round(duration / SAMPLE)) + 1):
        t0 = time.perf_counter()
        status, i, j, val, _w = eng.advance(s, st0.t + k * SAMPLE)
        seconds += time.perf_counter() - t0
        if status:
            return {"status": int(status), "message": eng.error_message(status, s, i, j, val)}
        samples.append(observables(eng.cfg, s, BAND))
    out = {"status": 0, "seconds": seconds, "seconds_per_unit_time": seconds / duration, "steps": eng.steps,
           "n_particles": int(s.n)}
    out["force_evaluations"] = eng.stepper.force_evaluations if eng.stepper else eng.steps
    if eng.stepper is not None and hasattr(eng.stepper, "rho"):
        out.update(stages=eng.stepper.stage_count, rho_evaluations=eng.stepper.rho_evaluations,
                   rejected=eng.stepper.rejected, last_rho=eng.stepper.rho)
    if eng.stepper is not None and hasattr(eng.stepper, "jacobians"):  # the implicit methods
        out.update(jacobians=eng.stepper.jacobians, rejected=eng.stepper.rejected)
    for key in samples[0]:
        vals = np.array([smp[key] for smp in samples])
        out[key] = float(vals.mean())
        out[key + "_sample_std"] = float(vals.std(ddof=1))
    return out


def main(path, duration=1.0, scenes=SCENES, model=None):
    rows = []
    for shape, a_d in scenes:
        base, st = grown(shape, a_d, extra=model)
        ref = None
        for extra in METHODS:
            r = {"shape": shape, "a_d": a_d, "t_start": 7.0, "duration": duration, "integrator": "euler",
                 "model": dict(model or {}), **extra, **measure(dict(base, **extra), st, duration)}
            if ref is None:
                ref = r
            elif r["status"] == 0:
                r["speedup_vs_default"] = None
                for key in ("Q_yy", "stress_anisotropy", "packing_fraction", "max_overlap"):
                    r[key + "_error"] = abs(r[key] - ref[key])
            print(json.dumps(r), flush=True)
            rows.append(r)
        default = next(r for r in rows if r["shape"] == shape and r.get("integrator") == "euler"
                       and "dt_fixed" not in r and "nudge" not in r)
        for r in rows:
            if r["shape"] == shape and r["status"] == 0 and "speedup_vs_default" in r:
                r["speedup_vs_default"] = default["seconds"] / r["seconds"]
    with open(path, "w") as fh:
        json.dump(rows, fh, indent=1)
    with open(path.rsplit(".", 1)[0] + ".md", "w") as fh:
        fh.write(table(rows))


def _label(r):
    if r.get("nudge"):
        return f"euler adaptive, state moved {r['nudge']:g} W (noise floor)"
    if "dt_fixed" in r:
        return f"{r['integrator']} fixed dt = {r['dt_fixed']:g}"
    if "step_error" in r:
        return f"{r['integrator']} adaptive, step_error = {r['step_error']:g}"
    return f"{r['integrator']} adaptive (default)"


def table(rows):
    """Markdown of the rows (generated; docs/speed_accuracy.md links it)."""
    out = ["<!-- generated by tests/bench/rkc_vs_euler.py; do not edit -->", "",
           "| shape | method | s per unit time | force evaluations | speed-up vs default | "
           "Q_yy error | anisotropy error | packing error | largest-contact error (W) | stopped |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        scene = f"{r['shape']} {r['a_d']:g}" + "".join(f", {k} = {v}" for k, v in r.get("model", {}).items())
        if r["status"]:
            out.append(f"| {scene} | {_label(r)} | | | | | | | | {r['message'][:90]} |")
            continue
        err = [f"{r[k + '_error']:.4f}" if k + "_error" in r else "(reference)" for k in
               ("Q_yy", "stress_anisotropy", "packing_fraction", "max_overlap")]
        speed = f"{r['speedup_vs_default']:.2f}" if r.get("speedup_vs_default") else ""
        out.append(f"| {scene} | {_label(r)} | {r['seconds_per_unit_time']:.1f} | "
                   f"{r['force_evaluations']} | {speed} | " + " | ".join(err) + " | |")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    if sys.argv[1] == "--table":  # regenerate the markdown from a saved JSON
        path = sys.argv[2]
        with open(path) as fh, open(path.rsplit(".", 1)[0] + ".md", "w") as out:
            out.write(table(json.load(fh)))
    else:
        import yaml

        args = sys.argv[1:]
        scenes, model = SCENES, {}
        if "--scenes" in args:
            scenes = [(s.split(":")[0], float(s.split(":")[1])) for s in args[args.index("--scenes") + 1].split(",")]
        for k, a in enumerate(args):
            if a == "--set":
                key, value = args[k + 1].split("=", 1)
                model[key] = yaml.safe_load(value)
        duration = [float(a) for a in args[1:2] if not a.startswith("--")]
        main(args[0], *duration, scenes=scenes, model=model)
