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

Solver: Newton's method, matrix-free.  ``J d = -R`` with
``J d = d - dt (v(q + e d) - v(q)) / e`` is solved by restarted GMRES (inexact Newton,
relative tolerance 0.1) in scaled unknowns (rotations times the bounding radius, so that
every component is an outline-point displacement), then a backtracking line search on
the largest scaled residual.  The dot products are serial sums in a fixed order, so the
result is the same for any thread count.

Convergence, in physical units: the residual displacement of every outline point
``|R_x|, |R_y|, r_b |R_theta|`` at most ``implicit_tol`` (a length).  Step size, by
accuracy: the local error of backward Euler is about ``dt/2 |v(q^{n+1}) - v(q^n)|`` per
outline point; a step whose largest estimate exceeds ``step_error`` is rejected and
retried shorter, and the next step is ``dt * clip(0.9 sqrt(step_error / err), 0.2, 2)``
within ``[dt_min, dt_max]``.  A uniform flow changes no velocity, so it costs no steps.
A Newton solve that does not converge in ``implicit_max_newton`` iterations rejects the
step and halves it; below ``dt_min`` the run stops with the documented error.
"""

import numpy as np

from .._numba import jit
from . import dynamics as D
from .model import C_STEPS, new_work


@jit()
def _dot(a, b):
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * b[i]
    return s


@jit()
def _max_abs(a):
    m = 0.0
    for i in range(a.shape[0]):
        v = abs(a[i])
        if not (v <= m):  # NaN propagates
            m = v
    return m


def _gmres(matvec, b, rtol, restart, max_restarts):
    """Restarted GMRES for ``A x = b`` from x = 0 with serial dot products (the same
    result for any thread count); returns (x, relative residual)."""
    n = b.shape[0]
    x = np.zeros(n)
    beta0 = np.sqrt(_dot(b, b))
    if beta0 == 0.0:
        return x, 0.0
    r = b.copy()
    rel = 1.0
    for _ in range(max_restarts):
        beta = np.sqrt(_dot(r, r))
        V = np.zeros((restart + 1, n))
        H = np.zeros((restart + 1, restart))
        V[0] = r / beta
        k_used = 0
        for k in range(restart):
            w = matvec(V[k])
            for j in range(k + 1):
                H[j, k] = _dot(w, V[j])
                w = w - H[j, k] * V[j]
            H[k + 1, k] = np.sqrt(_dot(w, w))
            k_used = k + 1
            e1 = np.zeros(k + 2)
            e1[0] = beta
            y, *_ = np.linalg.lstsq(H[: k + 2, : k + 1], e1, rcond=None)
            res = np.sqrt(_dot(e1 - H[: k + 2, : k + 1] @ y, e1 - H[: k + 2, : k + 1] @ y))
            rel = res / beta0
            if H[k + 1, k] == 0.0 or rel <= rtol:
                break
            V[k + 1] = w / H[k + 1, k]
        x = x + V[:k_used].T @ y
        if rel <= rtol:
            break
        r = b - matvec(x)
    return x, rel


class ImplicitStepper:
    """Backward-Euler steps of one engine's model (see the module docstring)."""

    def __init__(self, engine):
        self.engine = engine
        self.model = engine.model
        self.grid = engine.grid
        cfg = engine.cfg
        self.step_error = float(cfg["step_error"])
        self.tol = float(cfg["implicit_tol"])
        self.max_newton = int(cfg["implicit_max_newton"])
        self.force_evaluations = 0
        self.rejected = 0
        self.failure = ""

    # -- velocities of a trial state ---------------------------------------------
    def _velocity(self, n, q, g, w, counters, count=False):
        """Velocities (3n,) at positions q (x may leave the period: it is wrapped for
        the cell lists only) and growth g; the speed bound and contact check too."""
        m = self.model
        x = q[:n].copy()
        if m.period > 0.0:
            D.wrap_all(n, x, m.period)
        y = np.ascontiguousarray(q[n:2 * n])
        th = np.ascontiguousarray(q[2 * n:])
        vmax, imax, worst, wi, wj = D.velocities(n, m, self.grid, x, y, th, g, w, counters, count)
        self.force_evaluations += 1
        return np.concatenate([w.vx[:n], w.vy[:n], w.om[:n]]), (vmax, imax, worst, wi, wj)

    # -- one Newton solve ----------------------------------------------------------
    def _solve(self, n, qn, g1, dt, scale, w, counters):
        """Positions at t + dt; returns (q, v(q), converged)."""
        scratch = np.zeros(8, dtype=np.int64)
        q = qn.copy()
        v, _ = self._velocity(n, q, g1, w, scratch)
        R = q - qn - dt * v
        r_norm = _max_abs(scale * R)
        for _ in range(self.max_newton):
            if r_norm <= self.tol:
                return q, v, True
            if r_norm != r_norm:
                return q, v, False
            q_scale = 1.0 + np.sqrt(_dot(q, q) / q.shape[0])

            def matvec(z, q=q, v=v):
                dq = z / scale
                nz = np.sqrt(_dot(dq, dq) / dq.shape[0])
                if nz == 0.0:
                    return z.copy()
                eps = 1e-7 * q_scale / nz
                vp, _ = self._velocity(n, q + eps * dq, g1, w, scratch)
                return z - dt * scale * (vp - v) / eps

            z, _rel = _gmres(matvec, -scale * R, rtol=0.1, restart=30, max_restarts=2)
            d = z / scale
            alpha = 1.0
            while alpha >= 1.0 / 64:
                qt = q + alpha * d
                vt, _ = self._velocity(n, qt, g1, w, scratch)
                Rt = qt - qn - dt * vt
                rt = _max_abs(scale * Rt)
                if rt < r_norm:
                    q, v, R, r_norm = qt, vt, Rt, rt
                    break
                alpha *= 0.5
            else:
                return q, v, False
        return q, v, r_norm <= self.tol

    # -- stepping --------------------------------------------------------------------
    def advance(self, st, t_target, counters):
        """Step ``st`` in place until ``t_target`` (reached exactly) or an error; returns
        the status tuple of ``dynamics.advance``."""
        m = self.model
        p = st.particles()
        cap = st.x.shape[0]
        w = new_work(cap)
        t = st.t
        n = st.n
        next_id = st.next_id
        while t < t_target:
            if 2 * n + 2 > cap:
                st.n, st.next_id, st.t = n, next_id, t
                return D.NEED_CAPACITY, n, next_id, t, -1, -1, 0.0
            bad = D.first_nonfinite(n, p)
            if bad >= 0:
                return D.ERR_NONFINITE, n, next_id, t, bad, -1, np.nan
            qn = np.concatenate([st.x[:n], st.y[:n], st.theta[:n]])
            g0 = st.g[:n].copy()
            v0, (vmax, imax, worst, wi, wj) = self._velocity(n, qn, g0, w, counters, count=True)
            if vmax != vmax or vmax == np.inf:
                return D.ERR_NONFINITE, n, next_id, t, imax, -1, vmax
            if worst > m.max_measure:
                return D.ERR_OVERLAP, n, next_id, t, wi, wj, worst
            rb = w.rb[:n].copy()
            scale = np.concatenate([np.ones(2 * n), rb])
            dt = st.dt_next if st.dt_next > 0.0 else m.dt_max
            while True:
                dt = min(dt, m.dt_max)
                last = t + dt >= t_target
                dt_step = t_target - t if last else dt
                g1 = g0 + dt_step * st.gamma[:n]
                q, v1, ok = self._solve(n, qn, g1, dt_step, scale, w, counters)
                if ok:
                    dv = scale * (v1 - v0)
                    err = 0.5 * dt_step * _outline_speed(dv, n)
                    if err <= self.step_error:
                        break
                    factor = max(0.2, 0.9 * np.sqrt(self.step_error / err))
                else:
                    factor = 0.5
                self.rejected += 1
                dt = dt_step * factor
                if dt < m.dt_min:
                    why = "did not converge" if not ok else "needs a smaller step for its error bound"
                    self.failure = why
                    return D.ERR_STEP, n, next_id, t, imax, -1, dt
            # accepted: the next step from this one's error (not shortened by landing)
            grow = 2.0 if err == 0.0 else min(2.0, 0.9 * np.sqrt(self.step_error / err))
            if not last:
                st.dt_next = max(dt_step * grow, m.dt_min)
            elif st.dt_next <= 0.0:
                st.dt_next = max(dt_step * grow, m.dt_min)
            st.x[:n] = q[:n]
            st.y[:n] = q[n:2 * n]
            st.theta[:n] = q[2 * n:]
            st.g[:n] = g1
            t = t_target if last else t + dt_step
            counters[C_STEPS] += 1
            D.wrap_all(n, st.x, m.period)
            n = D.remove_outside(n, p, m, counters)
            n, next_id = D.divide(n, next_id, p, m, counters)
            D.wrap_all(n, st.x, m.period)
            st.n, st.next_id, st.t = n, next_id, t
            if n > m.max_n:
                return D.ERR_COUNT, n, next_id, t, -1, -1, float(n)
        return D.OK, n, next_id, t, -1, -1, 0.0


def _outline_speed(dv, n):
    """Largest |dv_x, dv_y| + |dv_theta| r_b over particles (dv already scaled)."""
    return float(np.max(np.hypot(dv[:n], dv[n:2 * n]) + np.abs(dv[2 * n:]))) if n else 0.0
