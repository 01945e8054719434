"""What earlier simulations cost, from snakemake's benchmark files: the workflow starts the
dearest runs first with it (rule ``simulate``'s priority), and
``tests/bench/workflow_cost.py`` tabulates it."""

import csv
import glob
import math
import os


def benchmark_seconds(path):
    """(wall, CPU) seconds of one snakemake benchmark file (CPU NaN where not recorded)."""
    with open(path) as fh:
        rec = next(csv.DictReader(fh, delimiter="\t"))
    return float(rec["s"]), float(rec.get("cpu_time") or "nan")


def scene_costs(bench_dir):
    """{scene: the largest CPU seconds (wall where CPU was not recorded) of any seed's run}
    from ``bench_dir/{shape}_{geometry}_ad{aspect}_seed{seed}.tsv``, every file read once;
    a file being written, or not a benchmark, gives no estimate."""
    costs = {}
    for path in glob.glob(os.path.join(glob.escape(bench_dir), "*_seed*.tsv")):
        scene = os.path.basename(path).rsplit("_seed", 1)[0]
        try:
            wall, cpu = benchmark_seconds(path)
        except (OSError, StopIteration, KeyError, ValueError):
            continue
        cost = cpu if math.isfinite(cpu) else wall
        if math.isfinite(cost):
            costs[scene] = max(cost, costs.get(scene, cost))
    return costs


def previous_cost(costs, shape, geometry, aspect):
    """What a run of this scene cost before (``scene_costs``; ``aspect`` as the run's name
    spells it), 0 when it never ran."""
    return costs.get(f"{shape}_{geometry}_ad{aspect}", 0.0)


def scheduling_priority(costs, shape, geometry, aspect):
    """Rule ``simulate``'s priority: the scene's ``previous_cost``, and for a scene never
    run the dearest cost of any: an unknown run may be the longest, and started last it
    would leave the other cores idle at the end.  0 where nothing ran."""
    return previous_cost(costs, shape, geometry, aspect) or max(costs.values(), default=0.0)
