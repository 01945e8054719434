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


def _costs(pattern):
    """CPU seconds (wall where CPU was not recorded) of every readable benchmark file
    matching ``pattern``."""
    costs = []
    for path in glob.glob(pattern):
        try:
            wall, cpu = benchmark_seconds(path)
        except (OSError, StopIteration, KeyError, ValueError):
            continue  # a file being written, or not a benchmark: no estimate from it
        cost = cpu if math.isfinite(cpu) else wall
        if math.isfinite(cost):
            costs.append(cost)
    return costs


def previous_cost(bench_dir, shape, geometry, aspect):
    """The largest CPU seconds (wall seconds where CPU was not recorded) that a run of this
    scene took before, any seed, from ``bench_dir/{shape}_{geometry}_ad{aspect}_seed*.tsv``
    (``aspect`` as the run's name spells it); 0 when none was run or none can be read."""
    return max(_costs(os.path.join(glob.escape(bench_dir), f"{shape}_{geometry}_ad{glob.escape(aspect)}_seed*.tsv")),
               default=0.0)


def scheduling_priority(bench_dir, shape, geometry, aspect):
    """Rule ``simulate``'s priority: the scene's ``previous_cost``, and for a scene never
    run the dearest cost of any run in ``bench_dir``: an unknown run may be the longest, and
    started last it would leave the other cores idle at the end.  0 where nothing ran."""
    return previous_cost(bench_dir, shape, geometry, aspect) or max(_costs(os.path.join(glob.escape(bench_dir), "*.tsv")),
                                                                   default=0.0)
