"""The closest-point rule smoothed at a fraction of the contact depth (issue 10: a
contact point smooth at a stated scale that recovers the paper's rule in the limit).

``rod_contact_smoothing = k`` puts a rod contact's force at the centroid of the part of
the contact whose gap is within ``k`` times its depth of the smallest gap: 0 is the
paper's closest-point rule, 1 the ``load_centroid`` rule (docs/model.md).  This bench
runs default-grid rod scenes (t_end = 14, seed 0, one thread per run, two runs side by
side) at several ``k`` and sets their steps and observables against the two rules' own
runs of the default grid, with the workflow's per-run statistics.

Run:
    python tests/bench/contact_smoothing.py run OUT [--smoothing 0.3,0.1,0.03,0] [--seeds 0,1,2]
                                                    [--scenes disk:0.5,disk:1,channel:4] [--set dx_max=0.0025]
    python tests/bench/contact_smoothing.py table OUT CENTROID_RESULTS > docs/contact_smoothing.md

Smoothing 0 is the paper's rule itself (the default), run the same way.
``CENTROID_RESULTS`` is a workflow result folder of the default grid's rods with
``rod_contact_point: load_centroid`` (for example that of docs/contact_rule.md): the
other end of the family.  A run already in OUT is not run again (its statistics are
kept), so a sweep can be extended seed by seed.
"""

import glob
import json
import multiprocessing
import os
import sys
import time

import netCDF4
import numpy as np
import yaml

SCENES = [("disk", 0.5), ("disk", 1.0), ("channel", 4.0)]
SMOOTHING = [0.3, 0.1, 0.03, 0.0]


def _name(geometry, a_d, seed=0):
    return f"rod_{geometry}_ad{a_d:g}_seed{seed}.nc"


def _run_one(args):
    out, k, geometry, a_d, seed, extra = args
    from proliferate.engine.simulation import Run

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import contact_rule_stats

    root = os.path.join(out, f"k{k:g}" + "".join(f"_{key}{v}" for key, v in extra.items()), "results")
    os.makedirs(os.path.join(root, "runs"), exist_ok=True)
    path = os.path.join(root, "runs", _name(geometry, a_d, seed))
    cfg = dict(shape="rod", aspect=a_d, geometry=geometry, t_end=14.0, seed=seed, threads=1,
               rod_contact_smoothing=k, progress_interval=1e9, **extra)
    if os.path.exists(path + ".json"):
        return json.load(open(path + ".json"))
    t0 = time.perf_counter()
    Run(cfg, path).run()
    wall = time.perf_counter() - t0
    contact_rule_stats.main(root, [path])
    with netCDF4.Dataset(path) as ds:
        steps = int(ds.getncattr("n_steps"))
    row = {"smoothing": k, "geometry": geometry, "a_d": a_d, "seed": seed, "steps": steps, "wall_s": wall, **extra}
    with open(path + ".json", "w") as fh:
        json.dump(row, fh)
    print(json.dumps(row), flush=True)
    return row


def run(out, smoothing, seeds, scenes, extra=None):
    os.makedirs(out, exist_ok=True)
    jobs = [(out, k, g, a, seed, dict(extra or {}))
            for seed in seeds for k in sorted(smoothing, reverse=True) for g, a in scenes]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        for _row in pool.imap_unordered(_run_one, jobs):
            pass


def _rows(out, tagged=False):
    """The per-run records: of the smoothing sweep, or (``tagged``) of the runs with
    extra settings (``--set``), which sit in folders named after them."""
    rows = [json.load(open(p)) for p in sorted(glob.glob(os.path.join(out, "k*", "results", "runs", "*.nc.json")))]
    return [r for r in rows if bool(set(r) - BASE_KEYS) == tagged]


BASE_KEYS = {"smoothing", "geometry", "a_d", "seed", "steps", "wall_s"}


def _steps(results, geometry, a_d):
    """Explicit steps of every seed's run of a scene in a results folder."""
    out = []
    for path in sorted(glob.glob(os.path.join(results, "runs", _name(geometry, a_d, "*")))):
        with netCDF4.Dataset(path) as ds:
            out.append(int(ds.getncattr("n_steps")))
    return np.array(out, dtype=float)


def _observables(results):
    """(observable, a_d) -> per-seed values of the rods (or, for the seed-pooled local
    velocity ratio, (value, seed sd, n)), from the per-run statistics."""
    from proliferate.studies.compare import _aggregates, _local_velocity, _per_seed

    agg = _aggregates(results)
    out = {}
    for name, da in _per_seed(agg, "rod").items():
        for a_d in da["a_d"].values:
            v = da.sel(a_d=a_d).values.ravel()
            v = v[np.isfinite(v)]
            if v.size:
                out[(name, float(a_d))] = v
    for name, (v, sd, n) in _local_velocity(agg, "rod").items():
        for a_d in v["a_d"].values:
            out[(name, float(a_d))] = (float(v.sel(a_d=a_d)), float(sd.sel(a_d=a_d)), n)
    return out


def _in_scenes(observable, a_d, scenes):
    """Whether a row belongs to the scenes run (the local velocity pools both geometries)."""
    if observable.startswith("local velocity"):
        return any(a == a_d for _g, a in scenes)
    return ("disk" if observable.startswith("disk") else "channel", a_d) in scenes


def _verdicts(compared, scenes=None, values=False):
    """The summary line of a ``studies.compare`` table and, after it, the rows judged
    beyond twice their standard error (only those of ``scenes`` if given), each with its
    number of standard errors or (``values``) with both grids' values."""
    beyond = []
    for line in compared.splitlines():
        if "**no**" not in line:
            continue
        cells = [c.strip() for c in line.split("|")]
        if scenes is not None and not _in_scenes(cells[1], float(cells[2]), scenes):
            continue
        detail = f": {cells[3]} against {cells[4]}" if values else " (" + line.split("**no** (")[1].split(")")[0] + ")"
        beyond.append(f"{cells[1]} at a_d {cells[2]}{detail}")
    summary = compared.strip().splitlines()[-1]
    return summary + (" Beyond: " + "; ".join(beyond) + "." if beyond else "")


def table(out, centroid):
    rows = _rows(out)
    ks = sorted({r["smoothing"] for r in rows}, reverse=True)
    scenes = sorted({(r["geometry"], r["a_d"]) for r in rows})
    folders = [centroid] + [os.path.join(out, f"k{k:g}", "results") for k in ks]
    obs = [_observables(f) for f in folders]
    cols = ["load_centroid (smoothing 1)"] + [f"smoothing {k:g}" + (" (closest, the paper's)" if k == 0 else "")
                                             for k in ks]
    lines = ["<!-- generated by tests/bench/contact_smoothing.py table; do not edit -->", "",
             "Default-grid rod scenes (t_end = 14, statistics from t = 10): mean ± standard deviation over "
             "the seeds (n).", "",
             "**Explicit steps to t_end** (deterministic; the cost measure), mean over the seeds. "
             "In brackets: the closest rule's steps over the column's.", "",
             "| scene | " + " | ".join(cols) + " |", "|---|" + "---|" * len(cols)]
    for g, a in scenes:
        steps = [_steps(f, g, a) for f in folders]
        ref = steps[-1].mean() if ks and ks[-1] == 0 and steps[-1].size else None
        cells = ["" if not s.size else f"{s.mean():,.0f}" + (f" ({ref / s.mean():.1f}x)" if ref else "") for s in steps]
        lines.append(f"| {g}, a_d {a:g} | " + " | ".join(cells) + " |")
    lines += ["", "**Observables** (rows: the scenes run here; the session-5 comparison, docs/contact_rule.md, "
              "found these among the ones the two rules change).", "",
              "| observable | a_d | " + " | ".join(cols) + " |", "|---|---|" + "---|" * len(cols)]

    def cell(v):
        if v is None:
            return ""
        if isinstance(v, tuple):
            return f"{v[0]:.4g} ± {v[1]:.2g} (n={v[2]})" if v[2] > 1 else f"{v[0]:.4g} (n=1)"
        if v.size > 1:
            return f"{v.mean():.4g} ± {v.std(ddof=1):.2g} (n={v.size})"
        return f"{v[0]:.4g} (n=1)"

    keys = sorted({key for o in obs for key in o if _in_scenes(key[0], key[1], scenes)})
    for name, a in keys:
        lines.append(f"| {name} | {a:g} | " + " | ".join(cell(o.get((name, a))) for o in obs) + " |")
    from proliferate.studies.compare import compare

    if ks and ks[-1] == 0:
        lines += ["", "**Against the paper's rule** (`proliferate.studies.compare`, each column against smoothing 0 "
                  "on these scenes: a difference is within the seed spread when it is at most twice its standard "
                  "error):", ""]
        for label, folder in zip(cols[:-1], folders[:-1]):
            lines.append(f"- {label}: " + _verdicts(compare(folders[-1], folder, ("closest", label)), scenes))
    tagged = {}
    for r in _rows(out, tagged=True):
        extra = {key: v for key, v in r.items() if key not in BASE_KEYS}
        tagged.setdefault((r["smoothing"], tuple(extra.items())), []).append(r)  # the order of the folder name
    if tagged:
        lines += ["", "**The same runs with other settings** (each against the sweep's run of the same smoothing, "
                  "seeds and scenes; `proliferate.studies.compare`):", ""]
    for (k, extra), runs in sorted(tagged.items()):
        folder = os.path.join(out, f"k{k:g}" + "".join(f"_{key}{v}" for key, v in extra), "results")
        table_k = compare(os.path.join(out, f"k{k:g}", "results"), folder, ("sweep", "other"))
        lv = ["; ".join(f"a_d {line.split('|')[2].strip()}: " + line.split("|")[3].strip() + " against "
                        + line.split("|")[4].strip()
                        for line in table_k.splitlines() if line.startswith("| local velocity ratio"))]
        lv = [x for x in lv if x]
        steps = np.mean([r["steps"] for r in runs])
        lines.append(f"- smoothing {k:g} with " + ", ".join(f"{key} = {v}" for key, v in extra)
                     + f" ({len(runs)} runs, {steps:,.0f} steps per run, {np.mean([r['wall_s'] for r in runs]):.0f} s): "
                     + _verdicts(table_k, values=True)
                     + (f" Local velocity ratio (top 1%), {lv[0]}." if lv else ""))
        if k != 0 and ks and ks[-1] == 0:
            lines.append("  - against the paper's rule (smoothing 0, default settings): "
                         + _verdicts(compare(folders[-1], folder, ("closest", "other"))))
    walls = {}
    for r in rows:
        walls.setdefault((r["geometry"], r["a_d"], r["smoothing"]), []).append(r["wall_s"])
    lines += ["", "Wall seconds per run (mean over seeds; two runs side by side, one thread each): " +
              ", ".join(f"{g} {a:g} at {k:g}: {np.mean(w):.0f}" for (g, a, k), w in sorted(walls.items())) + "."]
    return "\n".join(lines) + "\n"


def main(argv):
    if argv[0] == "run":
        smoothing, scenes, seeds = SMOOTHING, SCENES, [0]
        if "--smoothing" in argv:
            smoothing = [float(k) for k in argv[argv.index("--smoothing") + 1].split(",")]
        if "--seeds" in argv:
            seeds = [int(k) for k in argv[argv.index("--seeds") + 1].split(",")]
        if "--scenes" in argv:
            scenes = [(s.split(":")[0], float(s.split(":")[1])) for s in argv[argv.index("--scenes") + 1].split(",")]
        extra = {}
        for i, a in enumerate(argv):
            if a == "--set":
                key, value = argv[i + 1].split("=", 1)
                extra[key] = yaml.safe_load(value)
        run(argv[1], smoothing, seeds, scenes, extra)
    elif argv[0] == "table":
        sys.stdout.write(table(argv[1], argv[2]))
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
