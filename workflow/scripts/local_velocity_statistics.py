"""Thin adapter: per-run local-velocity study (read the trajectory, write the dataset)."""
import logging

from proliferate.io import read_trajectory, write_dataset
from proliferate.studies import local_velocity

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
a = snakemake.params.analysis
traj = read_trajectory(snakemake.input.traj, require_complete=True)
ds = local_velocity.study(traj, a["steady_state_from"], lag=a["local_velocity_lag"], k=a["local_velocity_neighbours"])
write_dataset(ds, snakemake.output[0])
