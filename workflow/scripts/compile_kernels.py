"""Thin adapter: a few steps of each shape on one thread, and the analysis's contact search
on their last frame, so every cached kernel (the contact and shape kernels and the serial
twins of the engine, engine/serial.py, which every one-thread simulation and analysis job
runs) is in the numba cache before jobs run side by side."""
import logging
import os
import tempfile

os.environ["NUMBA_NUM_THREADS"] = "1"

from proliferate.analysis.correlation import pairs_within  # noqa: E402
from proliferate.analysis.pairs import frame_contacts  # noqa: E402
from proliferate.engine import simulate  # noqa: E402
from proliferate.io import read_trajectory  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO)
with tempfile.TemporaryDirectory() as tmp:
    for shape in ("rod", "ellipse"):
        path = os.path.join(tmp, f"{shape}.nc")
        simulate(dict(shape=shape, aspect=2.0, geometry="disk", disk_radius=5.0, t_end=0.2), path)
        f = read_trajectory(path).frames[-1]
        frame_contacts(f["x"], f["y"], f["theta"], f["length"], shape, 2.0)
        frame_contacts(f["x"], f["y"], f["theta"], f["length"], shape, 2.0, period_x=20.0)
        pairs_within(f["x"], f["y"], 3.0)
