"""Thin adapter: stack the scene-size statistics."""
from proliferate.speed_accuracy.scene import aggregate_scene
from proliferate.io import write_dataset

write_dataset(aggregate_scene(snakemake.input.stats), snakemake.output[0])
