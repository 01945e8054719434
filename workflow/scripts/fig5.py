"""Thin adapter: Figure 5 from the local-velocity aggregate."""
import os

from proliferate.plots import figure5

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure5(snakemake.input.local_velocity, stem)
