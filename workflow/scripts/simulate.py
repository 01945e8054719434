"""Thin adapter: one simulation from the rule's params."""
import logging
import os

os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # before numba is imported

from proliferate.engine import simulate  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                    format="%(asctime)s %(levelname)s %(message)s")
cfg = dict(snakemake.params.cfg, threads=snakemake.threads, progress_interval=30.0)
simulate(cfg, snakemake.output[0])
