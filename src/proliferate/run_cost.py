"""What earlier simulations cost, from snakemake's benchmark files: the workflow starts the
dearest runs first with it (rule ``simulate``'s priority), and
``tests/bench/workflow_cost.py`` tabulates it.

A fresh clone has no benchmark files; it schedules by ``workflow/cost_prior.tsv``
instead: what each default scene cost in a measured reproduction (written by
``workflow_cost.py --write-prior``).  Only the order matters there; between session 18's
machine and session 19's the runs' costs changed by 2.1x to 4.1x, so the order carries
over roughly, not exactly (docs/default_run_cost.md)."""

import csv
import glob
import math
import os

import numpy as np


def benchmark_seconds(path):
    """(wall, CPU) seconds of one snakemake benchmark file (CPU NaN where not recorded)."""
    with open(path) as fh:
        rec = next(csv.DictReader(fh, delimiter="\t"))
    return float(rec["s"]), float(rec.get("cpu_time") or "nan")


def scene_costs(bench_dir):
    """{scene: the largest wall seconds of any seed's run} from
    ``bench_dir/{shape}_{geometry}_ad{aspect}_seed{seed}.tsv``, every file read once; a
    file being written, or not a benchmark, gives no estimate.  Wall, not CPU: a
    simulation runs on one thread, so its wall time is its CPU time where the cores are
    not shared, while snakemake records CPU time only by samples 30 s apart (a 31-s run
    recorded 15 s in session 19; tests/bench/workflow_cost.py's docstring)."""
    costs = {}
    for path in glob.glob(os.path.join(glob.escape(bench_dir), "*_seed*.tsv")):
        scene = os.path.basename(path).rsplit("_seed", 1)[0]
        try:
            wall, _ = benchmark_seconds(path)
        except (OSError, StopIteration, KeyError, ValueError):
            continue
        if math.isfinite(wall):
            costs[scene] = max(wall, costs.get(scene, wall))
    return costs


def scene_name(shape, geometry, aspect):
    """The scene part of a run's name (``aspect`` as the run's name spells it)."""
    return f"{shape}_{geometry}_ad{aspect}"


def read_prior(path):
    """{scene: seconds} of a cost prior (``write_prior``); {} if there is none."""
    if not os.path.exists(path):
        return {}
    with open(path) as fh:
        rows = [line.split("\t") for line in fh if line.strip() and not line.startswith("#")]
    return {scene: float(seconds) for scene, seconds in rows[1:]}


def write_prior(costs, path, source):
    """Write ``costs`` ({scene: seconds of a one-thread run}) as a cost prior, with its source."""
    with open(path, "w") as fh:
        fh.write(f"# What each scene's simulation cost (wall seconds of a one-thread run): the workflow's scheduling order in a\n"
                 f"# working directory without benchmark files (proliferate.run_cost). Source: {source}\n")
        fh.write("scene\tseconds\n")
        for scene in sorted(costs):
            fh.write(f"{scene}\t{costs[scene]:.0f}\n")


def loglog_cost(measured, a_d):
    """Cost at ``a_d`` from {a_d: cost}, linear in log cost against log a_d between the
    measured a_d and the nearest one's outside them."""
    aspects = sorted(measured)
    return float(np.exp(np.interp(np.log(a_d), np.log(aspects), np.log([measured[a] for a in aspects]))))


def estimated_cost(costs, shape, geometry, aspect):
    """A scene's cost from other scenes' ({scene: seconds}): its own if listed, else from
    the same shape and domain at other a_d (``loglog_cost``), else the dearest of all
    (an unknown run may be the longest); 0 for no costs."""
    own = costs.get(scene_name(shape, geometry, aspect))
    if own is not None:
        return own
    prefix = scene_name(shape, geometry, "")
    same = {float(s[len(prefix):]): c for s, c in costs.items() if s.startswith(prefix) and c > 0.0}
    if same:
        return loglog_cost(same, float(aspect))
    return max(costs.values(), default=0.0)


def previous_cost(costs, shape, geometry, aspect):
    """What a run of this scene cost before (``scene_costs``; ``aspect`` as the run's name
    spells it), 0 when it never ran."""
    return costs.get(scene_name(shape, geometry, aspect), 0.0)


def scheduling_priority(costs, shape, geometry, aspect, prior=None):
    """Rule ``simulate``'s priority: the scene's ``previous_cost``, and for a scene never
    run the dearest cost of any: an unknown run may be the longest, and started last it
    would leave the other cores idle at the end.  Where nothing ran yet (a fresh clone),
    the ``prior``'s estimate (``estimated_cost``); 0 without one."""
    if costs:
        return previous_cost(costs, shape, geometry, aspect) or max(costs.values())
    return estimated_cost(prior or {}, shape, geometry, aspect)
