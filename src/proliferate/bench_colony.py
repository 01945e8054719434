"""``proliferate bench-colony``: wall time for a free colony to grow from one cell to
each of a list of sizes (issue 10, item 5: the comparison users make with CellModeller).

The colony (``geometry: colony``: no boundary, nothing removed) starts from one cell
(``n_initial = 1``) and is advanced in slices of ``--slice`` time units; after each slice
the cell count, simulated time, wall time and steps are recorded, and the first slice
end at which the count reaches a size gives that size's time (and the largest contact
of the colony there, in W).  Each variant is a
comma-separated list of ``key=value`` config overrides (for example the integrator), run
one after the other from the same founder.  The compile of the kernels is done before
the clock starts (a few cells grown for a moment), so the times are the stepping alone.

Output: one JSON document (``--out``) with every variant's trace and its time to each
size, and a chart (``--chart``) of cell count against wall time and against simulated
time.  The reference figure users compare with (CellModeller 4, 2D example from one
cell, its default dt, CPU OpenCL, on a machine like ours): 178 s (153-196 s) from 1 to
10^4 cells (issue 10).
"""

import json
import shlex
import time

import numba
import numpy as np

from ._numba import thread_count
from .config import ConfigError, validate
from .engine import dynamics as D
from .engine.engine import Engine, SimulationError, initial_state
from .engine.model import C_STEPS, new_work

CELLMODELLER_S_TO_1E4 = (178.0, 153.0, 196.0)  # median, range; issue 10, conditions in the docstring


def parse_variant(text):
    """``"integrator=rkc,dt_fixed=1e-3"`` -> dict of overrides (values as YAML reads them)."""
    import yaml

    out = {}
    for item in filter(None, (s.strip() for s in text.split(","))):
        if "=" not in item:
            raise ConfigError(f"bench-colony --variant expects key=value[,key=value...], got {item!r}")
        k, v = item.split("=", 1)
        out[k.strip()] = yaml.safe_load(v)
    return out


def colony_config(aspect, overrides, max_cells, threads):
    cfg = dict(shape="rod", aspect=aspect, geometry="colony", n_initial=1, seed=0, threads=threads,
               max_particles=int(max_cells * 1.5) + 16, t_end=1e3)
    cfg.update(overrides)
    return validate(cfg)


def grow(cfg, sizes, slice_time=0.05, wall_limit=np.inf, report=None):
    """Grow the colony of ``cfg`` until it reaches ``max(sizes)`` cells or ``wall_limit``
    seconds have passed; returns the trace and the time to each size reached."""
    eng = Engine(cfg)
    st = initial_state(cfg)
    trace = [dict(t=0.0, n=int(st.n), wall_s=0.0, steps=0)]
    reached = {}
    wall0 = time.perf_counter()
    stopped = ""
    while st.n < max(sizes):
        status, i, j, val, _work = eng.advance(st, st.t + slice_time)
        wall = time.perf_counter() - wall0
        if status != D.OK:
            stopped = eng.error_message(status, st, i, j, val)
            break
        trace.append(dict(t=float(st.t), n=int(st.n), wall_s=wall, steps=eng.steps))
        for s in sizes:
            if s not in reached and st.n >= s:
                # the largest contact there (rods: overlap, ellipses: chord) in W: whether the
                # fixed stiffness still keeps the colony's contacts small at this size
                largest = float(eng.largest_contact(st)) / eng.model.width
                reached[s] = dict(wall_s=wall, t=float(st.t), steps=eng.steps, n=int(st.n), largest_contact_W=largest)
                if report:
                    report(f"{s:>7d} cells: {wall:8.1f} s wall, t = {st.t:.2f}, {eng.steps} steps, "
                           f"largest contact {largest:.3f} W")
        if wall > wall_limit:
            stopped = f"wall limit {wall_limit:g} s reached at {st.n} cells"
            break
    return dict(trace=trace, reached={str(k): v for k, v in sorted(reached.items())}, stopped=stopped)


def _compile(aspect, overrides, threads):
    """Compile the kernels outside the clock: a few cells for a short while (and, for
    rkc, the Jacobian bound its rare retries use)."""
    cfg = colony_config(aspect, overrides, 64, threads)
    grow(cfg, [4], slice_time=0.05)
    if cfg["integrator"] == "rkc":
        eng = Engine(cfg)
        st = initial_state(cfg)
        n = st.n
        eng.stepper.gershgorin_bound(n, np.concatenate([st.x[:n], st.y[:n], st.theta[:n]]), st.g[:n].copy(),
                                     new_work(n))


def run(aspect=4.0, sizes=(100, 1000, 10_000), variants=("",), threads=0, slice_time=0.05,
        wall_limit=np.inf, report=print):
    threads = thread_count(threads)
    numba.set_num_threads(threads)
    out = dict(aspect=aspect, sizes=list(sizes), threads=threads, slice=slice_time,
               cellmodeller_s_to_1e4=CELLMODELLER_S_TO_1E4, variants=[])
    for text in variants:
        overrides = parse_variant(text)
        cfg = colony_config(aspect, overrides, max(sizes), threads)
        _compile(aspect, overrides, threads)
        report(f"variant {text or 'defaults'}:")
        res = grow(cfg, list(sizes), slice_time, wall_limit, report)
        if res["stopped"]:
            report(f"  stopped: {res['stopped']}")
        out["variants"].append(dict(variant=text or "defaults", overrides=overrides, **res))
    return out


def chart(result, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for v in result["variants"]:
        tr = v["trace"][1:]
        a.plot([p["wall_s"] for p in tr], [p["n"] for p in tr], label=v["variant"])
        b.plot([p["t"] for p in tr], [p["n"] for p in tr], label=v["variant"])
    med, lo, hi = result["cellmodeller_s_to_1e4"]
    a.errorbar([med], [1e4], xerr=[[med - lo], [hi - med]], fmt="ks", label="CellModeller 4 (issue 10)")
    for ax, xl in ((a, "wall time [s]"), (b, "simulated time [1/<gamma>]")):
        ax.set(yscale="log", xlabel=xl, ylabel="cells")
    a.set_xscale("log")
    a.legend(fontsize=7)
    fig.suptitle(f"free colony of rods, a_d = {result['aspect']:g}, {result['threads']} threads")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def table(result, command=""):
    """Markdown: per variant the wall time (and simulated time, steps) to each size."""
    sizes = result["sizes"]
    med, lo, hi = result["cellmodeller_s_to_1e4"]
    lines = ["<!-- generated by proliferate bench-colony --markdown; do not edit -->", "",
             f"Free colony of rods, a_d = {result['aspect']:g}, from one cell, {result['threads']} threads"
             + (f" (`{command}`)" if command else "") + ". Per size: wall seconds to the first count at or "
             "above it (simulated time, steps, largest contact there in W: rods the overlap); kernels "
             "compiled before the clock starts.", "",
             "| variant | " + " | ".join(f"{s:,} cells" for s in sizes) + " | stopped |",
             "|---|" + "---|" * (len(sizes) + 1)]
    for v in result["variants"]:
        cells = []
        for s in sizes:
            r = v["reached"].get(str(s))
            largest = f", largest {r['largest_contact_W']:.3f} W" if r and "largest_contact_W" in r else ""
            cells.append(f"{r['wall_s']:.1f} s (t = {r['t']:.2f}, {r['steps']:,} steps{largest})" if r else "")
        note = f" ({v['note']})" if v.get("note") else ""
        lines.append(f"| {v['variant']}{note} | " + " | ".join(cells) + f" | {v['stopped']} |")
    ref = [f"{med:g} s ({lo:g}-{hi:g} s)" if s == 10_000 else "" for s in sizes]
    lines.append("| CellModeller 4 (issue 10: 2D example, default dt, CPU OpenCL, a machine like ours) | "
                 + " | ".join(ref) + " | |")
    return "\n".join(lines) + "\n"


def main(args):
    try:
        result = run(args.aspect, sorted(args.sizes), args.variant or [""], args.threads, args.slice,
                     args.wall_limit, report=lambda s: print(s, flush=True))
    except SimulationError as err:
        print(f"proliferate bench-colony: {err}")
        return 3
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(result, fh, indent=1)
    if args.chart:
        chart(result, args.chart)
    if args.markdown:
        with open(args.markdown, "w") as fh:
            fh.write(table(result, "proliferate " + shlex.join(args.argv)))
    return 0
