"""Thin adapter: ellipse solvers, failure rate against time per pair."""
from proliferate.speed_accuracy.contacts import contact_study

s = snakemake.params.study
contact_study(n_cases=s["cases"], seed=s["seed"]).to_netcdf(snakemake.output[0])
