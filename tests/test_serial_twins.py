"""engine.serial: the serial, cached twins of the explicit engine's kernels (one-thread runs
and the analysis) give the parallel kernels' results to the bit, are cached (the point of
having them), and call twins, never a parallel kernel.  Whole trajectories:
test_engine_run.py's thread-count test and the fingerprints of tests/hash_trajectories.py."""

import numpy as np
import pytest
from numba import prange

from proliferate._numba import jit
from proliferate.analysis.pairs import contact_model
from proliferate.engine import dynamics as D
from proliferate.engine import neighbours as N
from proliferate.engine import serial
from proliferate.engine.model import new_work
from proliferate.engine.neighbours import point_grid
from proliferate.shapes import PAIR_NONE, growth_progress


def _dense_frame(shape, a_d, n=300, seed=4):
    """Random poses at a packing that makes most candidate pairs touch."""
    rng = np.random.default_rng(seed)
    side = np.sqrt(n * 0.9 * a_d)
    x = rng.uniform(-side / 2, side / 2, n)
    y = rng.uniform(-side / 2, side / 2, n)
    theta = rng.uniform(0, np.pi, n)
    length = a_d * rng.uniform(0.55, 1.0, n)
    return x, y, theta, length


@pytest.mark.parametrize("shape,a_d", [("rod", 0.5), ("rod", 4.0), ("ellipse", 0.5), ("ellipse", 2.0)])
def test_the_serial_twins_give_the_parallel_kernels_results_to_the_bit(shape, a_d):
    x, y, theta, length = _dense_frame(shape, a_d)
    m = contact_model(shape, a_d)
    n = len(x)
    g = growth_progress(length, a_d, m.width)
    w_par, w_ser = new_work(n), new_work(n)
    D.particle_bodies(n, m, g, theta, w_par)
    serial.particle_bodies(n, m, g, theta, w_ser)
    for name in ("L", "c", "s", "hx", "hy", "rb", "mut", "mur"):
        assert np.array_equal(getattr(w_par, name)[:n], getattr(w_ser, name)[:n]), name
    xs, x0, y0, cell, nx, ny, period = point_grid(x, y, 2 * w_par.rb.max(), None)
    par = N.candidate_pairs(n, xs, y, w_par.rb, x0, y0, cell, nx, ny, period)
    ser = serial.candidate_pairs(n, xs, y, w_ser.rb, x0, y0, cell, nx, ny, period)
    for a, b in zip(par, ser):
        assert np.array_equal(a, b)
    first, pj, pdx = par
    out_p, kind_p, meas_p = D.pair_forces(n, m, xs, y, w_par, first, pj, pdx)
    out_s, kind_s, meas_s = serial.pair_forces(n, m, xs, y, w_ser, first, pj, pdx)
    assert (kind_p != PAIR_NONE).sum() > n  # a dense frame: the comparison covers many contacts
    assert np.array_equal(kind_p, kind_s)
    assert np.array_equal(out_p, out_s) and np.array_equal(meas_p, meas_s)


def test_the_twins_are_cached_and_the_parallel_kernels_are_not():
    from proliferate._numba import CACHE
    if not CACHE:
        pytest.skip("caching turned off (PROLIFERATE_NUMBA_CACHE=0)")
    twins = (serial.candidate_pairs, serial._pair_kernel, serial._bodies_kernel, serial.advance,
             serial.snapshot_virial, serial.largest_contact)
    for twin in twins:
        assert twin.targetoptions.get("parallel", False) is False
        assert twin._cache.__class__.__name__ != "NullCache"
    for kernel in (N.candidate_pairs, D._pair_kernel, D._bodies_kernel):
        assert kernel.targetoptions.get("parallel") is True
    for kernel in (N.candidate_pairs, D._pair_kernel, D._bodies_kernel, D.advance):
        assert kernel._cache.__class__.__name__ == "NullCache"


def _callees(kernel):
    """The kernels a kernel's code names (its global names that are kernels)."""
    from numba.core.registry import CPUDispatcher
    f = kernel.py_func
    named = (f.__globals__.get(k) for k in f.__code__.co_names)
    return {v.py_func.__qualname__: v for v in named if isinstance(v, CPUDispatcher)}


def test_no_twin_reaches_a_parallel_kernel():
    """Every kernel reachable from the twins is serial (a cached caller of a parallel kernel
    segfaults when loaded, numba #8578; and the serial engine would compile the parallel
    kernels inside it), while dynamics itself keeps its parallel kernels."""
    from proliferate._numba import is_parallel
    seen, todo = set(), [serial.advance, serial.snapshot_virial, serial.largest_contact, serial.pair_forces]
    while todo:
        k = todo.pop()
        if id(k) in seen:
            continue
        seen.add(id(k))
        assert not is_parallel(k), k.py_func.__qualname__
        todo += list(_callees(k).values())
    assert len(seen) > 20  # advance's whole call tree was walked
    g = serial.advance.py_func.__globals__
    assert g["velocities"] is not D.velocities and not is_parallel(g["velocities"])
    assert D.advance.py_func.__globals__["velocities"] is D.velocities  # the module itself untouched
    assert is_parallel(D.velocities) and is_parallel(D._pair_kernel)


@jit()
def _law_of_the_kernel():
    return 1.0


@jit()
def _law_of_the_twin():
    return 2.0


toy_law = _law_of_the_kernel


@jit(parallel=True, twin_globals={"toy_law": _law_of_the_twin})
def _toy_kernel(n):
    acc = np.zeros(n)
    for i in prange(n):
        acc[i] = toy_law()
    return acc.sum()


def test_a_twin_takes_the_kernels_twin_globals_and_the_kernel_keeps_its_own():
    from proliferate._numba import serial_twin
    assert _toy_kernel(3) == 3.0
    assert serial_twin(_toy_kernel)(3) == 6.0
    assert _toy_kernel.py_func.__globals__["toy_law"] is _law_of_the_kernel  # the module untouched


def test_the_pair_kernels_twin_inlines_the_pair_law_and_the_parallel_kernel_calls_it():
    """The parallel pair kernel compiles in every process, so it calls each pair law; its
    cached twin, which runs every workflow simulation, inlines them (whole default runs
    1.09-1.14x less CPU, docs/run_revisions_inline.json; same results to the bit: the
    first test here)."""
    from proliferate.shapes import ellipse, kernels, rod
    par, twin = D._pair_kernel.py_func.__globals__, serial._pair_kernel.py_func.__globals__
    assert par["pair_law"] is kernels.pair and par["pair_law_plain"] is kernels.pair_plain
    assert twin["pair_law"] is kernels.pair_inlined and twin["pair_law_plain"] is kernels.pair_plain_inlined
    for law in (kernels.pair_inlined, kernels.pair_plain_inlined, rod.contact_inlined, ellipse.pair_inlined):
        assert law.targetoptions.get("inline") == "always"
    for law in (rod.contact, ellipse.pair):  # called, so each compiles once and is cached
        assert law.targetoptions.get("inline", "never") == "never"
        assert law.py_func is {rod.contact: rod.contact_inlined, ellipse.pair: ellipse.pair_inlined}[law].py_func
    # the twin takes its particles as one chunk: one scratch allocation per evaluation
    assert par["PAIR_CHUNKS"] > 1 and twin["PAIR_CHUNKS"] == 1


@pytest.mark.parametrize("shape,a_d", [("rod", 0.5), ("rod", 4.0), ("ellipse", 2.0)])
def test_the_pair_law_without_scratch_is_the_pair_law_of_the_shapes_that_need_none(shape, a_d):
    """The pair kernel hands the scratch arrays only to the laws that use them
    (``shapes.kernels.pair_needs_scratch``; an array passed into a call per pair costs two
    atomic reference-count operations, session 27).  For the rods ``pair_plain`` is
    ``pair`` to the bit whatever the scratch holds; the ellipses' root search needs it."""
    from proliferate.shapes import kernels
    m = contact_model(shape, a_d)
    if shape == "ellipse":
        assert kernels.pair_needs_scratch(m.shape)
        return
    assert not kernels.pair_needs_scratch(m.shape)
    x, y, theta, length = _dense_frame(shape, a_d, n=120)
    n = len(x)
    w = new_work(n)
    D.particle_bodies(n, m, growth_progress(length, a_d, m.width), theta, w)
    junk = np.full(6, np.nan), np.ones(6, dtype=np.bool_)
    touching = 0
    for i in range(n):
        for j in range(i + 1, n):
            a = (m.shape, x[i], y[i], w.c[i], w.s[i], w.hx[i], w.hy[i], x[j], y[j], w.c[j], w.s[j], w.hx[j], w.hy[j],
                 m.rc, m.stiffness, m.smoothing)
            full, plain = kernels.pair(*a, *junk), kernels.pair_plain(*a)
            assert full == plain  # tuples of floats: equal to the bit (NaN would fail)
            touching += full[-1] != PAIR_NONE
    assert touching > n  # many contacts compared, not only disjoint pairs
