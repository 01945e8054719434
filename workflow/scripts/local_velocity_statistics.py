"""Thin adapter: per-run local-velocity statistics."""
import logging

from proliferate.statistics import local_velocity_statistics
from proliferate.io import write_dataset

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
a = snakemake.params.analysis
ds = local_velocity_statistics(snakemake.input.traj, a["steady_state_from"], lag=a["local_velocity_lag"],
                               k=a["local_velocity_neighbours"])
write_dataset(ds, snakemake.output[0])
