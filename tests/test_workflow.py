"""The workflow as a user meets it: dry runs, incremental re-runs, config errors."""

import glob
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


def _copy_workflow(d):
    for item in ("Snakefile", "workflow", "config", "profiles", "src"):
        src = os.path.join(ROOT, item)
        (shutil.copytree if os.path.isdir(src) else shutil.copy)(src, os.path.join(d, item))
    return str(d)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A copy of the workflow (not the results) to dry-run in."""
    return _copy_workflow(tmp_path_factory.mktemp("wf"))


def _jobs(output):
    return {line.split()[0]: int(line.split()[1]) for line in output.splitlines()
            if len(line.split()) == 2 and line.split()[1].isdigit() and line.split()[0] not in ("total", "job")}


def test_the_runs_whose_scene_cost_most_before_start_first(tmp_path):
    """Rule simulate's priority: a scene's wall seconds from an earlier run's benchmark
    file (any seed; one thread, so its CPU time, which snakemake records only by 30-s
    samples), so that adding seeds starts the dearest runs first; a scene never run
    counts as the dearest."""
    wd = _copy_workflow(tmp_path)
    os.makedirs(os.path.join(wd, "benchmarks", "simulate"))
    with open(os.path.join(wd, "benchmarks", "simulate", "ellipse_disk_ad0.5_seed0.tsv"), "w") as fh:
        fh.write("s\th:m:s\tmax_rss\tcpu_time\n1307.99\t0:21:47\t400.1\t1203.7\n")
    with open(os.path.join(wd, "benchmarks", "simulate", "rod_disk_ad2_seed0.tsv"), "w") as fh:
        fh.write("s\th:m:s\tmax_rss\tcpu_time\n80.3\t0:01:20\t366.0\t73.46\n")
    r = _dry(wd, "--configfile", "config/seeds3.yaml")
    assert r.returncode == 0, r.stderr
    sims = [j for j in r.stdout.split("\n\n") if "rule simulate:" in j]
    cheap = [j for j in sims if "rod_disk_ad2_seed" in j]
    assert len(sims) == 2 * 8 * 2 * 3 and len(cheap) == 3 and all("priority: 80.3" in j for j in cheap)
    assert all("priority: 1307.99" in j for j in sims if j not in cheap)  # known, or never run: the dearest


def test_a_fresh_clone_starts_the_runs_the_cost_prior_names_dearest_first(tmp_path):
    """Without benchmark files, rule simulate's priority is workflow/cost_prior.tsv's
    seconds for the scene (session 18's fresh clone, without it, started its two
    dearest runs 12th and 13th of 16)."""
    from proliferate.run_cost import estimated_cost, read_prior
    wd = _copy_workflow(tmp_path)
    prior = read_prior(os.path.join(wd, "workflow", "cost_prior.tsv"))
    r = _dry(wd)
    assert r.returncode == 0, r.stderr
    sims = [j for j in r.stdout.split("\n\n") if "rule simulate:" in j]
    assert len(sims) == 32
    seconds = set()
    for job in sims:
        shape, geometry, aspect = job.split("results/runs/")[1].split("_seed")[0].split("_")
        expected = estimated_cost(prior, shape, geometry, aspect[2:])
        assert f"priority: {expected}" in job, (shape, geometry, aspect)
        seconds.add(expected)
    assert len(seconds) > 16  # an order, not a tie


def test_dry_run_of_the_default_config_plans_every_run(workdir):
    r = _dry(workdir)
    assert r.returncode == 0, r.stderr
    jobs = _jobs(r.stdout)
    assert jobs["simulate"] == 2 * 8 * 2 * 1 and jobs["compile_kernels"] == 1
    assert jobs["channel_statistics"] == 2 * 8 and jobs["aggregate_channel"] == 1
    assert jobs["fig2_channel_order_stress"] == 1
    assert jobs["disk_statistics"] == 2 * 8 and jobs["aggregate_disk"] == 1 and jobs["fig3_disk_statistics"] == 1
    assert jobs["aggregate_snapshots"] == 1 and jobs["fig1_channel_snapshots"] == 1
    assert jobs["packing_statistics"] == 32 and jobs["aggregate_packing"] == 1 and jobs["fig4_packing"] == 1
    assert jobs["local_velocity_statistics"] == 32 and jobs["aggregate_local_velocity"] == 1
    assert jobs["fig5_local_velocity"] == 1
    assert jobs["overlap_statistics"] == 32 and jobs["aggregate_overlap"] == 1 and jobs["diag_overlap"] == 1
    assert jobs["animation"] == 2  # one channel run, one disk run


def test_paper_config_plans_the_full_sweep(workdir):
    r = _dry(workdir, "--configfile", "config/paper.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    jobs = _jobs(r.stdout)
    assert jobs["simulate"] == 2 * 15 * 2 * 5 and jobs["local_velocity_statistics"] == 300
    assert jobs["fig5_local_velocity"] == 1 and jobs["animation"] == 2


def test_slurm_profile_names_only_rules_that_exist(workdir):
    """A renamed rule would silently lose its cluster resources or its group."""
    import yaml

    with open(os.path.join(ROOT, "profiles", "slurm", "config.yaml")) as fh:
        profile = yaml.safe_load(fh)
    r = subprocess.run(SNAKEMAKE + ["--list-rules"], cwd=workdir, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rules = set(r.stdout.split())
    named = set(profile["groups"]) | set(profile["set-resources"]) | set(profile["set-threads"])
    assert named <= rules, named - rules
    assert profile["slurm-status-command"] == "squeue"  # sacct hangs without accounting
    assert {"channel_statistics", "disk_statistics", "packing_statistics", "local_velocity_statistics"} <= set(profile["groups"])


def test_speed_accuracy_target_plans_its_studies_and_refuses_unknown_keys(workdir, tmp_path):
    r = _dry(workdir, "speed_accuracy")
    assert r.returncode == 0, r.stderr[-3000:]
    jobs = _jobs(r.stdout)
    assert jobs["sa_integrators"] == 2 and jobs["sa_contacts"] == 1 and jobs["sa_scaling"] == 1
    assert jobs["sa_scene_simulate"] == 12 and jobs["sa_figures"] == 1  # 3 widths + 3 radii, 2 shapes
    assert "simulate" not in jobs  # the study never runs the figure grid
    bad = tmp_path / "sa.yaml"
    bad.write_text("speed_accuracy: {scene: {widths: [10], t_ends: [5]}}\n")
    r = _dry(workdir, "speed_accuracy", "--configfile", str(bad))  # --configfile takes several values: target first
    assert r.returncode != 0 and "unknown key 't_ends'" in (r.stdout + r.stderr)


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


def test_animations_never_add_simulations_outside_the_grid(workdir, tmp_path):
    """The default config's animation.runs are merged into any --configfile; those not in
    the grid are dropped (with a message) and the grid's own runs animated instead."""
    cfg = tmp_path / "g.yaml"
    cfg.write_text("grid: {shape: [ellipse], aspect: [3], geometry: [channel], seeds: [0]}\n")
    r = _dry(workdir, "--configfile", str(cfg))
    assert r.returncode == 0, r.stderr
    jobs = _jobs(r.stdout)
    assert jobs["simulate"] == 1 and jobs["animation"] == 1
    assert "results/animations/ellipse_channel_ad3_seed0.gif" in r.stdout
    assert "'animation.runs': rod_channel_ad4_seed0 is not in the grid" in r.stderr


def test_float_spellings_name_the_same_run(workdir, tmp_path):
    a = tmp_path / "a.yaml"
    a.write_text("grid: {shape: [rod], aspect: [1, 1.0, 2.50], geometry: [disk], seeds: [0]}\n")
    r = _dry(workdir, "--configfile", str(a))
    assert r.returncode == 0, r.stderr
    assert "rod_disk_ad1_seed0.nc" in r.stdout and "rod_disk_ad2.5_seed0.nc" in r.stdout
    assert _jobs(r.stdout)["simulate"] == 2


def test_run_names_keep_a_d_exactly(workdir, tmp_path):
    """4/3 and 1.33333 are two runs with two names (6 digits once made them one), and the
    name of 4/3 reads back as exactly 4/3."""
    a = tmp_path / "a.yaml"
    a.write_text(f"grid: {{shape: [rod], aspect: [{4 / 3!r}, 1.33333], geometry: [disk], seeds: [0]}}\n")
    r = _dry(workdir, "--configfile", str(a))
    assert r.returncode == 0, r.stderr
    assert _jobs(r.stdout)["simulate"] == 2
    assert f"rod_disk_ad{4 / 3!r}_seed0.nc" in r.stdout and "rod_disk_ad1.33333_seed0.nc" in r.stdout
    assert float(repr(4 / 3)) == 4 / 3


TINY = """grid: {{shape: [rod], aspect: [{aspects}], geometry: [channel], seeds: [0]}}
simulation: {{t_end: {t_end}, channel_width: 10.0, channel_length: 10.0{extra}}}
analysis: {{steady_state_from: 0.5, centre_band: {band}, local_velocity_neighbours: 3}}
"""


def test_reruns_exactly_what_a_change_affects(workdir, tmp_path):
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(TINY.format(aspects="2", t_end=1.0, band=2.0, extra=""))
    r = subprocess.run(SNAKEMAKE + ["--cores", "2", "--configfile", str(cfg)], cwd=workdir, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-3000:]
    assert os.path.exists(os.path.join(workdir, "results/figures/fig2_channel_order_stress.png"))

    def planned(**kw):
        cfg.write_text(TINY.format(**{"aspects": "2", "t_end": 1.0, "band": 2.0, "extra": "", **kw}))
        r = _dry(workdir, "--configfile", str(cfg))
        assert r.returncode == 0, r.stderr
        return _jobs(r.stdout)

    assert planned() == {}  # unchanged: nothing to do
    jobs = planned(band=1.5)  # analysis setting: statistics and downstream only
    assert "simulate" not in jobs and jobs["channel_statistics"] == 1 and jobs["fig2_channel_order_stress"] == 1
    jobs = planned(aspects="2, 3")  # one more a_d: one more simulation
    assert jobs["simulate"] == 1 and jobs["channel_statistics"] == 1 and jobs["aggregate_channel"] == 1
    jobs = planned(t_end=1.2)  # physics: the simulation again
    assert jobs["simulate"] == 1
    # keys of the other shape and the other domain: a rod channel run does not read them
    assert planned(extra=", ellipse_stiffness: 900.0, max_chord: 3.0, disk_radius: 40.0") == {}
    assert planned(extra=", rod_stiffness: 3.4e5")["simulate"] == 1  # its own shape's key does
    # editing the package re-runs the rules that use that part of it, and no others
    def touch(rel):
        with open(os.path.join(workdir, "src", "proliferate", rel), "a") as fh:
            fh.write("\n# touched by a test\n")

    touch("plots/fig2.py")
    jobs = planned()
    assert jobs.get("fig2_channel_order_stress") == 1 and jobs.get("fig1_channel_snapshots") == 1
    assert "simulate" not in jobs and "channel_statistics" not in jobs and "aggregate_snapshots" not in jobs
    touch("studies/channel.py")
    jobs = planned()
    assert jobs.get("channel_statistics") == 1 and "simulate" not in jobs
    touch("engine/dynamics.py")
    assert planned().get("simulate") == 1


def test_schema_agrees_with_the_parameter_table():
    """The workflow schema retypes the grid's enums and ranges; they must be those of
    proliferate.config (one source of truth, checked)."""
    import yaml

    from proliferate.config import PARAMETERS

    schema = yaml.safe_load(open(os.path.join(ROOT, "workflow", "schemas", "config.schema.yaml")))
    grid = schema["properties"]["grid"]["properties"]
    assert grid["shape"]["items"]["enum"] == list(PARAMETERS["shape"].choices)
    # the grid runs the paper's two domains (each with its study); any registered domain
    # (the free colony too) can be simulated from the command line
    assert grid["geometry"]["items"]["enum"] == ["channel", "disk"]
    assert set(grid["geometry"]["items"]["enum"]) <= set(PARAMETERS["geometry"].choices)
    assert grid["aspect"]["items"]["minimum"] == PARAMETERS["aspect"].minimum
    assert grid["aspect"]["items"]["maximum"] == PARAMETERS["aspect"].maximum
    assert grid["seeds"]["items"]["minimum"] == PARAMETERS["seed"].minimum


def _merged(path):
    """A --configfile as snakemake reads it: merged key by key into config/config.yaml."""
    import yaml
    from snakemake.utils import update_config

    with open(os.path.join(ROOT, "config", "config.yaml")) as fh:
        cfg = yaml.safe_load(fh)
    with open(path) as fh:
        update_config(cfg, yaml.safe_load(fh))
    return cfg


SHIPPED_CONFIGS = sorted(glob.glob(os.path.join(ROOT, "config", "*.yaml"))
                         + glob.glob(os.path.join(ROOT, "tests", "bench", "configs", "*.yaml")))


@pytest.mark.parametrize("path", SHIPPED_CONFIGS, ids=os.path.basename)
def test_every_shipped_config_is_valid_for_every_run_of_its_grid(path):
    """The configs the docs quote must run as written: the schema, and every run of the
    grid through proliferate.config (cheaper than a dry run each)."""
    from snakemake.utils import validate as validate_schema

    from proliferate.config import validate

    cfg = _merged(path)
    validate_schema(cfg, os.path.join(ROOT, "workflow", "schemas", "config.schema.yaml"))
    grid = cfg["grid"]
    for shape in grid["shape"]:
        for geometry in grid["geometry"]:
            for aspect in grid["aspect"]:
                for seed in grid["seeds"]:
                    validate(dict(cfg.get("simulation") or {}, shape=shape, geometry=geometry,
                                  aspect=float(aspect), seed=int(seed)))
