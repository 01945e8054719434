"""The free colony: no boundary, a cell grid that follows the particles."""

import numpy as np
import pytest

from engine_helpers import forces, model_for, state
from proliferate.contacts import ellipse_contact_force, rod_contact_force
from proliferate.engine.neighbours import grid_around
from proliferate.engine.simulation import Run
from proliferate.io import read_trajectory
from proliferate.studies import disk, packing


def _brute_force(shape, st, model):
    """Net force and torque from every pair through the public contact API (no cell list)."""
    n = st["n"]
    W, rc, k = model.width, model.rc, model.stiffness
    L = (1 + st["g"][:n]) * model.a_d * W / 2
    p = [(st["x"][i], st["y"][i], st["th"][i], L[i], W) + ((rc,) if shape == "rod" else ()) for i in range(n)]
    f = np.zeros((n, 2))
    tau = np.zeros(n)
    for i in range(n):
        for j in range(i + 1, n):
            if shape == "rod":
                fij, ti, tj, _c, _h = rod_contact_force(p[i], p[j], k)
            else:
                fij, ti, tj, _c, _h, _kind = ellipse_contact_force(p[i], p[j], k)
            f[i] += fij
            f[j] -= fij
            tau[i] += ti
            tau[j] += tj
    return f, tau


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_colony_forces_are_the_pair_sums_wherever_the_particles_are(shape):
    """Three clumps of touching particles far apart (one 400 away): the grown grid finds
    every contact the all-pairs sum through the contact API finds."""
    rng = np.random.default_rng(4)
    cfg, model, grid = model_for(dict(shape=shape, aspect=2.0, geometry="colony"))
    W = model.width
    xs, ys = [], []
    for cx, cy in ((0.0, 0.0), (30.0, -12.0), (400.0, 250.0)):
        xs += list(cx + rng.uniform(-1.5, 1.5, 12) * W)
        ys += list(cy + rng.uniform(-1.5, 1.5, 12) * W)
    n = len(xs)
    st = state(xs, ys, rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 1, n), cap=2 * n + 2)
    got = forces(st, model, grid)
    f, tau = _brute_force(shape, st, model)
    scale = np.abs(f).max()
    assert scale > 0  # the clumps touch
    assert np.allclose(got["fx"], f[:, 0], rtol=0, atol=1e-11 * scale)
    assert np.allclose(got["fy"], f[:, 1], rtol=0, atol=1e-11 * scale)
    assert np.allclose(got["tau"], tau, rtol=0, atol=1e-11 * scale * W * model.a_d)


def test_the_grown_grid_stays_the_size_of_the_colony():
    cell = 2.0
    x = np.array([0.0, 1.0, 3.0, 5.0])
    y = np.array([0.0, 2.0, 1.0, 4.0])
    x0, y0, c, nx, ny = grid_around(4, x, y, cell)
    assert c == cell and x0 <= 0.0 and y0 <= 0.0 and x0 + nx * c > 5.0 and y0 + ny * c > 4.0
    assert nx * ny <= 16
    # a stray particle 1e9 away: wider cells, not 1e17 cells
    x[3] = 1e9
    x0, y0, c, nx, ny = grid_around(4, x, y, cell)
    assert c >= cell and nx * ny <= 4 * 4 + 64 + nx + ny and x0 + nx * c > 1e9
    x[2] = np.nan  # a blown-up particle: still a bounded grid (the step then stops on it)
    x0, y0, c, nx, ny = grid_around(4, x, y, cell)
    assert np.isfinite([x0, y0, c]).all() and nx * ny <= 4 * 4 + 64 + nx + ny


@pytest.fixture(scope="module")
def colony_run(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("colony") / "colony.nc")
    Run(dict(shape="rod", aspect=3.0, geometry="colony", n_initial=1, t_end=5.0, seed=2, progress_interval=1e9), out).run()
    return read_trajectory(out, require_complete=True)


def test_a_colony_keeps_every_particle(colony_run):
    a = colony_run.attrs
    assert colony_run.complete and int(a["n_removed"]) == 0
    assert colony_run.n_particles[-1] == 1 + int(a["n_divisions"]) > 10
    assert int(a["n_wall_contacts"]) == 0


def test_a_colony_is_analysed_radially_over_its_own_extent(colony_run):
    ds = disk.study(colony_run, t_min=4.0)
    f = colony_run.frames[-1]
    R = np.sqrt(np.max(f["x"].astype(float) ** 2 + f["y"].astype(float) ** 2))
    assert float(ds["r"].max()) <= 0.6 * R + 0.5 and np.isfinite(float(ds["xi_global"]))
    ps = packing.study(colony_run, t_min=4.0, box=2.0)  # boxes inside the colony's radius
    assert ps.attrs["n_boxes"] > 0


def test_bench_colony_times_each_size_from_one_cell(tmp_path, capsys):
    """The benchmark users compare with CellModeller: one founder, the first slice at
    which each size is reached, a trace that only grows, the same colony for a variant
    that changes nothing, and a chart; a malformed variant names what it expects."""
    import json

    from proliferate.bench_colony import grow, colony_config
    from proliferate.cli import main

    out, png = tmp_path / "colony.json", tmp_path / "colony.png"
    assert main(["bench-colony", "--sizes", "4", "16", "--threads", "1", "--variant", "",
                 "--variant", "rod_contact_point=closest", "--out", str(out), "--chart", str(png),
                 "--markdown", str(tmp_path / "colony.md")]) == 0
    res = json.loads(out.read_text())
    a, b = res["variants"]
    assert a["trace"][0]["n"] == 1 and not a["stopped"]
    for v in (a, b):
        n = [p["n"] for p in v["trace"]]
        assert n == sorted(n) and n[-1] >= 16
        assert v["reached"]["4"]["n"] >= 4 and v["reached"]["16"]["t"] > v["reached"]["4"]["t"]
        # the largest overlap of a colony of 16 rods: in contact, far below max_overlap
        assert 0.0 < v["reached"]["16"]["largest_contact_W"] < 0.1
    assert [p["n"] for p in a["trace"]] == [p["n"] for p in b["trace"]]  # closest is the default
    assert png.stat().st_size > 1000
    md = (tmp_path / "colony.md").read_text()
    assert "| rod_contact_point=closest | " in md and "178 s (153-196 s)" not in md  # 10^4 not a column here
    assert "W)" in md  # the largest contact at each size
    assert "16 cells" in capsys.readouterr().out
    assert main(["bench-colony", "--variant", "integrator"]) == 2
    assert "bench-colony --variant expects key=value" in capsys.readouterr().err
    # a wall limit stops a variant and says so
    res = grow(colony_config(4.0, {}, 64, 1), [64], wall_limit=0.0)
    assert res["stopped"].startswith("wall limit 0 s reached")
