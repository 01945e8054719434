"""Shared figure settings: headless backend, fixed metadata (byte-identical re-runs)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SHAPE_STYLE = {"ellipse": {"color": "tab:blue", "marker": "o", "label": "ellipses"},
               "rod": {"color": "tab:red", "marker": "s", "label": "rods"}}


def save_figure(fig, stem):
    """Write ``stem.png`` and ``stem.pdf`` without timestamps or version stamps."""
    fig.savefig(f"{stem}.png", dpi=150, metadata={"Software": None})
    fig.savefig(f"{stem}.pdf", metadata={"Creator": None, "Producer": None, "CreationDate": None})
    plt.close(fig)
    return [f"{stem}.png", f"{stem}.pdf"]


def seed_mean_and_spread(da):
    """Mean over seeds and the standard deviation between them (NaN with one seed)."""
    mean = da.mean("seed", skipna=True)
    spread = da.std("seed", skipna=True, ddof=1) if da.sizes.get("seed", 1) > 1 else mean * float("nan")
    return mean, spread


def aspect_axis(ax, aspects):
    """Log axis of a_d with the grid's values as plain tick labels."""
    ax.set_xscale("log")
    ax.set_xticks(list(aspects))
    ax.set_xticklabels([f"{a:g}" for a in aspects])
    ax.minorticks_off()
    ax.set_xlabel(r"division aspect $a_\mathrm{d}$")
