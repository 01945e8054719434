"""Figure 1 (panels B-E): channel snapshots coloured by nematic orientation.

Each particle is drawn with its true outline (rounded rectangle or ellipse) and
coloured by the angle of its axis modulo pi on a cyclic colour map, shown as a colour
wheel (``plots.drawing``).  Panel A of the paper is a sketch of the contact laws, not
data.
"""

from .common import plt, save_figure
from .drawing import colour_wheel, draw_snapshot, snapshot_runs, snapshot_title


def figure1(snapshots_nc, stem):
    runs = snapshot_runs(snapshots_nc, "channel")
    if not runs:
        raise ValueError(f"{snapshots_nc} holds no channel run")
    fig, axes = plt.subplots(1, len(runs), figsize=(2.6 * len(runs) + 0.8, 5.2), squeeze=False)
    for ax, r, letter in zip(axes[0], runs, "BCDEFGH"):
        draw_snapshot(ax, r)
        ax.set_title(snapshot_title(r, letter), fontsize=9, loc="left")
    fig.subplots_adjust(left=0.02, right=0.86, top=0.92, bottom=0.03, wspace=0.08)
    colour_wheel(fig, [0.875, 0.42, 0.11, 0.16])
    return save_figure(fig, stem)
