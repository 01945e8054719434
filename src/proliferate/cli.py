"""Command line: ``proliferate simulate | bench | bench-contacts | params``."""

import argparse
import json
import logging
import sys

from . import domains, shapes
from .config import ConfigError, help_table, load_yaml, parse_set, validate


def _simulate(args):
    from .engine import RunInterrupted, SimulationError, simulate

    cfg = load_yaml(args.config) if args.config else {}
    for key, value in (("shape", args.shape), ("aspect", args.aspect), ("geometry", args.geometry),
                       ("seed", args.seed), ("t_end", args.t_end), ("threads", args.threads)):
        if value is not None:
            cfg[key] = value
    cfg.update(parse_set(args.set))
    cfg = validate(cfg)
    if args.partial_to:
        from .engine.simulation import Run

        frames = Run(cfg, args.out).write_partial(args.partial_to)
        if not frames:
            print(f"proliferate: {args.out} has no checkpointed frames yet ({args.out}.parts/checkpoint.npz)",
                  file=sys.stderr)
            return 1
        print(f"proliferate: {frames} frames of {args.out} written to {args.partial_to} (complete = false)",
              file=sys.stderr)
        return 0
    try:
        simulate(cfg, args.out, restart=args.restart)
    except RunInterrupted as err:
        print(f"proliferate: {err}", file=sys.stderr)
        return 128 + int(err.signum)  # the shell's convention for a signal's exit status
    except SimulationError as err:
        print(f"proliferate: simulation stopped: {err}", file=sys.stderr)
        return 3
    return 0


def _bench(args):
    from .bench import bench_engine

    cfg = load_yaml(args.config) if args.config else {}
    cfg.update(parse_set(args.set))
    result = bench_engine(args.shape, args.aspect, args.particles, args.steps, threads=args.threads,
                          packing=args.packing, seed=args.seed, cfg=cfg)
    print(json.dumps(result))
    return 0


def _bench_contacts(args):
    import numba

    from .bench_contacts import bench_contacts, markdown

    numba.set_num_threads(1)
    results = bench_contacts(args.pairs)
    for r in results:
        print(json.dumps(r))
    if args.markdown:
        with open(args.markdown, "w") as fh:
            fh.write(markdown(results, f"proliferate bench-contacts --pairs {args.pairs} --markdown {args.markdown}"))
    return 0


def _bench_colony(args):
    from .bench_colony import main as bench_colony

    return bench_colony(args)


def _bench_analysis(args):
    from .bench import bench_analysis

    print(json.dumps(bench_analysis(args.particles)))
    return 0


def _params(args):
    from .config import markdown_table

    print(markdown_table() if args.markdown else help_table())
    return 0


def build_parser():
    p = argparse.ArgumentParser(prog="proliferate", description=__doc__)
    p.add_argument("-q", "--quiet", action="store_true", help="only warnings and errors")
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser(
        "simulate",
        help="run one simulation and write a netCDF trajectory",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="config keys (set with --config FILE.yaml or --set key=value):\n" + help_table(),
    )
    s.add_argument("--shape", choices=shapes.NAMES)
    s.add_argument("--aspect", type=float, help="division aspect ratio a_d")
    s.add_argument("--geometry", choices=domains.NAMES)
    s.add_argument("--seed", type=int)
    s.add_argument("--t-end", type=float, dest="t_end", help="simulated time [1/<gamma>]")
    s.add_argument("--threads", type=int, help="numba threads (0: all cores)")
    s.add_argument("--out", required=True, help="output trajectory FILE.nc")
    s.add_argument("--config", help="YAML file of config keys")
    s.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a config key (repeatable)")
    s.add_argument("--restart", action="store_true", help="discard checkpoints and an existing output")
    s.add_argument("--partial-to", metavar="FILE.nc", help="do not run: write the frames the run of --out has "
                   "checkpointed so far (it may be running) to FILE.nc, marked complete = false")
    s.set_defaults(func=_simulate)

    b = sub.add_parser("bench", help="particle-steps per second on a dense periodic box (prints JSON)")
    b.add_argument("--shape", choices=shapes.NAMES, default="rod")
    b.add_argument("--aspect", type=float, default=4.0)
    b.add_argument("--particles", type=int, default=10_000)
    b.add_argument("--steps", type=int, default=50)
    b.add_argument("--packing", type=float, default=0.92, help="target area fraction")
    b.add_argument("--threads", type=int, default=0)
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--config", help="YAML file of config keys (stiffness, step control)")
    b.add_argument("--set", action="append", metavar="KEY=VALUE")
    b.set_defaults(func=_bench)

    c = sub.add_parser("bench-contacts", help="nanoseconds per pair of each contact kernel (prints JSON lines)")
    c.add_argument("--pairs", type=int, default=200_000)
    c.add_argument("--markdown", help="also write the results as a markdown table to this file")
    c.set_defaults(func=_bench_contacts)

    a = sub.add_parser("bench-analysis", help="seconds per call of each analysis function on one frame (prints JSON)")
    a.add_argument("--particles", type=int, default=10_000)
    a.set_defaults(func=_bench_analysis)

    g = sub.add_parser("bench-colony", help="wall time for a free colony of rods to grow from one cell to each size "
                       "(prints a line per size; JSON and chart optional)")
    g.add_argument("--aspect", type=float, default=4.0, help="division aspect ratio a_d of the rods")
    g.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 10_000], help="cell counts to time")
    g.add_argument("--variant", action="append", metavar="KEY=VALUE[,KEY=VALUE]",
                   help="config overrides of one variant, e.g. integrator=rkc (repeatable; default: the defaults)")
    g.add_argument("--threads", type=int, default=0, help="numba threads (0: all cores)")
    g.add_argument("--slice", type=float, default=0.05, help="simulated time between two counts")
    g.add_argument("--wall-limit", type=float, default=float("inf"), dest="wall_limit",
                   help="stop a variant after this many wall seconds")
    g.add_argument("--out", help="write the traces and times as JSON")
    g.add_argument("--chart", help="write cells against wall and simulated time (PNG/PDF)")
    g.add_argument("--markdown", help="write the times to each size as a markdown table")
    g.set_defaults(func=_bench_colony)

    q = sub.add_parser("params", help="list every config key with its default and meaning")
    q.add_argument("--markdown", action="store_true", help="as the table in docs/model.md")
    q.set_defaults(func=_params)
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)  # the command line, for generated tables
    logging.basicConfig(level=logging.WARNING if args.quiet else logging.INFO,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s", stream=sys.stderr)
    from .io import TrajectoryError

    try:
        return args.func(args)
    except (ConfigError, TrajectoryError) as err:
        print(f"proliferate: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
