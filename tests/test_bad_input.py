"""Bad input wherever a user can give it: one clear message naming the file or key and
what is allowed, exit status 2 from the command line, and nothing already computed lost
(the table of docs/bad_input.md lists each case and its message)."""

import os
import shutil
import subprocess
import sys

import netCDF4
import numpy as np
import pytest

from proliferate.cli import main
from proliferate.config import ConfigError, validate
from proliferate.engine.simulation import Run
from proliferate.io import TrajectoryError, read_trajectory
from proliferate.studies import channel, packing

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    p = str(tmp_path_factory.mktemp("good") / "run.nc")
    Run(dict(shape="rod", aspect=2.0, geometry="channel", channel_width=10.0, channel_length=10.0, t_end=0.3), p).run()
    return p


def test_damaged_file_names_the_file(good, tmp_path):
    bad = tmp_path / "cut.nc"
    bad.write_bytes(open(good, "rb").read()[:3000])  # a truncated copy
    with pytest.raises(TrajectoryError, match=f"trajectory {bad}: not a readable netCDF file"):
        read_trajectory(str(bad))
    text = tmp_path / "notes.nc"
    text.write_text("not netCDF at all")
    with pytest.raises(TrajectoryError, match="not a readable netCDF file"):
        read_trajectory(str(text))
    with pytest.raises(TrajectoryError, match="no such file"):
        read_trajectory(str(tmp_path / "missing.nc"))


def test_foreign_netcdf_and_other_layout_version(good, tmp_path):
    foreign = tmp_path / "foreign.nc"
    with netCDF4.Dataset(foreign, "w") as ds:
        ds.title = "sea surface temperature"
        ds.createDimension("t", 2)
        ds.createVariable("sst", "f4", ("t",))[:] = [1, 2]
    with pytest.raises(TrajectoryError, match="not a proliferate trajectory"):
        read_trajectory(str(foreign))
    other = tmp_path / "v9.nc"
    shutil.copy(good, other)
    with netCDF4.Dataset(other, "a") as ds:
        ds.trajectory_format = "9"
    with pytest.raises(TrajectoryError, match="layout version 9, this proliferate reads version 1"):
        read_trajectory(str(other))


def test_incomplete_trajectory_stops_its_statistics_naming_the_run(good, tmp_path):
    stopped = tmp_path / "rod_channel_ad2_seed0.nc"
    shutil.copy(good, stopped)
    with netCDF4.Dataset(stopped, "a") as ds:
        ds.complete = "false"
        ds.error = "overlap 0.6 W exceeds max_overlap"
    with pytest.raises(TrajectoryError, match="rod_channel_ad2_seed0.nc is incomplete.*max_overlap"):
        read_trajectory(str(stopped), require_complete=True)  # as the workflow adapters read
    with pytest.raises(TrajectoryError, match="rod_channel_ad2_seed0.nc is incomplete.*max_overlap"):
        channel.study(read_trajectory(str(stopped)), 0.0, 2.0)  # and a study refuses it itself


def test_seed_region_outside_the_domain_is_refused():
    with pytest.raises(ConfigError, match="'seed_radius': 100 places particles outside the domain; it must be <= 10"):
        validate(dict(geometry="channel", channel_width=20.0, channel_length=30.0, seed_radius=100.0))
    with pytest.raises(ConfigError, match="<= 6 \\(disk_radius\\)"):
        validate(dict(geometry="disk", disk_radius=6.0, seed_radius=7.0))
    assert validate(dict(geometry="disk", disk_radius=6.0, seed_radius=6.0))["seed_radius"] == 6.0


def test_contact_smoothing_outside_its_rule_is_a_config_error():
    """The smoothing is a member of the closest rule's family; load_centroid is its end
    point 1, so the two keys together are contradictory, and 1 itself is refused."""
    with pytest.raises(ConfigError, match="'rod_contact_point'/'rod_contact_smoothing': rod_contact_smoothing applies to rod_contact_point = closest"):
        validate(dict(rod_contact_point="load_centroid", rod_contact_smoothing=0.1))
    with pytest.raises(ConfigError, match="config key 'rod_contact_smoothing': 1.0 is out of range; it must be <= 0.999"):
        validate(dict(rod_contact_smoothing=1.0))
    with pytest.raises(ConfigError, match="config key 'rod_contact_smoothing': -0.1 is out of range"):
        validate(dict(rod_contact_smoothing=-0.1))
    assert validate(dict(rod_contact_smoothing=0.1))["rod_contact_smoothing"] == 0.1


def test_channel_too_narrow_for_the_cell_list_is_a_config_error():
    with pytest.raises(ConfigError, match="'channel_width': 8 is too narrow; it must be at least 8.57"):
        validate(dict(shape="rod", aspect=4.0, geometry="channel", channel_width=8.0, seed_radius=3.0))
    assert validate(dict(shape="rod", aspect=4.0, geometry="channel", channel_width=8.6))["channel_width"] == 8.6


def test_cli_exit_status_2_and_nothing_overwritten(good, tmp_path, capsys):
    assert main(["simulate", "--out", str(tmp_path / "x.nc"), "--set", "seed_radius=100"]) == 2
    assert "seed_radius" in capsys.readouterr().err
    # an existing damaged output is named and left as it is (no --restart given)
    out = tmp_path / "run.nc"
    out.write_bytes(b"half a file")
    assert main(["simulate", "--shape", "rod", "--aspect", "2", "--t-end", "0.2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "not a readable netCDF file" in err and "--restart" in err
    assert out.read_bytes() == b"half a file"


def _dry(tmp_path, text):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(text)
    return subprocess.run([sys.executable, "-m", "snakemake", "-n", "--quiet", "-s", os.path.join(ROOT, "Snakefile"),
                           "-d", str(tmp_path), "--configfile", str(cfg)], capture_output=True, text=True, cwd=ROOT)


@pytest.mark.parametrize("text,message", [
    ("grid: {shape: [rod], aspect: [2], geometry: [disk], seeds: [0]}\nsimulation: {disk_radius: 6, seed_radius: 8}\n",
     "config 'simulation' for the disk runs of the grid: config key 'seed_radius': 8 places particles outside"),
    ("grid: {shape: [rod], aspect: [2], geometry: [disk], seeds: [0]}\nanalysis: {local_velocity_lag: 0.15}\n",
     "config 'analysis.local_velocity_lag': 0.15 must be a whole multiple of simulation.snapshot_interval = 0.1"),
    ("grid: {shape: [rod], aspect: [2], geometry: [disk], seeds: [0]}\nanalysis: {flow_lag: 0.05}\n",
     "config 'analysis.flow_lag': 0.05 must be a whole multiple"),
    ("grid: {shape: [], aspect: [2], geometry: [disk], seeds: [0]}\n", "[] should be non-empty"),
    ("grid: {shape: [rod], aspect: [2], geometry: [disk], seeds: [0]}\nsimulation: {aspect: 3}\n",
     "'aspect' is set by the grid"),
])
def test_workflow_config_errors_exit_2_before_any_job(tmp_path, text, message):
    r = _dry(tmp_path, text)
    assert r.returncode == 2, r.stderr[-2000:]
    assert message in r.stderr and "Traceback" not in r.stderr


def test_domain_smaller_than_a_packing_box_warns_and_adds_nothing(good, caplog):
    with caplog.at_level("WARNING", logger="proliferate"):
        ds = packing.study(read_trajectory(good), t_min=0.0)
    assert ds.attrs["n_boxes"] == 0 and int(ds["count"].sum()) == 0
    assert "no 15 x 15 packing box fits in the domain" in caplog.text
