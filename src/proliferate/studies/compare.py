"""Two grids of runs side by side (issue 11: the rods' two contact rules), observable by
observable, each difference set against the spread between seeds.

    python -m proliferate.studies.compare RESULTS_A RESULTS_B --labels A B > table.md

``RESULTS_*`` are workflow result folders (``results/stats/...`` of the same grid run
twice with one setting changed).  The per-run statistics are aggregated here with the
current code.  For every observable and ``a_d``: the seed mean and standard deviation of
each grid, the difference, and whether it is within twice its standard error
``sqrt(s_A^2/n_A + s_B^2/n_B)``.  Where one grid has a single seed, the other grid's
spread stands for both (``s sqrt(1/n_A + 1/n_B)``, marked): a single run is judged
against the spread the other rule shows.  With one seed in each: not decidable.
"""

import argparse
import glob
import math
import os
import sys

import numpy as np

from .aggregate import aggregate_channel, aggregate_disk, aggregate_local_velocity, aggregate_runs


def _stats(root, pattern):
    return sorted(glob.glob(os.path.join(root, "stats", pattern)))


def _aggregates(root):
    out = {}
    channel = _stats(root, "*_channel_*.nc")
    disk = _stats(root, "*_disk_*.nc")
    lv = _stats(root, os.path.join("local_velocity", "*.nc"))
    if channel:
        out["channel"] = aggregate_channel(channel)
    if disk:
        out["disk"] = aggregate_disk(disk)
    if lv:
        out["local_velocity"] = aggregate_local_velocity(lv)
    for study in ("packing", "overlap"):  # per run and geometry, not pooled
        paths = _stats(root, os.path.join(study, "*.nc"))
        if paths:
            out[study] = aggregate_runs(paths, by_geometry=True)
    return out


def _per_seed(agg, shape):
    """Observable -> DataArray over (a_d, seed) for one shape."""
    out = {}
    if "channel" in agg:
        ch = agg["channel"].sel(shape=shape)
        out["channel Q_yy"] = ch["Q_yy"]
        out["channel stress anisotropy sigma_xx/sigma_yy"] = ch["stress_anisotropy"]
    if "disk" in agg:
        dk = agg["disk"].sel(shape=shape)
        out["disk v_dev"] = dk["v_dev"]
        out["disk global order xi"] = dk["xi_global"]
        out["disk decay length 1/(omega mu) (per seed)"] = 1.0 / (dk["corr_omega"] * dk["corr_mu"])
        width = float(np.diff(dk["angle"].values[:2])[0])
        near = dk["angle"] <= 10.0
        out["disk touching pairs within 10 deg of parallel (fraction)"] = (dk["pair_angle_density"].where(near).sum("angle", min_count=1) * width)
        out["disk touching pairs within 10 deg of 90 deg (fraction)"] = (
            dk["pair_angle_density"].where(dk["angle"] >= 80.0).sum("angle", min_count=1) * width)
    for g in agg["packing"]["geometry"].values if "packing" in agg else ():
        pk = agg["packing"].sel(shape=shape, geometry=g)
        n = pk["n"].sum("xi", min_count=1)
        out[f"{g} mean box packing fraction"] = pk["phi_sum"].sum("xi", min_count=1) / n.where(n > 0)
    for g in agg["overlap"]["geometry"].values if "overlap" in agg else ():
        ov = agg["overlap"].sel(shape=shape, geometry=g)
        out[f"{g} median overlap at the centre (W)"] = ov["overlap_median"]
        out[f"{g} largest overlap (W)"] = ov["overlap_max"]
    return out


def _local_velocity(agg, shape):
    if "local_velocity" not in agg:
        return {}
    lv = agg["local_velocity"].sel(shape=shape, subset="top1")
    n = agg["local_velocity"].sizes.get("seed", 1)
    return {"local velocity ratio, top 1% (seeds pooled)": (lv["velocity_ratio"], lv["velocity_ratio_seed_std"], n)}


def compare(root_a, root_b, labels=("A", "B"), shape="rod"):
    """Markdown table of every observable of both grids."""
    agg_a, agg_b = _aggregates(root_a), _aggregates(root_b)
    la, lb = labels
    lines = [f"| observable | a_d | {la} | {lb} | {lb} - {la} | within 2 standard errors |", "|---|---|---|---|---|---|"]
    decided = {"yes": 0, "no": 0}

    def row(name, a_d, ma, sa, na, mb, sb, nb):
        diff = mb - ma
        se, mark = math.nan, ""
        if na >= 2 and nb >= 2 and np.isfinite(sa) and np.isfinite(sb):
            se = math.sqrt(sa * sa / na + sb * sb / nb)
        elif max(na, nb) >= 2 and min(na, nb) >= 1:
            s = sa if na >= 2 else sb
            se, mark = s * math.sqrt(1.0 / na + 1.0 / nb), f" (spread of {la if na >= 2 else lb} only)"
        if np.isfinite(se) and se > 0:
            ok = abs(diff) <= 2 * se
            verdict = ("yes" if ok else f"**no** ({abs(diff) / se:.1f} se)") + mark
            decided["yes" if ok else "no"] += 1
        else:
            verdict = "one seed each: undecided"
        lines.append(f"| {name} | {a_d:g} | {ma:.4g} ± {sa:.2g} (n={na}) | {mb:.4g} ± {sb:.2g} (n={nb}) | {diff:+.3g} | {verdict} |")

    pa, pb = _per_seed(agg_a, shape), _per_seed(agg_b, shape)
    for name in pa:
        if name not in pb:
            continue
        for a_d in pa[name]["a_d"].values:
            if a_d not in pb[name]["a_d"].values:
                continue
            va, vb = pa[name].sel(a_d=a_d), pb[name].sel(a_d=a_d)
            na, nb = int(np.isfinite(va).sum()), int(np.isfinite(vb).sum())
            sa = float(va.std("seed", ddof=1)) if na >= 2 else math.nan
            sb = float(vb.std("seed", ddof=1)) if nb >= 2 else math.nan
            row(name, float(a_d), float(va.mean()), sa, na, float(vb.mean()), sb, nb)
    la_, lb_ = _local_velocity(agg_a, shape), _local_velocity(agg_b, shape)
    for name, (va, sa, na) in la_.items():
        if name not in lb_:
            continue
        vb, sb, nb = lb_[name]
        for a_d in va["a_d"].values:
            if a_d in vb["a_d"].values:
                row(name, float(a_d), float(va.sel(a_d=a_d)), float(sa.sel(a_d=a_d)), na,
                    float(vb.sel(a_d=a_d)), float(sb.sel(a_d=a_d)), nb)
    summary = f"{decided['yes']} of {decided['yes'] + decided['no']} decidable differences within 2 standard errors."
    return "\n".join(lines) + "\n\n" + summary + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results_a")
    ap.add_argument("results_b")
    ap.add_argument("--labels", nargs=2, default=("A", "B"))
    ap.add_argument("--shape", default="rod")
    args = ap.parse_args(argv)
    sys.stdout.write(compare(args.results_a, args.results_b, tuple(args.labels), args.shape))


if __name__ == "__main__":
    main()
