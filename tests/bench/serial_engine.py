"""Whole one-thread runs on the serial engine (``engine.serial``: cached twins) against the
parallel kernels on one thread (compiled in every process), side by side on the two
cores: process CPU seconds including compilation or cache loading, wall seconds, and
whether the two trajectories are byte-identical.

Run: python tests/bench/serial_engine.py OUT.json SHAPE:GEOMETRY:A_D [...] [--t-end T]
(each scene in the default config's domain; the serial variant's cache is warmed first,
as the workflow's compile_kernels rule does.)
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
c0, w0 = time.process_time(), time.perf_counter()
from proliferate.engine import dynamics as D
from proliferate.engine import engine as E
from proliferate.engine import simulate
variant, shape, geometry, a_d, t_end, out = sys.argv[1:]
if variant == "parallel":
    E.Engine._kernels = lambda self: D
simulate(dict(shape=shape, geometry=geometry, aspect=float(a_d), t_end=float(t_end), threads=1,
              progress_interval=1e9), out)
print(json.dumps(dict(cpu=time.process_time() - c0, wall=time.perf_counter() - w0)))
"""


def run_pair(scene, t_end, tmp):
    shape, geometry, a_d = scene.split(":")
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    procs, outs = {}, {}
    for variant in ("serial", "parallel"):
        out = outs[variant] = os.path.join(tmp, f"{variant}_{shape}_{geometry}_{a_d}.nc")
        procs[variant] = subprocess.Popen([sys.executable, "-c", CHILD, variant, shape, geometry, a_d, str(t_end), out],
                                          env=env, stdout=subprocess.PIPE, text=True)
    row = {"scene": scene, "t_end": t_end}
    for variant, p in procs.items():
        stdout, _ = p.communicate()
        if p.returncode != 0:
            raise SystemExit(f"{variant} run of {scene} failed ({p.returncode})")
        row[variant] = json.loads(stdout.strip().splitlines()[-1])
    row["identical"] = fingerprint(outs["serial"]) == fingerprint(outs["parallel"])
    row["cpu_ratio_serial_over_parallel"] = row["serial"]["cpu"] / row["parallel"]["cpu"]
    return row


def main(argv):
    out, scenes = argv[0], [a for a in argv[1:] if ":" in a]
    t_end = float(argv[argv.index("--t-end") + 1]) if "--t-end" in argv else 14.0
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        # warm the serial twins' cache (compile_kernels does this in the workflow)
        subprocess.run([sys.executable, "-c", CHILD, "serial", "rod", "disk", "2.0", "0.05", os.path.join(tmp, "w.nc")],
                       check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, NUMBA_NUM_THREADS="1"))
        for scene in scenes:
            row = run_pair(scene, t_end, tmp)
            rows.append(row)
            print(f"{scene}: serial {row['serial']['cpu']:.1f} s CPU, parallel {row['parallel']['cpu']:.1f} s CPU, "
                  f"ratio {row['cpu_ratio_serial_over_parallel']:.3f}, identical {row['identical']}", flush=True)
    with open(out, "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1:])
