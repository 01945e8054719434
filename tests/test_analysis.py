"""Analysis functions against answers known in advance and naive all-pairs versions."""

import numpy as np
import pytest
from scipy.special import j0

from engine_helpers import model_for, forces, state
from proliferate.analysis import (
    box_packing, channel_centre_stress, channel_flow, channel_order, damped_oscillation,
    fit_damped_oscillation, folded_angle_deg, local_velocity_frame, local_velocity_statistics,
    binned_tail_statistics, neighbourhood_sketch, order_binned_sums,
    nematic_tensor, orientation_correlation, pairs_within, particle_areas, radial_flow,
    region_stress, scalar_order, stress_profile, touching_pairs, viscous_flux,
)
import shapely
import shapely.affinity
from shapely.geometry import LineString, Point, Polygon
from proliferate.domains import domain
from proliferate.engine import dynamics as D


def test_perfect_alignment_and_random_angles():
    assert channel_order(np.zeros(10), np.full(10, np.pi / 2), band=1) == pytest.approx(1.0)
    assert channel_order(np.zeros(10), np.zeros(10), band=1) == pytest.approx(-1.0)
    assert scalar_order(np.full(7, 0.3)) == pytest.approx(1.0)
    assert np.allclose(nematic_tensor([0.0, np.pi]), [[1, 0], [0, -1]])
    rng = np.random.default_rng(0)
    N = 200
    xi2 = [scalar_order(rng.uniform(0, 2 * np.pi, N)) ** 2 for _ in range(2000)]
    assert np.mean(xi2) * N == pytest.approx(1.0, rel=0.06)  # E[xi^2] = 1/N exactly


def _naive_correlation(x, y, theta, edges, period=None):
    sums = np.zeros(len(edges) - 1)
    cnt = np.zeros(len(edges) - 1)
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            dx = x[j] - x[i]
            if period:
                dx -= period * np.round(dx / period)
            d = np.hypot(dx, y[j] - y[i])
            k = np.searchsorted(edges, d, side="right") - 1
            if 0 <= k < len(edges) - 1:
                sums[k] += np.cos(2 * (theta[i] - theta[j]))
                cnt[k] += 1
    with np.errstate(invalid="ignore"):
        return np.where(cnt > 0, sums / np.maximum(cnt, 1), np.nan), cnt


@pytest.mark.parametrize("period", [None, 20.0, 9.0])
def test_correlation_matches_naive_all_pairs(period):
    rng = np.random.default_rng(1)
    n = 300
    x = rng.uniform(-10, 10, n) if period is None else rng.uniform(-period / 2, period / 2, n)
    y = rng.uniform(-10, 10, n)
    th = rng.uniform(0, np.pi, n)
    edges = np.linspace(0, 4.0, 9)
    c, cnt = orientation_correlation(x, y, th, edges, period_x=period)
    cn, cntn = _naive_correlation(x, y, th, edges, period)
    assert np.array_equal(cnt, cntn)
    assert np.allclose(c, cn, equal_nan=True, atol=1e-12)


def test_rotating_director_gives_the_bessel_correlation():
    """phi(x) = q x: c(r) = <cos(2 q r cos a)>_a = J0(2 q r) for isotropic pair directions."""
    rng = np.random.default_rng(2)
    P, Ly, n = 40.0, 400.0, 8000
    q = np.pi * 4 / P  # periodic director field
    x = rng.uniform(-P / 2, P / 2, n)
    y = rng.uniform(-Ly / 2, Ly / 2, n)
    edges = np.linspace(0.25, 6.0, 24)
    c, cnt = orientation_correlation(x, y, q * x, edges, period_x=P)
    r = 0.5 * (edges[1:] + edges[:-1])
    # bin average of J0 over the annulus (weight r)
    rr = np.linspace(edges[0], edges[-1], 2301)
    expect = [np.average(j0(2 * q * rr[(rr >= a) & (rr < b)]), weights=rr[(rr >= a) & (rr < b)])
              for a, b in zip(edges[:-1], edges[1:])]
    assert np.allclose(c, expect, atol=0.03)


@pytest.mark.parametrize("a,omega,mu", [(0.9, 0.6, 0.35), (0.7, 0.25, 1.0), (1.0, 1.2, 0.8)])
def test_damped_oscillation_is_fitted_back_within_errors(a, omega, mu):
    rng = np.random.default_rng(3)
    r = np.linspace(0.5, 25, 60)
    c = damped_oscillation(r, a, omega, mu) + rng.normal(0, 0.01, r.size)
    fit = fit_damped_oscillation(r, c)
    for key, true in (("a", a), ("omega", omega), ("mu", mu)):
        assert abs(fit[key] - true) <= 4 * fit[f"{key}_err"] + 0.01 * abs(true), (key, fit)
    assert 0 < fit["mu"] <= 1


def test_fit_flags_a_correlation_dying_within_the_first_bin():
    """Seen at a_d = 2: c = 0.9 in the first bin, noise after. The model can only follow
    it with a short decay and an amplitude extrapolated far above 1; the fit says so."""
    rng = np.random.default_rng(12)
    r = np.arange(0.75, 9.0, 0.5)
    c = np.where(r < 1.0, 0.9, rng.normal(0, 0.03, r.size))
    fit = fit_damped_oscillation(r, c)
    assert not fit["resolved"] and 1.0 / (fit["omega"] * fit["mu"]) < 0.5
    assert fit_damped_oscillation(r, damped_oscillation(r, 0.8, 0.3, 1.0))["resolved"]


def test_fit_ignores_empty_bins_and_needs_data():
    r = np.linspace(0.5, 10, 20)
    c = damped_oscillation(r, 0.8, 0.5, 1.0)
    c[[3, 7]] = np.nan
    assert fit_damped_oscillation(r, c)["mu"] == pytest.approx(1.0, abs=1e-3)
    with pytest.raises(ValueError, match="four"):
        fit_damped_oscillation(r[:3], c[:3])


def test_radial_and_channel_flow_of_exact_fields():
    rng = np.random.default_rng(4)
    m = rng.uniform(-10, 10, (500, 2))
    a, tau = 0.34, 0.2
    x0, x1 = m - a * m * tau / 2, m + a * m * tau / 2
    drvr, vdev = radial_flow(x0[:, 0], x0[:, 1], x1[:, 0], x1[:, 1], tau)
    assert drvr == pytest.approx(a, rel=1e-12) and vdev == pytest.approx(0.0, abs=1e-12)
    y0 = rng.uniform(-15, 15, 300)
    lam = 0.6836
    y1 = y0 * np.exp(lam * tau)
    slope = channel_flow(y0, y1, tau)
    assert slope == pytest.approx(2 / tau * np.tanh(lam * tau / 2), rel=1e-9)  # exact for the exponential flow


def _rigid_fit_naive(xn, yn, vxn, vyn):
    """U and Omega by lstsq on v_j = U + Omega z x (r_j - r_c)."""
    cx, cy = xn.mean(), yn.mean()
    A = np.zeros((2 * len(xn), 3))
    A[0::2, 0] = 1
    A[1::2, 1] = 1
    A[0::2, 2] = -(yn - cy)
    A[1::2, 2] = xn - cx
    b = np.empty(2 * len(xn))
    b[0::2], b[1::2] = vxn, vyn
    sol = np.linalg.lstsq(A, b, rcond=None)[0]
    return sol, cx, cy


def test_local_velocity_matches_naive_least_squares_and_rigid_motion_is_zero():
    rng = np.random.default_rng(5)
    n, k = 200, 20
    x, y = rng.uniform(0, 12, n), rng.uniform(0, 12, n)
    th = rng.normal(0.3, 0.3, n)
    vx, vy = rng.normal(size=n), rng.normal(size=n)
    vp, vq, order = local_velocity_frame(x, y, vx, vy, th, k=k)
    for i in rng.choice(n, 15, replace=False):
        d = np.hypot(x - x[i], y - y[i])
        nb = np.argsort(d, kind="stable")[1:k + 1]
        (ux, uy, om), cx, cy = _rigid_fit_naive(x[nb], y[nb], vx[nb], vy[nb])
        rel = np.array([vx[i] - ux + om * (y[i] - cy), vy[i] - uy - om * (x[i] - cx)])
        phi = 0.5 * np.arctan2(np.sin(2 * th[nb]).mean(), np.cos(2 * th[nb]).mean())
        nvec = np.array([np.cos(phi), np.sin(phi)])
        assert vp[i] == pytest.approx(rel @ nvec, abs=1e-10)
        assert vq[i] == pytest.approx(rel @ np.array([-nvec[1], nvec[0]]), abs=1e-10)
        assert order[i] == pytest.approx(scalar_order(th[nb]), abs=1e-12)
    # any rigid motion: zero relative velocity
    U, Om = np.array([0.7, -1.3]), 0.45
    rvx, rvy = U[0] - Om * y, U[1] + Om * x
    vp, vq, _ = local_velocity_frame(x, y, rvx, rvy, th, k=k)
    assert np.abs(vp).max() < 1e-10 and np.abs(vq).max() < 1e-10
    # the same through a periodic side
    vp, vq, _ = local_velocity_frame(np.mod(x, 10.0), y, U[0] + 0 * x, U[1] + Om * 0 * x, th, k=k, period_x=10.0)
    assert np.abs(vp).max() < 1e-10 and np.abs(vq).max() < 1e-10


def test_uniform_extension_gives_the_ratio_of_its_rates():
    """v = e_par (r.n) n + e_perp (r.n_perp) n_perp: sqrt(<v_par^2>/<v_perp^2>) -> e_par/e_perp
    (the rigid fit's spurious rotation is O(1/sqrt(k)); k = 60 keeps it below 1%)."""
    rng = np.random.default_rng(6)
    n = 6000
    x, y = rng.uniform(0, 80, n), rng.uniform(0, 80, n)
    t0 = 0.4
    nv = np.array([np.cos(t0), np.sin(t0)])
    pv = np.array([-nv[1], nv[0]])
    e_par, e_perp = 1.0, 0.4
    rn, rp = x * nv[0] + y * nv[1], x * pv[0] + y * pv[1]
    vx = e_par * rn * nv[0] + e_perp * rp * pv[0]
    vy = e_par * rn * nv[1] + e_perp * rp * pv[1]
    vp, vq, order = local_velocity_frame(x, y, vx, vy, np.full(n, t0), k=60)
    inner = (x > 10) & (x < 70) & (y > 10) & (y < 70)
    ratio = np.sqrt(np.mean(vp[inner] ** 2) / np.mean(vq[inner] ** 2))
    assert ratio == pytest.approx(e_par / e_perp, rel=0.03)
    stats = local_velocity_statistics(vp, vq, order, a_e=1.5)
    assert stats["top1"]["n"] == 60 and stats["low10"]["n"] == 600


def test_viscous_flux_takes_the_smaller_rescaled_component():
    """Values where the two branches differ, each way round: min, not max or either one."""
    # sqrt(4 / 0.5) = 2.83 against sqrt(1 * 0.5) = 0.71: the across branch
    assert viscous_flux(4.0, 1.0, 0.5) == pytest.approx(np.sqrt(0.5), rel=1e-15)
    # sqrt(1 / 4) = 0.5 against sqrt(9 * 4) = 6: the along branch
    assert viscous_flux(1.0, 9.0, 4.0) == pytest.approx(0.5, rel=1e-15)


def test_binned_tails_match_the_exact_tails_of_the_samples():
    """Order-binned sums give the low-10% / top-1% statistics of the raw samples; pooling
    the sums of two halves equals binning the whole."""
    rng = np.random.default_rng(8)
    n = 50_000
    order = rng.beta(4, 1.5, n)
    v_par = rng.normal(size=n) * (1 + 2 * order)  # tails differ from the bulk
    v_perp = rng.normal(size=n) * (2 - order)
    exact = local_velocity_statistics(v_par, v_perp, order, a_e=1.3)
    halves = [order_binned_sums(v_par[s], v_perp[s], order[s]) for s in (slice(0, n // 2), slice(n // 2, n))]
    pooled = {k: halves[0][k] + halves[1][k] for k in halves[0]}
    whole = order_binned_sums(v_par, v_perp, order)
    for k in whole:
        np.testing.assert_allclose(pooled[k], whole[k], rtol=1e-12, atol=1e-12)
    binned = binned_tail_statistics(pooled, a_e=1.3)
    ranked = np.argsort(order, kind="stable")
    tails = {"low10": ranked[: n // 10], "top1": ranked[-n // 100:]}
    for subset, sel in tails.items():
        assert binned[subset]["n"] == pytest.approx(exact[subset]["n"], abs=1e-6)
        # only the boundary bin is shared: the difference must be a small part of the
        # tail mean's own sampling error (bins of width 5e-4 in order)
        for key, v in (("v_par_sq", v_par), ("v_perp_sq", v_perp)):
            sampling_error = np.std(v[sel] ** 2) / np.sqrt(len(sel))
            assert abs(binned[subset][key] - exact[subset][key]) < 0.25 * sampling_error, (subset, key)
        assert binned[subset]["local_order"] == pytest.approx(exact[subset]["local_order"], abs=5e-4)
    with pytest.raises(ValueError, match="no local-velocity samples"):
        binned_tail_statistics({k: 0 * v for k, v in whole.items()}, a_e=1.0)


def test_neighbourhood_sketch_is_in_the_director_frame_and_rigid_motion_vanishes():
    rng = np.random.default_rng(9)
    n, k = 300, 20
    x, y = rng.uniform(0, 15, n), rng.uniform(0, 15, n)
    th = np.where(np.hypot(x - 7, y - 7) < 3, 0.8, rng.uniform(0, np.pi, n))  # an ordered patch
    U, Om = np.array([0.3, 0.9]), -0.7
    sk = neighbourhood_sketch(x, y, U[0] - Om * y, U[1] + Om * x, th, np.full(n, 2.0), k=k)
    assert len(sk["x"]) == k + 1 and sk["x"][0] == 0 and sk["y"][0] == 0
    assert sk["local_order"] == pytest.approx(1.0)
    np.testing.assert_allclose(np.mod(sk["theta"] + np.pi / 2, np.pi) - np.pi / 2, 0.0, atol=1e-12)
    assert np.abs(sk["vx"]).max() < 1e-10 and np.abs(sk["vy"]).max() < 1e-10
    # an extension along the director: relative velocities as the naive least squares
    # gives them, rotated into the director frame
    nv = np.array([np.cos(0.8), np.sin(0.8)])
    s = (x - 7) * nv[0] + (y - 7) * nv[1]
    sk = neighbourhood_sketch(x, y, s * nv[0], s * nv[1], th, np.full(n, 2.0), k=k)
    c, sn = np.cos(0.8), np.sin(0.8)
    dx, dy = c * sk["x"] - sn * sk["y"], sn * sk["x"] + c * sk["y"]  # back to the lab frame
    wx, wy = (dx * nv[0] + dy * nv[1]) * nv[0], (dx * nv[0] + dy * nv[1]) * nv[1]
    (ux, uy, om), cx, cy = _rigid_fit_naive(dx[1:], dy[1:], wx[1:], wy[1:])
    rx, ry = wx - ux + om * (dy - cy), wy - uy - om * (dx - cx)
    np.testing.assert_allclose(sk["vx"], c * rx + sn * ry, atol=1e-10)
    np.testing.assert_allclose(sk["vy"], -sn * rx + c * ry, atol=1e-10)


def test_stress_of_two_particles_pressed_together():
    cfg, model, grid = model_for(dict(shape="rod", aspect=3.0, geometry="disk", disk_radius=20.0))
    W = model.width
    st = state([0.0, 0.0], [0.0, 0.9 * W], [0.0, 0.0], [0.5, 0.5])
    f = forces(st, model, grid)
    area = 7.0
    sxx, syy, sxy = region_stress(f["sxx"], f["syy"], f["sxy"], area)
    F = f["fy"][1]  # force on the upper particle (pushed up)
    assert F > 0
    assert syy == pytest.approx(-F * 0.9 * W / area, rel=1e-12)
    assert sxx == pytest.approx(0.0, abs=1e-12 * abs(syy))
    s = channel_centre_stress(np.array([0.0, 0.9 * W]), f["sxx"], f["syy"], f["sxy"], channel_width=7.0, band=1.0)
    assert s[1] == pytest.approx(syy * area / (7.0 * 2.0))  # both particles, band area 7 x 2
    px, py = stress_profile(np.array([0.0, 0.9 * W]), f["sxx"], f["syy"], 7.0, [-1.0, 0.0, 1.0])
    assert py.sum() * 7.0 == pytest.approx(syy * area)


def test_packing_of_a_known_lattice():
    corners = domain(dict(geometry="channel", channel_width=30.0, channel_length=47.0)).packing_boxes(15.0)
    assert len(corners) == 2 * 3
    a_d = 2.0
    g = np.full(4, 0.5)
    L = (1 + g) * a_d * np.sqrt(2 / a_d) / 2
    A = particle_areas(L, "ellipse", a_d)
    xs, ys = np.meshgrid(np.arange(-14.5, 15, 3.0), np.arange(-22.5, 22.6, 3.0))  # 10 x 16 grid
    x, y = xs.ravel(), ys.ravel()
    areas = np.full(x.size, A[0])
    th = np.where(np.arange(x.size) % 2 == 0, 0.0, np.pi / 2)
    phi, xi, count = box_packing(x, y, th, areas, corners)
    assert np.all(count == 25)  # 5 x 5 lattice sites per 15 x 15 box
    assert np.allclose(phi, 25 * A[0] / 225)
    # disk: one box centred on the origin; R = 30 holds it and its four neighbours
    dcorners = domain(dict(geometry="disk", disk_radius=30.0)).packing_boxes(15.0)
    assert sorted(map(tuple, dcorners)) == [(-22.5, -7.5), (-7.5, -22.5), (-7.5, -7.5), (-7.5, 7.5), (7.5, -7.5)]
    assert len(domain(dict(geometry="disk", disk_radius=15.0)).packing_boxes(15.0)) == 1  # the default disk: one box
    assert len(domain(dict(geometry="disk", disk_radius=10.0)).packing_boxes(15.0)) == 0


def _outline(x, y, th, L, shape, a_d, quad_segs=64):
    """The particle's outline as a shapely polygon: the buffered inner frame of a rod, a
    scaled circle for an ellipse; and the largest distance of the polygon from the
    true outline (inscribed, so the polygon lies inside)."""
    W = np.sqrt(2 / a_d)
    if shape == "rod":
        rc = min(1, a_d / 2) * W / 2
        hx, hy = max(L / 2 - rc, 0.0), max(W / 2 - rc, 0.0)
        c, s = np.cos(th), np.sin(th)
        corners = [(x + sx * hx * c - sy * hy * s, y + sx * hx * s + sy * hy * c) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        frame = Polygon(corners) if hx > 0 and hy > 0 else (LineString([corners[0], corners[2]]) if hx + hy > 0 else Point(x, y))
        return frame.buffer(rc, quad_segs=quad_segs), rc * (1 - np.cos(np.pi / 4 / quad_segs))
    circle = Point(0.0, 0.0).buffer(1.0, quad_segs=quad_segs)
    poly = shapely.affinity.rotate(shapely.affinity.scale(circle, L / 2, W / 2, origin=(0, 0)), th, origin=(0, 0), use_radians=True)
    return shapely.affinity.translate(poly, x, y), max(L, W) / 2 * (1 - np.cos(np.pi / 4 / quad_segs))


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_touching_pairs_match_polygon_outlines(shape):
    """Touching pairs against shapely polygons of the outlines, no contact kernel: every
    pair whose inscribed polygons overlap is found, and no pair whose polygons are apart
    by more than the polygon error is.  Pairs within that error either way are
    the only ones left undecided."""
    rng = np.random.default_rng(7)
    a_d = 2.5
    n = 150
    x, y = rng.uniform(0, 12, n), rng.uniform(0, 12, n)
    th = rng.uniform(0, np.pi, n)
    L = (1 + rng.uniform(0, 1, n)) * a_d * np.sqrt(2 / a_d) / 2
    i, j = touching_pairs(x, y, th, L, shape, a_d)
    got = {(min(a, b), max(a, b)) for a, b in zip(i, j)}
    polys = [_outline(x[k], y[k], th[k], L[k], shape, a_d) for k in range(n)]
    sure = undecided = 0
    for a in range(n):
        for b in range(a + 1, n):
            (pa, ea), (pb, eb) = polys[a], polys[b]
            band = ea + eb
            if pa.intersects(pb):  # inscribed polygons overlap: so do the outlines
                assert (a, b) in got, (a, b)
                sure += 1
            elif pa.distance(pb) > band:  # apart by more than the polygons' error
                assert (a, b) not in got, (a, b)
            else:
                undecided += 1
    assert sure > 20 and undecided < 0.1 * sure


def test_folded_angle():
    assert np.allclose(folded_angle_deg([0.1, 3.0, 1.0], [0.1 + np.pi, 0.0, 1.0 + np.pi / 2]), [0.0, np.degrees(np.pi - 3.0), 90.0])


def _brute_force_mu_interval(r, c):
    """Naive reference for mu's profile interval: on a grid of phi, (a, omega) refitted
    from several cold starts (no warm start, no root finder); the interval's ends are
    where the profile cost, interpolated linearly, crosses min + s2/2."""
    from scipy.optimize import least_squares

    f_scale = 0.1 * np.std(c)

    def cost_at(phi):
        best = np.inf
        for om0 in (0.05, 0.2, 0.8):
            res = least_squares(lambda q: q[0] * np.exp(-q[1] * np.cos(phi) * r) * np.cos(q[1] * r * np.sin(phi)) - c,
                                [1.0, om0], bounds=([-np.inf, 1e-12], [np.inf, np.inf]), loss="soft_l1", f_scale=f_scale)
            best = min(best, res.cost)
        return best

    phis = np.linspace(0.0, 1.4, 281)
    prof = np.array([cost_at(p) for p in phis])
    k = int(np.argmin(prof))
    level = prof[k] + prof[k] / max(len(r) - 3, 1)  # min + s2/2, s2 = 2 cost / dof

    def crossing(idx):
        for i0, i1 in zip(idx[:-1], idx[1:]):
            if prof[i1] > level:
                return phis[i0] + (level - prof[i0]) / (prof[i1] - prof[i0]) * (phis[i1] - phis[i0])
        return phis[idx[-1]]

    phi_lo = crossing(list(range(k, -1, -1))) if k > 0 else 0.0
    phi_hi = crossing(list(range(k, len(phis))))
    return np.cos(phi_hi), np.cos(phi_lo), k == 0 or prof[0] <= level


@pytest.mark.parametrize("case", ["interior", "overdamped"])
def test_mu_interval_equals_a_brute_force_profile(case):
    """An interior fit (mu = 0.6) and data the model can only reach at its bound: a sum
    of two decaying exponentials (overdamped, as the ellipses' c(r) looks), fitted at mu = 1."""
    rng = np.random.default_rng(5)
    r = np.linspace(0.5, 20, 40)
    clean = damped_oscillation(r, 0.7, 0.25, 0.6) if case == "interior" else 0.5 * np.exp(-0.15 * r) + 0.3 * np.exp(-r)
    c = clean + rng.normal(0, 0.01, r.size)
    fit = fit_damped_oscillation(r, c)
    low, high, at_bound = _brute_force_mu_interval(r, c)
    assert fit["mu_at_bound"] == at_bound == (case == "overdamped")
    assert fit["mu_low"] == pytest.approx(low, abs=2e-3)
    assert fit["mu_high"] == pytest.approx(high, abs=2e-3)
    assert fit["mu_low"] < fit["mu"] <= fit["mu_high"] <= 1.0
    if case == "overdamped":
        assert fit["mu"] == fit["mu_high"] == 1.0 and fit["mu_err"] == pytest.approx(1.0 - fit["mu_low"])


def test_mu_interval_at_the_bound_is_robust_to_rounding():
    """The curvature error of mu at its bound was rounding (1.5e-4 on one machine and
    5.6e-4 on another for the same run); the profile limit moves with the data, not with
    the last bits of it."""
    rng = np.random.default_rng(9)
    r = np.linspace(0.5, 20, 40)
    c = 0.5 * np.exp(-0.15 * r) + 0.3 * np.exp(-r) + rng.normal(0, 0.01, r.size)
    fit = fit_damped_oscillation(r, c)
    nudged = fit_damped_oscillation(r, c * (1.0 + 1e-12 * rng.normal(size=c.size)))
    assert fit["mu_at_bound"] and nudged["mu_at_bound"]
    assert 0.0 < fit["mu_err"] < 0.5
    assert nudged["mu_err"] == pytest.approx(fit["mu_err"], rel=1e-5)


def test_mu_interval_covers_the_truth_about_one_standard_error_of_the_time():
    """60 noisy copies of an interior case (mu = 0.6): a one-standard-error interval
    contains the truth in 68% of them; binomial spread of 60 draws about 6%."""
    rng = np.random.default_rng(7)
    r = np.linspace(0.5, 25, 60)
    hits = 0
    for _ in range(60):
        fit = fit_damped_oscillation(r, damped_oscillation(r, 0.7, 0.25, 0.6) + rng.normal(0, 0.01, r.size))
        hits += fit["mu_low"] <= 0.6 <= fit["mu_high"]
    assert 0.68 - 3 * 0.06 <= hits / 60 <= 0.68 + 3 * 0.06
