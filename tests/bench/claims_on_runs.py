"""The claims report at this code on an earlier reproduction's runs, without rerunning
its simulations: the channel and disk aggregates recomputed from its trajectories with the
workflow's own study and aggregate functions, the other aggregates as its workflow wrote
them (use it only where their code has not changed since).

Run: python tests/bench/claims_on_runs.py REPRO_CLONE WORKDIR > claims.md
(session 16: REPRO_CLONE = session 16's fresh-clone reproduction of b87fe7e; docs/claims_default_run.md)
"""
import glob
import os
import sys

import yaml
from proliferate.io import read_trajectory
from proliferate.studies import channel, disk
from proliferate.studies.aggregate import aggregate_channel, aggregate_disk
from proliferate.claims import load, report_markdown
R, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
a = dict({"flow_lag": 0.2}, **yaml.safe_load(open(f"{R}/config/config.yaml"))["analysis"])  # common.smk ANALYSIS_DEFAULTS
ch, dk = [], []
for p in sorted(glob.glob(f"{R}/results/runs/*.nc")):
    t = read_trajectory(p, require_complete=True)
    name = os.path.basename(p)
    if "_disk_" in name:
        ds = disk.study(t, a["steady_state_from"], lag=a["flow_lag"]); dk.append(f"{out}/disk_{name}")
        ds.to_netcdf(dk[-1])
    else:
        ds = channel.study(t, a["steady_state_from"], band=a["centre_band"]); ch.append(f"{out}/channel_{name}")
        ds.to_netcdf(ch[-1])
aggregate_channel(ch).to_netcdf(f"{out}/channel.nc")
aggregate_disk(dk).to_netcdf(f"{out}/disk.nc")
paths = {k: f"{R}/results/aggregates/{k}.nc" for k in ("packing", "local_velocity", "overlap")}
paths.update(channel=f"{out}/channel.nc", disk=f"{out}/disk.nc")
note = "Grid: rod, ellipse; a_d = 0.5, 1, 2, 4; channel, disk; seeds 0."
src = ("`proliferate.claims` on an earlier reproduction's runs (`tests/bench/claims_on_runs.py`: channel and disk "
       "aggregates recomputed by the workflow's study and aggregate functions, the others as that run's workflow wrote them)")
sys.stdout.write(report_markdown(load(paths), grid_note=note, source=src))
