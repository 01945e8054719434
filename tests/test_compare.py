"""Two grids side by side (``studies.compare``) on per-run files written by hand."""

import numpy as np
import pytest
import xarray as xr

from proliferate.studies.compare import compare


def _channel_run(path, seed, q, a_d=2.0):
    ds = xr.Dataset({f"{n}_mean": ((), v) for n, v in (("Q_yy", q), ("sigma_xx", -80.0), ("sigma_yy", -70.0), ("dvy_dy", 0.68))})
    for n in ("Q_yy", "sigma_xx", "sigma_yy"):
        ds[f"{n}_std"] = ((), 0.01)
    ds["sigma_yy_profile"] = ("y", np.zeros(3))
    ds = ds.assign_coords(y=[-1.0, 0.0, 1.0])
    ds.attrs.update(shape="rod", aspect=a_d, seed=seed)
    ds.to_netcdf(path)


def _grid(root, qs):
    (root / "stats").mkdir(parents=True)
    for seed, q in enumerate(qs):
        _channel_run(root / "stats" / f"rod_channel_ad2_seed{seed}.nc", seed, q)


def test_difference_is_judged_by_the_seed_standard_error(tmp_path):
    _grid(tmp_path / "a", [0.50, 0.52, 0.48])
    _grid(tmp_path / "same", [0.51, 0.49, 0.50])
    _grid(tmp_path / "shifted", [0.70, 0.72, 0.68])
    _grid(tmp_path / "one", [0.60])
    same = compare(str(tmp_path / "a"), str(tmp_path / "same"))
    row = next(line for line in same.splitlines() if line.startswith("| channel Q_yy"))
    assert row.endswith("| yes |") and "0.5 ± 0.02 (n=3)" in row
    shifted = compare(str(tmp_path / "a"), str(tmp_path / "shifted"))
    row = next(line for line in shifted.splitlines() if line.startswith("| channel Q_yy"))
    assert "**no** (" in row and "+0.2 |" in row  # 0.2 / sqrt(2 * 0.02^2 / 3) = 12 se
    one = compare(str(tmp_path / "a"), str(tmp_path / "one"))
    assert "(spread of A only)" in one and "**no**" in one  # 0.6 against 0.50 ± 0.02
    assert "one seed each: undecided" in compare(str(tmp_path / "one"), str(tmp_path / "one"))


def test_a_seed_a_grid_lacks_is_missing_not_zero():
    """The pair-angle fractions are sums over angle bins: a seed that one grid did not
    run at some a_d (all NaN in the aggregate) must stay missing, not count as 0."""
    from proliferate.studies.compare import _per_seed

    angle = np.arange(1.0, 91.0, 2.0)
    density = np.full((1, 2, 2, angle.size), 1.0 / 90.0)
    density[0, 1, 1] = np.nan  # a_d = 1, seed 1 not run
    dims = ("shape", "a_d", "seed")
    dk = xr.Dataset({"pair_angle_density": (dims + ("angle",), density),
                     **{v: (dims, np.ones((1, 2, 2))) for v in ("v_dev", "xi_global", "corr_omega", "corr_mu")}},
                    coords=dict(shape=["rod"], a_d=[0.5, 1.0], seed=[0, 1], angle=angle))
    near = _per_seed({"disk": dk}, "rod")["disk touching pairs within 10 deg of parallel (fraction)"]
    assert float(near.sel(a_d=0.5, seed=1)) == pytest.approx(5 * 2 / 90.0, rel=1e-12)  # bins at 1, 3, ..., 9 deg
    assert np.isnan(float(near.sel(a_d=1.0, seed=1)))


def _packing_and_overlap_run(root, seed, phi, depth, geometry="channel"):
    name = f"rod_{geometry}_ad2_seed{seed}.nc"
    attrs = dict(shape="rod", aspect=2.0, seed=seed, geometry=geometry)
    for sub in ("packing", "overlap"):
        (root / "stats" / sub).mkdir(parents=True, exist_ok=True)
    # two order bins holding 1 and 3 boxes: the run's mean is over boxes, not bins
    pk = xr.Dataset({"n": ("xi", [1.0, 3.0]), "phi_sum": ("xi", [phi, 3 * phi])}, coords={"xi": [0.25, 0.75]})
    pk.attrs.update(attrs)
    pk.to_netcdf(root / "stats" / "packing" / name)
    ov = xr.Dataset({"overlap_median": ((), depth), "overlap_max": ((), 4 * depth)})
    ov.attrs.update(attrs)
    ov.to_netcdf(root / "stats" / "overlap" / name)


def test_packing_and_overlaps_are_compared_per_geometry(tmp_path):
    for seed, (phi, depth) in enumerate([(0.90, 0.010), (0.91, 0.011), (0.89, 0.009)]):
        _packing_and_overlap_run(tmp_path / "a", seed, phi, depth)
        _packing_and_overlap_run(tmp_path / "b", seed, phi + 0.05, depth)
    table = compare(str(tmp_path / "a"), str(tmp_path / "b"))
    rows = {line.split("|")[1].strip(): line for line in table.splitlines() if line.startswith("| channel")}
    assert "0.9 ± 0.01 (n=3)" in rows["channel mean box packing fraction"]
    assert "**no**" in rows["channel mean box packing fraction"]  # +0.05 against a spread of 0.01
    assert rows["channel median overlap at the centre (W)"].endswith("| yes |")
    assert "0.04 ± 0.004 (n=3)" in rows["channel largest overlap (W)"]
