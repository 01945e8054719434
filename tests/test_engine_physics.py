"""The engine against results known without it: growth law, relaxation, division,
periodic images, mobilities."""

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, Polygon

from engine_helpers import advance, arrays_for, forces, state
from proliferate.engine import dynamics as D
from proliferate.engine.rng import growth_rate, uniform01
from proliferate.engine.simulation import Run
from proliferate.io import read_trajectory
from proliferate.shapes import (
    ellipse_polar_moment, rod_area, rod_corner_radius, rod_polar_moment, width_from_aspect,
)

LAMBDA = 0.6836  # solves 2 E[exp(-Lambda/gamma)] = 1 for gamma ~ U[3/4, 5/4]


def test_lambda_constant_is_what_the_division_law_implies():
    from scipy.integrate import quad
    from scipy.optimize import brentq

    f = lambda lam: 2 * quad(lambda g: np.exp(-lam / g) / 0.5, 0.75, 1.25)[0] - 1
    assert brentq(f, 0.1, 2.0) == pytest.approx(LAMBDA, abs=5e-5)


def test_counter_based_growth_rates():
    rates = np.array([growth_rate(7, i, 0.75, 1.25) for i in range(20000)])
    assert rates.min() >= 0.75 and rates.max() < 1.25
    assert rates.mean() == pytest.approx(1.0, abs=0.005)
    assert np.allclose(np.histogram(rates, 10, (0.75, 1.25))[0] / 2000, 1, atol=0.08)
    assert growth_rate(7, 5, 0.75, 1.25) == growth_rate(7, 5, 0.75, 1.25)
    assert uniform01(7, 5, 1) != uniform01(8, 5, 1)


def test_free_colony_grows_exponentially_and_mean_g(tmp_path):
    """Dilute start in a large disk: N ~ exp(Lambda t) and <g> -> 0.4414."""
    cfg = dict(shape="rod", aspect=3.0, geometry="disk", disk_radius=60.0, n_initial=64,
               seed_radius=45.0, t_end=5.0, snapshot_interval=0.25, seed=3)
    out = str(tmp_path / "free.nc")
    Run(cfg, out).run()
    t = read_trajectory(out)
    sel = t.time >= 2.5
    slope = np.polyfit(t.time[sel], np.log(t.n_particles[sel]), 1)[0]
    assert slope == pytest.approx(LAMBDA, rel=0.03)
    g = np.concatenate([f["g"] for f in t.frames[-4:]])
    assert g.mean() == pytest.approx(0.4414, abs=0.02)
    assert t.attrs["n_removed"] == 0


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_two_overlapping_particles_relax_apart_along_the_normal(shape):
    cfg, ip, fp = arrays_for(dict(shape=shape, aspect=3.0, geometry="disk", disk_radius=20.0,
                                  growth_rate_min=1e-9, growth_rate_max=2e-9))
    W = fp[D.F_WIDTH]
    # side by side, parallel, overlapping by 10% of W (an offset along the axis would
    # put the force off the centres and rightly rotate them)
    st = state([0.0, 0.0], [0.0, 0.9 * W], [0.0, 0.0], [0.5, 0.5])
    f0 = forces(st, ip, fp)
    assert f0["fy"][0] < 0 < f0["fy"][1]
    assert f0["fx"][0] == pytest.approx(0, abs=1e-9 * abs(f0["fy"][0]))
    assert f0["fy"][0] == -f0["fy"][1] and f0["fx"][0] == -f0["fx"][1]  # exactly
    status, t, counters, _ = advance(st, 0.2, ip, fp)
    assert status == D.OK and t == 0.2
    gap = st["y"][1] - st["y"][0]
    assert gap > 0.97 * W  # relaxed to (near) contact
    assert abs(st["x"][1] - st["x"][0]) < 1e-9 * W  # moved along the normal only
    assert abs(st["th"][0]) < 1e-6 and abs(st["th"][1]) < 1e-6  # no spurious rotation


@pytest.mark.parametrize("shape,a_d", [("rod", 4.0), ("rod", 0.75), ("ellipse", 2.5), ("ellipse", 0.6)])
def test_division_places_daughters_and_conserves_area(shape, a_d):
    cfg, ip, fp = arrays_for(dict(shape=shape, aspect=a_d, geometry="disk", disk_radius=20.0))
    W = fp[D.F_WIDTH]
    rc = fp[D.F_RC]
    theta = 0.7
    st = state([1.0], [2.0], [theta], [1.0 - 1e-9])
    L_div = a_d * W
    status, t, counters, _ = advance(st, 1e-6, ip, fp)
    assert status == D.OK and st["n"] == 2 and counters[D.C_DIVISIONS] == 1
    n = np.array([np.cos(theta), np.sin(theta)])
    pos = np.stack([st["x"][:2], st["y"][:2]], axis=1)
    assert np.allclose(pos[0], [1, 2] + L_div / 4 * n, atol=1e-6)
    assert np.allclose(pos[1], [1, 2] - L_div / 4 * n, atol=1e-6)
    assert np.all(st["th"][:2] == theta) and np.all(st["g"][:2] == 0.0)
    assert sorted(st["ids"][:2]) == [100, 101]  # fresh ids
    if shape == "rod":
        area = lambda L: rod_area(L, W, rc)
        loss = (4 - np.pi) * rc**2
    else:
        area = lambda L: np.pi * L * W / 4
        loss = 0.0
    assert 2 * area(L_div / 2) == pytest.approx(area(L_div) - loss, rel=1e-12)
    # the daughters touch without overlapping: no force
    f = forces(st, ip, fp)
    assert np.abs(f["fx"]).max() < 1e-6 and np.abs(f["fy"]).max() < 1e-6


def test_periodic_images_interact_across_the_channel_side():
    cfg, ip, fp = arrays_for(dict(shape="rod", aspect=2.0, geometry="channel", channel_width=12.0))
    W = fp[D.F_WIDTH]
    half = 6.0
    # rods pointing along y, overlapping through the side x = +-6
    a = state([half - 0.45 * W, -half + 0.45 * W], [0.0, 0.3], [np.pi / 2, np.pi / 2], [0.3, 0.6])
    b = state([-0.45 * W, 0.45 * W], [0.0, 0.3], [np.pi / 2, np.pi / 2], [0.3, 0.6])
    fa, fb = forces(a, ip, fp), forces(b, ip, fp)
    assert fa["fx"][0] < 0 < fa["fx"][1]  # pushed apart through the boundary
    for key in ("fx", "fy", "tau", "sxx", "syy", "sxy"):
        assert np.allclose(fa[key], fb[key], rtol=1e-9, atol=1e-12), key


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_hard_walls_push_back(shape):
    cfg, ip, fp = arrays_for(dict(shape=shape, aspect=2.0, geometry="channel", channel_width=12.0,
                                  channel_walls=True))
    W = fp[D.F_WIDTH]
    st = state([6.0 - 0.4 * W, -6.0 + 0.4 * W, 0.0], [0.0, 3.0, -3.0], [np.pi / 2, 0.3, 0.0], [0.5, 0.5, 0.5])
    f = forces(st, ip, fp)
    assert f["fx"][0] < 0 < f["fx"][1] and f["fx"][2] == 0.0
    # a particle standing straight against the wall feels no torque
    assert abs(f["tau"][0]) < 1e-9 * abs(f["fx"][0])


def _relaxed_positions(integrator, dt, shape, t_end):
    cfg, ip, fp = arrays_for(dict(shape=shape, aspect=3.0, geometry="disk", disk_radius=20.0,
                                  growth_rate_min=1e-9, growth_rate_max=2e-9, integrator=integrator,
                                  step_control="fixed", dt_fixed=dt, rod_stiffness=2e4, ellipse_stiffness=200.0))
    W = fp[D.F_WIDTH]
    st = state([0.0, 0.3, -0.8], [0.0, 0.7 * W, 0.4], [0.0, 0.2, 1.2], [0.5, 0.3, 0.7])
    status, t, counters, _ = advance(st, t_end, ip, fp)
    assert status == D.OK
    return np.concatenate([st["x"][:3], st["y"][:3], st["th"][:3]]), counters[D.C_CONTACTS]


# The chord law (F ~ sqrt(depth)) lets a contact open in finite time, a kink in the
# trajectory that costs every integrator its order; rods (F ~ depth^1.5) relax
# smoothly, but contacts that open or close within the window still blur the order.
# So the window is short enough for every contact to stay as it is (checked).
@pytest.mark.parametrize("shape,t_end,dts", [("rod", 4e-4, (2e-5, 1e-5)), ("ellipse", 4e-4, (2e-5, 1e-5))])
def test_euler_is_first_and_heun_second_order(shape, t_end, dts):
    ref, _ = _relaxed_positions("heun", dts[1] / 100, shape, t_end)
    err = {}
    for k in ("euler", "heun"):
        err[k] = []
        for dt in dts:
            pos, contacts = _relaxed_positions(k, dt, shape, t_end)
            assert contacts % round(t_end / dt) == 0  # same number of contacts every step
            err[k].append(np.abs(pos - ref).max())
    assert err["euler"][0] / err["euler"][1] == pytest.approx(2.0, rel=0.25)
    assert err["heun"][0] / err["heun"][1] == pytest.approx(4.0, rel=0.3)
    assert err["heun"][1] < err["euler"][1]


def test_mobilities_match_polygon_moments():
    for a_d in (0.3, 0.8, 1.5, 3.0, 6.0):
        W = width_from_aspect(a_d)
        rc = rod_corner_radius(a_d, W)
        for g in (0.0, 0.5, 1.0):
            L = (1 + g) * a_d * W / 2
            hx, hy = max(L / 2 - rc, 0), max(W / 2 - rc, 0)
            frame = Polygon([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]) if hx > 0 and hy > 0 else (
                shapely.LineString([(-hx, -hy), (hx, hy)]) if hx + hy > 0 else Point(0, 0))
            poly = frame.buffer(rc, quad_segs=512)
            assert rod_area(L, W, rc) == pytest.approx(poly.area, rel=1e-5)
            # polar moment by triangulating from the centre: J = sum over edges
            xy = np.asarray(poly.exterior.coords)
            x0, y0, x1, y1 = xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1]
            cr = x0 * y1 - x1 * y0
            J = abs(np.sum(cr * (x0**2 + x0 * x1 + x1**2 + y0**2 + y0 * y1 + y1**2))) / 12  # either orientation
            assert rod_polar_moment(L, W, rc) == pytest.approx(J, rel=1e-5)
    a, b = 0.8, 0.3  # ellipse J = A (a^2 + b^2) / 4 = pi a b (a^2 + b^2) / 4
    assert ellipse_polar_moment(2 * a, 2 * b) == pytest.approx(np.pi * a * b * (a * a + b * b) / 4)
