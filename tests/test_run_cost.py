"""proliferate.run_cost: earlier runs' costs from snakemake's benchmark files."""

import math
import os

from proliferate.run_cost import (benchmark_seconds, previous_cost, read_prior, scene_costs, scheduling_priority,
                                   write_prior)

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def _bench(path, wall, cpu):
    path.write_text(HEADER + f"{wall}\t0:00:00\t1\t1\t1\t1\t0\t0\t90\t{cpu}\n")


def test_a_benchmark_file_gives_its_wall_and_cpu_seconds(tmp_path):
    _bench(tmp_path / "a.tsv", 80.3, 73.46)
    assert benchmark_seconds(tmp_path / "a.tsv") == (80.3, 73.46)
    _bench(tmp_path / "b.tsv", 12.0, "")
    wall, cpu = benchmark_seconds(tmp_path / "b.tsv")
    assert wall == 12.0 and math.isnan(cpu)


def test_the_previous_cost_of_a_scene_is_its_dearest_seed_and_no_other_scene(tmp_path):
    _bench(tmp_path / "rod_disk_ad1_seed0.tsv", 200.0, 150.0)
    _bench(tmp_path / "rod_disk_ad1_seed3.tsv", 260.0, 240.0)
    _bench(tmp_path / "rod_disk_ad1.5_seed0.tsv", 900.0, 800.0)  # another a_d, not a seed of ad1
    _bench(tmp_path / "rod_channel_ad1_seed0.tsv", 900.0, 800.0)
    _bench(tmp_path / "ellipse_disk_ad1_seed0.tsv", 900.0, 800.0)
    costs = scene_costs(str(tmp_path))
    assert previous_cost(costs, "rod", "disk", "1") == 260.0  # wall seconds: snakemake's CPU lags by 30-s samples
    assert previous_cost(costs, "rod", "disk", "1.5") == 900.0
    assert previous_cost(costs, "rod", "disk", "4") == 0.0
    assert previous_cost(scene_costs(str(tmp_path / "missing")), "rod", "disk", "1") == 0.0


def test_a_file_without_cpu_time_counts_and_a_broken_one_does_not(tmp_path):
    _bench(tmp_path / "rod_disk_ad2_seed0.tsv", 95.0, "")
    (tmp_path / "rod_disk_ad2_seed1.tsv").write_text(HEADER)  # header only: being written
    (tmp_path / "rod_disk_ad2_seed2.tsv").write_text("not a benchmark\n")
    assert previous_cost(scene_costs(str(tmp_path)), "rod", "disk", "2") == 95.0


def test_a_scene_never_run_is_scheduled_as_the_dearest_known(tmp_path):
    _bench(tmp_path / "rod_disk_ad1_seed0.tsv", 200.0, 150.0)
    _bench(tmp_path / "rod_channel_ad1_seed0.tsv", 900.0, 800.0)
    costs = scene_costs(str(tmp_path))
    assert scheduling_priority(costs, "rod", "disk", "1") == 200.0  # known: its own cost
    assert scheduling_priority(costs, "ellipse", "disk", "0.5") == 900.0  # unknown: may be the longest
    assert scheduling_priority(scene_costs(str(tmp_path / "fresh")), "rod", "disk", "1") == 0.0


def test_a_fresh_clone_schedules_by_the_prior_and_interpolates_other_aspects(tmp_path):
    prior = {"rod_channel_ad0.5": 1000.0, "rod_channel_ad2": 100.0, "rod_channel_ad4": 400.0, "ellipse_disk_ad1": 700.0}
    fresh = scene_costs(str(tmp_path / "fresh"))
    assert scheduling_priority(fresh, "rod", "channel", "2", prior) == 100.0  # listed
    # a_d 1 lies halfway between 0.5 and 2 in log a_d: the geometric mean of their costs
    assert math.isclose(scheduling_priority(fresh, "rod", "channel", "1", prior), math.sqrt(1000.0 * 100.0))
    assert math.isclose(scheduling_priority(fresh, "rod", "channel", "8", prior), 400.0)  # beyond: the nearest a_d's (exp of its log)
    assert scheduling_priority(fresh, "rod", "disk", "1", prior) == 1000.0  # no such scene: the dearest
    assert scheduling_priority(fresh, "rod", "disk", "1", {}) == 0.0


def test_benchmarks_of_this_directory_outrank_the_prior(tmp_path):
    _bench(tmp_path / "rod_channel_ad2_seed0.tsv", 60.0, 50.0)
    prior = {"rod_channel_ad2": 100.0, "rod_channel_ad4": 400.0}
    costs = scene_costs(str(tmp_path))
    assert scheduling_priority(costs, "rod", "channel", "2", prior) == 60.0
    assert scheduling_priority(costs, "rod", "channel", "4", prior) == 60.0  # unknown here: the dearest here


def test_the_prior_file_round_trips_and_the_shipped_one_covers_the_default_grid(tmp_path):
    import os
    import yaml
    costs = {"ellipse_disk_ad0.5": 921.4, "rod_channel_ad1": 298.0}
    write_prior(costs, tmp_path / "p.tsv", "a test")
    assert read_prior(tmp_path / "p.tsv") == {"ellipse_disk_ad0.5": 921.0, "rod_channel_ad1": 298.0}
    assert read_prior(tmp_path / "none.tsv") == {}
    root = os.path.join(os.path.dirname(__file__), "..")
    shipped = read_prior(os.path.join(root, "workflow", "cost_prior.tsv"))
    grid = yaml.safe_load(open(os.path.join(root, "config", "config.yaml")))["grid"]
    for shape in grid["shape"]:
        for geometry in grid["geometry"]:
            for aspect in grid["aspect"]:
                assert f"{shape}_{geometry}_ad{aspect:g}" in shipped  # measured, not interpolated


def _bench_script(name):
    """A script of tests/bench as a module."""
    import importlib.util
    spec = importlib.util.spec_from_file_location(name, os.path.join(os.path.dirname(__file__), "bench", f"{name}.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _workflow_cost():
    return _bench_script("workflow_cost")


def test_workflow_cost_by_seed_sums_each_seeds_simulations(tmp_path, capsys):
    """tests/bench/workflow_cost.py --by-seed: per (shape, domain) and seed the wall seconds
    summed, with the run counts, and each seed's sum over the first seed's."""
    os.makedirs(tmp_path / "simulate")
    for name, wall in (("rod_disk_ad2_seed0", 40.0), ("rod_disk_ad4_seed0", 60.0), ("rod_disk_ad2_seed1", 50.0),
                       ("rod_disk_ad4_seed1", 70.0), ("ellipse_channel_ad2_seed0", 100.0),
                       ("ellipse_channel_ad2_seed1", 90.0)):
        _bench(tmp_path / "simulate" / f"{name}.tsv", wall, 1.0)  # CPU samples are not what is summed
    _workflow_cost().by_seed(str(tmp_path))
    out = capsys.readouterr().out
    assert "| rod | disk | 100 (2) | 120 (2) | 1.20 |" in out
    assert "| ellipse | channel | 100 (1) | 90 (1) | 0.90 |" in out
    assert "| all | | 200 | 210 | 1.05 |" in out


def test_workflow_cost_against_compares_wall_seconds_on_both_sides(tmp_path, capsys):
    """tests/bench/workflow_cost.py --against: a cost prior holds wall seconds, so this
    run's side must be its wall seconds too, not snakemake's sampled CPU (the two
    differed here by 10x, as a short job's CPU sample lags)."""
    wc = _workflow_cost()
    for folder in ("new", "old"):
        os.makedirs(tmp_path / folder / "simulate")
    _bench(tmp_path / "new" / "simulate" / "rod_disk_ad2_seed0.tsv", 40.0, 4.0)
    _bench(tmp_path / "old" / "simulate" / "rod_disk_ad2_seed0.tsv", 80.0, 70.0)
    prior = tmp_path / "prior.tsv"
    write_prior({"rod_disk_ad2": 60.0}, str(prior), "a test")
    wc.against(str(tmp_path / "new"), str(prior))
    assert "| rod_disk_ad2_seed0 | 60 | 40 | 1.50 |" in capsys.readouterr().out
    wc.against(str(tmp_path / "new"), str(tmp_path / "old"))
    assert "| rod_disk_ad2_seed0 | 80 | 40 | 2.00 |" in capsys.readouterr().out


def test_run_revisions_table_states_each_scene_of_its_json(tmp_path):
    """tests/bench/run_revisions.py --table: the docs quote an A/B of whole runs from its
    JSON, generated, not copied; a run that was not byte-identical says so."""
    import json
    rr = _bench_script("run_revisions")
    path = tmp_path / "ab.json"
    runs = [dict(scene="rod:channel:0.5", t_end=8.0, cpu_before=137.2, cpu_after=83.6, before_over_after=137.2 / 83.6,
                 identical=True),
            dict(scene="ellipse:disk:2", t_end=8.0, cpu_before=30.0, cpu_after=40.0, before_over_after=0.75,
                 identical=False)]
    path.write_text(json.dumps(dict(before="a", after="b", runs=runs)))
    lines = rr.table(str(path)).splitlines()
    assert lines[0].startswith("<!-- generated by python tests/bench/run_revisions.py --table")
    assert lines[3] == "| rod:channel:0.5 | 8 | 137.2 | 83.6 | 1.64 | yes |"
    assert lines[4] == "| ellipse:disk:2 | 8 | 30.0 | 40.0 | 0.75 | no |"
