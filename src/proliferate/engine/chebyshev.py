"""Runge-Kutta-Chebyshev steps: explicit, but stable far beyond the Euler limit
(issue 10).

Why this method: the overdamped contact dynamics ``q' = v(q) = M F(q)`` is stiff with a
real spectrum (for conservative laws ``M^{1/2} K M^{1/2}`` is symmetric), which is the
case Chebyshev methods are made for.  An s-stage first-order damped RKC step (Verwer,
Hundsdorfer and Sommeijer 1990; Sommeijer, Shampine and Verwer 1997) is stable on the
real interval ``[-beta(s), 0]`` of ``dt * lambda`` with ``beta(s) ~ 1.9 s^2``, against 2
for Euler: s force evaluations buy a step about s^2 Euler steps long, so a step set by
accuracy costs ``~ sqrt(dt rho)`` evaluations.  It needs no Jacobian, no linear solve and
no smoothness: the kink of the rods' closest-point law, the chord law's singular onset
and contact changes inside a step are as harmless as for Euler.  (Backward Euler's
Newton solve is defeated by exactly those, docs/speed_accuracy.md section 6.)

Stages (``w0 = 1 + damping / s^2``, ``w1 = T_s(w0) / T_s'(w0)``, ``b_j = 1 / T_j(w0)``,
``T_j`` the Chebyshev polynomials)::

    Y_0 = q^n,  Y_1 = Y_0 + (w1 / w0) dt v(Y_0)
    Y_j = 2 w0 (b_j / b_{j-1}) Y_{j-1} - (b_j / b_{j-2}) Y_{j-2} + 2 w1 (b_j / b_{j-1}) dt v(Y_{j-1})
    q^{n+1} = Y_s

each rate evaluated with the particle lengths at the stage's own time ``t + c_j dt``
(``c_j = w1 T_j'(w0) / T_j(w0)``), then growth ``g += dt gamma``.  ``s`` is the smallest with
``beta(s) >= 1.2 dt rho``, ``rho`` the spectral radius of ``dv/dq`` from a nonlinear
power iteration (finite differences of v, warm-started from the last eigenvector),
renewed every ``RHO_EVERY`` steps, whenever the particle count has changed by more than
``RENEW_FRACTION`` since the last estimate (by divisions or removals; below 100
particles that is every one; warm-started from the old eigenvector on the particles that
kept their index), after every rejected step and at every snapshot (so that resumed runs are byte-identical).
A step that goes unstable, ends beyond the contact bound (``max_overlap`` /
``max_chord``) or moves an outline point further than a stable step can (twice dt times
the fastest start speed, plus 0.05 W: an unstable mode that flung a particle clear of its
contacts; checked at fixed steps too) is retried once with rho the larger of a fresh
estimate doubled and the Gershgorin bound of the assembled Jacobian (a true bound at the step's start): the estimate can lag a stiff mode that a
contact formed by growth adds between two estimates, and a power iteration can miss one.
Stable by construction, the retry is kept if finite and within the contact bound (its
error is then the step's own inaccuracy, not an unstable mode).  The step itself is set
by accuracy (``stepper.PoseStepper``); ``rkc_max_stages`` caps s, and a step that
would need more is shortened.
"""

import functools

import numpy as np

from . import dynamics as D
from .jacobian import force_jacobian
from .stepper import PoseStepper, mobilities, outline_speed

DAMPING = 0.05     # the standard choice (the default of rkc_damping): |P(z)| <= 0.95 on the stiff part
SAFETY = 1.2       # beta(s) >= SAFETY * dt * rho
RHO_EVERY = 25     # steps between spectral-radius estimates
RENEW_FRACTION = 0.01  # ... or sooner, once the count has changed by more than this fraction
RHO_ITERATIONS = 12
RHO_TOLERANCE = 0.05
MOTION_FACTOR = 2.0  # a step moving an outline point by more than this x dt |v0| ...
MOTION_FLOOR = 0.05  # ... plus this many W went unstable


@functools.lru_cache(maxsize=4)
def _start_pattern(size):
    """A fixed pattern with a component along every unknown (power-iteration start)."""
    out = np.cos(np.arange(size) * 0.7548776662)
    out.flags.writeable = False
    return out


def stage_coefficients(s, damping=DAMPING):
    """(w0, w1, b (s+1,), beta, c (s+1,)) of the s-stage first-order damped Chebyshev
    method; ``c_j`` is the time (fraction of the step) at which stage j is consistent."""
    w0 = 1.0 + damping / (s * s)
    T = np.empty(s + 1)
    dT = np.empty(s + 1)
    T[0], T[1], dT[0], dT[1] = 1.0, w0, 0.0, 1.0
    for j in range(2, s + 1):
        T[j] = 2.0 * w0 * T[j - 1] - T[j - 2]
        dT[j] = 2.0 * T[j - 1] + 2.0 * w0 * dT[j - 1] - dT[j - 2]
    w1 = T[s] / dT[s]
    return w0, w1, 1.0 / T, (1.0 + w0) / w1, w1 * dT / T


def stability_bound(s, damping=DAMPING):
    """beta(s): the method is stable for dt * lambda in [-beta(s), 0]."""
    return stage_coefficients(s, damping)[3]


def stages_for(dt_rho, max_stages, damping=DAMPING):
    """Smallest s (>= 1) with beta(s) >= SAFETY * dt_rho, or max_stages."""
    need = SAFETY * dt_rho
    s = max(1, int(np.ceil(np.sqrt(need / 1.9))) - 1)
    while s < max_stages and stability_bound(s, damping) < need:
        s += 1
    return min(s, max_stages)


def chebyshev_step(q, v0, dt, s, velocity, damping=DAMPING):
    """One s-stage step from q (``v0`` the rate at q and the step's start);
    ``velocity(y, c)`` is the rate of state y at the fraction c of the step.  For
    ``velocity(y, c) = lambda y`` the result is ``P_s(dt lambda) q`` with
    ``P_s(z) = T_s(w0 + w1 z) / T_s(w0)``."""
    w0, w1, b, _beta, c = stage_coefficients(s, damping)
    prev = q
    cur = q + (w1 / w0) * dt * v0
    for j in range(2, s + 1):
        rate = velocity(cur, c[j - 1])
        nxt = (2.0 * w0 * b[j] / b[j - 1]) * cur - (b[j] / b[j - 2]) * prev + (2.0 * w1 * b[j] / b[j - 1]) * dt * rate
        prev, cur = cur, nxt
    return cur


class ChebyshevStepper(PoseStepper):
    """First-order damped Runge-Kutta-Chebyshev steps (see the module docstring)."""

    name = "rkc"
    solve_failure = "went unstable or needed more than rkc_max_stages stages"
    remedy = ("raise rkc_max_stages or step_error, lower dt_min or dt_fixed, or use integrator: euler "
              "(docs/speed_accuracy.md, 'Runge-Kutta-Chebyshev')")

    def __init__(self, engine):
        super().__init__(engine)
        self.max_stages = int(engine.cfg["rkc_max_stages"])
        # not L-stable: a stiff mode shrinks by |P| <= 1/T_s(w0) per step, not to its
        # equilibrium; more damping shrinks it faster for a shorter interval per stage
        self.damping = float(engine.cfg["rkc_damping"])
        self.rho = 0.0
        self.rho_age = RHO_EVERY  # estimate at the first step
        self.eigenvector = None
        self.stage_count = 0
        self.rho_evaluations = 0
        self._rejected_seen = 0
        self.retried = 0  # steps retried with a radius at least the Gershgorin bound

    def advance(self, st, t_target, counters):
        """As ``PoseStepper.advance``; the spectral-radius estimate starts afresh at every
        call (every snapshot interval), so that a run resumed from a checkpoint takes
        exactly the steps of the uninterrupted one."""
        self.eigenvector = None
        self.rho_age = RHO_EVERY
        return super().advance(st, t_target, counters)

    # -- the spectral radius of dv/dq ----------------------------------------------
    def spectral_radius(self, n, q, g, w, v0, scale):
        """Largest |eigenvalue| of dv/dq at q by a nonlinear power iteration: each
        iterate ``z -> (v(q + eps z/|z|) - v(q)) |z| / eps``, eps such that the largest
        perturbation has size 1e-6 W (the tangent: a secant of 1e-4 W leaves out the
        singular onset of shallow ellipse contacts, and those modes, integrated unstably,
        biased Q_yy by 0.03 on the default ellipse channel, docs/rkc_bench_secant.md); norms in scaled coordinates (rotations times the
        bounding radius).  Warm-started from the last eigenvector (mapped onto the new count
        after a division or removal)."""
        scratch = np.zeros(8, dtype=np.int64)
        # a deterministic start with every component: the force velocities plus a fixed
        # pattern, so that no mode is missed when v0 is small
        pattern = _start_pattern(3 * n) * (np.max(np.abs(scale * v0)) + 1.0) / scale
        z = self.eigenvector
        if z is not None and z.shape[0] != 3 * n and np.all(np.isfinite(z)):
            # the count changed (a division or removal): the old eigenvector, block by block
            # (x, y, theta), on the particles that kept their index; on the new particles
            # (a daughter and the pair it forms) the pattern at the same size, so that the
            # new contact's mode is in the start vector
            old, keep = z.shape[0] // 3, min(z.shape[0] // 3, n)
            z = pattern * (np.max(np.abs(self.eigenvector)) / np.max(np.abs(pattern)))
            for b in range(3):
                z[b * n:b * n + keep] = self.eigenvector[b * old:b * old + keep]
        if z is None or not np.all(np.isfinite(z)) or not np.any(z):
            z = v0 + pattern
        eps = 1e-6 * self.model.width
        rho = 0.0
        for _ in range(RHO_ITERATIONS):
            size = np.sqrt(np.dot(scale * z, scale * z))
            if not (size > 0.0):
                break
            dz = eps / size * z
            v, _ = self._velocity(n, q + dz, g, w, scratch)
            self.rho_evaluations += 1
            diff = v - v0
            new = np.sqrt(np.dot(scale * diff, scale * diff)) / eps
            z = diff
            converged = abs(new - rho) <= RHO_TOLERANCE * new
            rho = new
            if converged:
                break
        self.eigenvector = z
        return rho

    def gershgorin_bound(self, n, q, g, w):
        """An upper bound on the spectral radius of dv/dq at q: the largest absolute row
        sum of ``M^{1/2} (dF/dq) M^{1/2}`` (similar to ``M dF/dq``, so the same eigenvalues;
        Gershgorin's discs hold them all), from the assembled finite-difference Jacobian.
        No start vector can miss a mode, which the power iteration can after a division."""
        m = self.model
        x, y, th = self._poses(n, q)
        D.particle_bodies(n, m, g, th, w)
        rows, cols, vals = force_jacobian(n, m, self.grid, x, y, th, w)
        self.rho_evaluations += 4  # about the cost of four force evaluations
        root = np.sqrt(mobilities(n, w))
        sums = np.zeros(3 * n)
        np.add.at(sums, rows, np.abs(vals) * root[rows] * root[cols])
        return float(sums.max()) if n else 0.0

    # -- one step ----------------------------------------------------------------------
    def _solve(self, n, qn, g0, g1, dt, scale, w, v0):
        scratch = np.zeros(8, dtype=np.int64)
        # renewed when the count has changed by more than RENEW_FRACTION since the last
        # estimate too: a division adds a touching pair at once, and in a small colony that
        # can raise rho several-fold within the RHO_EVERY steps (a fixed 5e-3 step blew up
        # at 8 cells before), while in a large one, dividing at every step, one new pair
        # among thousands rarely moves it and a renewal at every step cost a quarter of
        # the run; warm-started, so it is cheap
        if (self.rejected > self._rejected_seen or self.rho_age >= RHO_EVERY or self.eigenvector is None
                or abs(n - self.eigenvector.shape[0] // 3) > RENEW_FRACTION * (self.eigenvector.shape[0] // 3)):
            self.rho = self.spectral_radius(n, qn, g0, w, v0, scale)
            self.rho_age = 0
            self._rejected_seen = self.rejected
        out = self._stages(n, qn, g0, g1, dt, scale, w, v0, scratch)
        if out is None:
            self.solve_failure = "needed more than rkc_max_stages stages"
            return qn, v0, False  # a shorter step
        if out[2] and out[3]:
            return out[0], out[1], True
        # the step went unstable, ends beyond the contact bound or moved too far for a
        # stable step: the estimate missed a stiff mode that appeared since it was made (a
        # contact formed by growth) or that its start vector missed; retry once with a
        # radius no mode at the start can exceed (whole runs at a fixed 5e-3 stopped this
        # way, docs/speed_accuracy.md section 8).  Stable by construction, the retry's
        # error is the fixed step's own inaccuracy, so it is kept if finite and in bounds.
        self.eigenvector = None
        self.rho = max(2.0 * self.spectral_radius(n, qn, g0, w, v0, scale), self.gershgorin_bound(n, qn, g0, w))
        self.rho_age = 0
        self.retried += 1
        out = self._stages(n, qn, g0, g1, dt, scale, w, v0, scratch)
        if out is None:
            self.solve_failure = "needed more than rkc_max_stages stages"
            return qn, v0, False
        if not out[2]:
            # say which: an unstable step, or contacts the model cannot hold at this size
            worst, bound = out[4] / self.model.width, self.model.max_measure / self.model.width
            if worst > bound:
                self.solve_failure = (f"ended, even with a radius bounding every mode at its start, with a contact of "
                                      f"{worst:.3g} W, beyond the contact bound {bound:g} W (max_overlap / max_chord; "
                                      f"the contacts are too soft for this pressure: raise the stiffness)")
            else:
                self.solve_failure = "went unstable (non-finite velocities)"
        return out[0], out[1], out[2]

    def _stages(self, n, qn, g0, g1, dt, scale, w, v0, scratch):
        """One RKC step with the current spectral radius: (q, v(q), sound, plausible,
        largest contact), sound meaning finite and within the contact bound, plausible no
        outline point moved by more than ``MOTION_FACTOR dt |v0| + MOTION_FLOOR W``; None
        if it needs more than rkc_max_stages."""
        s = stages_for(dt * self.rho, self.max_stages, self.damping)
        if SAFETY * dt * self.rho > stability_bound(s, self.damping):
            return None  # needs more stages than allowed: a shorter step
        # each stage sees the lengths of its own time: with the start-of-step lengths the
        # stages relax towards the equilibrium of the old lengths, an error of a full
        # step's growth (8x Euler's on a growing rod cluster)
        cur = chebyshev_step(qn, v0, dt, s, lambda y, c: self._velocity(n, y, g0 + c * (g1 - g0), w, scratch)[0],
                             self.damping)
        self.stage_count += s
        self.rho_age += 1
        v1, (vmax, _i, worst, _wi, _wj) = self._velocity(n, cur, g1, w, scratch)
        sound = vmax == vmax and vmax != np.inf and worst <= self.model.max_measure
        # an unstable mode can also fling a particle clear of every contact (finite, no
        # overlap; seen: a rho 17x too low after a division flung a rod 25 W out of a
        # colony of 20).  A stable step moves no further than dt |v0| along any mode
        # (|P_s(z) - 1| <= |z| on the stability interval, as for Euler), so an outline
        # point that moved much further gives the instability away, at a fixed step too;
        # the floor covers what growth within the step pushes.
        moved = outline_speed(scale * (cur - qn), n)
        bound = MOTION_FACTOR * dt * outline_speed(scale * v0, n) + MOTION_FLOOR * self.model.width
        return cur, v1, sound, moved <= bound, worst
