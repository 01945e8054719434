"""One whole scene simulated by two source trees side by side, one thread each, so that
both runs see the same machine at the same time: CPU seconds, steps and CPU per step,
and the ratio before / after.

Run: python tests/bench/scene_ab.py BEFORE_SRC AFTER_SRC OUTDIR [--shape S] [--aspect A]
         [--geometry G] [--seed N] [--t-end T]
(each *_SRC a checkout's src/ folder, e.g. a `git worktree` of the old commit; the
default scene is the default grid's ellipse channel at a_d 2 to t = 14). Needs two free
cores: the two runs start together. Prints one markdown table. Session 18:
docs/ellipse_speed.md.
"""

import argparse
import os
import subprocess
import sys
import time

import netCDF4


def start(src, out, args):
    env = dict(os.environ, PYTHONPATH=src, NUMBA_CACHE_DIR=os.path.join(os.path.dirname(out), ".numba-" + os.path.basename(out)))
    cmd = [sys.executable, "-m", "proliferate.cli", "simulate", "--shape", args.shape, "--aspect", str(args.aspect),
           "--geometry", args.geometry, "--seed", str(args.seed), "--t-end", str(args.t_end), "--threads", "1",
           "--restart", "--out", out]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def steps_of(path):
    with netCDF4.Dataset(path) as ds:
        return int(ds.getncattr("n_steps"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("outdir")
    ap.add_argument("--shape", default="ellipse")
    ap.add_argument("--aspect", type=float, default=2.0)
    ap.add_argument("--geometry", default="channel")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--t-end", type=float, default=14.0)
    args = ap.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    runs = {label: start(src, os.path.join(args.outdir, f"{label}.nc"), args)
            for label, src in (("before", args.before), ("after", args.after))}
    cpu, wall = {}, {}
    t0 = time.time()
    pending = dict(runs)
    while pending:
        pid, status, usage = os.wait4(-1, 0)
        for label, proc in list(pending.items()):
            if proc.pid == pid:
                if os.waitstatus_to_exitcode(status) != 0:
                    sys.exit(f"the {label} run failed (exit {os.waitstatus_to_exitcode(status)})")
                cpu[label] = usage.ru_utime + usage.ru_stime
                wall[label] = time.time() - t0
                proc.returncode = 0
                del pending[label]
    print(f"`python tests/bench/scene_ab.py {args.before} {args.after} {args.outdir} --shape {args.shape} "
          f"--aspect {args.aspect:g} --geometry {args.geometry} --seed {args.seed} --t-end {args.t_end:g}` "
          "(both runs started together, one thread each; CPU includes the first call's compilation):\n")
    print("| tree | CPU [s] | wall [s] | steps | CPU per step [ms] |")
    print("|---|---|---|---|---|")
    per = {}
    for label, src in (("before", args.before), ("after", args.after)):
        steps = steps_of(os.path.join(args.outdir, f"{label}.nc"))
        per[label] = cpu[label] / steps
        print(f"| {label}: `{src}` | {cpu[label]:.0f} | {wall[label]:.0f} | {steps} | {1e3 * per[label]:.3f} |")
    print(f"\nBefore / after: {cpu['before'] / cpu['after']:.2f}x in CPU, {per['before'] / per['after']:.2f}x per step.")


if __name__ == "__main__":
    main()
