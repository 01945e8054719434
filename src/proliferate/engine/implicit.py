"""Backward Euler for the overdamped dynamics: a step set by accuracy, not by the
stiffness of the contacts (issue 10).

One step from ``q^n = (x, y, theta)`` at time ``t`` to ``t + dt``: growth is explicit
(``g' = g + dt gamma``, the lengths and mobilities of the end of the step), and the
positions solve

    R(q) = q - q^n - dt v(q; g') = 0,

``v`` the overdamped velocity (mobility times net contact force).  For conservative
contact laws this is the stationary point of the incremental potential
``sum |r - r^n|^2 / (2 dt mu_t) + (theta - theta^n)^2 / (2 dt mu_r) + U(q; g')``; it is
stable for any step.

Two solvers, both from the explicit predictor (or q^n, whichever is better), both
converged when every outline point's residual displacement ``|R_x|, |R_y|, r_b |R_theta|``
is at most ``implicit_tol`` (a length):

- conservative laws (ellipses; rods with the unsmoothed closest-point rule): Newton on the
  incremental potential (``engine.energy``), its Hessian from forward differences of the
  pair kernel, symmetrised (``jacobian.potential_hessian``); the Newton step by
  truncated PCG where that Hessian is positive definite, else with every pair's block
  projected onto the PSD cone and an Armijo line search on E (E falls at every iterate);
- rods' ``load_centroid`` rule and the smoothed closest rule (not gradients): Newton on
  the residual with the sparse Jacobian ``J = I - dt M dF/dq``, GMRES right-preconditioned
  by its block ILU(0) (``engine.block_solve``), and a backtracking line search on the
  mean square scaled residual.

``integrator: linear_implicit`` (:class:`LinearImplicitStepper`) takes the first of those
Newton iterations, from ``q^n``, as the step (linearly implicit Euler), for every law.

Serial sums throughout: the same result for any thread count.  Step size control, the
outer loop and the documented stops are ``engine.stepper``'s.
"""

import numpy as np
from .._numba import jit
from . import dynamics as D
from .energy import contact_energy, kinetic_term
from .block_solve import StepSystem, dot
from .jacobian import block_solve, csr_matvec, hessian_matrix, potential_hessian, step_system
from .model import C_CONTACTS, C_WALL_CONTACTS, N_COUNTERS
from .stepper import PoseStepper, mobilities


@jit()
def _max_abs(a):
    m = 0.0
    for i in range(a.shape[0]):
        v = abs(a[i])
        if not (v <= m):  # NaN propagates
            m = v
    return m


def _truncated_pcg(matvec, precond, g, rtol, max_iter):
    """Preconditioned CG for ``H d = -g`` from d = 0, stopped at the first direction of
    non-positive curvature (Steihaug): every iterate is then a descent direction of a
    function with gradient g.  Serial dot products (the same for any thread count)."""
    d = np.zeros(g.shape[0])
    r = -g
    z = precond(r)
    p = z.copy()
    rz = dot(r, z)
    rz0 = rz
    for k in range(max_iter):
        if not (rz > rtol * rtol * rz0):
            break
        Hp = matvec(p)
        kappa = dot(p, Hp)
        if not (kappa > 0.0):
            return (p if k == 0 else d), True
        alpha = rz / kappa
        d = d + alpha * p
        r = r - alpha * Hp
        z = precond(r)
        rz_new = dot(r, z)
        p = z + (rz_new / rz) * p
        rz = rz_new
    return d, False


class ImplicitStepper(PoseStepper):
    """Backward-Euler steps of one engine's model (see the module docstring)."""

    name = "implicit"
    solve_failure = "did not converge"
    remedy = ("the Newton solve fails or the error bound cannot be met; raise implicit_max_newton, step_error or "
              "implicit_tol, lower dt_min or dt_fixed, or use integrator: euler (docs/speed_accuracy.md, "
              "'Implicit integrator')")

    def __init__(self, engine):
        super().__init__(engine)
        cfg = engine.cfg
        self.tol = float(cfg["implicit_tol"])
        self.max_newton = int(cfg["implicit_max_newton"])
        # the incremental potential is a merit function only for conservative laws: rods'
        # unsmoothed closest-point rule, ellipses' chord law without an onset ramp
        self.conservative = self.model.smoothing == 0.0
        self.energy_evaluations = 0
        self.jacobians = 0
        self.trace = []  # incremental potential of each Newton iterate of the last solve

    # -- one Newton solve ----------------------------------------------------------
    def _jacobian(self, n, q, g1, dt, w):
        """J = I - dt M dF/dq at q, in blocks, with its ILU(0) factors (``StepSystem``)."""
        m = self.model
        x, y, th = self._poses(n, q)
        D.particle_bodies(n, m, g1, th, w)
        self.jacobians += 1
        return StepSystem(*step_system(n, m, self.grid, x, y, th, w, mobilities(n, w), dt))

    def _hessians(self, n, q, g1, dt, w):
        """The contact potential's Hessian at q: COO (rows, cols, values, values
        projected pair by pair onto the PSD cone) and the mobilities (3n,)."""
        m = self.model
        x, y, th = self._poses(n, q)
        D.particle_bodies(n, m, g1, th, w)
        self.jacobians += 1
        return potential_hessian(n, m, self.grid, x, y, th, w), mobilities(n, w)

    @staticmethod
    def _newton_direction(n, rows, cols, vals, mob, dt, grad):
        """Truncated-PCG solution of ``H d = -grad``; returns (d, hit negative curvature)."""
        indptr, indices, data, inv = hessian_matrix(n, rows, cols, vals, mob, dt)
        return _truncated_pcg(lambda z: csr_matvec(indptr, indices, data, z), lambda z: block_solve(inv, z),
                              grad, rtol=1e-2, max_iter=100)

    def _incremental_potential(self, n, q, qn, g1, dt, w):
        m = self.model
        x, y, th = self._poses(n, q)
        D.particle_bodies(n, m, g1, th, w)
        self.energy_evaluations += 1
        return kinetic_term(n, q, qn, w.mut, w.mur, dt) + contact_energy(n, m, self.grid, x, y, w)

    @staticmethod
    def _linear_solve(J, b):
        """Newton's linear solve, to a relative residual of 1e-3."""
        return J.solve(b, 1e-3, 3)[0]

    def _solve(self, n, qn, g0, g1, dt, scale, w, v_guess):
        """Positions at t + dt; returns (q, v(q), converged): by minimising the
        incremental potential where the contact law is conservative, else by Newton
        on the residual."""
        if self.conservative:
            return self._solve_energy(n, qn, g1, dt, scale, w, v_guess)
        return self._solve_residual(n, qn, g1, dt, scale, w, v_guess)

    def _residual_of(self, n, qn, g1, dt, scale, w):
        """The function q -> (v(q), R(q) = q - q^n - dt v(q), largest and summed square
        scaled residual) of one step."""
        scratch = np.zeros(8, dtype=np.int64)

        def residual(q):
            v, _ = self._velocity(n, q, g1, w, scratch)
            R = q - qn - dt * v
            sR = scale * R
            return v, R, _max_abs(sR), dot(sR, sR)

        return residual

    def _solve_energy(self, n, qn, g1, dt, scale, w, v_guess):
        """Newton's method on the incremental potential E (IPC-style): the direction
        from truncated PCG on E's Hessian (always a descent direction), a backtracking
        line search on E itself (Armijo), from the explicit predictor or q^n, whichever
        has the lower E.  Converged when the largest scaled residual is at most
        ``implicit_tol``.  E decreases at every iterate; where its decrease drowns in
        the rounding of E (near convergence) a step is accepted if it lowers the
        residual instead.
        """
        residual = self._residual_of(n, qn, g1, dt, scale, w)

        def potential(q):
            return self._incremental_potential(n, q, qn, g1, dt, w)

        q = qn + dt * v_guess
        E = potential(q)
        E_n = potential(qn)
        if not (E <= E_n):
            q, E = qn.copy(), E_n
        v, R, r_max, r_sq = residual(q)
        self.trace = [E]
        for _ in range(self.max_newton):
            if r_max <= self.tol:
                return q, v, True
            if r_max != r_max:
                return q, v, False
            (rows, cols, h_true, h_proj), mob = self._hessians(n, q, g1, dt, w)
            grad = R / (dt * mob)
            # the true Hessian first (Newton converges fast near the solution); where it
            # is indefinite or its full step does not lower E enough, the projected one
            # with a backtracking line search
            qt = None
            d, negative = self._newton_direction(n, rows, cols, h_true, mob, dt, grad)
            slope = dot(grad, d)
            if not negative and slope < 0.0:
                Et = potential(q + d)
                if Et <= E + 1e-4 * slope:
                    qt = q + d
            if qt is None:
                d, _neg = self._newton_direction(n, rows, cols, h_proj, mob, dt, grad)
                slope = dot(grad, d)
                if not (slope < 0.0):  # rounding only: preconditioned steepest descent
                    d = -grad * dt * mob
                    slope = dot(grad, d)
                qt, Et = self._line_search(q, d, E, slope, r_sq, potential, residual)
                if qt is None:
                    return q, v, False
            vt, Rt, rt_max, rt_sq = residual(qt)
            q, E, v, R, r_max, r_sq = qt, Et, vt, Rt, rt_max, rt_sq
            self.trace.append(E)
        return q, v, r_max <= self.tol

    @staticmethod
    def _line_search(q, d, E, slope, r_sq, potential, residual):
        """Backtracking (Armijo) on the incremental potential along d; where E's change
        is within its rounding, a step that lowers the residual is taken instead.
        Returns (the new point, its E), or (None, None) below a step of 1/1024."""
        rounding = 1e-12 * abs(E)
        alpha = 1.0
        while alpha >= 1.0 / 1024:
            qt = q + alpha * d
            Et = potential(qt)
            if Et <= E + 1e-4 * alpha * slope:
                return qt, Et
            if abs(Et - E) <= rounding and residual(qt)[3] < r_sq:
                return qt, Et
            alpha *= 0.5
        return None, None

    def _solve_residual(self, n, qn, g1, dt, scale, w, v_guess):
        """Positions at t + dt for a non-conservative law (rods' smoothed rules);
        returns (q, v(q), converged).

        Newton with the sparse Jacobian at every iterate, from the explicit predictor
        ``q^n + dt v_guess`` (or q^n, whichever has the smaller residual); a
        backtracking line search on the mean square scaled residual; converged when
        the largest scaled residual is at most ``implicit_tol``.
        """
        residual = self._residual_of(n, qn, g1, dt, scale, w)

        q = qn + dt * v_guess
        v, R, r_max, r_sq = residual(q)
        v_n, R_n, r_max_n, r_sq_n = residual(qn)
        if not (r_sq <= r_sq_n):
            q, v, R, r_max, r_sq = qn.copy(), v_n, R_n, r_max_n, r_sq_n
        for _ in range(self.max_newton):
            if r_max <= self.tol:
                return q, v, True
            if r_max != r_max:
                return q, v, False
            d = self._linear_solve(self._jacobian(n, q, g1, dt, w), -R)
            alpha = 1.0
            while True:
                qt = q + alpha * d
                vt, Rt, rt_max, rt_sq = residual(qt)
                if rt_sq < r_sq:
                    break
                alpha *= 0.5
                if alpha < 1.0 / 16:
                    return q, v, False
            q, v, R, r_max, r_sq = qt, vt, Rt, rt_max, rt_sq
        return q, v, r_max <= self.tol


def _contact_set_changed(at_start, at_end):
    """Whether the touching pairs or wall contacts changed in number between two
    counted force evaluations (a contact gained and one lost in the same step escape it:
    the estimate is then filtered as before)."""
    return at_start[C_CONTACTS] != at_end[C_CONTACTS] or at_start[C_WALL_CONTACTS] != at_end[C_WALL_CONTACTS]


class LinearImplicitStepper(ImplicitStepper):
    """Linearly implicit Euler (Rosenbrock-Euler): backward Euler's first Newton
    iteration from ``q^n``, taken as the step.

    One Jacobian ``J = I - dt M dF/dq`` at ``(q^n, g^{n+1})`` and one GMRES solve of
    ``J (q - q^n) = dt v(q^n; g^{n+1})`` per step: no iteration to convergence, so no
    tolerance to meet and nothing for a kink to stall.  It is exact for linear
    contact forces and first order like backward Euler; stable for a stiff mode as far
    as the linearisation holds (within a step, the Hertz and chord laws stiffen with
    depth and the contact set changes, which the error estimate has to catch).

    Step control is the shared estimate ``dt/2 |v(q^{n+1}) - v(q^n)|`` filtered through
    ``J^{-1}`` (Shampine's estimate for stiff methods): a stiff mode the step damps
    without resolving it changes the velocity a lot but the state little, and the
    filter weighs it by that change of state, ``dt mu k`` smaller.  Both solves stop at
    a residual of a tenth of ``step_error`` (a length, so the solve's error is stated in
    the same units as the step's; with fixed steps too), the step's solve also at 1e-4
    of its right-hand side (at short steps the step itself is below ``step_error``).
    A solve whose GMRES does not get there, or whose end state is not finite, counts as
    failed: the step is halved.
    """

    name = "linear_implicit"
    solve_failure = "failed (GMRES short of its tolerance or a non-finite end state)"
    remedy = ("the error bound cannot be met or GMRES does not converge; raise step_error, lower dt_min or "
              "dt_fixed, or use integrator: euler (docs/speed_accuracy.md, 'Linearly implicit Euler')")
    # GMRES's tolerance in units of step_error: a residual r of J x = b leaves an error
    # J^{-1} r in x, at most |r| where the contact Hessian H is positive semidefinite
    # (J = I + dt M H); a growing (buckling) mode amplifies it by 1 / (1 - dt lambda)
    solve_fraction = 0.1
    relative_tol = 1e-4
    # filter a failed estimate again where the contact set changed (_estimate); off only
    # in tests/bench/second_filter.py, which measures it against the single filter
    second_filter = True

    def __init__(self, engine):
        super().__init__(engine)
        # the last step's system matrix and its filter tolerance, for the error estimate,
        # and the end state to filter a failed estimate at again (see _estimate)
        self._filter_system = None
        self._end_state = None

    def _solve(self, n, qn, g0, g1, dt, scale, w, v_guess):
        at_start = np.zeros(N_COUNTERS, dtype=np.int64)
        vn, _ = self._velocity(n, qn, g1, w, at_start, count=True)  # at the end-of-step lengths
        J = self._jacobian(n, qn, g1, dt, w)
        # a length bound on the solve's displacement error (theta scaled by the
        # largest bounding radius)
        atol = self.solve_fraction * self.step_error / float(np.max(scale))
        self._filter_system = (J, atol / (0.5 * dt))
        self._end_state = None
        b = dt * vn
        # at short steps the step itself is below step_error: a relative bound keeps
        # the solve accurate against it (and the method first order at fixed steps)
        d, ok = self._gmres_solve(J, b, min(atol, self.relative_tol * np.sqrt(dot(b, b))))
        q = qn + d
        at_end = np.zeros(N_COUNTERS, dtype=np.int64)
        v, _ = self._velocity(n, q, g1, w, at_end, count=True)
        if _contact_set_changed(at_start, at_end):
            self._end_state = (q, g1, w)  # for a second estimate (_estimate)
        return q, v, bool(ok and np.all(np.isfinite(v)))

    @staticmethod
    def _gmres_solve(J, b, atol):
        """``J x = b`` to a residual of at most ``atol`` (2-norm); returns (x, whether
        it got there)."""
        norm = np.sqrt(dot(b, b))
        if norm == 0.0:
            return np.zeros_like(b), True
        x, rel = J.solve(b, atol / norm, 5)
        return x, bool(rel * norm <= atol)

    def _error_change(self, dv):
        """``J^{-1} dv`` (Shampine's filter), solved to a tenth of the error bound."""
        J, atol = self._filter_system
        return self._gmres_solve(J, dv, atol)[0]

    def _estimate(self, dt, scale, dv, n):
        """The filtered estimate; where it fails and the contact set changed within the
        step, filtered again through J at the end state.

        A contact that starts within the step is a stiff mode the step's J (at q^n) does
        not have: its force enters the estimate in full although the state it moves is
        ``1 + dt mu k`` times smaller.  That was the most common cause of rejected
        attempts (docs/speed_accuracy.md, section 6).  The end state's J has the contact.
        Only a failed estimate is filtered again, so every step accepted before still is;
        the second filter can only accept more, and it is meant for gained contacts
        (where a contact ended, the end state's J lacks a stiff mode the step's had, and
        damps that particle's change less)."""
        err = super()._estimate(dt, scale, dv, n)
        if err > self.step_error and self._end_state is not None and self.second_filter:
            q, g1, w = self._end_state
            self._end_state = None
            self._filter_system = (self._jacobian(n, q, g1, dt, w), self._filter_system[1])
            err = super()._estimate(dt, scale, dv, n)
        return err
