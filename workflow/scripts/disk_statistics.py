"""Thin adapter: per-run disk statistics."""
import logging

from proliferate.statistics import disk_statistics
from proliferate.io import write_dataset

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
a = snakemake.params.analysis
write_dataset(disk_statistics(snakemake.input.traj, a["steady_state_from"], lag=a["flow_lag"]), snakemake.output[0])
