"""The engine against results known without it: growth law, relaxation, division,
periodic images, mobilities."""

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, Polygon

from engine_helpers import advance, model_for, forces, state
from proliferate.engine import dynamics as D
from proliferate.engine.rng import growth_rate, uniform01
from proliferate.engine.simulation import Run
from proliferate.io import read_trajectory
from proliferate.engine.model import C_CONTACTS, C_DIVISIONS, C_REMOVED
from proliferate.shapes import ellipse, rod, width_from_aspect

LAMBDA = 0.6836  # solves 2 E[exp(-Lambda/gamma)] = 1 for gamma ~ U[3/4, 5/4]


def test_lambda_constant_is_what_the_division_law_implies():
    from scipy.integrate import quad
    from scipy.optimize import brentq

    f = lambda lam: 2 * quad(lambda g: np.exp(-lam / g) / 0.5, 0.75, 1.25)[0] - 1
    assert brentq(f, 0.1, 2.0) == pytest.approx(LAMBDA, abs=5e-5)


@pytest.mark.parametrize("lo,hi,mean_g", [(0.75, 1.25, 0.4414), (0.75, 0.8, 0.4427), (0.5, 1.5, None)])
def test_growth_law_from_the_configured_bounds(lo, hi, mean_g):
    """Lambda and <g> from the rate bounds, against a direct 2D quadrature of the
    steady age distribution (weight exp(-Lambda g / gamma) / gamma), and against the
    values the paper and MODEL.md quote for [3/4, 5/4] and [3/4, 4/5]."""
    from scipy.integrate import dblquad, quad
    from scipy.optimize import brentq

    from proliferate.growth import mean_growth_progress, population_growth_rate

    lam = brentq(lambda L: 2 * quad(lambda gm: np.exp(-L / gm), lo, hi)[0] / (hi - lo) - 1, 0.01, 5)
    assert population_growth_rate(lo, hi) == pytest.approx(lam, rel=1e-9)
    w = lambda g, gm: np.exp(-lam * g / gm) / gm
    num = dblquad(lambda g, gm: g * w(g, gm), lo, hi, 0, 1)[0]
    den = dblquad(w, lo, hi, 0, 1)[0]
    assert mean_growth_progress(lo, hi) == pytest.approx(num / den, rel=1e-8)
    if mean_g is not None:
        assert mean_growth_progress(lo, hi) == pytest.approx(mean_g, abs=5e-5)
    if (lo, hi) == (0.75, 1.25):
        assert population_growth_rate(lo, hi) == pytest.approx(LAMBDA, abs=5e-5)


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
    cfg, model, grid = model_for(dict(shape=shape, aspect=3.0, geometry="disk", disk_radius=20.0,
                                  growth_rate_min=1e-9, growth_rate_max=2e-9))
    W = model.width
    # side by side, parallel, overlapping by 10% of W (an offset along the axis would
    # put the force off the centres and rightly rotate them)
    st = state([0.0, 0.0], [0.0, 0.9 * W], [0.0, 0.0], [0.5, 0.5])
    f0 = forces(st, model, grid)
    assert f0["fy"][0] < 0 < f0["fy"][1]
    assert f0["fx"][0] == pytest.approx(0, abs=1e-9 * abs(f0["fy"][0]))
    assert f0["fy"][0] == -f0["fy"][1] and f0["fx"][0] == -f0["fx"][1]  # exactly
    status, t, counters, _ = advance(st, 0.2, model, grid)
    assert status == D.OK and t == 0.2
    gap = st["y"][1] - st["y"][0]
    assert gap > 0.97 * W  # relaxed to (near) contact
    assert abs(st["x"][1] - st["x"][0]) < 1e-9 * W  # moved along the normal only
    assert abs(st["th"][0]) < 1e-6 and abs(st["th"][1]) < 1e-6  # no spurious rotation


def _outline_polygon(shape, x, y, theta, L, W, rc, segs=256):
    """Outline of one particle as a shapely polygon (independent of the engine)."""
    c, s = np.cos(theta), np.sin(theta)
    if shape == "rod":
        hx, hy = max(L / 2 - rc, 0), max(W / 2 - rc, 0)
        pts = [(x + sx * hx * c - sy * hy * s, y + sx * hx * s + sy * hy * c) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        frame = Polygon(pts) if hx > 0 and hy > 0 else (shapely.LineString([pts[0], pts[2]]) if hx + hy > 0 else Point(x, y))
        return frame.buffer(rc, quad_segs=segs)
    t = np.linspace(0, 2 * np.pi, 4 * segs, endpoint=False)
    u, v = L / 2 * np.cos(t), W / 2 * np.sin(t)
    return Polygon(np.column_stack([x + c * u - s * v, y + s * u + c * v]))


@pytest.mark.parametrize("shape,a_d", [("rod", 4.0), ("rod", 0.75), ("ellipse", 2.5), ("ellipse", 0.6)])
def test_division_places_daughters_inside_the_mother(shape, a_d):
    """The engine's daughters, drawn from its state as polygons: they tile the mother's
    outline except the corner roundings of the new ends (rods: (4 - pi) R_c^2 in all;
    ellipses: the two half-length ellipses have the mother's area but not its outline),
    never overlap each other, and carry fresh ids and g = 0."""
    cfg, model, grid = model_for(dict(shape=shape, aspect=a_d, geometry="disk", disk_radius=20.0))
    W = model.width
    rc = model.rc
    theta = 0.7
    st = state([1.0], [2.0], [theta], [1.0 - 1e-9])
    L_div = a_d * W
    mother = _outline_polygon(shape, 1.0, 2.0, theta, L_div, W, rc)
    status, t, counters, _ = advance(st, 1e-6, model, grid)
    assert status == D.OK and st["n"] == 2 and counters[C_DIVISIONS] == 1
    assert np.all(st["th"][:2] == theta) and np.all(st["g"][:2] == 0.0)
    assert sorted(st["ids"][:2]) == [100, 101]  # fresh ids
    L = (1 + st["g"][:2]) * a_d * W / 2
    d = [_outline_polygon(shape, st["x"][k], st["y"][k], st["th"][k], L[k], W, rc) for k in range(2)]
    assert d[0].intersection(d[1]).area < 1e-9  # they touch, not overlap
    union = d[0].union(d[1])
    if shape == "rod":
        assert union.difference(mother).area < 1e-6 * mother.area  # inside the mother
        assert mother.area - union.area == pytest.approx((4 - np.pi) * rc**2, rel=2e-3, abs=1e-7)
    else:
        assert union.area == pytest.approx(mother.area, rel=1e-4)
        assert mother.difference(union).area == pytest.approx(union.difference(mother).area, rel=1e-3)
    # the daughters touch without overlapping: no force
    f = forces(st, model, grid)
    assert np.abs(f["fx"]).max() < 1e-6 and np.abs(f["fy"]).max() < 1e-6


@pytest.mark.parametrize("geometry", ["channel", "disk"])
def test_particles_leaving_the_domain_are_removed_at_that_step_and_never_return(geometry):
    """Particles that do not grow, placed just inside the open boundary and pushed out
    slowly (soft contacts) by an overlapping neighbour: each is removed at the first step
    that ends with its centre outside, counted once, and its id never reappears."""
    extra = dict(channel_width=12.0, channel_length=10.0) if geometry == "channel" else dict(disk_radius=5.0)
    cfg, model, grid = model_for(dict(shape="rod", aspect=2.0, geometry=geometry, growth_rate_min=1e-9,
                                  growth_rate_max=2e-9, step_control="fixed", dt_fixed=1e-3, rod_stiffness=300.0,
                                  **extra))
    W = model.width
    edge = 5.0
    # three pairs overlapping along the outward direction; the outer one of each pair
    # is pushed across the boundary, the inner one inwards; one lone particle far inside
    xs, ys = [], []
    for k, phi in enumerate((0.3, 1.7, 4.0)):
        e = np.array([0.0, 1.0]) if geometry == "channel" else np.array([np.cos(phi), np.sin(phi)])
        base = (np.array([-4.0 + 4.0 * k, 0.0]) if geometry == "channel" else np.zeros(2))
        side = 1.0 if k % 2 == 0 else -1.0
        e = e * (side if geometry == "channel" else 1.0)
        outer = base + e * (edge - 0.05 * W)
        inner = outer - e * 0.7 * W
        for p in (outer, inner):
            xs.append(p[0])
            ys.append(p[1])
    xs.append(0.0)
    ys.append(0.0)
    n0 = len(xs)
    # growth axis across the push, so the push is a clean side-by-side Hertz contact
    ths = [np.arctan2(ys[i], xs[i]) + np.pi / 2 if geometry == "disk" else 0.0 for i in range(n0)]
    st = state(xs, ys, ths, [0.5] * n0, gammas=[1e-9] * n0)  # no growth, no division
    outer_ids = {0, 2, 4}
    seen_out = {}
    t = 0.0
    for step in range(3000):
        ids_before = set(st["ids"][: st["n"]].tolist())
        x_prev, y_prev = st["x"][: st["n"]].copy(), st["y"][: st["n"]].copy()
        status, t, counters, _ = advance(st, t + 1e-3, model, grid, t=t)
        assert status == D.OK
        ids_after = set(st["ids"][: st["n"]].tolist())
        assert ids_after <= ids_before  # nothing reappears, nothing new
        for i in ids_before - ids_after:
            seen_out[i] = step
        # everything still there has its centre inside
        x, y = st["x"][: st["n"]], st["y"][: st["n"]]
        inside = np.abs(y) <= edge if geometry == "channel" else np.hypot(x, y) <= edge
        assert inside.all()
        if len(seen_out) == 3:
            break
    assert set(seen_out) == outer_ids  # exactly the pushed-out particles
    assert min(seen_out.values()) > 2  # a gentle push: the crossing takes several steps
    assert st["n"] == n0 - 3


def test_removal_counter_counts_each_removed_particle_once():
    cfg, model, grid = model_for(dict(shape="ellipse", aspect=2.0, geometry="disk", disk_radius=3.0,
                                  growth_rate_min=1e-9, growth_rate_max=2e-9))
    # four particles already outside, two inside: one step removes the four
    st = state([3.5, -3.2, 0.0, 0.0, 0.5, -0.5], [0.0, 0.0, 3.1, -4.0, 0.0, 0.0], [0.0] * 6, [0.2] * 6)
    status, t, counters, _ = advance(st, 1e-4, model, grid)
    assert status == D.OK and st["n"] == 2 and counters[C_REMOVED] == 4
    assert sorted(st["ids"][:2]) == [4, 5]
    status, t, counters2, _ = advance(st, 2e-4, model, grid, t=t)
    assert counters2[C_REMOVED] == 0 and st["n"] == 2


def test_periodic_images_interact_across_the_channel_side():
    cfg, model, grid = model_for(dict(shape="rod", aspect=2.0, geometry="channel", channel_width=12.0))
    W = model.width
    half = 6.0
    # rods pointing along y, overlapping through the side x = +-6
    a = state([half - 0.45 * W, -half + 0.45 * W], [0.0, 0.3], [np.pi / 2, np.pi / 2], [0.3, 0.6])
    b = state([-0.45 * W, 0.45 * W], [0.0, 0.3], [np.pi / 2, np.pi / 2], [0.3, 0.6])
    fa, fb = forces(a, model, grid), forces(b, model, grid)
    assert fa["fx"][0] < 0 < fa["fx"][1]  # pushed apart through the boundary
    for key in ("fx", "fy", "tau", "sxx", "syy", "sxy"):
        assert np.allclose(fa[key], fb[key], rtol=1e-9, atol=1e-12), key


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_hard_walls_push_back(shape):
    cfg, model, grid = model_for(dict(shape=shape, aspect=2.0, geometry="channel", channel_width=12.0,
                                  channel_walls=True))
    W = model.width
    st = state([6.0 - 0.4 * W, -6.0 + 0.4 * W, 0.0], [0.0, 3.0, -3.0], [np.pi / 2, 0.3, 0.0], [0.5, 0.5, 0.5])
    f = forces(st, model, grid)
    assert f["fx"][0] < 0 < f["fx"][1] and f["fx"][2] == 0.0
    # a particle standing straight against the wall feels no torque
    assert abs(f["tau"][0]) < 1e-9 * abs(f["fx"][0])


def _relaxed_positions(integrator, dt, shape, t_end):
    cfg, model, grid = model_for(dict(shape=shape, aspect=3.0, geometry="disk", disk_radius=20.0,
                                  growth_rate_min=1e-9, growth_rate_max=2e-9, integrator=integrator,
                                  step_control="fixed", dt_fixed=dt, rod_stiffness=2e4, ellipse_stiffness=200.0,
                                  rod_contact_point="load_centroid"))
    W = model.width
    st = state([0.0, 0.3, -0.8], [0.0, 0.7 * W, 0.4], [0.0, 0.2, 1.2], [0.5, 0.3, 0.7])
    status, t, counters, _ = advance(st, t_end, model, grid)
    assert status == D.OK
    return np.concatenate([st["x"][:3], st["y"][:3], st["th"][:3]]), counters[C_CONTACTS]


# The chord law (F ~ sqrt(depth)) lets a contact open in finite time, a kink in the
# trajectory that costs every integrator its order; rods (F ~ depth^1.5) relax
# smoothly, but contacts that open or close within the window still blur the order.
# So the window is short enough for every contact to stay as it is (checked).  The rods'
# default closest-point rule makes the torque jump where a pair passes through parallel
# (docs/model.md), another kink (measured: Heun's error ratio 1.2 instead of 4); the order
# is the integrator's property, so it is measured on the smooth load-centroid rule.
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
        rc = rod.corner_radius(a_d, W)
        for g in (0.0, 0.5, 1.0):
            L = (1 + g) * a_d * W / 2
            hx, hy = max(L / 2 - rc, 0), max(W / 2 - rc, 0)
            frame = Polygon([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]) if hx > 0 and hy > 0 else (
                shapely.LineString([(-hx, -hy), (hx, hy)]) if hx + hy > 0 else Point(0, 0))
            poly = frame.buffer(rc, quad_segs=512)
            assert rod.area(L, W, rc) == pytest.approx(poly.area, rel=1e-5)
            # polar moment by triangulating from the centre: J = sum over edges
            xy = np.asarray(poly.exterior.coords)
            x0, y0, x1, y1 = xy[:-1, 0], xy[:-1, 1], xy[1:, 0], xy[1:, 1]
            cr = x0 * y1 - x1 * y0
            J = abs(np.sum(cr * (x0**2 + x0 * x1 + x1**2 + y0**2 + y0 * y1 + y1**2))) / 12  # either orientation
            assert rod.polar_moment(L, W, rc) == pytest.approx(J, rel=1e-5)
    a, b = 0.8, 0.3  # ellipse J = A (a^2 + b^2) / 4 = pi a b (a^2 + b^2) / 4
    assert ellipse.polar_moment(2 * a, 2 * b, 0.0) == pytest.approx(np.pi * a * b * (a * a + b * b) / 4)


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_hard_walls_let_no_particle_through(shape, tmp_path):
    """A walled channel filled and pressed for a while: no centre ever beyond a wall,
    and no outline deeper into a wall than MODEL.md's overlap criterion, 2% of W
    (measured here: 0.26% for rods, 0.13% for ellipses)."""
    out = str(tmp_path / "walls.nc")
    Run(dict(shape=shape, aspect=2.0, geometry="channel", channel_width=8.0, channel_length=10.0,
             channel_walls=True, t_end=3.0, seed=4), out).run()
    traj = read_trajectory(out)
    W = float(traj.attrs["width"])
    assert traj.complete and traj.attrs["n_wall_contacts"] > 0 and traj.n_particles[-1] > 20
    for f in traj.frames:
        assert np.all(np.abs(f["x"]) < 4.0)
        # the outline's reach across: rods' frame plus R_c, ellipses' support function
        c, s = np.abs(np.cos(f["theta"])), np.abs(np.sin(f["theta"]))
        if shape == "rod":
            rc = float(traj.attrs["corner_radius"])
            reach = (f["length"] / 2 - rc) * c + (W / 2 - rc) * s + rc
        else:
            reach = np.sqrt((f["length"] / 2 * c) ** 2 + (W / 2 * s) ** 2)
        assert np.all(np.abs(f["x"]) + reach - 4.0 < 0.02 * W)


def test_the_engine_applies_the_configured_rod_contact_rule():
    """A pressed, slightly tilted side-by-side pair: the engine's torques are those of
    the contact API under the run's rod_contact_point / rod_contact_smoothing, and the
    three rules give three different torques (so the keys reach the kernel)."""
    from proliferate.contacts import rod_contact_force

    torques = {}
    for r, k in (("closest", 0.0), ("closest", 0.2), ("load_centroid", 0.0)):
        cfg, model, grid = model_for(dict(shape="rod", aspect=4.0, geometry="channel",
                                          rod_contact_point=r, rod_contact_smoothing=k))
        W, g = model.width, 0.5
        L = (1 + g) * model.a_d * W / 2
        st = state([0.0, 0.3 * W], [0.0, 0.97 * W], [0.0, 2e-3], [g, g])
        got = forces(st, model, grid)
        f, t1, t2, _c, _h = rod_contact_force((0.0, 0.0, 0.0, L, W, model.rc),
                                              (0.3 * W, 0.97 * W, 2e-3, L, W, model.rc),
                                              model.stiffness, rule=r, smoothing=k)
        assert got["fx"][0] == pytest.approx(f[0], rel=1e-12) and got["fy"][0] == pytest.approx(f[1], rel=1e-12)
        assert got["tau"][0] == pytest.approx(t1, rel=1e-12) and got["tau"][1] == pytest.approx(t2, rel=1e-12)
        torques[(r, k)] = t1
    assert len({round(v, 9) for v in torques.values()}) == 3
    assert abs(torques[("closest", 0.2)]) < abs(torques[("closest", 0.0)])
