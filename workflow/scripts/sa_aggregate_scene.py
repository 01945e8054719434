"""Thin adapter: stack the scene-size statistics."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.speed_accuracy.scene import aggregate_scene
from proliferate.io import write_dataset

write_dataset(aggregate_scene(snakemake.input.stats), snakemake.output[0])
