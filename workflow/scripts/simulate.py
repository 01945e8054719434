"""Thin adapter: one simulation from the rule's params."""
import logging
import os

os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # before numba is imported

from proliferate.config import RUNTIME_KEYS  # noqa: E402
from proliferate.engine import simulate  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                    format="%(asctime)s %(levelname)s %(message)s")
# Runtime keys (checkpoint and progress intervals) change no number, so they are read
# from the config rather than params: changing them never re-runs a simulation.
# Threads come from the rule, so that parallel jobs do not oversubscribe the cores.
runtime = {"progress_interval": 30.0}
runtime.update((k, v) for k, v in (snakemake.config.get("simulation") or {}).items() if k in RUNTIME_KEYS)
runtime["threads"] = snakemake.threads
cfg = dict(snakemake.params.cfg, **runtime)
simulate(cfg, snakemake.output[0])
