"""Thin adapter: per-run overlap study (read the trajectory, write the dataset)."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.io import read_trajectory, write_dataset
from proliferate.studies import overlap

a = snakemake.params.analysis
traj = read_trajectory(snakemake.input.traj, require_complete=True)
write_dataset(overlap.study(traj, a["steady_state_from"], a["centre_band"], a["overlap_median_bound"],
                            a["overlap_largest_bound"]), snakemake.output[0])
