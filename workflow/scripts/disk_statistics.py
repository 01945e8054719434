"""Thin adapter: per-run disk study (read the trajectory, write the dataset)."""
import logging

from proliferate.io import read_trajectory, write_dataset
from proliferate.studies import disk

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
a = snakemake.params.analysis
traj = read_trajectory(snakemake.input.traj, require_complete=True)
write_dataset(disk.study(traj, a["steady_state_from"], lag=a["flow_lag"]), snakemake.output[0])
