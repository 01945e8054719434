"""Thin adapter: per-run packing study (read the trajectory, write the dataset)."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.io import read_trajectory, write_dataset
from proliferate.studies import packing

traj = read_trajectory(snakemake.input.traj, require_complete=True)
write_dataset(packing.study(traj, snakemake.params.analysis["steady_state_from"]), snakemake.output[0])
