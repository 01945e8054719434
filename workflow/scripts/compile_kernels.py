"""Thin adapter: a few steps of each shape so every kernel is in the numba cache."""
import logging
import os
import tempfile

os.environ["NUMBA_NUM_THREADS"] = "1"

from proliferate.engine import simulate  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
with tempfile.TemporaryDirectory() as tmp:
    for shape in ("rod", "ellipse"):
        simulate(dict(shape=shape, aspect=2.0, geometry="disk", disk_radius=5.0, t_end=0.2),
                 os.path.join(tmp, f"{shape}.nc"))
