"""Thin adapter: the time-stepping and stiffness study for one shape."""
import logging
import os

os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # before numba is imported

from proliferate.speed_accuracy.integrators import integrator_study  # noqa: E402
from proliferate.io import write_dataset  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
s = snakemake.params.study
shape = snakemake.wildcards.shape
scene = dict(shape=shape, aspect=float(s["shapes"][shape]), geometry="channel", channel_width=s["channel_width"],
             channel_length=s["channel_length"], seed=s["seed"], dt_max=s["dt_max"], threads=snakemake.threads)
methods = [dict(integrator=i, step_control="adaptive", dx_max=d) for i in ("euler", "heun") for d in s["dx_max"]]
methods += [dict(integrator="euler", step_control="fixed", dt_fixed=d) for d in s["dt_fixed"]]
methods += [dict(integrator="rkc", step_control="fixed", dt_fixed=d) for d in s["rkc_dt_fixed"]]
methods += [dict(integrator="linear_implicit", step_control="adaptive", step_error=e)
            for e in s["linear_implicit_step_error"]]
reference = dict(integrator="heun", step_control="adaptive", dx_max=s["reference_dx_max"])
ds = integrator_study(scene, methods, reference, s["t_start"], s["duration"], s["band"], s["stiffness_factors"])
write_dataset(ds, snakemake.output[0])
