"""Thin adapter: an animated GIF of one run."""
import logging
import os

from proliferate.plots import animate_run

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
os.makedirs(os.path.dirname(snakemake.output[0]), exist_ok=True)
animate_run(snakemake.input.traj, snakemake.output[0], every=snakemake.params.every, fps=snakemake.params.fps)
