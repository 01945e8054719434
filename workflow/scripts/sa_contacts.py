"""Thin adapter: ellipse solvers, failure rate against time per pair."""
from proliferate.speed_accuracy.contacts import contact_study
from proliferate.io import write_dataset

s = snakemake.params.study
write_dataset(contact_study(n_cases=s["cases"], seed=s["seed"]), snakemake.output[0])
