"""What a shorter or earlier statistics window would do to the claims report, on one
reproduction's runs: each window ``T_END:FROM`` cuts the runs at ``T_END`` (the run that
``t_end = T_END`` makes: its frames are the longer run's first ones, byte for byte) and
starts the statistics at ``FROM``; the channel and disk aggregates are recomputed
(``claims_on_runs.recompute``), the others are the reproduction's.

Run: python tests/bench/window_choice.py REPRO_CLONE WORKDIR OUT.md 14:10 13:10 12:9 12:8
(session 17: docs/window_choice.md, on session 16's fresh-clone reproduction)
"""
import argparse
import os

from claims_on_runs import recompute
from claims_table import verdict_table
from proliferate.claims import evaluate, load


def window(spec):
    t_end, t0 = (float(v) for v in spec.split(":"))
    return t_end, t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("repro")
    ap.add_argument("workdir")
    ap.add_argument("out")
    ap.add_argument("windows", nargs="+", type=window, help="T_END:FROM, the first is the reference")
    args = ap.parse_args()
    results = []
    for t_end, t0 in args.windows:
        rows, _flagged, _drifting = evaluate(load(recompute(args.repro, os.path.join(args.workdir, f"w{t_end:g}_{t0:g}"),
                                                            t_end, t0)))
        results.append(rows)
    names = [f"{t0:g} to {t_end:g}" for t_end, t0 in args.windows]
    intro = (f"Claims report verdicts on the runs of `{args.repro}` with the statistics over each window "
             "(`t_end` the window's end; the channel and disk aggregates recomputed, the packing, local-velocity "
             "and overlap aggregates as that run wrote them, over its own window).")
    with open(args.out, "w") as fh:
        fh.write(verdict_table(names, results, intro, "tests/bench/window_choice.py"))


if __name__ == "__main__":
    main()
