"""Where methods break down (issue 6), each a test: too-large explicit steps, the
predictor of Heun meeting a fresh contact, touching daughters, strongly oblate rods
whose inner frames penetrate, and blow-ups that must stop with the engine's error."""

import numpy as np
import pytest

from proliferate.contacts import ellipse_contact_force, rod_contact_force
from proliferate.engine import SimulationError
from proliferate.engine.simulation import Run
from proliferate.io import read_trajectory
from proliferate.shapes import shape as shape_of
from proliferate.speed_accuracy.integrators import colony_state, evolve, observables

DENSE = dict(shape="rod", aspect=2.0, geometry="channel", channel_width=8.0, channel_length=10.0, seed=3)


@pytest.fixture(scope="module")
def dense_colony():
    """A channel full of rods (reference stepping) to start the step tests from."""
    return colony_state(dict(DENSE, integrator="heun", dx_max=0.002), 3.0)


def test_too_large_euler_step_is_stopped_not_turned_into_numbers(dense_colony):
    st, _sec, steps, msg = evolve(dict(DENSE, step_control="fixed", dt_fixed=1e-3), dense_colony, 0.2)
    assert msg and ("max_overlap" in msg or "non-finite" in msg), msg
    assert steps < 200  # stopped early, at the step that went wrong
    # the same state is fine with the adaptive step, and its observables are sane
    st, _sec, steps, msg = evolve(dict(DENSE), dense_colony, 0.2)
    assert msg == "" and steps > 0
    obs = observables(DENSE, st, band=2.0)
    assert -1 <= obs["Q_yy"] <= 1 and 0.5 < obs["packing_fraction"] < 1.3 and obs["max_overlap"] < 0.1


def test_heun_with_a_loose_step_cap_survives_contacts_forming_within_a_step():
    """Regression: the adaptive step saw only the start-of-step velocity; a contact made
    by growth during a step of dt_max = 0.02 sent the corrector flying (overlap 0.7 W at
    t = 0.54). The predictor's velocity now rejects such steps."""
    cfg = dict(DENSE, integrator="heun", dx_max=0.0005, dt_max=0.02)
    st = colony_state(cfg, 1.5)
    assert st.n > 4


@pytest.mark.parametrize("a_d", [0.25, 0.5, 1.0, 1.5, 2.0, 4.0, 8.0])
def test_touching_daughters_feel_no_force(a_d):
    """At division the daughters sit at r +- L/4 n, length L/2: touching, not overlapping.
    Rods: any rounding-level overlap gives a force below 1e-12 (Hertz: h^1.5).
    Ellipses: the chord law is infinitely stiff at first touch (chord ~ sqrt(depth)), so a
    rounding-level overlap may leave a chord of ~sqrt(eps) W; bound it at 1e-6 k_e W."""
    rng = np.random.default_rng(int(a_d * 100))
    for shape in ("rod", "ellipse"):
        W, rc = shape_of(shape).sizes(a_d)
        L = a_d * W
        for _ in range(20):
            th = rng.uniform(0, 2 * np.pi)
            c = rng.uniform(-50, 50, 2)
            n = np.array([np.cos(th), np.sin(th)])
            p1, p2 = c + L / 4 * n, c - L / 4 * n
            if shape == "rod":
                f, t1, t2, _cp, _h = rod_contact_force((*p1, th, L / 2, W, rc), (*p2, th, L / 2, W, rc), 1.7e5)
                assert np.hypot(*f) < 1e-12 and abs(t1) < 1e-12 and abs(t2) < 1e-12
            else:
                f, t1, t2, _cp, _m, _kind = ellipse_contact_force((*p1, th, L / 2, W), (*p2, th, L / 2, W), 300.0)
                assert np.hypot(*f) <= 1e-6 * 300.0 * W and abs(t1) <= 1e-6 * 300.0 * W * L


def test_oblate_rods_with_penetrating_frames_are_pushed_apart_continuously():
    """a_d = 0.25: corner radius 0.0625 W, so an overlap beyond 12.5% W makes the inner
    frames intersect. Through that threshold the force must stay repulsive along the
    line of approach and equal to the Hertz law of the overlap on both branches (distance, separating axis)."""
    a_d = 0.25
    W, rc = shape_of("rod").sizes(a_d)
    L = a_d * W  # a plate: W across its axis, L along it
    # two plates stacked along their axis (x): touching at d = L, frames meet at d = L - 2 R_c
    gaps = np.linspace(L - 4 * rc, L - 0.01 * rc, 400)  # from frames deep inside each other to barely touching
    mags = []
    for d in gaps:
        f, t1, t2, _cp, h = rod_contact_force((0.0, 0.0, 0.0, L, W, rc), (d, 0.0, 0.0, L, W, rc), 1.0)
        assert f[0] < 0 and abs(f[1]) < 1e-12 * abs(f[0]) and abs(t1) < 1e-12  # pushed back along -x
        mags.append(-f[0])
    # analytic: faces flat against each other, overlap h = L - d on both branches
    # (the separating axis gives the frames' penetration as a negative distance)
    h = L - gaps
    hertz = 0.5 * np.sqrt(rc / 2) * h ** 1.5
    np.testing.assert_allclose(mags, hertz, rtol=1e-12)
    assert gaps[0] < L - 2 * rc < gaps[-1]


def test_strongly_oblate_rods_grow_a_colony_without_stopping(tmp_path):
    out = str(tmp_path / "oblate.nc")
    Run(dict(shape="rod", aspect=0.25, geometry="disk", disk_radius=5.0, t_end=2.5, seed=4), out).run()
    t = read_trajectory(out)
    assert t.complete and len(t.frames[-1]["x"]) > 8


def test_blow_up_stops_with_the_engines_error(tmp_path):
    out = str(tmp_path / "blow.nc")
    with pytest.raises(SimulationError, match="max_overlap|non-finite"):
        Run(dict(DENSE, t_end=3.0, step_control="fixed", dt_fixed=2e-3), out).run()
    t = read_trajectory(out)
    assert not t.complete and t.attrs["error"]
