"""The speed/accuracy study's machinery on tiny inputs (the study itself runs in the
workflow target ``speed_accuracy``)."""

import numpy as np
import pytest
import xarray as xr

from proliferate.engine.simulation import Run
from proliferate.speed_accuracy import DEFAULTS, plots, settings
from oracles.solver_study import contact_study, naive_local_intersections
from proliferate.speed_accuracy.integrators import integrator_study
from proliferate.speed_accuracy.scaling import scaling_study
from proliferate.speed_accuracy.scene import aggregate_scene, scene_statistics

SCENE = dict(shape="rod", aspect=2.0, geometry="channel", channel_width=8.0, channel_length=10.0, seed=1, dt_max=0.02)
REFERENCE = dict(integrator="heun", step_control="adaptive", dx_max=0.002)


def test_settings_override_key_by_key_and_name_unknown_keys():
    s = settings({"contacts": {"cases": 5}})
    assert s["contacts"] == {"cases": 5, "seed": DEFAULTS["contacts"]["seed"]}
    assert s["scene"] == DEFAULTS["scene"]
    with pytest.raises(ValueError, match="unknown study 'contact'.*contacts"):
        settings({"contact": {}})
    with pytest.raises(ValueError, match="'speed_accuracy.scaling': unknown key 'size'"):
        settings({"scaling": {"size": [10]}})


@pytest.fixture(scope="module")
def integrators(tmp_path_factory):
    methods = [REFERENCE, dict(integrator="euler", step_control="adaptive", dx_max=0.005),
               dict(integrator="euler", step_control="fixed", dt_fixed=2e-3),
               dict(integrator="linear_implicit", step_control="adaptive", step_error=1e-2)]
    ds = integrator_study(SCENE, methods, REFERENCE, t_start=2.0, duration=0.1, band=2.0, stiffness_factors=(0.5, 1.0))
    path = str(tmp_path_factory.mktemp("sa") / "integrators_rod.nc")
    ds.to_netcdf(path)
    return ds, path


def test_integrator_study_compares_against_the_reference_and_records_failures(integrators):
    """Errors are |method - reference| of the observables, each side recomputed here from
    its own evolution of the shared colony (outside the study's code path)."""
    from proliferate.config import validate
    from proliferate.speed_accuracy.integrators import OBSERVABLES, colony_state, evolve, observables

    ds, _ = integrators
    ref_cfg = dict(validate(SCENE), **REFERENCE)
    st0 = colony_state(ref_cfg, 2.0)
    ref = observables(ref_cfg, evolve(ref_cfg, st0, 0.1)[0], 2.0)
    euler_cfg = dict(validate(SCENE), integrator="euler", step_control="adaptive", dx_max=0.005)
    euler_obs = observables(euler_cfg, evolve(euler_cfg, st0, 0.1)[0], 2.0)
    euler = ds.isel(method=1)
    assert not bool(euler["failed"])
    for k in OBSERVABLES:
        assert float(ds[f"{k}_reference"]) == ref[k]  # deterministic: the same bits again
        assert float(euler[k]) == euler_obs[k]
        assert float(euler[f"{k}_error"]) == abs(euler_obs[k] - ref[k])
    assert any(float(euler[f"{k}_error"]) > 0 for k in OBSERVABLES)  # a coarser method differs
    # the reference method itself, rerun as a method, reproduces the reference bit for bit
    assert all(float(ds.isel(method=0)[f"{k}_error"]) == 0.0 for k in OBSERVABLES)
    broken = ds.isel(method=2)  # a fixed step far beyond the stability limit
    msg = str(broken["message"])
    assert bool(broken["failed"]) and ("max_overlap" in msg or "non-finite" in msg), msg
    assert all(np.isnan(float(broken[k])) for k in OBSERVABLES)  # never a number from a run that blew up
    implicit = ds.isel(method=3)  # labelled by the key that sets its step
    assert str(implicit["method"].values) == "linear_implicit adaptive step_error=0.01" and not bool(implicit["failed"])
    assert all(np.isfinite(float(implicit[f"{k}_error"])) for k in OBSERVABLES)
    # stiffness factor 1 with the scene's own stepping is the adaptive Euler default run
    assert ds["stiffness_factor"].values.tolist() == [0.5, 1.0]
    assert np.all(np.isfinite(ds["stiffness_Q_yy"]))
    assert float(ds["stiffness_steps_per_lifetime"].sel(stiffness_factor=0.5)) < float(
        ds["stiffness_steps_per_lifetime"].sel(stiffness_factor=1.0))  # softer: fewer steps


def test_contact_study_flags_the_naive_quartic_and_not_the_robust_kernel():
    ds = contact_study(n_cases=3, categories=("far_from_origin", "generic"))
    assert ds["failure_rate"].sel(solver="robust").max() == 0
    assert float(ds["failure_rate"].sel(solver="naive", category="far_from_origin")) > 0
    # solving in the first ellipse's frame removes the cancellation far from the origin
    assert float(ds["failure_rate"].sel(solver="naive_local", category="far_from_origin")) == 0
    assert np.all(ds["ns_per_call"] > 0)


def test_naive_local_solver_maps_its_points_back():
    e1, e2 = (3.0, -2.0, 1.0, 0.5, 0.3), (3.5, -2.2, 0.8, 0.4, 1.2)
    pts = naive_local_intersections(e1, e2)
    assert len(pts) in (2, 4)
    for cx, cy, t, length, width in (e1, e2):
        a, b = length / 2, width / 2
        c, s = np.cos(t), np.sin(t)
        u = (c * (pts[:, 0] - cx) + s * (pts[:, 1] - cy)) / a
        v = (-s * (pts[:, 0] - cx) + c * (pts[:, 1] - cy)) / b
        np.testing.assert_allclose(u * u + v * v, 1.0, atol=1e-9)


def test_scaling_study_and_scene_study_and_their_figures(integrators, tmp_path):
    sc = scaling_study(sizes=(300, 600), shapes=("rod",), work=3000, threads=1, repeats=1)
    assert sc["ns_per_particle_step"].dims == ("shape", "n") and np.all(sc["ns_per_particle_step"] > 0)
    sc.to_netcdf(tmp_path / "scaling.nc")
    stats = []
    for geometry, size in (("channel", 8.0), ("channel", 10.0), ("disk", 5.0)):
        out = str(tmp_path / f"run_{geometry}{size:g}.nc")
        domain = dict(channel_width=size, channel_length=10.0) if geometry == "channel" else dict(disk_radius=size)
        Run(dict(shape="rod", aspect=2.0, geometry=geometry, t_end=3.0, seed=2, **domain), out).run()
        ds = scene_statistics(out, window_ends=(2.0, 3.0), span=1.0, band=2.0)
        first = "Q_yy" if geometry == "channel" else "xi_global"
        assert ds[first].dims == ("window_end",) and np.all(np.abs(ds[first]) <= 1)
        p = str(tmp_path / f"stats_{geometry}{size:g}.nc")
        ds.to_netcdf(p)
        stats.append(p)
    agg = aggregate_scene(stats)
    assert agg["Q_yy"].dims == ("shape", "width", "window_end") and agg["width"].values.tolist() == [8.0, 10.0]
    assert agg["v_dev"].dims == ("shape", "radius", "window_end") and agg["radius"].values.tolist() == [5.0]
    # a window ending before the run's end leaves the later frames out
    assert float(agg["v_dev"].sel(window_end=2.0).squeeze()) != float(agg["v_dev"].sel(window_end=3.0).squeeze())
    agg.to_netcdf(tmp_path / "scene.nc")
    cs = contact_study(n_cases=1, categories=("generic",))
    cs.to_netcdf(tmp_path / "contacts.nc")
    _, ipath = integrators
    files = (plots.integrator_figure([ipath], str(tmp_path / "i")) + plots.stiffness_figure([ipath], str(tmp_path / "s"))
             + plots.contacts_figure(str(tmp_path / "contacts.nc"), str(tmp_path / "c"))
             + plots.scaling_figure(str(tmp_path / "scaling.nc"), str(tmp_path / "n"))
             + plots.scene_figure(str(tmp_path / "scene.nc"), str(tmp_path / "sc")))
    assert len(files) == 10 and all((tmp_path / f).stat().st_size > 1000 for f in files)
    assert xr.load_dataset(ipath).attrs["reference"].startswith("heun adaptive")


def test_bench_contacts_prints_every_kernel_and_writes_its_table(tmp_path, capsys):
    import json

    from proliferate import cli

    out = tmp_path / "contacts.md"
    assert cli.main(["bench-contacts", "--pairs", "2000", "--markdown", str(out)]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert {(r["kernel"], r["pairs"]) for r in rows} >= {("ellipse", "candidates"), ("spherocylinder", "touching")}
    assert all(r["ns_per_pair"] > 0 for r in rows)
    ellipse = [r for r in rows if r["kernel"] == "ellipse"]
    assert all(r["shortcut_speedup"] > 0 for r in ellipse)
    text = out.read_text()
    assert text.startswith("<!-- generated by proliferate bench-contacts") and text.count("| ellipse |") == 3


def _windows(values, stds, counts, geometry="channel", complete=1, span=2.0):
    ends = np.arange(len(values), dtype=float) + 4.0
    ds = xr.Dataset({"Q_yy": ("window_end", np.asarray(values, float)),
                     "Q_yy_time_std": ("window_end", np.asarray(stds, float)),
                     "n_particles": ("window_end", np.asarray(counts, float))},
                    coords={"window_end": ends})
    ds.attrs.update(geometry=geometry, span=span, complete=complete)
    return ds


def test_the_steady_state_starts_where_every_later_window_has_settled():
    from proliferate.speed_accuracy.window import settled, steady_from

    # Q_yy relaxes (0.2, 0.6, 0.85, 0.9, 0.91, 0.9), spread 0.01; the count fills by window 3
    ds = _windows([0.2, 0.6, 0.85, 0.9, 0.91, 0.9], [0.01] * 6, [50, 150, 290, 300, 302, 301])
    assert settled(ds).values.tolist() == [False, False, False, True, True, True]
    assert steady_from(ds) == (7.0 - 2.0, "settled from there to the end")  # window (5, 7]
    # a count still growing by 10% per window: no plateau, whatever Q_yy does
    growing = _windows([0.9] * 6, [0.01] * 6, [100, 110, 121, 133, 146, 161])
    assert steady_from(growing)[0] is None and "no plateau" in steady_from(growing)[1]
    # an excursion after settling restarts the steady state after it
    late = _windows([0.9, 0.9, 0.5, 0.9, 0.9, 0.9], [0.01] * 6, [300] * 6)
    assert steady_from(late)[0] == 7.0 - 2.0
    # a run still going is never decided
    assert steady_from(_windows([0.9] * 6, [0.01] * 6, [300] * 6, complete=0))[0] is None


def test_window_table_counts_particles_per_window_of_a_partial_run(tmp_path):
    from proliferate.io import read_trajectory
    from proliferate.speed_accuracy.window import window_table

    out = str(tmp_path / "c.nc")
    Run(dict(SCENE, t_end=2.0), out).run()
    traj = read_trajectory(out)
    ds = window_table(traj, window_ends=(1.0, 2.0), span=1.0, band=2.0)
    t, n = np.asarray(traj.time), np.asarray(traj.n_particles)
    assert ds["n_particles"].values[1] == pytest.approx(n[(t > 1.0 + 1e-9) & (t <= 2.0 + 1e-9)].mean())
    assert ds["n_particles"].values[0] < ds["n_particles"].values[1]  # a growing colony
    assert ds.attrs["complete"] == 1 and ds["Q_yy"].dims == ("window_end",)


def test_paper_window_states_each_starts_statistics_as_the_workflows_studies_give_them(tmp_path):
    """tests/bench/paper_window.py's window statistics: one row per start inside the run,
    Q_yy and the stress anisotropy as the channel study's time means (v_dev and the
    global order as the disk study's), the overlaps as the overlap study's (the numbers
    the workflow aggregates)."""
    import importlib.util
    import os

    from proliferate.io import read_trajectory
    from proliferate.studies import channel, overlap

    path = os.path.join(os.path.dirname(__file__), "bench", "paper_window.py")
    spec = importlib.util.spec_from_file_location("paper_window", path)
    pw = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pw)
    out = str(tmp_path / "c.nc")
    Run(dict(SCENE, t_end=2.0), out).run()
    traj = read_trajectory(out)
    rows = [r for r in pw.window_statistics(traj, [1.0, 5.0, None], band=2.0) if r.startswith("| ") and r[2].isdigit()]
    assert len(rows) == 1 and rows[0].startswith("| 1 |")  # t = 5 is past the run's end
    cells = [c.strip() for c in rows[0].strip("|").split("|")]
    ch, ov = channel.study(traj, 1.0, 2.0), overlap.study(traj, 1.0, 2.0)
    assert cells[2] == f"{float(ch['Q_yy_mean']):.3f} +- {float(ch['Q_yy_std']):.3f}"
    assert float(cells[3]) == pytest.approx(float(ch["sigma_xx_mean"]) / float(ch["sigma_yy_mean"]), abs=5e-4)
    assert float(cells[4]) == pytest.approx(float(ov["overlap_median"]), abs=5e-5)
    assert cells[-1] == ("yes" if int(ov["overlap_ok"]) else "**no**")
    # a run not complete: no steady verdict, but the same rows over its frames so far, marked partial
    import dataclasses

    partial = dataclasses.replace(traj, attrs=dict(traj.attrs, complete="false"))
    text = pw.section(out, partial, 1.0, 2.0, [1.0])
    assert "not decided" in text and "**Partial run:**" in text
    after = text.split("**Partial run:**")[1]  # the statistics below the window table
    assert [r for r in after.splitlines() if r.startswith("| 1 |")] == [rows[0]]
    # a disk run: v_dev and the global order as the disk study's time means
    from proliferate.studies import disk

    out = str(tmp_path / "d.nc")
    Run(dict(SCENE, geometry="disk", disk_radius=5.0, t_end=2.0), out).run()
    traj = read_trajectory(out)
    rows = [r for r in pw.window_statistics(traj, [1.0], band=2.0) if r.startswith("| ") and r[2].isdigit()]
    cells = [c.strip() for c in rows[0].strip("|").split("|")]
    dk, ov = disk.study(traj, 1.0), overlap.study(traj, 1.0, 2.0)
    assert cells[2] == f"{float(dk['v_dev']):.3f} +- {float(dk['v_dev_time_std']):.3f}"
    assert cells[3] == f"{float(dk['xi_global']):.3f} +- {float(dk['xi_global_time_std']):.3f}"
    assert float(cells[4]) == pytest.approx(float(ov["overlap_median"]), abs=5e-5)


def test_a_window_without_a_value_has_not_settled_and_a_reference_without_one_is_skipped():
    from proliferate.speed_accuracy.window import settled

    ds = _windows([np.nan, 0.9, 0.9], [np.nan, 0.01, 0.01], [300, 300, 300])
    assert settled(ds).values.tolist() == [False, True, True]
    ds = _windows([0.1, 0.5, np.nan], [0.01, 0.01, np.nan], [290, 300, 300])  # judged by the count alone
    assert settled(ds).values.tolist() == [True, True, True]


def test_the_disk_is_judged_by_v_dev_and_the_global_order_not_by_its_fit():
    from proliferate.speed_accuracy.window import settled

    ends = np.array([8.0, 10.0, 12.0])
    ds = xr.Dataset({"v_dev": ("window_end", [0.7, 0.71, 0.7]), "v_dev_time_std": ("window_end", [0.03] * 3),
                     "xi_global": ("window_end", [0.50, 0.52, 0.51]), "xi_global_time_std": ("window_end", [0.02] * 3),
                     "decay_length": ("window_end", [5.0, 9.0, 14.0]), "n_particles": ("window_end", [540.0] * 3)},
                    coords={"window_end": ends})
    ds.attrs.update(geometry="disk", span=2.0, complete=1)
    assert settled(ds).values.tolist() == [True, True, True]
    ds["xi_global"] = ("window_end", [0.30, 0.52, 0.51])
    assert settled(ds).values.tolist() == [False, True, True]
