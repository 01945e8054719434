"""What the pose-vector integrators (``implicit``, ``rkc``) share: the state as one
vector ``q = [x.., y.., theta..]``, velocities of a trial state, the outer loop of
growth, removal and division, and step control by a local error estimate.

The outer loop (:meth:`PoseStepper.advance`) does what ``dynamics.advance`` does for the
explicit methods: checks (non-finite, contact measure) at the start of every step, one
step of the subclass's ``_solve``, growth, wrap, removal at open boundaries, division.
Step control: the local error of a first-order step is about
``dt/2 |v(q^{n+1}) - v(q^n)|`` per outline point; a step whose largest estimate exceeds
``step_error`` is rejected and retried shorter, and the next step is
``dt * clip(0.9 sqrt(step_error / err), 0.2, 2)`` within ``[dt_min, dt_max]``.  A uniform
flow changes no velocity, so it costs no steps.  A ``_solve`` that fails halves the
step; below ``dt_min`` the run stops with the documented error.  The proposed next step
is part of the state (``dt_next``), so a resumed run is byte-identical.

Pair lists with a skin: these methods evaluate velocities many times per step (stages,
power iterations, Newton iterates) at states that differ little, so the cell-list search
(about 40% of a rod evaluation) is made once with widened bounding circles and reused
until some particle has moved plus grown its bounding radius by half the skin
(``neighbour_skin``, in W), or the particles change (a division or removal).  A reused
list yields exactly the touching pairs of a fresh one; only their order may differ,
which changes sums in the last bits.  The list starts afresh at every ``advance`` call
(every snapshot interval), so resumed runs stay byte-identical.
"""

import numpy as np

from ..shapes import shape as shape_of
from . import dynamics as D
from .model import C_DIVISIONS, C_REMOVED, C_STEPS, Grid, new_work


class PairList:
    """A candidate-pair list with a skin and the check that it still holds."""

    def __init__(self, model, grid, cfg, skin):
        self.skin = 0.0
        self.grid = grid
        if skin > 0.0:
            # cells wide enough for the widened circles (a fixed grid is rebuilt so; a
            # periodic width too narrow for three such cells keeps skin 0)
            from ..domains import domain
            cutoff = shape_of(cfg["shape"]).interaction_range(float(cfg["aspect"])) + skin * model.width
            x0, y0, cell, nx, ny, grows = domain(cfg).cell_grid(cutoff)
            if not (model.period > 0.0 and nx < 3):
                self.skin = skin * model.width
                self.grid = Grid(x0=float(x0), y0=float(y0), cell=float(cell), nx=int(nx), ny=int(ny),
                                 period=grid.period, grows=bool(grows))
        self.pairs = None
        self.builds = 0
        self.uses = 0

    def forget(self):
        self.pairs = None

    def velocities(self, n, m, x, y, th, g, w, counters, count, q):
        """``dynamics.velocities`` at the poses (x wrapped, y, th) of the unknowns q."""
        if self.skin == 0.0:
            return D.velocities(n, m, self.grid, x, y, th, g, w, counters, count)
        D.particle_bodies(n, m, g, th, w)  # the bounding radii at this state (and the rest of the bodies)
        rb = w.rb[:n]
        if self.pairs is not None and self.q0.shape[0] == q.shape[0]:
            moved = np.hypot(q[:n] - self.q0[:n], q[n:2 * n] - self.q0[n:2 * n])
            if np.max(moved + np.maximum(rb - self.rb0, 0.0)) > 0.5 * self.skin:
                self.pairs = None
        else:
            self.pairs = None
        if self.pairs is None:
            self.pairs = D.skin_pairs(n, self.grid, x, y, w.rb, self.skin)
            self.q0 = q.copy()
            self.rb0 = rb.copy()
            self.builds += 1
        self.uses += 1
        first, pj, pdx = self.pairs
        return D.velocities_listed(n, m, x, y, w, first, pj, pdx, counters, count)


def mobilities(n, w):
    """Mobility of each unknown (3n,): translational for x and y, rotational for theta."""
    return np.concatenate([w.mut[:n], w.mut[:n], w.mur[:n]])


def outline_speed(dv, n):
    """Largest |dv_x, dv_y| + |dv_theta| r_b over particles (dv already scaled)."""
    return float(np.max(np.hypot(dv[:n], dv[n:2 * n]) + np.abs(dv[2 * n:]))) if n else 0.0


class PoseStepper:
    """Base of the integrators that step the pose vector from Python (subclasses give
    ``_solve(n, qn, g0, g1, dt, scale, w, v0) -> (q, v(q; g1), ok)`` and ``name``)."""

    name = "?"
    solve_failure = "failed"
    remedy = ""

    def __init__(self, engine):
        self.engine = engine
        self.model = engine.model
        self.grid = engine.grid
        self.step_error = float(engine.cfg["step_error"])
        self.force_evaluations = 0
        self.rejected = 0
        self.failure = ""
        self.pair_list = PairList(self.model, self.grid, engine.cfg, float(engine.cfg["neighbour_skin"]))

    def _poses(self, n, q):
        """(x, y, theta) arrays of the unknowns, x wrapped into the period (the unknowns
        themselves stay unwrapped, so that R = q - q^n is continuous)."""
        x = q[:n].copy()
        if self.model.period > 0.0:
            D.wrap_all(n, x, self.model.period)
        return x, np.ascontiguousarray(q[n:2 * n]), np.ascontiguousarray(q[2 * n:])

    def _velocity(self, n, q, g, w, counters, count=False):
        """Velocities (3n,) at positions q (x may leave the period: it is wrapped for
        the cell lists only) and growth g; the speed bound and contact check too."""
        m = self.model
        x, y, th = self._poses(n, q)
        vmax, imax, worst, wi, wj = self.pair_list.velocities(n, m, x, y, th, g, w, counters, count, q)
        self.force_evaluations += 1
        return np.concatenate([w.vx[:n], w.vy[:n], w.om[:n]]), (vmax, imax, worst, wi, wj)

    def _error_change(self, dv):
        """The velocity change the error estimate measures (``dt/2`` times it): as it is
        for the explicit-stage and Newton methods; ``linear_implicit`` filters it."""
        return dv

    def _estimate(self, dt, scale, dv, n):
        """The step's error estimate, a length: ``dt/2`` times the outline speed of the
        (filtered) velocity change ``dv`` over the step."""
        return 0.5 * dt * outline_speed(scale * self._error_change(dv), n)

    # -- stepping --------------------------------------------------------------------
    def _adaptive_step(self, st, n, t, t_target, qn, g0, v0, scale, w):
        """One accepted step under the error bound (shorter retries as needed); sets
        ``st.dt_next``.  Returns (status, q, v(q), g, dt, landed on t_target)."""
        m = self.model
        dt = st.dt_next if st.dt_next > 0.0 else m.dt_max
        while True:
            dt = min(dt, m.dt_max)
            last = t + dt >= t_target
            dt_step = t_target - t if last else dt
            g1 = g0 + dt_step * st.gamma[:n]
            q, v1, ok = self._solve(n, qn, g0, g1, dt_step, scale, w, v0)
            if ok:
                err = self._estimate(dt_step, scale, v1 - v0, n)
                if err <= self.step_error:
                    break
                factor = max(0.2, 0.9 * np.sqrt(self.step_error / err))
            else:
                factor = 0.5
            self.rejected += 1
            dt = dt_step * factor
            if dt < m.dt_min:
                self.failure = self.solve_failure if not ok else "needs a smaller step for its error bound"
                return D.ERR_STEP, q, v1, g1, dt, last
        # the next step from this one's error (a step shortened to land on t_target
        # keeps the proposal it had)
        grow = 2.0 if err == 0.0 else min(2.0, 0.9 * np.sqrt(self.step_error / err))
        if not last or st.dt_next <= 0.0:
            st.dt_next = max(dt_step * grow, m.dt_min)
        return D.OK, q, v1, g1, dt_step, last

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
        self.pair_list.forget()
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
            if not m.adaptive:  # fixed step: no error control, a failed solve stops the run
                last = t + m.dt_fixed >= t_target
                dt_step = t_target - t if last else m.dt_fixed
                g1 = g0 + dt_step * st.gamma[:n]
                q, v1, ok = self._solve(n, qn, g0, g1, dt_step, scale, w, v0)
                if not ok:
                    self.failure = f"{self.solve_failure} at the fixed step dt_fixed = {m.dt_fixed:g}"
                    return D.ERR_STEP, n, next_id, t, imax, -1, dt_step
            else:
                status, q, v1, g1, dt_step, last = self._adaptive_step(st, n, t, t_target, qn, g0, v0, scale, w)
                if status != D.OK:
                    return status, n, next_id, t, imax, -1, dt_step
            st.x[:n] = q[:n]
            st.y[:n] = q[n:2 * n]
            st.theta[:n] = q[2 * n:]
            st.g[:n] = g1
            t = t_target if last else t + dt_step
            counters[C_STEPS] += 1
            D.wrap_all(n, st.x, m.period)
            changes = counters[C_REMOVED] + counters[C_DIVISIONS]
            n = D.remove_outside(n, p, m, counters)
            n, next_id = D.divide(n, next_id, p, m, counters)
            D.wrap_all(n, st.x, m.period)
            if counters[C_REMOVED] + counters[C_DIVISIONS] != changes:
                self.pair_list.forget()  # indices moved or particles changed size
            st.n, st.next_id, st.t = n, next_id, t
            if n > m.max_n:
                return D.ERR_COUNT, n, next_id, t, -1, -1, float(n)
        return D.OK, n, next_id, t, -1, -1, 0.0


