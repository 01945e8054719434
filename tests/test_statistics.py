"""Per-run statistics and aggregation on small real runs."""

import numpy as np
import pytest
import xarray as xr

from proliferate.engine.simulation import Run
from proliferate.io import read_trajectory
from proliferate.shapes import shape as shape_of
from proliferate.studies import channel, disk, local_velocity, overlap, packing
from proliferate.studies.aggregate import (
    aggregate_channel, aggregate_disk, aggregate_local_velocity, aggregate_overlap, aggregate_packing, aggregate_snapshots,
)


def _study(module):
    """A study called as the workflow adapter calls it: from the trajectory file."""
    return lambda path, *args, **kw: module.study(read_trajectory(path, require_complete=True), *args, **kw)


channel_statistics = _study(channel)
disk_statistics = _study(disk)
local_velocity_statistics = _study(local_velocity)
packing_statistics = _study(packing)
overlap_statistics = _study(overlap)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("runs")
    out = {}
    for shape in ("rod", "ellipse"):
        for geometry, extra in (("disk", dict(disk_radius=4.0)), ("channel", dict(channel_width=10.0, channel_length=10.0))):
            p = str(d / f"{shape}_{geometry}.nc")
            Run(dict(shape=shape, aspect=2.0, geometry=geometry, t_end=4.5, seed=1, seed_radius=2.0, **extra), p).run()
            out[(shape, geometry)] = p
    return out


def _naive_disk_flow_and_order(path, t_min, lag):
    """The paper's formulas written out particle by particle (dicts by id, no helper of
    the package): d_r v_r, v_dev per frame pair, xi = sqrt(-det Q) per frame."""
    from proliferate.io import read_trajectory

    traj = read_trajectory(path)
    frames = {round(float(t), 6): f for t, f in zip(traj.time, traj.frames)}
    drvr, vdev, xi = [], [], []
    for t0, f0 in frames.items():
        if t0 < t_min - 1e-9:
            continue
        th = f0["theta"].astype(float)
        qxx = np.mean(2 * np.cos(th) ** 2 - 1)
        qxy = np.mean(2 * np.cos(th) * np.sin(th))
        xi.append(np.sqrt(qxx**2 + qxy**2))  # -det Q for the traceless symmetric Q
        f1 = frames.get(round(t0 + lag, 6))
        if f1 is None:
            continue
        later = {int(i): (float(x), float(y)) for i, x, y in zip(f1["id"], f1["x"], f1["y"])}
        pairs = [((float(x), float(y)), later[int(i)]) for i, x, y in zip(f0["id"], f0["x"], f0["y"]) if int(i) in later]
        g = []
        for (x0, y0), (x1, y1) in pairs:
            mx, my = (x0 + x1) / 2, (y0 + y1) / 2
            g.append(((x1 - x0) * mx + (y1 - y0) * my) / (lag * (mx * mx + my * my)))
        grad = np.mean(g)
        dev = [np.hypot((x1 - x0) / lag - grad * (x0 + x1) / 2, (y1 - y0) / lag - grad * (y0 + y1) / 2)
               for (x0, y0), (x1, y1) in pairs]
        drvr.append(grad)
        vdev.append(np.mean(dev))
    return np.mean(drvr), np.mean(vdev), np.mean(xi), np.std(vdev), np.std(xi)


def test_disk_statistics_match_the_formulas_written_out(runs, tmp_path):
    paths = []
    for shape in ("rod", "ellipse"):
        ds = disk_statistics(runs[(shape, "disk")], t_min=3.5)
        drvr, vdev, xi, vdev_std, xi_std = _naive_disk_flow_and_order(runs[(shape, "disk")], 3.5, 0.2)
        assert float(ds.dr_vr) == pytest.approx(drvr, rel=1e-9)
        assert float(ds.v_dev) == pytest.approx(vdev, rel=1e-9)
        assert float(ds.xi_global) == pytest.approx(xi, rel=1e-9)
        assert float(ds.v_dev_time_std) == pytest.approx(vdev_std, rel=1e-9) and vdev_std > 0
        assert float(ds.xi_global_time_std) == pytest.approx(xi_std, rel=1e-9) and xi_std > 0
        assert float(ds.dr_vr) == pytest.approx(0.6836 / 2, rel=0.25)  # mean field once the disk is full
        width = float(ds.angle[1] - ds.angle[0])
        assert float(ds.pair_angle_density.sum()) * width == pytest.approx(1.0)
        finite = np.isfinite(ds.corr.values)
        assert finite.sum() >= 2 and np.all(np.abs(ds.corr.values[finite]) <= 1)  # 3 bins for R = 4
        assert np.array_equal(finite, ds.corr_pairs.values > 0)  # NaN exactly where no pair fell
        p = str(tmp_path / f"{shape}.nc")
        ds.to_netcdf(p)
        paths.append(p)
    agg = aggregate_disk(paths)
    assert agg["xi_global"].dims == ("shape", "a_d", "seed") and list(agg["shape"].values) == ["ellipse", "rod"]
    assert agg["corr"].dims == ("shape", "a_d", "seed", "r")


def test_channel_statistics_and_aggregate(runs, tmp_path):
    paths = []
    for shape in ("rod", "ellipse"):
        ds = channel_statistics(runs[(shape, "channel")], t_min=3.5, band=2.0)
        # written out: Q_yy = <2 n_y^2 - 1> and sigma = sum of virials / band area, over
        # the particles with |y| < band, then the mean over the frames at t >= 3.5
        from proliferate.io import read_trajectory

        traj = read_trajectory(runs[(shape, "channel")])
        q, sxx, syy = [], [], []
        for t, f in zip(traj.time, traj.frames):
            if t < 3.5 - 1e-9:
                continue
            band = np.abs(f["y"]) < 2.0
            q.append(np.mean(2 * np.sin(f["theta"][band].astype(float)) ** 2 - 1))
            sxx.append(f["sxx"][band].astype(float).sum() / (10.0 * 4.0))
            syy.append(f["syy"][band].astype(float).sum() / (10.0 * 4.0))
        assert float(ds.Q_yy_mean) == pytest.approx(np.mean(q), rel=1e-6)
        assert float(ds.sigma_xx_mean) == pytest.approx(np.mean(sxx), rel=1e-6)
        assert float(ds.sigma_yy_mean) == pytest.approx(np.mean(syy), rel=1e-6) and np.mean(syy) < 0
        p = str(tmp_path / f"c_{shape}.nc")
        ds.to_netcdf(p)
        paths.append(p)
    agg = aggregate_channel(paths)
    for name in ("Q_yy", "sigma_xx", "sigma_yy", "dvy_dy"):
        assert agg[name].dims == ("shape", "a_d", "seed") and np.isfinite(agg[name]).all()
    assert agg["sigma_yy_profile"].dims == ("shape", "a_d", "seed", "y")


def test_statistics_refuse_the_wrong_geometry_and_window(runs):
    with pytest.raises(ValueError, match="not a disk run"):
        disk_statistics(runs[("rod", "channel")], 3.5)
    with pytest.raises(ValueError, match="steady_state_from"):
        channel_statistics(runs[("rod", "channel")], t_min=50.0, band=2.0)


def test_snapshot_aggregate_and_figures_are_written(runs, tmp_path):
    from proliferate.io import read_trajectory
    from proliferate.plots import figure1

    paths = [runs[("rod", "channel")], runs[("ellipse", "channel")]]
    ds = aggregate_snapshots(paths)
    last = [read_trajectory(p).frames[-1] for p in paths]
    assert list(ds["count"].values) == [len(f["x"]) for f in last]
    assert np.allclose(ds["x"].values[: len(last[0]["x"])], last[0]["x"])
    nc = str(tmp_path / "snap.nc")
    ds.to_netcdf(nc)
    files = figure1(nc, str(tmp_path / "fig1"))
    assert all(__import__("os").path.getsize(f) > 1000 for f in files)
    with pytest.raises(ValueError, match="no channel run"):
        figure1(_snapshots_of(runs, "disk", tmp_path), str(tmp_path / "fig1_disk"))


def _snapshots_of(runs, geometry, tmp_path):
    nc = str(tmp_path / f"snap_{geometry}.nc")
    aggregate_snapshots([runs[("rod", geometry)], runs[("ellipse", geometry)]]).to_netcdf(nc)
    return nc


def test_disk_figure_draws_the_disk_snapshots(runs, tmp_path):
    from proliferate.plots import figure3

    paths = []
    for shape in ("rod", "ellipse"):
        p = str(tmp_path / f"d_{shape}.nc")
        disk_statistics(runs[(shape, "disk")], t_min=3.5).to_netcdf(p)
        paths.append(p)
    disk_nc = str(tmp_path / "disk.nc")
    aggregate_disk(paths).to_netcdf(disk_nc)
    files = figure3(disk_nc, _snapshots_of(runs, "disk", tmp_path), str(tmp_path / "fig3"))
    assert all(__import__("os").path.getsize(f) > 1000 for f in files)


def test_local_velocity_statistics_pool_runs_and_make_figure5(runs, tmp_path):
    from proliferate.plots import figure5

    paths = []
    for (shape, geometry), traj in sorted(runs.items()):
        ds = local_velocity_statistics(traj, t_min=3.5, lag=0.1, k=6)
        assert ds.sizes["member"] == 7 and ds.attrs["geometry"] == geometry
        # one sample per particle present in both frames of each pair 0.1 apart (ids
        # matched here from the raw frames)
        from proliferate.io import read_trajectory

        t = read_trajectory(traj)
        frames = {round(float(tt), 6): f for tt, f in zip(t.time, t.frames)}
        matched = sum(len(np.intersect1d(f["id"], frames[round(t0 + 0.1, 6)]["id"]))
                      for t0, f in frames.items() if t0 >= 3.5 - 1e-9 and round(t0 + 0.1, 6) in frames)
        assert float(ds["n"].sum()) == matched > 0
        p = str(tmp_path / f"lv_{shape}_{geometry}.nc")
        ds.to_netcdf(p)
        paths.append(p)
    agg = aggregate_local_velocity(paths)
    assert agg["velocity_ratio"].dims == ("shape", "a_d", "subset")
    assert list(agg["subset"].values) == ["low10", "top1"]
    top, low = agg.sel(subset="top1"), agg.sel(subset="low10")
    assert np.all(top["local_order"] >= low["local_order"])
    total = sum(float(xr.load_dataset(p)["n"].sum()) for p in paths if "rod" in p)
    assert float(agg["n_samples"].sel(shape="rod", subset="top1").squeeze()) == pytest.approx(0.01 * total)
    np.testing.assert_allclose(agg["velocity_ratio"], np.sqrt(agg["v_par_sq"] / agg["v_perp_sq"]))
    # a_e from the runs' own growth-rate bounds ([3/4, 5/4]: <g> = 0.4414, the paper's)
    assert float(agg["a_e"].squeeze()) == pytest.approx((1 + 0.4414) * 2.0 / 2, abs=1e-4)
    nc = str(tmp_path / "lv.nc")
    agg.to_netcdf(nc)
    files = figure5(nc, str(tmp_path / "fig5"))
    assert all(__import__("os").path.getsize(f) > 1000 for f in files)
    with pytest.raises(ValueError, match="snapshot_interval"):
        local_velocity_statistics(runs[("rod", "disk")], t_min=3.5, lag=0.123)


def test_local_velocity_aggregate_counts_the_seeds_behind_each_point_for_the_claims(runs, tmp_path):
    """The pooled file has no seed axis: a point with a lost run must say it has fewer
    seeds, and the claims' error there must take that count's degrees of freedom."""
    from proliferate import claims

    paths = []
    for shape, seeds in (("rod", (1, 2, 3)), ("ellipse", (1, 2))):  # an ellipse seed lost
        ds = local_velocity_statistics(runs[(shape, "channel")], t_min=3.5, lag=0.1, k=6)
        for seed in seeds:
            p = str(tmp_path / f"lv_{shape}_{seed}.nc")
            ds.assign_attrs(seed=seed).to_netcdf(p)
            paths.append(p)
    agg = aggregate_local_velocity(paths)
    assert agg.sizes["seed"] == 3  # the sketches' axis: the grid's seeds
    counts = agg["velocity_ratio_n_seeds"].sel(subset="top1", a_d=2.0)
    assert int(counts.sel(shape="rod")) == 3 and int(counts.sel(shape="ellipse")) == 2
    for shape, dof in (("rod", 2), ("ellipse", 1)):
        value, noise = claims._lv({"local_velocity": agg}, "velocity_ratio", shape, 2.0)
        assert value == float(agg["velocity_ratio"].sel(shape=shape, a_d=2.0, subset="top1"))
        assert noise.dof == dof


def test_animation_has_one_frame_per_picked_frame(runs, tmp_path):
    from PIL import Image

    from proliferate.io import read_trajectory
    from proliferate.plots import animate_run

    traj = read_trajectory(runs[("ellipse", "disk")])
    out = animate_run(runs[("ellipse", "disk")], str(tmp_path / "a.gif"), every=10, fps=5, dpi=30)
    expected = len(range(0, len(traj.frames), 10)) + ((len(traj.frames) - 1) % 10 != 0)
    assert Image.open(out).n_frames == expected


def test_packing_statistics_pool_over_geometries(tmp_path):
    """Channel 30 x 30: 4 boxes per frame; the pooled histogram counts them all."""
    p = str(tmp_path / "c.nc")
    Run(dict(shape="ellipse", aspect=2.0, geometry="channel", channel_width=30.0, channel_length=30.0,
             t_end=0.4, seed=2, n_initial=80, seed_radius=14.0), p).run()
    ds = packing_statistics(p, t_min=0.0)
    assert ds.attrs["n_outside_histogram"] == 0
    assert ds.attrs["n_boxes"] == int(ds["count"].sum()) == int(ds["n"].sum())
    # written out: the four 15 x 15 boxes of each frame, area of the particles centred
    # in a box over 225 (ellipse areas pi L W / 4), boxes with no particle left out
    from proliferate.io import read_trajectory

    traj = read_trajectory(p)
    W = np.sqrt(2 / 2.0)
    phis = []
    for f in traj.frames:
        for x0 in (-15.0, 0.0):
            for y0 in (-15.0, 0.0):
                inside = (f["x"] >= x0) & (f["x"] < x0 + 15) & (f["y"] >= y0) & (f["y"] < y0 + 15)
                if inside.any():
                    phis.append(np.sum(np.pi * f["length"][inside].astype(float) * W / 4) / 225.0)
    assert ds.attrs["n_boxes"] == len(phis)
    np.testing.assert_allclose(np.sort(ds["sample_phi"].values[: len(phis)]), np.sort(phis), rtol=1e-6)
    out = str(tmp_path / "s.nc")
    ds.to_netcdf(out)
    agg = aggregate_packing([out])
    assert float(agg["count"].sum()) == ds.attrs["n_boxes"]
    assert agg["phi_mean"].dims == ("shape", "a_d", "xi")


@pytest.fixture(scope="module")
def extreme_channels(tmp_path_factory):
    """Prolate rods (a_d = 4) and oblate ellipses (a_d = 0.5) in a small channel."""
    d = tmp_path_factory.mktemp("extreme")
    out = {}
    for shape, a_d in (("rod", 4.0), ("ellipse", 0.5)):
        p = str(d / f"{shape}.nc")
        Run(dict(shape=shape, aspect=a_d, geometry="channel", channel_width=9.0, channel_length=12.0,
                 t_end=6.5, seed=1), p).run()
        out[shape] = p
    return out


def test_channel_order_has_the_papers_sign_at_the_extreme_aspects(extreme_channels):
    """Prolate particles align with the channel (Q_yy > 0), oblate ellipses across it."""
    q = {s: float(channel_statistics(p, 3.0, 2.0).Q_yy_mean) for s, p in extreme_channels.items()}
    assert q["rod"] > 0.05 and q["ellipse"] < -0.2, q


def test_channel_stress_profile_is_the_force_balance_parabola(extreme_channels):
    """Force balance on a slab: d sigma_yy / dy = zeta phi v_y with v_y = (dv_y/dy) y, so
    sigma_yy(y) = (zeta phi dv_y/dy / 2) (y^2 - (L/2)^2): the contact virial (forces)
    against the flow measured from positions and the packing from the outlines.  The
    parabola is the filled channel's: four founders of area ~6 fill its 108 at
    t ~ ln(18) / Lambda = 4.2, so the window starts at 4.5 (from t = 3, half its frames
    were of a channel still filling, and the curvature came out 37% low for the ellipses
    once their stiffness changed)."""
    from proliferate.analysis import particle_areas
    from proliferate.io import read_trajectory

    t_filled = 4.5
    for shape, p in extreme_channels.items():
        ds = channel_statistics(p, t_filled, 2.0, profile_bins=8)
        traj = read_trajectory(p)
        a_d = traj.config["aspect"]
        phi = np.mean([particle_areas(f["length"], shape, a_d).sum() / (9.0 * 12.0)
                       for t, f in zip(traj.time, traj.frames) if t >= t_filled])
        c2, c1, c0 = np.polyfit(ds.y.values, ds.sigma_yy_profile.values, 2)
        expect = phi * float(ds.dvy_dy_mean) / 2  # zeta = 1
        assert c2 == pytest.approx(expect, rel=0.25), shape
        assert abs(c1) * 6.0 < 0.15 * abs(c0)  # symmetric about the centre
        assert c0 == pytest.approx(-c2 * 36.0, rel=0.25), shape  # zero at the outlets y = +-6


def test_walled_channel_is_analysed_with_walls(tmp_path):
    """Hard side walls: the local-velocity neighbourhoods must not reach across the
    channel as if its sides were periodic (they once did: periodicity was read off the
    word 'channel').  The statistics equal the sums over neighbourhoods without wrap,
    and differ from those of a periodic reading of the same frames."""
    from proliferate import analysis as A
    from proliferate.io import read_trajectory

    p = str(tmp_path / "walled.nc")
    Run(dict(shape="rod", aspect=2.0, geometry="channel", channel_width=9.0, channel_length=10.0,
             channel_walls=True, t_end=3.0, seed=4), p).run()
    ds = local_velocity_statistics(p, t_min=2.0, lag=0.1, k=6)
    traj = read_trajectory(p)

    def sums(period):
        total = np.zeros(len(A.local_velocity.ORDER_EDGES) - 1)
        for k0, k1 in A.lagged_pairs(traj, 0.1, 2.0):
            v = A.frame_velocities(traj.frames[k0], traj.frames[k1], 0.1, period_x=period)
            total += A.order_binned_sums(*A.local_velocity_frame(v["x"], v["y"], v["vx"], v["vy"], v["theta"],
                                                                 k=6, period_x=period))["v_perp_sq"]
        return total

    np.testing.assert_array_equal(ds["v_perp_sq_sum"].values, sums(None))
    assert not np.array_equal(sums(None), sums(9.0))  # the walls make a difference here


def test_runs_of_different_growth_laws_are_not_pooled(runs, tmp_path):
    """a_e comes from <g> of the growth-rate bounds; runs that disagree on it cannot be
    pooled into one a_e, and the aggregate says so instead of picking one."""
    paths = []
    for k, g in enumerate((None, 0.4427)):
        ds = local_velocity_statistics(runs[("rod", "disk")], t_min=3.5, lag=0.1, k=6)
        if g is not None:
            ds.attrs["mean_growth_progress"] = g
            ds.attrs["seed"] = 99
        p = str(tmp_path / f"lv{k}.nc")
        ds.to_netcdf(p)
        paths.append(p)
    assert float(xr.load_dataset(paths[0]).attrs["mean_growth_progress"]) == pytest.approx(0.4414, abs=1e-4)
    with pytest.raises(ValueError, match="disagree on mean_growth_progress"):
        aggregate_local_velocity(paths)


def test_newborn_bound_is_the_plain_bound_plus_the_birth_protrusion():
    """Rods' daughters lie inside their mother: no allowance. Ellipses': the protrusion at
    the run's a_d. With a division angle kick the daughters are elsewhere: no allowance."""
    from proliferate.config import validate

    assert overlap.newborn_largest_bound(validate(dict(shape="rod", aspect=4.0))) == 0.10
    for a_d in (0.5, 2.0, 8.0):
        cfg = validate(dict(shape="ellipse", aspect=a_d))
        assert overlap.newborn_largest_bound(cfg) == 0.10 + shape_of("ellipse").birth_protrusion(a_d)
        assert 0.04 < shape_of("ellipse").birth_protrusion(a_d) < 0.11
    kicked = validate(dict(shape="ellipse", aspect=2.0, division_angle_noise=0.05))
    assert overlap.newborn_largest_bound(kicked) == 0.10


def test_overlap_study_orders_its_statistics_and_flags_runs_outside_the_criterion(runs, tmp_path):
    """Median <= p95 <= largest at the centre <= largest anywhere; a run is flagged
    exactly when a bound is broken, and the aggregate names it."""
    paths = []
    for (shape, geometry), p in sorted(runs.items()):
        ds = overlap_statistics(p, 3.0, 2.0)
        v = {k: float(ds[k]) for k in ds.data_vars}
        assert v["n_contacts_centre"] > 0 and v["n_frames"] > 1
        assert 0 < v["overlap_median"] <= v["overlap_p95"] <= v["overlap_max_centre"] <= v["overlap_max"]
        # the largest anywhere is that of the settled contacts or of those with a newborn
        # partner, and each is held to its own bound: 0.1 W, and 0.1 W plus the shape's
        # birth protrusion (none for rods)
        assert v["overlap_max"] == np.nanmax([v["overlap_max_settled"], v["overlap_max_newborn"]])
        protrusion = {"rod": 0.0, "ellipse": shape_of("ellipse").birth_protrusion(2.0)}[shape]
        assert v["newborn_bound"] == pytest.approx(0.10 + protrusion, rel=1e-12)
        assert v["overlap_ok"] == int(v["overlap_median"] <= 0.02 and not v["overlap_max_settled"] > 0.10
                                      and not v["overlap_max_newborn"] > v["newborn_bound"] and v["n_deep"] == 0)
        assert v["n_contacts"] >= v["n_contacts_centre"]
        assert (v["n_beyond_largest"] > 0) == (v["overlap_max"] > 0.10)
        # the count of contacts beyond the bound on the largest: none at the largest itself,
        # at least one just below it, never more than the contacts; those with a newborn among them
        assert overlap_statistics(p, 3.0, 2.0, largest_bound=v["overlap_max"])["n_beyond_largest"] == 0
        below = overlap_statistics(p, 3.0, 2.0, largest_bound=0.5 * v["overlap_max"])
        assert 1 <= int(below["n_beyond_largest"]) <= v["n_contacts"]
        assert 0 <= int(below["n_beyond_largest_newborn"]) <= int(below["n_beyond_largest"])
        out = tmp_path / f"{shape}_{geometry}.nc"
        # the rod channel run judged by a median bound below its own median: flagged
        strict = (shape, geometry) == ("rod", "channel")
        bound = 0.5 * v["overlap_median"] if strict else 0.02
        overlap_statistics(p, 3.0, 2.0, median_bound=bound).to_netcdf(out)
        paths.append(str(out))
    agg = aggregate_overlap(paths)
    for name in ("overlap_max_settled", "overlap_max_newborn", "newborn_bound"):
        assert name in agg
    assert agg["overlap_ok"].sel(geometry="channel", shape="rod").item() == 0
    assert agg.attrs["flagged"] == "channel/rod/a_d=2/seed=1"


def _disk_row(seed, corr, pairs, r, **scalars):
    ds = xr.Dataset({"corr": ("r", corr), "corr_pairs": ("r", pairs),
                     **{k: ((), v) for k, v in scalars.items()}}, coords={"r": r})
    ds.attrs.update(shape="rod", aspect=2.0, seed=seed)
    return ds


def test_disk_aggregate_fits_the_seed_pooled_correlation():
    """Two seeds with different microdomain sizes, one with three times the pairs: the
    aggregate fits the pair-weighted mean c(r) (pooled by hand here), which the mean of
    the two seeds' own fits is not; scalars get their between-seed spread."""
    from proliferate.analysis import damped_oscillation, fit_damped_oscillation

    r = np.arange(0.75, 12, 0.5)
    cases = [(damped_oscillation(r, 0.9, 0.5, 0.35), np.full_like(r, 300.0)),
             (damped_oscillation(r, 0.9, 1.2, 0.35), np.full_like(r, 100.0))]
    fits = [fit_damped_oscillation(r, c, weights=w) for c, w in cases]
    rows = [_disk_row(k, c, w, r, dr_vr=0.3 + 0.1 * k, v_dev=0.5, xi_global=0.6,
                      corr_a=fits[k]["a"], corr_omega=fits[k]["omega"], corr_mu=fits[k]["mu"])
            for k, (c, w) in enumerate(cases)]
    agg = aggregate_disk(rows)
    pooled = (300 * cases[0][0] + 100 * cases[1][0]) / 400
    assert agg["corr_pooled"].sel(shape="rod", a_d=2.0).values == pytest.approx(pooled, rel=1e-12)
    ref = fit_damped_oscillation(r, pooled, weights=np.full_like(r, 400.0))
    got = {k: float(agg[f"fit_{k}"].sel(shape="rod", a_d=2.0)) for k in ("a", "omega", "mu")}
    assert got == pytest.approx({k: ref[k] for k in got}, rel=1e-9)
    mean_of_fits = {k: np.mean([f[k] for f in fits]) for k in got}
    assert abs(mean_of_fits["omega"] - got["omega"]) > 0.05  # the old way is measurably off
    assert float(agg["fit_decay_length"].sel(shape="rod", a_d=2.0)) == pytest.approx(1 / (got["omega"] * got["mu"]))
    assert float(agg["dr_vr_seed_std"].sel(shape="rod", a_d=2.0)) == pytest.approx(np.std([0.3, 0.4], ddof=1))
    one = aggregate_disk(rows[:1])
    assert np.isnan(float(one["dr_vr_seed_std"].sel(shape="rod", a_d=2.0)))  # one seed: no spread


def test_window_drift_compares_the_halves_of_a_window_by_their_spreads():
    from proliferate.studies.common import disagreement, window_drift

    t = np.arange(10.0, 14.01, 0.1)
    rng = np.random.default_rng(1)
    steady = 0.5 + 0.02 * rng.standard_normal(len(t))
    a, b = steady[t <= 12.0], steady[t > 12.0]  # written out: halves at the window's middle
    expect = (b.mean() - a.mean()) / (2 * np.sqrt(a.std() ** 2 + b.std() ** 2))  # signed: second half minus first
    assert window_drift(t, steady) == pytest.approx(expect, rel=1e-12) and abs(window_drift(t, steady)) < 1
    ramp = steady + 0.2 * (t - 10.0)  # ordering through the window
    assert window_drift(t, ramp) > 1
    assert window_drift(t, steady - 0.2 * (t - 10.0)) < -1  # losing order: the same size, the other sign
    assert np.isnan(window_drift(t[:3], steady[:3]))  # too few samples in a half
    assert disagreement(1.0, 0.0, 1.0, 0.0) == 0.0 and disagreement(1.0, 0.0, 2.0, 0.0) == np.inf


def test_the_studies_record_how_much_their_window_drifts(runs):
    from proliferate.io import read_trajectory
    from proliferate.studies.common import window_drift

    ch = channel_statistics(runs[("rod", "channel")], t_min=3.5, band=2.0)
    assert float(ch["Q_yy_drift"]) == pytest.approx(window_drift(ch["time"].values, ch["Q_yy_t"].values), rel=1e-12)
    aniso = ch["sigma_xx_t"].values / ch["sigma_yy_t"].values
    assert float(ch["stress_anisotropy_drift"]) == pytest.approx(window_drift(ch["time"].values, aniso), rel=1e-12)
    dk = disk_statistics(runs[("rod", "disk")], t_min=3.5)
    traj = read_trajectory(runs[("rod", "disk")])
    times = [t for t in traj.time if t >= 3.5 - 1e-9]
    xi = [float(np.hypot(np.mean(np.cos(2 * f["theta"].astype(float))), np.mean(np.sin(2 * f["theta"].astype(float)))))
          for t, f in zip(traj.time, traj.frames) if t >= 3.5 - 1e-9]
    assert float(dk["xi_global_drift"]) == pytest.approx(window_drift(times, xi), rel=1e-6)
    assert np.isfinite(float(dk["v_dev_drift"]))
