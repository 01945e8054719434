"""Thin adapter: per-run channel statistics."""
import logging

from proliferate.statistics import channel_statistics
from proliferate.io import write_dataset

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
a = snakemake.params.analysis
ds = channel_statistics(snakemake.input.traj, a["steady_state_from"], a["centre_band"], a["profile_bins"])
write_dataset(ds, snakemake.output[0])
