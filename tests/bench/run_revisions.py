"""Whole one-thread runs of the default scenes (the serial engine, as every workflow
simulation runs them) by two source trees side by side on the two cores: process CPU
seconds with the numba cache warmed, the ratio before / after, and whether the two
trajectories are byte-identical.

Run: python tests/bench/run_revisions.py OUT.json BEFORE_SRC AFTER_SRC SHAPE:GEOMETRY:A_D [...] [--t-end T]
(each *_SRC a checkout's src/ folder, e.g. a `git worktree` of the old commit; each tree
gets its own numba cache beside it, warmed by a short run first, as the workflow's
compile_kernels rule does, so the figures leave out compilation.)  Both variants run at
once, one per core, so machine noise hits both alike; read the ratios, not the seconds.
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from hash_trajectories import fingerprint  # noqa: E402  (data, result attributes, config)

CHILD = r"""
import json, sys, time
from proliferate.engine import simulate
shape, geometry, a_d, t_end, out = sys.argv[1:]
c0 = time.process_time()
simulate(dict(shape=shape, geometry=geometry, aspect=float(a_d), t_end=float(t_end), threads=1,
              progress_interval=1e9), out)
print(json.dumps(dict(cpu=time.process_time() - c0)))
"""


def _env(src):
    return dict(os.environ, PYTHONPATH=src, NUMBA_NUM_THREADS="1",
                NUMBA_CACHE_DIR=os.path.join(os.path.dirname(os.path.abspath(src)), ".numba-revisions"))


def _start(src, shape, geometry, a_d, t_end, out):
    return subprocess.Popen([sys.executable, "-c", CHILD, shape, geometry, a_d, str(t_end), out],
                            env=_env(src), stdout=subprocess.PIPE, text=True)


def _result(proc):
    out, _ = proc.communicate()
    if proc.returncode != 0:
        raise SystemExit(f"a run failed (exit {proc.returncode})")
    return json.loads(out.strip().splitlines()[-1])


def main(out_json, before, after, scenes, t_end):
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, src in (("before", before), ("after", after)):  # warm each tree's cache
            for shape in sorted({s.split(":")[0] for s in scenes}):
                _result(_start(src, shape, "disk", "2", 0.2, os.path.join(tmp, f"warm_{label}_{shape}.nc")))
        for scene in scenes:
            shape, geometry, a_d = scene.split(":")
            outs = {label: os.path.join(tmp, f"{label}_{scene}.nc") for label in ("before", "after")}
            procs = {label: _start(src, shape, geometry, a_d, t_end, outs[label])
                     for label, src in (("before", before), ("after", after))}
            res = {label: _result(p) for label, p in procs.items()}
            row = dict(scene=scene, t_end=t_end, cpu_before=res["before"]["cpu"], cpu_after=res["after"]["cpu"],
                       before_over_after=res["before"]["cpu"] / res["after"]["cpu"],
                       identical=fingerprint(outs["before"]) == fingerprint(outs["after"]))
            print(json.dumps(row), flush=True)
            rows.append(row)
    with open(out_json, "w") as fh:
        json.dump(dict(before=before, after=after, runs=rows), fh, indent=1)


if __name__ == "__main__":
    args = sys.argv[1:]
    t_end = 14.0
    if "--t-end" in args:
        k = args.index("--t-end")
        t_end = float(args[k + 1])
        del args[k:k + 2]
    if len(args) < 4:
        raise SystemExit(__doc__)
    main(args[0], args[1], args[2], args[3:], t_end)
