"""The statistics window of a scene, measured on its own run (issue 11 item 6:
``config/paper.yaml``'s window at its own scale): windowed Q_yy and stress anisotropy
(channel) or v_dev and global order (disk), and the particle count, with the steady
state's start where the run is complete (``proliferate.speed_accuracy.window``).  For a
complete run also the statistics over the steady window, from the measured start and from
each ``--start`` (default: ``analysis.steady_state_from`` of config/paper.yaml); for a run
not complete the same statistics from each ``--start`` to its last frame, marked partial:
the channel's Q_yy and stress anisotropy (``studies.channel``) or the disk's v_dev and
global order (``studies.disk``) and, for either domain,
the overlaps against the criterion (``studies.overlap``), so that a window's choice shows
what it does to the numbers and whether the contacts stay valid at this scale.

Each argument is a trajectory FILE.nc.  Where FILE.nc does not exist yet but FILE.nc.parts
does (a run of tests/bench/paper_scale.py still going, or stopped between segments), the
frames checkpointed so far are read through ``Run.write_partial``, with the config from
the YAML file beside it that paper_scale.py wrote (``<stem without _seed0>.yaml``).

Run: python tests/bench/paper_window.py OUT.md RUN.nc [RUN.nc ...]   [--span 2] [--band BAND] [--start T ...]
     (BAND: the centre band's half width, default the config's analysis.centre_band of
     config/paper.yaml, 6)
"""

import argparse
import dataclasses
import os
import tempfile

import numpy as np
import yaml

from proliferate.config import validate
from proliferate.engine.simulation import Run
from proliferate.io import read_trajectory
from proliferate.speed_accuracy.window import settled, steady_from, window_table
from proliferate.studies import channel, disk, overlap

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def load(path, tmp):
    """The run's trajectory: the finished file, else the frames it has checkpointed."""
    if os.path.exists(path):
        return read_trajectory(path)
    cfg_path = path.replace("_seed0.nc", ".yaml")
    with open(cfg_path) as fh:
        cfg = validate(yaml.safe_load(fh))
    dest = os.path.join(tmp, os.path.basename(path))
    if not Run(cfg, path).write_partial(dest):
        raise SystemExit(f"{path}: no checkpointed frames yet")
    return read_trajectory(dest)


def section(path, traj, span, band, other_starts=()):
    t_last = float(traj.time[-1])
    ends = np.arange(span, t_last + 1e-9, span)  # windows that do not overlap: none settles by sharing frames
    ds = window_table(traj, ends, span, band)
    start, why = steady_from(ds)
    names = [q for q in ("Q_yy", "stress_anisotropy", "v_dev", "xi_global") if q in ds]
    cfg = traj.config
    extent = "complete" if traj.complete else f"partial, to t = {t_last:g} of {cfg['t_end']:g}"
    head = f"### {os.path.basename(path)}: {cfg['shape']} a_d {cfg['aspect']:g}, {cfg['geometry']}, {extent}"
    where = f"centre band |y| < {band:g}" if cfg["geometry"] == "channel" else "the whole disk"
    lines = [head, "", f"Windows (end - {span:g}, end]; {where}. "
             f"Steady from: **{start if start is not None else 'not decided'}** ({why}).", "",
             "| window end | particles | " + " | ".join(names) + " | settled |",
             "|---|---|" + "---|" * len(names) + "---|"]
    ok = settled(ds).values
    for k, end in enumerate(ds["window_end"].values):
        cells = []
        for q in names:
            v = float(ds[q].values[k])
            s = ds[f"{q}_time_std"].values[k] if f"{q}_time_std" in ds else np.nan
            cells.append(f"{v:.3f}" + (f" +- {s:.3f}" if np.isfinite(s) else ""))
        mark = "reference" if k == len(ok) - 1 else ("yes" if ok[k] else "no")
        lines.append(f"| {end:g} | {ds['n_particles'].values[k]:.0f} | " + " | ".join(cells) + f" | {mark} |")
    if traj.complete and start is not None:
        lines += window_statistics(traj, [start, *other_starts], band)
    elif not traj.complete and other_starts:  # no verdict, but the numbers so far
        lines += window_statistics(_frames_so_far(traj), list(other_starts), band, partial=True)
    return "\n".join(lines) + "\n"


def _frames_so_far(traj):
    """A partial run's frames, which the studies would refuse (an incomplete run's
    statistics must never pass for a run's): handed over as complete on purpose, for
    rows that ``window_statistics(partial=True)`` labels as the frames so far."""
    return dataclasses.replace(traj, attrs=dict(traj.attrs, complete="true"),
                               source=f"{traj.source} (the frames so far)")


def _mean_and_spread(ds, name, spread):
    return f"{float(ds[name]):.3f} +- {float(ds[spread]):.3f}"


def window_statistics(traj, starts, band, partial=False):
    """Rows of the steady window's statistics from each start inside the run (the
    channel's Q_yy and stress anisotropy, or the disk's v_dev and global order, as the
    workflow's studies give them; and the overlaps against the criterion).  ``partial``:
    the run is not complete, so the rows end at its last frame and say nothing of where
    it becomes steady."""
    t_last = float(traj.time[-1])
    starts = sorted(t for t in set(starts) if t is not None and t < t_last)
    is_channel = traj.config["geometry"] == "channel"
    head = ["from t", "frames"] + (["Q_yy", "stress_anisotropy"] if is_channel else ["v_dev", "xi_global"]) + \
        ["overlap median [W]", "95th percentile [W]", "largest settled [W]", "largest, newborn partner [W]", "within criterion"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for t0 in starts:
        ov = overlap.study(traj, t0, band)
        cells = [f"{t0:g}", f"{int(ov['n_frames'])}"]
        if is_channel:
            ch = channel.study(traj, t0, band)
            cells += [_mean_and_spread(ch, "Q_yy_mean", "Q_yy_std"),
                      f"{float(ch['sigma_xx_mean']) / float(ch['sigma_yy_mean']):.3f}"]
        else:
            dk = disk.study(traj, t0)
            cells += [_mean_and_spread(dk, "v_dev", "v_dev_time_std"), _mean_and_spread(dk, "xi_global", "xi_global_time_std")]
        cells += [f"{float(ov[k]):.4f}" for k in ("overlap_median", "overlap_p95", "overlap_max_settled", "overlap_max_newborn")]
        cells.append("yes" if int(ov["overlap_ok"]) else "**no**")
        lines.append("| " + " | ".join(cells) + " |")
    where = f"centre band {band:g}" if is_channel else f"overlap median within {band:g} of the centre"
    so_far = (" **Partial run:** the statistics of the frames so far, from each start given (`--start`); "
              "not a steady state's, which a run not complete cannot show.") if partial else ""
    return ["", f"Statistics of the window from each start to t = {t_last:g} ({where}; "
            f"overlap criterion: median <= {overlap.MEDIAN_BOUND:g} W at the centre, largest <= {overlap.LARGEST_BOUND:g} W "
            "between settled particles, with a partner just born at most that plus the birth protrusion (`newborn_bound`), "
            "no deep contact; `studies.channel`, `studies.disk`, `studies.overlap`; +- the spread over the window's frames)."
            + so_far, ""] + lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="OUT.md")
    ap.add_argument("runs", nargs="+", help="RUN.nc (or a paper_scale.py run still going: RUN.nc.parts)")
    ap.add_argument("--span", type=float, default=2.0, help="window length")
    ap.add_argument("--start", type=float, action="append",
                    help="another start of the statistics window, repeatable (default: config/paper.yaml's analysis.steady_state_from)")
    ap.add_argument("--band", type=float, default=None,
                    help="the centre band's half width (default: config/paper.yaml's analysis.centre_band)")
    args = ap.parse_args()
    span, band, out, runs = args.span, args.band, args.out, args.runs
    with open(os.path.join(ROOT, "config", "paper.yaml")) as fh:
        analysis = yaml.safe_load(fh)["analysis"]
    if band is None:
        band = float(analysis["centre_band"])
    parts = ["<!-- generated by tests/bench/paper_window.py; do not edit -->", "",
             "Where each run becomes steady (`proliferate.speed_accuracy.window`: a window has settled when each "
             "quantity is within 2 sqrt(s^2 + s_last^2) of the last window's, s the spread over the window's frames, "
             "or within 5% where there is no spread, and the particle count within 5%; undecided for a run that is "
             "not complete).", ""]
    with tempfile.TemporaryDirectory() as tmp:
        for path in runs:
            starts = args.start or [float(analysis["steady_state_from"])]
            parts.append(section(path, load(path, tmp), span, band, starts))
    with open(out, "w") as fh:
        fh.write("\n".join(parts))
    print("\n".join(parts))


if __name__ == "__main__":
    main()
