"""The claims report at this code on an earlier reproduction's runs, without rerunning
its simulations: the channel and disk aggregates recomputed from its trajectories with the
workflow's own study and aggregate functions, the other aggregates as its workflow wrote
them (use it only where their code has not changed since).

Run: python tests/bench/claims_on_runs.py REPRO_CLONE WORKDIR > claims.md
(session 16: REPRO_CLONE = session 16's fresh-clone reproduction of b87fe7e; docs/claims_default_run.md)

``recompute`` can also cut the runs at an earlier ``t_end`` and start the statistics at
another time (``tests/bench/window_choice.py``): a run with a smaller ``t_end`` is the
first frames of the longer one, byte for byte, so this is the run that config would make.
"""
import dataclasses
import glob
import os
import sys

import numpy as np
import yaml
from proliferate.io import read_trajectory
from proliferate.studies import channel, disk
from proliferate.studies.aggregate import aggregate_channel, aggregate_disk
from proliferate.claims import load, report_markdown

SOURCE = ("`proliferate.claims` on an earlier reproduction's runs (`tests/bench/claims_on_runs.py`: channel and disk "
          "aggregates recomputed by the workflow's study and aggregate functions, the others as that run's workflow wrote them)")


def analysis_config(repro):
    """The reproduction's analysis keys over the workflow's defaults (common.smk ANALYSIS_DEFAULTS)."""
    return dict({"flow_lag": 0.2}, **yaml.safe_load(open(f"{repro}/config/config.yaml"))["analysis"])


def cut(traj, t_end):
    """The trajectory's frames up to ``t_end``."""
    k = int(np.searchsorted(traj.time, t_end + 1e-9))
    return dataclasses.replace(traj, time=traj.time[:k], n_particles=traj.n_particles[:k], frames=traj.frames[:k],
                               frame_variables={n: v[:k] for n, v in traj.frame_variables.items()})


def recompute(repro, out, t_end=None, steady_from=None):
    """Channel and disk aggregates of the reproduction's runs into ``out``; returns the
    aggregate paths ``proliferate.claims.load`` takes."""
    os.makedirs(out, exist_ok=True)
    a = analysis_config(repro)
    t0 = a["steady_state_from"] if steady_from is None else steady_from
    ch, dk = [], []
    for p in sorted(glob.glob(f"{repro}/results/runs/*.nc")):
        t = read_trajectory(p, require_complete=True)
        if t_end is not None:
            t = cut(t, t_end)
        name = os.path.basename(p)
        if "_disk_" in name:
            dk.append(f"{out}/disk_{name}")
            disk.study(t, t0, lag=a["flow_lag"]).to_netcdf(dk[-1])
        else:
            ch.append(f"{out}/channel_{name}")
            channel.study(t, t0, band=a["centre_band"]).to_netcdf(ch[-1])
    aggregate_channel(ch).to_netcdf(f"{out}/channel.nc")
    aggregate_disk(dk).to_netcdf(f"{out}/disk.nc")
    paths = {k: f"{repro}/results/aggregates/{k}.nc" for k in ("packing", "local_velocity", "overlap")}
    paths.update(channel=f"{out}/channel.nc", disk=f"{out}/disk.nc")
    return paths


if __name__ == "__main__":
    R, out = sys.argv[1], sys.argv[2]
    note = "Grid: rod, ellipse; a_d = 0.5, 1, 2, 4; channel, disk; seeds 0."
    sys.stdout.write(report_markdown(load(recompute(R, out)), grid_note=note, source=SOURCE))
