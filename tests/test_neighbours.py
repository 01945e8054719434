"""Cell lists against all pairs, and pair lists with a skin against fresh ones."""

import numpy as np
import pytest

from engine_helpers import model_for
from proliferate.engine import dynamics as D
from proliferate.engine.model import N_COUNTERS, new_work
from proliferate.engine.neighbours import candidate_pairs, grid_around
from proliferate.engine.stepper import PairList


def _naive_pairs(x, y, rb, period):
    """Every pair whose bounding circles overlap, with the nearest image: {(i, j): shift}
    with i < j, the shift applied to j."""
    out = {}
    n = len(x)
    for i in range(n):
        for j in range(i + 1, n):
            dx = x[j] - x[i]
            shift = 0.0
            if period:
                shift = -period * np.round(dx / period)
            if (dx + shift) ** 2 + (y[j] - y[i]) ** 2 < (rb[i] + rb[j]) ** 2:
                out[(i, j)] = shift
    return out


def _listed(first, pj, pdx, n):
    out = {}
    for i in range(n):
        for q in range(first[i], first[i + 1]):
            j = int(pj[q])
            key = (min(i, j), max(i, j))
            assert key not in out, f"pair {key} listed twice"
            out[key] = pdx[q] if i < j else -pdx[q]
    return out


@pytest.mark.parametrize("period", [0.0, 23.0])
def test_candidate_pairs_are_exactly_the_overlapping_bounding_circles(period):
    rng = np.random.default_rng(3)
    n, cell = 600, 2.0
    rb = rng.uniform(0.3, 1.0, n)
    x = rng.uniform(-11.5, 11.5, n)
    y = rng.uniform(-12, 12, n)
    x0, y0, c, nx, ny = grid_around(n, x, y, cell)
    if period:
        nx = int(period // cell)
        c, x0 = period / nx, -period / 2
    first, pj, pdx = candidate_pairs(n, x, y, rb, x0, y0, c, nx, ny, period)
    got = _listed(first, pj, pdx, n)
    want = _naive_pairs(x, y, rb, period)
    assert len(want) > 1000
    assert got.keys() == want.keys()
    assert all(got[k] == want[k] for k in want)


def _packed_rods(n_side=12, seed=0):
    rng = np.random.default_rng(seed)
    cfg, model, grid = model_for(dict(shape="rod", aspect=3.0, geometry="channel", channel_width=18.0,
                                      channel_length=18.0, integrator="rkc"))
    W = model.width
    gx, gy = np.meshgrid(np.arange(n_side) * 1.2 * W * 3.0 - 7.5, np.arange(n_side) * 0.95 * W - 5.0)
    x = gx.ravel() + rng.normal(0, 0.05 * W, gx.size)
    y = gy.ravel() + rng.normal(0, 0.05 * W, gx.size)
    th = rng.normal(0, 0.1, gx.size)
    g = rng.uniform(0, 0.9, gx.size)
    return cfg, model, grid, x, y, th, g


def _forces(n, model, grid, x, y, th, g, plist=None, q=None):
    w = new_work(n)
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    if plist is None:
        out = D.velocities(n, model, grid, x, y, th, g, w, counters, True)
    else:
        out = plist.velocities(n, model, x, y, th, g, w, counters, True, q)
    return out, counters, np.concatenate([w.fx[:n], w.fy[:n], w.tau[:n], w.sxx[:n]])


def test_a_reused_skin_list_gives_the_forces_of_a_fresh_list_and_is_renewed_when_it_must():
    """Moved and grown by less than half the skin, the list made at the start gives the
    same contacts and forces as a fresh cell list (to the last bits of a reordered sum);
    moved by more, it is made anew."""
    cfg, model, grid, x, y, th, g = _packed_rods()
    n = len(x)
    plist = PairList(model, grid, cfg, 0.5)
    assert plist.skin == pytest.approx(0.5 * model.width)
    q0 = np.concatenate([x, y, th])
    _forces(n, model, grid, x, y, th, g, plist, q0)
    assert plist.builds == 1
    rng = np.random.default_rng(1)
    for step in range(5):
        # each particle moves by at most 0.15 skin and grows a little: still valid
        dr = rng.uniform(-1, 1, (2, n)) * 0.1 * plist.skin
        x1, y1, th1, g1 = x + dr[0], y + dr[1], th + rng.normal(0, 0.05, n), g + 0.002 * step
        q1 = np.concatenate([x1, y1, th1])
        ref, c_ref, f_ref = _forces(n, model, grid, x1, y1, th1, g1)
        got, c_got, f_got = _forces(n, model, grid, x1, y1, th1, g1, plist, q1)
        assert plist.builds == 1
        assert c_got.tolist() == c_ref.tolist()  # the same contacts, of the same kinds
        scale = np.max(np.abs(f_ref))
        assert scale > 0 and np.max(np.abs(f_got - f_ref)) <= 1e-12 * scale
        assert got[2] == ref[2]  # largest contact measure
    x2 = x.copy()
    x2[7] += 0.6 * plist.skin
    _forces(n, model, grid, x2, y, th, g, plist, np.concatenate([x2, y, th]))
    assert plist.builds == 2


def test_skin_zero_is_a_fresh_list_at_every_evaluation():
    cfg, model, grid, x, y, th, g = _packed_rods()
    n = len(x)
    plist = PairList(model, grid, cfg, 0.0)
    ref = _forces(n, model, grid, x, y, th, g)[2]
    got = _forces(n, model, grid, x, y, th, g, plist, np.concatenate([x, y, th]))[2]
    assert plist.skin == 0.0 and np.array_equal(got, ref)


def test_rkc_with_a_skin_follows_rkc_without_one():
    """A small rkc colony at a fixed step, with and without list reuse, through five
    divisions (each must drop the list): the same cells at positions equal to a few
    ulps (a reordered sum, amplified over the run)."""
    from proliferate.bench_colony import colony_config
    from proliferate.engine.engine import Engine, initial_state

    out = {}
    for skin in (0.0, 0.5):
        cfg = colony_config(4.0, dict(rod_contact_smoothing=0.1, integrator="rkc", step_control="fixed",
                                      dt_fixed=5e-3, neighbour_skin=skin), 64, 1)
        eng = Engine(cfg)
        st = initial_state(cfg)
        for t in np.arange(0.5, 2.51, 0.5):
            assert eng.advance(st, t)[0] == D.OK
        out[skin] = (st.n, st.ids[:st.n].copy(), st.x[:st.n].copy(), st.y[:st.n].copy(), eng.stepper.pair_list)
    (n0, ids0, x0, y0, l0), (n1, ids1, x1, y1, l1) = out[0.0], out[0.5]
    assert n0 == n1 == 6 and np.array_equal(ids0, ids1)
    assert np.max(np.abs(x1 - x0)) < 1e-9 and np.max(np.abs(y1 - y0)) < 1e-9
    assert l0.builds == 0 and l1.uses > 3 * l1.builds > 0  # skin 0 never keeps a list; 0.5 reuses
