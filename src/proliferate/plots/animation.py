"""An animated GIF of one run: the colony growing, drawn as in Figure 1.

Reads the trajectory itself (an animation needs every frame, which no aggregate keeps).
Pillow, a matplotlib dependency, writes the GIF; no ffmpeg is needed.
"""

import logging

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter

from ..domains import domain
from ..io import read_trajectory
from .common import plt
from .drawing import colour_wheel, draw_snapshot, snapshot_title

log = logging.getLogger("proliferate")


def animate_run(path, out, every=1, fps=12, dpi=80):
    """Write ``out`` (GIF) from the trajectory ``path``, one animation frame per
    ``every``-th written frame."""
    if every < 1:
        raise ValueError(f"every must be >= 1, got {every}")
    traj = read_trajectory(path)
    meta = traj.scene
    picked = list(range(0, len(traj.frames), every))
    if picked[-1] != len(traj.frames) - 1:
        picked.append(len(traj.frames) - 1)  # always end on the last frame
    tall = not domain(meta).radial
    fig = plt.figure(figsize=(3.6, 5.0) if tall else (5.0, 4.4))
    ax = fig.add_axes([0.02, 0.02, 0.76, 0.9])
    colour_wheel(fig, [0.8, 0.42, 0.18, 0.16])

    def draw(k):
        ax.clear()
        f = traj.frames[picked[k]]
        draw_snapshot(ax, {**meta, **{v: np.asarray(f[v]) for v in ("x", "y", "theta", "length")}})
        ax.set_title(f"{snapshot_title(meta)}\nt = {traj.time[picked[k]]:.1f}, N = {len(f['x'])}", fontsize=8, loc="left")
        return []

    anim = FuncAnimation(fig, draw, frames=len(picked), blit=False)
    anim.save(out, writer=PillowWriter(fps=fps), dpi=dpi)
    plt.close(fig)
    log.info("%s: %d frames written to %s", path, len(picked), out)
    return out
