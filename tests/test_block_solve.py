"""The implicit steps' linear algebra (engine.block_solve): the block assembly of
``J = I - dt M dF/dq`` against the scalar Jacobian, block ILU(0) by its defining property,
GMRES against numpy's dense solve."""

import numpy as np
import pytest

from engine_helpers import model_for
from proliferate.engine import dynamics as D
from proliferate.engine.block_solve import StepSystem, ilu_solve, matvec
from proliferate.engine.jacobian import force_jacobian, step_system
from proliferate.engine.model import new_work
from proliferate.engine.stepper import mobilities
from test_implicit import BASE, _cluster

DT = 1e-3


def _system(shape, n=9, seed=7, **extra):
    """A pressed cluster (closest-point rods: the paper's rule) and its step system at DT,
    with the scalar Jacobian's dense ``I - dt M K`` assembled independently by numpy."""
    cfg, model, grid = model_for(dict(BASE, shape=shape, rod_contact_point="closest", **extra))
    x, y, th, g = _cluster(shape, n=n, seed=seed)
    return _system_and_reference(model, grid, x, y, th, g)[:2]


def _system_and_reference(model, grid, x, y, th, g):
    """(StepSystem, the dense ``I - DT M K`` from the scalar COO Jacobian K, K)."""
    n = len(x)
    w = new_work(n)
    D.particle_bodies(n, model, g, th, w)
    mob = mobilities(n, w)
    rows, cols, vals = force_jacobian(n, model, grid, x, y, th, w)
    K = np.zeros((3 * n, 3 * n))
    np.add.at(K, (rows, cols), vals)
    ref = np.eye(3 * n) - DT * mob[:, None] * K
    return StepSystem(*step_system(n, model, grid, x, y, th, w, mob, DT)), ref, K


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_block_assembly_equals_the_scalar_jacobians_system(shape):
    """Every entry, the pattern (a block per touching pair, sorted, no duplicates), and the
    product with a vector."""
    system, ref = _system(shape)
    assert np.abs(ref - np.eye(ref.shape[0])).max() > 1.0  # far from the explicit regime
    assert np.allclose(system.dense(), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    bptr, bcol = system.bptr, system.bcol
    n = bptr.shape[0] - 1
    for i in range(n):
        row = bcol[bptr[i]:bptr[i + 1]]
        assert np.all(np.diff(row) > 0) and i in row
        touching = {j for j in range(n) if j != i and np.abs(ref[i::n, j::n]).max() > 0}
        assert set(row) - {i} == touching
    v = np.random.default_rng(2).normal(size=ref.shape[0])
    assert np.allclose(matvec(bptr, bcol, system.vals, v), ref @ v, rtol=1e-13, atol=1e-13 * np.abs(ref @ v).max())


def test_block_assembly_includes_the_side_walls():
    """Rods pressed against hard side walls: the walls' diagonal blocks are in J."""
    cfg, model, grid = model_for(dict(BASE, shape="rod", geometry="channel", channel_walls=True,
                                      channel_width=7.0, channel_length=30.0,
                                      rod_contact_point="closest"))
    x = np.array([-3.2, 3.2, 0.0])
    y = np.array([0.0, 0.3, 2.5])
    th = np.array([1.5, 1.6, 0.1])
    g = np.array([0.5, 0.5, 0.5])
    system, ref, K = _system_and_reference(model, grid, x, y, th, g)
    assert np.abs(K[0::3, 0::3]).max() > 0  # the first rod does touch its wall (n = 3)
    assert np.allclose(system.dense(), ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def _factors_dense(system):
    n = system.bptr.shape[0] - 1
    L, U = np.eye(3 * n), np.zeros((3 * n, 3 * n))
    for i in range(n):
        for p in range(system.bptr[i], system.bptr[i + 1]):
            j = system.bcol[p]
            (L if j < i else U)[i::n, j::n] = system.lu[p]
    return L, U


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_ilu0_reproduces_the_matrix_on_its_pattern_and_inverts_its_own_product(shape):
    """ILU(0)'s definition: L unit lower and U upper on J's block pattern with (L U)_ij =
    J_ij wherever J has a block; the preconditioner applies (L U)^{-1} exactly."""
    system, ref = _system(shape)
    L, U = _factors_dense(system)
    n = system.bptr.shape[0] - 1
    pattern = np.zeros((3 * n, 3 * n), dtype=bool)
    for i in range(n):
        for j in system.bcol[system.bptr[i]:system.bptr[i + 1]]:
            pattern[i::n, j::n] = True
    product = L @ U
    assert np.allclose(product[pattern], ref[pattern], rtol=0, atol=1e-11 * np.abs(ref).max())
    assert not np.allclose(product, ref, rtol=0, atol=1e-6)  # a 3x3 grid drops fill: not the exact LU
    z = np.random.default_rng(3).normal(size=3 * n)
    got = ilu_solve(system.bptr, system.bcol, system.lu, system.dinv, system.dpos, z)
    assert np.allclose(product @ got, z, rtol=0, atol=1e-10 * np.abs(z).max())


def test_ilu0_of_a_single_touching_pair_is_the_exact_factorisation():
    """Two touching particles: J's block pattern is full, so ILU(0) is LU and one
    preconditioner application solves J x = b."""
    system, ref = _system("rod", n=2, seed=1)
    b = np.random.default_rng(4).normal(size=ref.shape[0])
    got = ilu_solve(system.bptr, system.bcol, system.lu, system.dinv, system.dpos, b)
    assert np.allclose(got, np.linalg.solve(ref, b), rtol=1e-12, atol=1e-12 * np.abs(b).max())


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_gmres_solves_the_step_system_as_numpy_does(shape):
    """GMRES (right ILU(0) preconditioning, one cycle and with restarts) on a pressed
    cluster of nine, against numpy's dense solve; its reported residual is the true one."""
    system, ref = _system(shape)
    b = np.random.default_rng(1).normal(size=ref.shape[0])
    exact = np.linalg.solve(ref, b)
    assert system.solve(b, 1e-9, 1, restart=5)[1] > 1e-9  # GMRES(5) does need restarts here
    for restart, rtol in ((60, 1e-10), (5, 1e-9)):
        sol, rel = system.solve(b, rtol, 50, restart=restart)
        assert rel <= rtol
        assert np.linalg.norm(b - ref @ sol) / np.linalg.norm(b) == pytest.approx(rel, rel=1e-3, abs=1e-12)
        assert np.abs(sol - exact).max() < 1e3 * rtol * np.abs(exact).max()


def test_gmres_of_a_zero_right_hand_side_is_zero():
    system, ref = _system("ellipse")
    sol, rel = system.solve(np.zeros(ref.shape[0]), 1e-8, 5)
    assert rel == 0.0 and not sol.any()


def test_the_cofactor_inverse_of_a_block_is_numpys_and_nan_where_singular():
    from proliferate.engine.block_solve import _inverse3
    from numba import njit

    @njit
    def inverse(a):
        out = np.empty((3, 3))
        _inverse3(a, out)
        return out

    rng = np.random.default_rng(5)
    for _ in range(20):
        a = np.eye(3) + rng.normal(scale=3.0, size=(3, 3))
        assert np.allclose(inverse(a), np.linalg.inv(a), rtol=1e-10, atol=1e-12 * np.abs(np.linalg.inv(a)).max())
    assert np.isnan(inverse(np.ones((3, 3)))).all()
