"""The implicit (backward Euler) integrator: its Jacobian, its order, the incremental
potential, agreement with explicit Euler, failure; determinism and resume of both
Python-stepped integrators (implicit and rkc)."""

import filecmp

import numpy as np
import pytest

from engine_helpers import forces, model_for, state
from proliferate.contacts import rod_contact_force
from proliferate.engine import Engine, SimulationError
from proliferate.engine import dynamics as D
from proliferate.engine.engine import State
from proliferate.engine.jacobian import force_jacobian
from proliferate.engine.model import new_work
from proliferate.engine.simulation import Run


def _cluster(shape, n=6, seed=3, a_d=2.0):
    """n particles on a grid, each pressed about 4% of W into its neighbours along and
    across, tilted by up to 0.15 rad (no exactly parallel sides)."""
    rng = np.random.default_rng(seed)
    W = np.sqrt(2 / a_d)
    g = rng.uniform(0.45, 0.55, n)
    L = 1.5 * a_d * W / 2
    side = int(np.ceil(np.sqrt(n)))
    k = np.arange(n)
    x = (k % side) * (L - 0.04 * W)
    y = (k // side) * (0.96 * W)
    th = rng.uniform(-0.15, 0.15, n)
    return x - x.mean(), y - y.mean(), th, g


def _state(x, y, th, g, gamma=1.0):
    st = State(len(x), 4 * len(x) + 64)
    st.x[: st.n], st.y[: st.n], st.theta[: st.n], st.g[: st.n] = x, y, th, g
    st.gamma[: st.n] = gamma
    st.ids[: st.n] = np.arange(st.n)
    st.next_id = st.n
    return st


# Rods with the smooth load-centroid rule unless a test says otherwise: with the default
# closest-point rule Newton does not converge on the 8- and 10-rod clusters below at
# dt = 2e-5 (the torque jumps through parallel; docs/speed_accuracy.md, section 6).
BASE = dict(aspect=2.0, geometry="disk", disk_radius=20.0, seed=0, growth_rate_min=1.0, growth_rate_max=1.0,
            rod_contact_point="load_centroid")


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_sparse_jacobian_matches_central_differences_of_the_whole_force_field(shape):
    cfg, model, grid = model_for(dict(BASE, shape=shape, rod_contact_point="closest"))
    x, y, th, g = _cluster(shape)
    n = len(x)
    w = new_work(n)
    D.particle_bodies(n, model, g, th, w)
    rows, cols, vals = force_jacobian(n, model, grid, x, y, th, w)
    K = np.zeros((3 * n, 3 * n))
    np.add.at(K, (rows, cols), vals)
    assert np.count_nonzero(K) > 0

    def field(q):
        st = state(q[:n], q[n:2 * n], q[2 * n:], g)
        f = forces(st, model, grid)
        return np.concatenate([f["fx"], f["fy"], f["tau"]])

    q = np.concatenate([x, y, th])
    h = 1e-6
    ref = np.empty_like(K)
    for k in range(3 * n):
        e = np.zeros(3 * n)
        e[k] = h
        ref[:, k] = (field(q + e) - field(q - e)) / (2 * h)
    scale = np.abs(ref).max()
    assert np.allclose(K, ref, rtol=0, atol=1e-4 * scale)


def _advance(cfg, st, t_end):
    eng = Engine(cfg)
    s = st.copy()
    status, i, j, val, _work = eng.advance(s, t_end)
    assert status == D.OK, eng.error_message(status, s, i, j, val)
    return s, eng


def _poses(st, n):
    return np.concatenate([st.x[:n], st.y[:n], st.theta[:n]])


# the implicit methods as the tests below run them: Newton to 1e-10 (at the default
# tolerance the explicit predictor already satisfies the implicit equations at such
# steps, and a comparison would prove nothing); the linearised step has no tolerance
IMPLICIT_METHODS = {"implicit": dict(integrator="implicit", implicit_tol=1e-10),
                    "linear_implicit": dict(integrator="linear_implicit")}


@pytest.mark.parametrize("method,shape,n", [("implicit", "rod", 2), ("implicit", "rod", 10), ("implicit", "ellipse", 2),
                                            ("linear_implicit", "rod", 2), ("linear_implicit", "rod", 10),
                                            ("linear_implicit", "ellipse", 2), ("linear_implicit", "ellipse", 10)])
def test_agrees_with_explicit_euler_as_the_step_shrinks(method, shape, n):
    """Both methods are first order: their difference at t = 0.002 halves with the step
    (2e-6 -> 1e-6), so they converge to the same trajectory.  The steps sit inside the
    first-order regime: at 4e-6 the two ellipses at k_e = 550 are not yet (4e-6 -> 2e-6
    gave a ratio of 2.52, from 2e-6 on 1.99-2.06; at k_e = 450 2.01).  Ten ellipses are left out
    for Newton: it does not converge to 1e-10 there (docs/speed_accuracy.md, "Implicit
    integrator"); the linearised step does not iterate, so it takes them."""
    x, y, th, g = _cluster(shape, n=n, seed=n)
    st = _state(x, y, th, g)
    cfg = dict(BASE, shape=shape)
    diffs = []
    for dt in (2e-6, 1e-6):
        a, _ = _advance(dict(cfg, step_control="fixed", dt_fixed=dt), st, 0.002)
        b, _ = _advance(dict(cfg, **IMPLICIT_METHODS[method], step_control="fixed", dt_fixed=dt), st, 0.002)
        diffs.append(np.abs(_poses(a, n) - _poses(b, n)).max())
    moved = np.abs(_poses(a, n) - _poses(st, n)).max()
    assert moved > 1e-3  # the clump did move apart
    assert 0 < diffs[1] < 1e-2 * moved
    assert 1.7 < diffs[0] / diffs[1] < 2.3, diffs


@pytest.fixture(scope="module")
def eight_rods_reference():
    """Eight pressed rods and explicit Euler's state at t = 0.002 with dt = 1e-8."""
    x, y, th, g = _cluster("rod", n=8, seed=5)
    st = _state(x, y, th, g)
    ref, _ = _advance(dict(BASE, shape="rod", step_control="fixed", dt_fixed=1e-8), st, 0.002)
    return st, ref


@pytest.mark.parametrize("method", sorted(IMPLICIT_METHODS))
def test_first_order_in_dt_against_a_fine_reference(method, eight_rods_reference):
    """Eight pressed rods, errors at t = 0.002 for dt = 2e-5, 1e-5, 5e-6 (fixed steps)
    against explicit Euler at dt = 1e-8: each halving halves the error."""
    st, ref = eight_rods_reference
    cfg = dict(BASE, shape="rod")
    errs = []
    for dt in (2e-5, 1e-5, 5e-6):
        s, _ = _advance(dict(cfg, **IMPLICIT_METHODS[method], step_control="fixed", dt_fixed=dt), st, 0.002)
        errs.append(np.abs(np.concatenate([s.x[:8] - ref.x[:8], s.y[:8] - ref.y[:8]])).max())
    ratios = [errs[0] / errs[1], errs[1] / errs[2]]
    assert all(1.7 < r < 2.3 for r in ratios), (errs, ratios)


def _hertz_energy(st, model):
    """U = (Y/5) sqrt(R_c/2) h^{5/2} summed over touching rod pairs (the closest-point rule's
    potential), through the public contact API."""
    n = st.n
    L = (1 + st.g[:n]) * model.a_d * model.width / 2
    p = [(st.x[i], st.y[i], st.theta[i], L[i], model.width, model.rc) for i in range(n)]
    U = 0.0
    for i in range(n):
        for j in range(i + 1, n):
            h = rod_contact_force(p[i], p[j], model.stiffness, rule="closest")[4]
            U += model.stiffness / 5 * np.sqrt(model.rc / 2) * max(h, 0.0) ** 2.5
    return U


def test_incremental_potential_decreases_in_every_accepted_step():
    """Two rods in a T, 3% of W into each other, with the closest-point rule (a
    conservative law whose closest points are unique here): E(q) = sum |r - r^n|^2 /
    (2 dt mu_t) + (theta - theta^n)^2 / (2 dt mu_r) + U(q; g^{n+1}) is lower at the
    accepted state than at the start of the step, for steps of 1e-3 (about a hundred
    times the explicit stability limit of this contact)."""
    from proliferate.shapes import rod

    dt = 1e-3
    cfg = dict(BASE, shape="rod", rod_contact_point="closest", integrator="implicit", step_control="fixed", dt_fixed=dt)
    eng = Engine(cfg)
    m = eng.model
    L = 1.5 * m.a_d * m.width / 2
    st = _state(np.array([0.0, 0.1]), np.array([0.0, 0.5 * m.width + 0.5 * L - 0.03 * m.width]),
                np.array([0.0, np.pi / 2 + 0.05]), np.full(2, 0.5))
    for _ in range(5):
        before = st.copy()
        status, i, j, val, _w = eng.advance(st, st.t + dt)
        assert status == D.OK, eng.error_message(status, st, i, j, val)
        n = st.n
        grown = before.copy()
        grown.g[:n] = st.g[:n]  # U at the end-of-step lengths (g^{n+1})
        Ls = (1 + st.g[:n]) * m.a_d * m.width / 2
        area = np.array([rod.area(Li, m.width, m.rc) for Li in Ls])
        J = np.array([rod.polar_moment(Li, m.width, m.rc) for Li in Ls])
        kinetic = (np.sum(((st.x[:n] - before.x[:n]) ** 2 + (st.y[:n] - before.y[:n]) ** 2) * m.friction * area)
                   + np.sum((st.theta[:n] - before.theta[:n]) ** 2 * m.friction * J)) / (2 * dt)
        E_after = kinetic + _hertz_energy(st, m)
        E_before = _hertz_energy(grown, m)
        assert E_before > 0 and E_after < E_before, (E_before, E_after)


def test_the_energy_solver_lowers_the_incremental_potential_at_every_iterate():
    """Ten pressed ellipses, one step of 1e-3 (far past the explicit limit): the
    solver's incremental potential falls at every Newton iterate, and its value at the
    end equals an independent one (shapely lens areas of 4096-gons for U)."""
    import shapely.affinity as sa
    import shapely.geometry as sg
    from proliferate.shapes import ellipse

    x, y, th, g = _cluster("ellipse", n=10, seed=3)
    st = _state(x, y, th, g)
    dt = 1e-3
    eng = Engine(dict(BASE, shape="ellipse", integrator="implicit", step_control="fixed", dt_fixed=dt))
    before = st.copy()
    status, i, j, val, _w = eng.advance(st, dt)
    assert status == D.OK, eng.error_message(status, st, i, j, val)
    trace = np.array(eng.stepper.trace)
    assert len(trace) >= 3 and np.all(np.diff(trace) < 0), trace
    m = eng.model
    n = st.n
    L = (1 + st.g[:n]) * m.a_d * m.width / 2

    def outline(k):
        p = sa.scale(sg.Point(0, 0).buffer(1.0, 1024), L[k] / 2, m.width / 2, origin=(0, 0))
        return sa.translate(sa.rotate(p, st.theta[k], use_radians=True, origin=(0, 0)), st.x[k], st.y[k])

    polys = [outline(k) for k in range(n)]
    U = m.stiffness * sum(polys[a].intersection(polys[b]).area for a in range(n) for b in range(a + 1, n))
    area = np.array([ellipse.area(Lk, m.width, 0.0) for Lk in L])
    J = np.array([ellipse.polar_moment(Lk, m.width, 0.0) for Lk in L])
    kinetic = (np.sum(((st.x[:n] - before.x[:n]) ** 2 + (st.y[:n] - before.y[:n]) ** 2) * m.friction * area)
               + np.sum((st.theta[:n] - before.theta[:n]) ** 2 * m.friction * J)) / (2 * dt)
    assert kinetic + U == pytest.approx(trace[-1], rel=1e-4)


def test_a_solver_that_cannot_converge_stops_with_the_documented_error(tmp_path):
    cfg = dict(BASE, shape="rod", integrator="implicit", implicit_max_newton=1, implicit_tol=1e-300,
               dt_min=1e-4, t_end=0.2)
    with pytest.raises(SimulationError, match="the implicit step did not converge.*implicit_max_newton"):
        Run(cfg, str(tmp_path / "a.nc")).run()


def _one_linear_implicit_step(shape, dt):
    """A pressed six-particle cluster before and after one fixed linear_implicit step of
    dt, the engine, and the public velocity field at the step's end lengths, q ->
    (velocities, (touching pairs, wall contacts))."""
    x, y, th, g = _cluster(shape, n=6, seed=11)
    n = len(x)
    st = _state(x, y, th, g)
    cfg = dict(BASE, shape=shape, rod_contact_point="closest", integrator="linear_implicit",
               step_control="fixed", dt_fixed=dt)
    s, eng = _advance(cfg, st, dt)
    _cfg, model, grid = model_for(cfg)
    g1 = g + dt * st.gamma[:n]

    def field(q):
        f = forces(state(q[:n], q[n:2 * n], q[2 * n:], g1), model, grid)
        return np.concatenate([f["vx"], f["vy"], f["om"]]), f["contacts"]

    return st, s, eng, field


def _central_jacobian(field, q, h=1e-6):
    """dv/dq by central differences of ``field(q)[0]``."""
    K = np.empty((q.size, q.size))
    for k in range(q.size):
        e = np.zeros(q.size)
        e[k] = h
        K[:, k] = (field(q + e)[0] - field(q - e)[0]) / (2 * h)
    return K


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_a_linear_implicit_step_is_one_dense_backward_euler_linearisation(shape):
    """One step of dt = 1e-3 (about a hundred explicit limits) from a pressed cluster
    equals ``q^n + (I - dt dv/dq)^{-1} dt v(q^n)``, with v the velocity field at the
    end-of-step lengths through the public force API and dv/dq its central differences,
    solved densely by numpy; its error estimate's velocity change is ``(I - dt
    dv/dq)^{-1}`` of the plain one, against the same dense matrix."""
    dt = 1e-3
    st, s, eng, field = _one_linear_implicit_step(shape, dt)
    n = st.n
    qn = _poses(st, n)
    K = _central_jacobian(field, qn)
    J = np.eye(3 * n) - dt * K
    expected = qn + np.linalg.solve(J, dt * field(qn)[0])
    step = expected - qn
    assert np.abs(step).max() > 1e-3  # the cluster moved within the step
    assert np.abs(_poses(s, n) - expected).max() < 1e-2 * np.abs(step).max()
    # and differs from the explicit step it replaces
    assert np.abs(dt * field(qn)[0] - step).max() > 0.1 * np.abs(step).max()
    # the filter is solved to a residual of a tenth of the error bound, in the estimate's
    # units; its error is that times |J^-1| at most (more than 1 where a mode grows: this
    # rod cluster has one, J an eigenvalue below 0)
    dv = np.random.default_rng(0).normal(scale=100.0, size=3 * n)
    filtered = eng.stepper._error_change(dv)
    ref = np.linalg.solve(J, dv)
    J_engine = eng.stepper._filter_system[0].dense()
    residual = 0.5 * dt * np.linalg.norm(J_engine @ filtered - dv)
    assert residual <= 0.1 * eng.stepper.step_error
    exact = np.linalg.solve(J_engine, dv)
    assert 0.5 * dt * np.linalg.norm(filtered - exact) <= np.linalg.norm(np.linalg.inv(J_engine), 2) * residual * (1 + 1e-9)
    assert np.abs(filtered - ref).max() < 0.05 * np.abs(ref).max()
    # a stiff relaxing mode is damped by 1 / (1 + dt |lambda|)
    lam, vec = np.linalg.eig(K)
    k = int(np.argmin(lam.real))
    assert abs(lam[k].imag) < 1e-9 * abs(lam[k]) and dt * -lam[k].real > 3.0
    mode = 100.0 * vec[:, k].real / np.abs(vec[:, k].real).max()
    damped = eng.stepper._error_change(mode)
    assert np.abs(damped - mode / (1.0 - dt * lam[k].real)).max() <= 0.2 * eng.stepper.step_error / dt


@pytest.mark.parametrize("dt", [1e-7, 1e-3])
def test_a_failed_estimate_is_filtered_again_where_the_contacts_changed(dt):
    """The estimate's filter is the step's J (at q^n); an estimate that fails is filtered
    again through the end state's J if the contact set changed within the step (at
    dt = 1e-3 this rod cluster gains and loses pairs; at 1e-7 it keeps them), and not if
    it held.  Against I - dt dv/dq from central differences of the public force field at
    that state, solved densely."""
    from proliferate.engine.stepper import outline_speed

    st, s, eng, field = _one_linear_implicit_step("rod", dt)
    n = st.n

    def dense_J(q):
        return np.eye(3 * n) - dt * _central_jacobian(field, q)

    qn, q_end = _poses(st, n), _poses(s, n)
    changed = field(qn)[1] != field(q_end)[1]
    assert changed == (dt == 1e-3)
    stepper, scale, tol = eng.stepper, np.ones(3 * n), eng.stepper.step_error

    def estimate_with(J, dv):
        return 0.5 * dt * outline_speed(np.linalg.solve(J, dv), n)

    def engine_J_is(J):
        got = stepper._filter_system[0].dense()
        return np.abs(got - J).max() <= 1e-4 * np.abs(J - np.eye(3 * n)).max()

    J_start = dense_J(qn)
    direction = np.random.default_rng(0).normal(size=3 * n)
    # (the filter is solved to a residual of 0.1 tol, so a small estimate is known to
    # about that times |J^-1|, 12.5 here: only that it passes is asserted)
    small = direction * (0.3 * tol / estimate_with(J_start, direction))
    assert stepper._estimate(dt, scale, small, n) <= tol  # passes: not filtered again
    assert engine_J_is(J_start)
    large = direction * (100.0 * tol / estimate_with(J_start, direction))
    err = stepper._estimate(dt, scale, large, n)
    J_filter = dense_J(q_end) if changed else J_start
    assert engine_J_is(J_filter)
    assert err == pytest.approx(estimate_with(J_filter, large), rel=0.05)
    assert changed == (abs(err - 100.0 * tol) > 5.0 * tol)  # a different filter, a different estimate


def test_a_linear_solve_that_fails_stops_with_the_documented_error(tmp_path, monkeypatch):
    from proliferate.engine.implicit import LinearImplicitStepper
    monkeypatch.setattr(LinearImplicitStepper, "solve_fraction", 1e-300)  # GMRES can never meet it
    cfg = dict(BASE, shape="rod", integrator="linear_implicit", dt_min=1e-4, t_end=0.2)
    with pytest.raises(SimulationError, match="the linear_implicit step failed .GMRES short of its tolerance.*raise step_error"):
        Run(cfg, str(tmp_path / "a.nc")).run()


# the integrators that step from Python (engine/stepper.py) share these guarantees
SMALL_RUNS = {
    "implicit": dict(shape="ellipse", aspect=2.0, geometry="disk", disk_radius=5.0, t_end=0.8, seed=1,
                     integrator="implicit", step_error=1e-2, progress_interval=1e9),
    "rkc": dict(shape="rod", aspect=2.0, geometry="disk", disk_radius=5.0, t_end=0.8, seed=1,
                integrator="rkc", step_error=1e-2, progress_interval=1e9),
    "linear_implicit": dict(shape="rod", aspect=2.0, geometry="disk", disk_radius=5.0, t_end=0.8, seed=1,
                            integrator="linear_implicit", step_error=1e-2, progress_interval=1e9),
}


@pytest.mark.parametrize("integrator", sorted(SMALL_RUNS))
def test_runs_are_the_same_bytes_for_any_thread_count(tmp_path, integrator):
    cfg = SMALL_RUNS[integrator]
    a, b = str(tmp_path / "a.nc"), str(tmp_path / "b.nc")
    Run(dict(cfg, threads=1), a).run()
    Run(dict(cfg, threads=2), b).run()
    assert filecmp.cmp(a, b, shallow=False)


@pytest.mark.parametrize("integrator", sorted(SMALL_RUNS))
def test_an_interrupted_run_resumes_to_the_identical_file(tmp_path, monkeypatch, integrator):
    cfg = SMALL_RUNS[integrator]
    ref, out = str(tmp_path / "ref.nc"), str(tmp_path / "out.nc")
    Run(cfg, ref).run()
    calls = {"n": 0}
    original = Engine.advance

    def interrupted(self, st, t_target):
        calls["n"] += 1
        if calls["n"] == 5:
            raise KeyboardInterrupt
        return original(self, st, t_target)

    monkeypatch.setattr(Engine, "advance", interrupted)
    with pytest.raises(KeyboardInterrupt):
        Run(dict(cfg, checkpoint_interval=0), out).run()
    monkeypatch.setattr(Engine, "advance", original)
    Run(dict(cfg, checkpoint_interval=0), out).run()
    assert filecmp.cmp(out, ref, shallow=False)
