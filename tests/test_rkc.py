"""The Runge-Kutta-Chebyshev integrator (``integrator: rkc``): its stability polynomial
against numpy's Chebyshev polynomials, its stage count, its spectral-radius estimate
against the eigenvalues of the assembled Jacobian, first order against a fine explicit
reference, stability far past the Euler limit, failure (determinism and resume:
test_implicit.py, parametrized over both Python-stepped integrators)."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as sla
from numpy.polynomial import chebyshev as npcheb

from proliferate.engine import Engine, SimulationError
from proliferate.engine import dynamics as D
from proliferate.engine.chebyshev import chebyshev_step, stability_bound, stage_coefficients, stages_for, SAFETY
from proliferate.engine.jacobian import force_jacobian
from proliferate.engine.model import new_work
from proliferate.io import read_trajectory
from proliferate.engine.simulation import Run
from test_implicit import BASE, _advance, _cluster, _poses, _state


def _P(s, z, damping=0.05):
    """Stability polynomial from numpy's Chebyshev series, independently of the engine."""
    w0, w1, _b, _beta, _c = stage_coefficients(s, damping)
    Ts = npcheb.Chebyshev.basis(s)
    return Ts(w0 + w1 * z) / Ts(w0)


@pytest.mark.parametrize("damping", [0.05, 1.0, 2.0])
@pytest.mark.parametrize("s", [1, 2, 3, 5, 10, 40])
def test_the_stages_apply_the_damped_chebyshev_polynomial(s, damping):
    beta = stability_bound(s, damping)
    z = np.linspace(-beta, 0.0, 201)
    y = chebyshev_step(np.ones_like(z), z.copy(), 1.0, s, lambda v, c: z * v, damping)
    assert np.allclose(y, _P(s, z, damping), rtol=0, atol=1e-10)
    assert np.all(np.abs(y) <= 1.0 + 1e-12)  # stable on the whole interval
    h = 1e-5  # first order: P(z) = 1 + z + O(z^2)
    assert (_P(s, h, damping) - _P(s, -h, damping)) / (2 * h) == pytest.approx(1.0, rel=1e-6)
    if s >= 2:
        # where T_s oscillates (w0 + w1 z in [-1, 1]) a mode shrinks by at least 1/T_s(w0)
        # per step: the damping the rkc_damping key buys
        w0, w1 = stage_coefficients(s, damping)[:2]
        inside = np.abs(w0 + w1 * z) <= 1.0
        assert np.abs(y[inside]).max() <= 1.0 / npcheb.Chebyshev.basis(s)(w0) + 1e-12
    if s >= 2 and damping == 0.05:  # the interval grows like s^2 (Euler: 2)
        assert 1.8 * s * s < beta < 2.0 * s * s
    if s >= 5 and damping == 1.0:  # more damping, a shorter interval: 1.26 s^2
        assert 1.2 * s * s < beta < 1.3 * s * s


def test_the_stage_count_is_the_smallest_that_is_stable():
    for damping in (0.05, 1.0, 2.0):
        for dt_rho in (0.5, 3.0, 40.0, 1234.0):
            s = stages_for(dt_rho, 500, damping)
            assert stability_bound(s, damping) >= SAFETY * dt_rho
            assert s == 1 or stability_bound(s - 1, damping) < SAFETY * dt_rho
    assert stages_for(1e9, 7) == 7


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_the_spectral_radius_estimate_and_bound_against_the_assembled_jacobian(shape):
    """The power iteration from below, the Gershgorin bound of the retry from above."""
    cfg = dict(BASE, shape=shape, rod_contact_point="closest", integrator="rkc")
    eng = Engine(cfg)
    m = eng.model
    x, y, th, g = _cluster(shape, n=9, seed=2)
    n = len(x)
    w = new_work(n)
    D.particle_bodies(n, m, g, th, w)
    rows, cols, vals = force_jacobian(n, m, eng.grid, x, y, th, w)
    mob = np.concatenate([w.mut[:n], w.mut[:n], w.mur[:n]])
    A = sp.diags(mob) @ sp.coo_matrix((vals, (rows, cols)), shape=(3 * n, 3 * n)).tocsr()
    exact = np.abs(np.linalg.eigvals(A.toarray())).max()
    q = np.concatenate([x, y, th])
    stp = eng.stepper
    v0, _ = stp._velocity(n, q, g, w, np.zeros(8, dtype=np.int64))
    scale = np.concatenate([np.ones(2 * n), w.rb[:n]])
    est = stp.spectral_radius(n, q, g, w, v0, scale)
    # a power iteration stopped at 5% change approaches from below
    assert 0.8 * exact < est < 1.05 * exact, (est, exact)
    bound = stp.gershgorin_bound(n, q, g, w)
    assert exact <= bound < 4.0 * exact, (bound, exact)


def test_first_order_in_dt_against_a_fine_reference():
    """Eight growing rods (closest-point rule, the paper's), relaxed first, then 0.03
    time units with fixed steps 1.6e-3, 8e-4, 4e-4 (two to four stages) against Euler at
    1e-7: the error halves with the step, and it is below Euler's at the same step
    (first-order error constant 1/3 against Euler's 1/2; with all stages at the
    start-of-step lengths it was 8 times Euler's)."""
    x, y, th, g = _cluster("rod", n=8, seed=5)
    cfg = dict(BASE, shape="rod", rod_contact_point="closest")
    st, _ = _advance(dict(cfg, step_control="fixed", dt_fixed=1e-6), _state(x, y, th, g), 0.01)
    T = st.t + 0.03
    ref, _ = _advance(dict(cfg, step_control="fixed", dt_fixed=1e-7), st, T)
    errs = []
    for dt in (1.6e-3, 8e-4, 4e-4):
        s, eng = _advance(dict(cfg, integrator="rkc", step_control="fixed", dt_fixed=dt), st, T)
        assert eng.stepper.stage_count > eng.steps  # more than one stage per step
        errs.append(np.abs(_poses(s, 8) - _poses(ref, 8)).max())
    moved = np.abs(_poses(ref, 8) - _poses(st, 8)).max()
    assert moved > 1e-2 and errs[0] < 0.01 * moved
    ratios = [errs[0] / errs[1], errs[1] / errs[2]]
    assert all(1.7 < r < 2.3 for r in ratios), (errs, ratios)
    e, _ = _advance(dict(cfg, step_control="fixed", dt_fixed=4e-4), st, T)
    assert errs[2] < np.abs(_poses(e, 8) - _poses(ref, 8)).max()


def test_steps_far_past_the_euler_limit_stay_stable():
    """Ten growing ellipses, relaxed first: RKC at 50x the linear Euler limit 2/rho
    follows the fine reference.  (Euler itself survives 5x that limit here, with a
    larger error: the chord law's force grows only like the square root of the depth,
    so the linearly unstable modes saturate; that is why the explicit default works.)"""
    x, y, th, g = _cluster("ellipse", n=10, seed=7)
    cfg = dict(BASE, shape="ellipse", step_control="fixed")
    st, _ = _advance(dict(cfg, dt_fixed=1e-6), _state(x, y, th, g), 0.01)
    eng = Engine(dict(cfg, integrator="rkc"))
    n = st.n
    w = new_work(n)
    q = _poses(st, n)
    v0, _ = eng.stepper._velocity(n, q, st.g[:n], w, np.zeros(8, dtype=np.int64))
    rho = eng.stepper.spectral_radius(n, q, st.g[:n], w, v0, np.concatenate([np.ones(2 * n), w.rb[:n]]))
    dt_euler = 2.0 / rho
    T = st.t + 1000 * dt_euler
    ref, _ = _advance(dict(cfg, dt_fixed=0.05 * dt_euler), st, T)
    s, eng = _advance(dict(cfg, integrator="rkc", dt_fixed=50 * dt_euler), st, T)
    assert eng.stepper.stage_count / eng.steps >= 5  # it did need the stages
    moved = np.abs(_poses(ref, n) - _poses(st, n)).max()
    assert moved > 1e-3
    assert np.abs(_poses(s, n) - _poses(ref, n)).max() < 0.05 * moved


def test_a_step_that_needs_more_stages_than_allowed_stops_with_the_documented_error(tmp_path):
    cfg = dict(BASE, shape="rod", integrator="rkc", rkc_max_stages=1, step_control="fixed", dt_fixed=5e-3,
               t_end=4.0)  # the first contacts after the first divisions need more than one stage
    with pytest.raises(SimulationError, match="the rkc step needed more than rkc_max_stages stages.*raise rkc_max_stages"):
        Run(cfg, str(tmp_path / "a.nc")).run()


def test_the_spectral_radius_follows_the_divisions_of_a_small_colony():
    """A free colony from one smooth rod (rod_contact_smoothing 0.1) at a fixed RKC step
    of 5e-3: every division adds a touching pair at once, which in a colony of a few
    cells raises the spectral radius several-fold between two scheduled estimates.
    Renewed at every count change it grows on; kept until due (the old rule) it blew up
    at 8 cells (overlap 0.64 W at t = 1.87), and with a warm start blind to the new
    particles at 30 cells."""
    from proliferate.bench_colony import colony_config, grow

    cfg = colony_config(4.0, dict(rod_contact_smoothing=0.1, integrator="rkc", step_control="fixed",
                                  dt_fixed=5e-3), 64, 1)
    res = grow(cfg, [64])
    assert res["stopped"] == "" and res["reached"]["64"]["n"] >= 64


def test_a_step_beyond_the_contact_bound_is_retried_with_a_fresh_spectral_radius(tmp_path):
    """The default channel from its four founders, smooth rods (rod_contact_smoothing
    0.1), RKC at a fixed 5e-3: a contact formed by growth between two estimates made a
    step go unstable at t = 1.81 (overlap 0.89 W) until a step that ends beyond
    max_overlap is retried once with rho estimated afresh and doubled."""
    from proliferate.engine.simulation import Run

    cfg = dict(shape="rod", aspect=4.0, geometry="channel", t_end=2.5, seed=0, threads=1,
               rod_contact_smoothing=0.1, integrator="rkc", step_control="fixed", dt_fixed=5e-3)
    traj = read_trajectory(Run(cfg, str(tmp_path / "run.nc")).run(), require_complete=True)
    assert traj.time[-1] == pytest.approx(2.5)


def _isolated(st, reach):
    """Indices of particles with no other particle's centre within ``reach``."""
    x, y = st.x[:st.n], st.y[:st.n]
    d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    np.fill_diagonal(d, np.inf)
    return np.flatnonzero(d.min(axis=1) > reach)


def test_no_rod_is_flung_out_of_a_small_colony_at_a_fixed_step():
    """A free colony from one smooth rod at a fixed RKC step of 5e-3, in slices of 0.5
    (the estimate starts afresh at each, as at every snapshot).  After a division the
    estimate came out up to 17x too low; the unstable mode flung a rod clear of every
    contact (finite, no overlap, so the step was kept) until a step that moves a rod
    further than a stable step can (2 dt |v0| + 0.05 W) is treated as unstable and
    retried."""
    from proliferate.bench_colony import colony_config
    from proliferate.engine.engine import Engine, initial_state
    from proliferate.shapes import shape as shape_of

    cfg = colony_config(4.0, dict(rod_contact_smoothing=0.1, integrator="rkc", step_control="fixed",
                                  dt_fixed=5e-3), 64, 1)
    eng = Engine(cfg)
    st = initial_state(cfg)
    reach = shape_of("rod").interaction_range(4.0)
    for t in np.arange(0.5, 5.01, 0.5):
        assert eng.advance(st, t)[0] == 0
        if st.n > 1:
            assert not len(_isolated(st, reach)), (t, st.n, _isolated(st, reach))
    assert st.n >= 30 and eng.stepper.retried > 0


def test_contacts_too_soft_for_the_pressure_stop_with_that_reason(tmp_path):
    """A colony whose contacts exceed max_overlap even after the bounded retry stops
    naming the contact, the bound and the remedy (not 'went unstable')."""
    from proliferate.bench_colony import colony_config, grow

    cfg = colony_config(4.0, dict(rod_contact_smoothing=0.1, integrator="rkc", step_control="fixed",
                                  dt_fixed=5e-3, max_overlap=0.001), 64, 1)
    res = grow(cfg, [64])
    assert "beyond the contact bound 0.001 W" in res["stopped"] and "raise the stiffness" in res["stopped"], res["stopped"]
