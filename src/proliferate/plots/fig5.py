"""Figure 5: local velocity fluctuations and viscous relaxation against a_d.

(A, B) the most ordered neighbourhood (k nearest neighbours) of a rod and of an ellipse
run, rotated so the local director lies along x, with each particle's velocity relative
to the neighbourhood's rigid motion as an arrow; (C) rms relative velocity along
(v_par) and across (v_perp) the local director, for the 10% least ordered samples
(dashed) and the top 1% (solid), ellipses and rods apart; (D) mean local order of the
top 1%; (E) their velocity ratio sqrt(<v_par^2>/<v_perp^2>) with the ensemble aspect a_e
in black; (F) viscous flux min(sqrt(<v_par^2>/a_e), sqrt(<v_perp^2> a_e)).
The paper's extra views of the sketch (centred on one particle, rescaled coordinates)
are left out.
"""

import numpy as np
import xarray as xr

from .common import SHAPE_STYLE, aspect_axis, plt, save_figure
from .drawing import draw_particles

COMPONENT_STYLE = {"v_par_sq": ("tab:green", r"$v_\parallel$"), "v_perp_sq": ("tab:purple", r"$v_\perp$")}
SUBSET_STYLE = {"low10": "--", "top1": "-"}


def _sketch(ax, ds, shape, letter):
    """Neighbourhood of the run (any geometry, first seed) with the highest a_d whose
    sketch is the most ordered."""
    best = None
    for geometry in ds["geometry"].values if shape in ds["shape"].values else []:
        for a_d in ds["a_d"].values:
            sub = ds.sel(shape=shape, a_d=a_d, geometry=geometry).isel(seed=0)
            order = float(sub["sketch_local_order"])
            if np.isfinite(order) and (best is None or order > best[0]):
                best = (order, sub, a_d)
    ax.set(aspect="equal", xticks=[], yticks=[])
    if best is None:
        ax.set_title(f"({letter}) no {shape} run", loc="left", fontsize=9)
        return
    order, sub, a_d = best
    draw_particles(ax, shape, sub["sketch_x"].values, sub["sketch_y"].values, sub["sketch_theta"].values,
                   sub["sketch_length"].values, float(sub["sketch_width"]), float(sub["sketch_corner_radius"]),
                   linewidth=0.5, facecolor="0.85")
    # arrows scaled so the fastest is one particle width long
    vmax = float(np.max(np.hypot(sub["sketch_vx"], sub["sketch_vy"])))
    scale = vmax / float(sub["sketch_width"]) if vmax > 0 else 1.0
    ax.quiver(sub["sketch_x"], sub["sketch_y"], sub["sketch_vx"], sub["sketch_vy"], angles="xy", scale_units="xy",
              scale=scale, color="tab:red", width=0.008, zorder=3)
    span = float(np.max(np.abs(np.concatenate([sub["sketch_x"], sub["sketch_y"]])))) + float(sub["sketch_length"].max())
    ax.set(xlim=(-span, span), ylim=(-span, span))
    ax.set_title(f"({letter}) {shape}s, $a_\\mathrm{{d}}$ = {a_d:g}, local order {order:.2f}", loc="left", fontsize=9)


def figure5(local_velocity_nc, stem):
    ds = xr.load_dataset(local_velocity_nc)
    aspects = ds["a_d"].values
    fig, axes = plt.subplots(2, 4, figsize=(15, 7), constrained_layout=True)
    _sketch(axes[0, 0], ds, "rod", "A")
    _sketch(axes[0, 1], ds, "ellipse", "B")
    for ax, shape in zip(axes[0, 2:], ("ellipse", "rod")):
        ax.set_title(f"(C) {shape}s: relative velocity", loc="left")
        if shape in ds["shape"].values:
            for comp, (colour, label) in COMPONENT_STYLE.items():
                for subset, ls in SUBSET_STYLE.items():
                    rms = np.sqrt(ds[comp].sel(shape=shape, subset=subset))
                    ax.plot(aspects, rms, ls, color=colour, marker="o", ms=3,
                            label=f"{label}, {'top 1%' if subset == 'top1' else 'lowest 10%'}")
        aspect_axis(ax, aspects)
        ax.set(ylabel="rms relative velocity", yscale="log")
        ax.legend(frameon=False, fontsize=7)
    panels = ((axes[1, 0], "local_order", "(D) local order (top 1%)", r"$\langle\xi_\mathrm{local}\rangle$"),
              (axes[1, 1], "velocity_ratio", "(E) velocity ratio (top 1%)", r"$\sqrt{\langle v_\parallel^2\rangle/\langle v_\perp^2\rangle}$"),
              (axes[1, 2], "viscous_flux", "(F) viscous flux (top 1%)", "viscous flux"))
    for ax, name, title, label in panels:
        for shape in ds["shape"].values:
            st = SHAPE_STYLE[str(shape)]
            ax.plot(aspects, ds[name].sel(shape=shape, subset="top1"), color=st["color"], marker=st["marker"], label=st["label"])
        aspect_axis(ax, aspects)
        ax.set(ylabel=label)
        ax.set_title(title, loc="left")
    axes[1, 1].plot(aspects, ds["a_e"], color="k", lw=1, label=r"$a_\mathrm{e}$")
    axes[1, 1].set(yscale="log")
    for ax in axes[1, :3]:
        ax.legend(frameon=False, fontsize=8)
    axes[1, 3].axis("off")
    n = ds["n_samples"].sel(subset="top1")
    axes[1, 3].text(0, 0.9, "samples in the top 1%:\n" + "\n".join(
        f"{s}s: {int(np.nanmin(n.sel(shape=s)))}-{int(np.nanmax(n.sel(shape=s)))} per $a_\\mathrm{{d}}$"
        for s in ds["shape"].values), va="top", fontsize=9, transform=axes[1, 3].transAxes)
    return save_figure(fig, stem)
