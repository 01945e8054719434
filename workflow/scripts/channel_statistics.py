"""Thin adapter: per-run channel study (read the trajectory, write the dataset)."""
import logging

from proliferate.io import read_trajectory, write_dataset
from proliferate.studies import channel

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
a = snakemake.params.analysis
traj = read_trajectory(snakemake.input.traj, require_complete=True)
write_dataset(channel.study(traj, a["steady_state_from"], a["centre_band"], a["profile_bins"]), snakemake.output[0])
