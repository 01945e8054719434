"""Thin adapter: Figure 3 from the disk and snapshot aggregates."""
import os

from proliferate.plots import figure3

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure3(snakemake.input.disk, snakemake.input.snapshots, stem)
