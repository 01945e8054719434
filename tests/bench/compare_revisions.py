"""`proliferate bench` of two source trees, interleaved in one run, as ratios.

Run: python tests/bench/compare_revisions.py BEFORE_SRC AFTER_SRC [REPEATS [STEPS]]
(each *_SRC is a checkout's src/ folder, e.g. a `git worktree` of the old commit).
Each repetition runs the benchmark of both trees back to back for rods (a_d 4) and
ellipses (a_d 2), 10^4 packed particles, STEPS (default 300) steps, 2 threads, so that machine noise
hits both alike; prints one JSON line per measurement and the median ratio
after/before of particle-steps per second per shape.
"""

import json
import os
import statistics
import subprocess
import sys


def bench(src, shape, a_d, steps):
    env = dict(os.environ, PYTHONPATH=src, NUMBA_CACHE_DIR=os.path.join(src, "..", ".numba-bench"))
    out = subprocess.run([sys.executable, "-m", "proliferate.cli", "bench", "--shape", shape, "--aspect", str(a_d),
                          "--particles", "10000", "--steps", str(steps), "--threads", "2"],
                         env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(before, after, repeats=3, steps=300):
    rates = {}
    for rep in range(repeats):
        for shape, a_d in (("rod", 4.0), ("ellipse", 2.0)):
            for label, src in (("before", before), ("after", after)):
                r = bench(src, shape, a_d, steps)
                rates.setdefault((shape, label), []).append(r["particle_steps_per_second"])
                print(json.dumps({"rep": rep, "tree": label, **r}), flush=True)
    for shape in ("rod", "ellipse"):
        b = statistics.median(rates[(shape, "before")])
        a = statistics.median(rates[(shape, "after")])
        print(json.dumps({"shape": shape, "median_before": b, "median_after": a, "ratio_after_before": a / b}))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], *(int(v) for v in sys.argv[3:5]))
