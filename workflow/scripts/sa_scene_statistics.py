"""Thin adapter: windowed channel statistics of one scene-size run."""
from proliferate.speed_accuracy.scene import scene_statistics

s = snakemake.params.study
scene_statistics(snakemake.input.traj, s["window_ends"], s["span"], s["band"]).to_netcdf(snakemake.output[0])
