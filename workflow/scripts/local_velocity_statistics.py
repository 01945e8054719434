"""Thin adapter: per-run local-velocity statistics."""
import logging

from proliferate.statistics import local_velocity_statistics

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
a = snakemake.params.analysis
local_velocity_statistics(snakemake.input.traj, a["steady_state_from"], lag=a["local_velocity_lag"],
                          k=a["local_velocity_neighbours"]).to_netcdf(snakemake.output[0])
