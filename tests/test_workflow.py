"""The workflow as a user meets it: dry runs, incremental re-runs, config errors."""

import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def _dry(workdir, *extra):
    r = subprocess.run(SNAKEMAKE + ["-n", "--cores", "1", *extra], cwd=workdir, capture_output=True, text=True)
    return r


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A copy of the workflow (not the results) to dry-run in."""
    d = tmp_path_factory.mktemp("wf")
    for item in ("Snakefile", "workflow", "config", "profiles", "src"):
        src = os.path.join(ROOT, item)
        (shutil.copytree if os.path.isdir(src) else shutil.copy)(src, os.path.join(d, item))
    return str(d)


def _jobs(output):
    return {line.split()[0]: int(line.split()[1]) for line in output.splitlines()
            if len(line.split()) == 2 and line.split()[1].isdigit() and line.split()[0] not in ("total", "job")}


def test_dry_run_of_the_default_config_plans_every_run(workdir):
    r = _dry(workdir)
    assert r.returncode == 0, r.stderr
    jobs = _jobs(r.stdout)
    assert jobs["simulate"] == 2 * 4 * 2 * 1 and jobs["compile_kernels"] == 1


def test_lint_is_clean():
    r = subprocess.run(SNAKEMAKE + ["--lint"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_bad_config_is_refused_with_the_key(workdir, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("grid: {shape: [cube], aspect: [1], geometry: [disk], seeds: [0]}\n")
    r = _dry(workdir, "--configfile", str(bad))
    assert r.returncode != 0 and "cube" in (r.stdout + r.stderr)
    bad.write_text("grid: {shape: [rod], aspect: [1], geometry: [disk], seeds: [0]}\nsimulation: {dx_maxx: 1}\n")
    r = _dry(workdir, "--configfile", str(bad))
    assert r.returncode != 0 and "dx_maxx" in (r.stdout + r.stderr)


def test_float_spellings_name_the_same_run(workdir, tmp_path):
    a = tmp_path / "a.yaml"
    a.write_text("grid: {shape: [rod], aspect: [1, 1.0, 2.50], geometry: [disk], seeds: [0]}\n")
    r = _dry(workdir, "--configfile", str(a))
    assert r.returncode == 0, r.stderr
    assert "rod_disk_ad1_seed0.nc" in r.stdout and "rod_disk_ad2.5_seed0.nc" in r.stdout
    assert _jobs(r.stdout)["simulate"] == 2
