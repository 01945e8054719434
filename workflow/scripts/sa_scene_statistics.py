"""Thin adapter: windowed channel statistics of one scene-size run."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.speed_accuracy.scene import scene_statistics
from proliferate.io import write_dataset

s = snakemake.params.study
write_dataset(scene_statistics(snakemake.input.traj, s["window_ends"], s["span"], s["band"]), snakemake.output[0])
