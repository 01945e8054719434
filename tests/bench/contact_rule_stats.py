"""Per-run statistics (channel or disk, local velocity, overlap) of trajectories made outside
the workflow, written where ``studies.compare`` looks for them, with the default
analysis settings of the workflow (steady_state_from 10, centre_band 3, lags 0.2 / 0.1,
20 neighbours).  For the contact-rule comparison: the closest-rule runs of extra seeds.

Run: python tests/bench/contact_rule_stats.py RESULTS_DIR TRAJECTORY.nc ...
"""

import os
import sys

from proliferate.io import read_trajectory, write_dataset
from proliferate.studies import channel, disk, local_velocity, overlap


def main(root, paths):
    for path in paths:
        name = os.path.basename(path)
        traj = read_trajectory(path, require_complete=True)
        for sub in ("local_velocity", "overlap"):
            os.makedirs(os.path.join(root, "stats", sub), exist_ok=True)
        out = os.path.join(root, "stats", name)
        if not os.path.exists(out):
            ds = channel.study(traj, 10.0, 3.0) if traj.config["geometry"] == "channel" else disk.study(traj, 10.0, lag=0.2)
            write_dataset(ds, out)
        out = os.path.join(root, "stats", "local_velocity", name)
        if not os.path.exists(out):
            write_dataset(local_velocity.study(traj, 10.0, lag=0.1, k=20), out)
        out = os.path.join(root, "stats", "overlap", name)
        if not os.path.exists(out):
            write_dataset(overlap.study(traj, 10.0, 3.0), out)
        print("done", name, flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
