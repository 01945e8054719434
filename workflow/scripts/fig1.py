"""Thin adapter: Figure 1 from the snapshot aggregate."""
import os

from proliferate.plots import figure1

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure1(snakemake.input.snapshots, stem)
