"""Two grids side by side (``studies.compare``) on per-run files written by hand."""

import numpy as np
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
