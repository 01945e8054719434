"""Thin adapter: Figure 2 from the channel aggregate."""
import os

from proliferate.plots import figure2

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure2(snakemake.input.channel, stem)
