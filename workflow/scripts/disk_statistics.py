"""Thin adapter: per-run disk statistics."""
import logging

from proliferate.statistics import disk_statistics

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
a = snakemake.params.analysis
disk_statistics(snakemake.input.traj, a["steady_state_from"], lag=a["flow_lag"]).to_netcdf(snakemake.output[0])
