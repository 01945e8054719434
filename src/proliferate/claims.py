"""The paper's claims about Figures 2-5, each tested on the aggregates.

Every claim turns into one or more *effects* that the claim says are positive (for
"Q_yy < 0 for oblate rods" the effect is ``-Q_yy``; for "at least 0.9" it is
``Q_yy - 0.9``), each with a noise estimate ``s``:

- the standard error between seeds (``*_seed_std / sqrt(n_seeds)``) with two or more
  seeds;
- with one seed, for time means that have one (``NAME_time_std``: the channel's Q_yy and
  stresses, the disk's v_dev and global order), the standard deviation over time of the
  run's instantaneous values: larger than the error of a time mean when the quantity
  decorrelates within the window, so a claim that passes with it passes conservatively
  (the report says which noise was used).  Not so for a quantity that fluctuates more
  slowly: the rod disk's global order at a_d 1 spreads 1.6-2.2x more between windows than
  within one (docs/rod_ad1_long.md), and the drift check (next) catches such a run only
  when its window's two halves happen to differ;
- for fit parameters, the fit's standard error;
- otherwise none.

An effect beyond ``+k s`` holds, beyond ``-k s`` does not hold, anything else (or no
noise estimate) is not resolved.  ``k = 2`` for a noise known from many samples (a
spread over a window's frames, a fit, half a bin).  A standard error between n seeds is
itself estimated from n values, so its ``k`` is Student's t quantile with n - 1 degrees
of freedom at the one-sided level of two normal standard errors (97.7%): 4.53 for three
seeds, 14.0 for two, 2.32 for ten (``critical``).  Two standard errors from three seeds
would let a null effect pass one way or the other in 18% of cases instead of 4.6%.  Each
noise carries its own degrees of freedom (``Noise``): the seeds behind that value less
one; for a difference of two such means the fewer of the two (``combined``), where
Welch's degrees of freedom lie between that and their sum: conservative.  A claim holds
if all its effects hold, does not hold if any does not, and is otherwise not resolved.  A claim that uses a run outside the
overlap criterion (``studies.overlap``) is not resolved, and says so.

``evaluate(aggregates)`` returns the rows and the runs that decided a "not resolved"
(outside the overlap criterion, or with a drifting window); ``report_markdown`` writes
``results/claims.md``.  Every number in the report names the aggregate variables it
comes from.
"""

import dataclasses
import math

import numpy as np
import xarray as xr
from scipy import stats

from .seeds import seed_count

HOLDS, FAILS, OPEN = "holds", "does not hold", "not resolved"
SIGMAS = 2.0
LEVEL = float(stats.norm.cdf(SIGMAS))  # one-sided level of SIGMAS normal standard errors
TRANSITION = 4.0 / 3.0  # the paper's oblate-prolate transition of a_d


def critical(dof):
    """How many noise estimates an effect must be beyond: SIGMAS for a noise known from
    many samples (``dof`` infinite), Student's t at the same one-sided level for a
    standard error estimated with ``dof`` degrees of freedom (seeds - 1)."""
    return SIGMAS if math.isinf(dof) else float(stats.t.ppf(LEVEL, dof))


@dataclasses.dataclass
class Effect:
    label: str  # what is compared, with its value
    value: float  # positive if the claim is right
    noise: float  # NaN if unknown
    noise_kind: str
    dof: float = math.inf  # degrees of freedom of the noise estimate (seeds - 1 for a seed error)

    @property
    def threshold(self):
        return critical(self.dof)

    @property
    def verdict(self):
        if not np.isfinite(self.value):
            return OPEN
        if not np.isfinite(self.noise):
            return OPEN
        if self.value > self.threshold * self.noise:
            return HOLDS
        if self.value < -self.threshold * self.noise:
            return FAILS
        return OPEN


@dataclasses.dataclass(frozen=True)
class Noise:
    """A noise estimate: its size, what it is, and how many degrees of freedom it was
    estimated with (infinite for a spread over many frames, a fit or half a bin; n - 1
    for a standard error between n seeds)."""
    s: float  # NaN if unknown
    kind: str
    dof: float = math.inf


NO_NOISE = Noise(math.nan, "none")


def combined(*noises):
    """The noise of a sum or difference of independent values: sizes in quadrature,
    kinds named once each, and the fewest degrees of freedom (conservative: Welch's lie
    between the fewest and their sum)."""
    kinds = list(dict.fromkeys(n.kind for n in noises))
    return Noise(math.hypot(*(n.s for n in noises)), " and ".join(kinds), min(n.dof for n in noises))


def scaled(noise, factor):
    """The noise of ``factor`` times a value."""
    return dataclasses.replace(noise, s=abs(factor) * noise.s)


def largest(noises):
    """The largest of these noises, standing for each of them (an upper bound), with the
    fewest degrees of freedom among them."""
    noises = list(noises)
    top = max(noises, key=lambda n: n.s)
    return dataclasses.replace(top, dof=min(n.dof for n in noises))


def _beyond(effects):
    """``2 s`` or ``4.53 s``, or both, for the thresholds these effects were held to."""
    return " / ".join(f"{k:.3g} s" for k in sorted({e.threshold for e in effects}))


def _run_label(run, why=""):
    """``channel rod a_d=4`` of a (geometry, shape, a_d) run, with ``(why)`` if given."""
    g, s, a = run
    return f"{g} {s} a_d={a:g}" + (f" ({why})" if why else "")


@dataclasses.dataclass
class Result:
    claim: "Claim"
    effects: list
    runs: set  # (geometry, shape, a_d) the claim used
    note: str = ""

    def verdict_and_reason(self, flagged=(), drifting=None):
        used_bad = sorted(r for r in self.runs if r in set(flagged))
        if used_bad:
            names = ", ".join(_run_label(r) for r in used_bad)
            return OPEN, f"uses runs outside the overlap criterion ({names})"
        unsteady = sorted(r for r in self.runs if r in (drifting or {}))
        if unsteady:
            names = ", ".join(_run_label(r, drifting[r]) for r in unsteady)
            return OPEN, (f"uses runs not steady in the statistics window: {names}; a drift (with several "
                          "seeds, one they share), or with one seed a fluctuation slower than the window, whose "
                          "time spread then understates the error: run longer, or more seeds")
        if not self.effects:
            return OPEN, self.note or "the grid has no a_d values this claim is about"
        verdicts = [e.verdict for e in self.effects]
        kinds = sorted({e.noise_kind for e in self.effects})
        if FAILS in verdicts:
            bad = [e for e in self.effects if e.verdict == FAILS]
            return FAILS, f"opposite beyond {_beyond(bad)}: {'; '.join(e.label for e in bad)} (s: {', '.join(kinds)})"
        if all(v == HOLDS for v in verdicts):
            return HOLDS, f"every effect beyond {_beyond(self.effects)} (s: {', '.join(kinds)})"
        if any(not np.isfinite(e.noise) for e in self.effects):
            return OPEN, "no noise estimate (one seed, and no spread over time for this quantity): run more seeds"
        weak = [e for e in self.effects if e.verdict == OPEN]
        return OPEN, f"within {_beyond(weak)}: {'; '.join(e.label for e in weak)} (s: {', '.join(kinds)})"


@dataclasses.dataclass
class Claim:
    key: str
    figure: str
    paper: str  # the paper's statement, paraphrased closely
    test: str  # what is tested here
    sources: str  # aggregate variables
    evaluate: object  # (aggregates) -> (effects, runs, note)
    shapes: tuple = ("rod", "ellipse")  # the shapes the claim compares or is about


# -- reading the aggregates ---------------------------------------------------------

def _n_seeds(da):
    """Seeds with a finite value at one point (1 for a value without a seed axis)."""
    return int(seed_count(da)) if "seed" in da.dims else 1


def _seed_error(std, n):
    """The standard error of a mean of n seeds whose spread is ``std``."""
    return Noise(float(std) / math.sqrt(n), "seed standard error", n - 1)


def _value_and_noise(ds, name, shape, a_d):
    """Seed mean of ``name`` at (shape, a_d) and its ``Noise`` (see the module docstring)."""
    da = ds[name].sel(shape=shape, a_d=a_d)
    mean = float(da.mean("seed", skipna=True)) if "seed" in da.dims else float(da)
    n = _n_seeds(da)
    if n >= 2 and f"{name}_seed_std" in ds:
        return mean, _seed_error(ds[f"{name}_seed_std"].sel(shape=shape, a_d=a_d), n)
    if f"{name}_time_std" in ds:
        return mean, Noise(float(ds[f"{name}_time_std"].sel(shape=shape, a_d=a_d).mean("seed")), "time std of one run")
    return mean, NO_NOISE


def _excess(channel, shape, a_d):
    """abs(sigma_xx)/abs(sigma_yy) - 1 at the centre, with its noise."""
    r, noise = _value_and_noise(channel, "stress_anisotropy", shape, a_d)
    if not np.isfinite(noise.s):
        sxx, nx = _value_and_noise(channel, "sigma_xx", shape, a_d)
        syy, ny = _value_and_noise(channel, "sigma_yy", shape, a_d)
        noise = Noise(abs(r) * math.hypot(nx.s / sxx, ny.s / syy), "time std of one run")
    return r - 1.0, noise


def _q(channel, shape, a_d):
    return _value_and_noise(channel, "Q_yy", shape, a_d)


def _aspects(ds, shape, name):
    """The a_d values at which ``name`` was measured for ``shape``."""
    if shape not in ds["shape"].values:
        return []
    da = ds[name].sel(shape=shape)
    other = [d for d in da.dims if d != "a_d"]
    ok = np.isfinite(da).any(other) if other else np.isfinite(da)
    return [float(a) for a in da["a_d"].values[ok.values]]


def _effect(label, value, noise):
    return Effect(label, float(value), float(noise.s), noise.kind, noise.dof)


def _fmt(x):
    return f"{x:+.3g}" if np.isfinite(x) else "nan"


# -- Figure 2 -------------------------------------------------------------------------

def _q_sign(agg):
    ch = agg["channel"]
    effects, runs = [], set()
    for shape in ("rod", "ellipse"):
        for a in _aspects(ch, shape, "Q_yy"):
            if abs(a - TRANSITION) < 1e-9:
                continue
            q, err = _q(ch, shape, a)
            sign = 1.0 if a > TRANSITION else -1.0
            effects.append(_effect(f"{shape} a_d={a:g}: Q_yy = {q:.3f} ± {err.s:.2g}", sign * q, err))
            runs.add(("channel", shape, a))
    return effects, runs, ""


def _prolate_rods_order(agg):
    ch = agg["channel"]
    effects, runs = [], set()
    for a in _aspects(ch, "rod", "Q_yy"):
        if a >= 4.0:
            q, err = _q(ch, "rod", a)
            effects.append(_effect(f"a_d={a:g}: Q_yy = {q:.3f} ± {err.s:.2g} against 0.9", q - 0.9, err))
            runs.add(("channel", "rod", a))
    return effects, runs, "needs a_d >= 4"


def _ellipses_mirror(agg):
    ch = agg["channel"]
    effects, runs = [], set()
    have = _aspects(ch, "ellipse", "Q_yy")
    for a in have:
        inverse = [b for b in have if abs(a * b - 1.0) < 1e-9 and b > 1.0]
        for b in inverse:
            qa, na = _q(ch, "ellipse", a)
            qb, nb = _q(ch, "ellipse", b)
            mismatch = abs(qa + qb)
            effects.append(_effect(f"Q_yy({a:g}) = {qa:.3f}, Q_yy({b:g}) = {qb:.3f}: |sum| = {mismatch:.3f} against 0.15",
                                   0.15 - mismatch, combined(na, nb)))
            runs |= {("channel", "ellipse", a), ("channel", "ellipse", b)}
    return effects, runs, "needs a_d and 1/a_d in the grid"


def _oblate_rods_disordered(agg):
    ch = agg["channel"]
    effects, runs = [], set()
    for a in _aspects(ch, "rod", "Q_yy"):
        if a < 1.0 and a in _aspects(ch, "ellipse", "Q_yy"):
            qr, nr = _q(ch, "rod", a)
            qe, ne = _q(ch, "ellipse", a)
            effects.append(_effect(f"a_d={a:g}: |Q_yy| rods {abs(qr):.3f}, ellipses {abs(qe):.3f}", abs(qe) - abs(qr),
                                   combined(nr, ne)))
            runs |= {("channel", "rod", a), ("channel", "ellipse", a)}
    return effects, runs, "needs oblate a_d < 1"


def _ellipse_oblate_excess(agg):
    ch = agg["channel"]
    aspects = [a for a in _aspects(ch, "ellipse", "sigma_xx") if a < 1.0]
    if not aspects:
        return [], set(), "needs oblate a_d < 1"
    a = min(aspects)
    e, err = _excess(ch, "ellipse", a)
    return ([_effect(f"a_d={a:g}: excess {e:+.1%} ± {err.s:.1%}, within 30% ± 10%", 0.10 - abs(e - 0.30), err)],
            {("channel", "ellipse", a)}, "")


def _ellipse_prolate_excess(agg):
    ch = agg["channel"]
    effects, runs = [], set()
    for a in _aspects(ch, "ellipse", "sigma_xx"):
        if a > 1.0:
            e, err = _excess(ch, "ellipse", a)
            # inside [5%, 20%]: 10-15% with 5 points either side
            effects.append(_effect(f"a_d={a:g}: excess {e:+.1%} ± {err.s:.1%}, within [5%, 20%]", 0.075 - abs(e - 0.125), err))
            runs.add(("channel", "ellipse", a))
    return effects, runs, "needs a_d > 1"


def _rods_fall_and_invert(agg):
    ch = agg["channel"]
    have = _aspects(ch, "rod", "sigma_xx")
    lo = [a for a in have if 2.0 <= a < 4.0]
    hi = [a for a in have if a >= 4.0]
    if not lo or not hi:
        return [], set(), "needs a_d in [2, 4) and a_d >= 4"
    a0, a1 = min(lo), max(hi)
    e0, n0 = _excess(ch, "rod", a0)
    e1, n1 = _excess(ch, "rod", a1)
    return ([_effect(f"excess falls: {e0:+.1%} at {a0:g} to {e1:+.1%} at {a1:g}", e0 - e1, combined(n0, n1)),
             _effect(f"negative at a_d={a1:g}: {e1:+.1%} ± {n1.s:.1%}", -e1, n1)],
            {("channel", "rod", a0), ("channel", "rod", a1)}, "")


def _rods_minimum_near_one(agg):
    ch = agg["channel"]
    have = _aspects(ch, "rod", "sigma_xx")
    near = [a for a in have if 0.75 <= a <= 1.34]
    below = [a for a in have if a < min(near, default=0.0)]
    above = [a for a in have if min(near, default=np.inf) < a <= 2.0]
    if not near or not below or not above:
        return [], set(), "needs a_d near 1 with grid points on both sides"
    # sigma_yy is nearly the same at every a_d, so the excess ratio stands for Figure 2's
    # |sigma_xx| normalised by the largest |sigma_yy|
    a_min = min(near, key=lambda a: _excess(ch, "rod", a)[0])
    em, nm = _excess(ch, "rod", a_min)
    effects = []
    for b in (max(below), min(a for a in above if a > a_min) if any(a > a_min for a in above) else None):
        if b is None:
            continue
        eb, nb = _excess(ch, "rod", b)
        effects.append(_effect(f"excess {eb:+.1%} at {b:g} against {em:+.1%} at {a_min:g}", eb - em, combined(nb, nm)))
    return effects, {("channel", "rod", a) for a in (a_min, max(below), *above)}, ""


# -- Figure 3 -------------------------------------------------------------------------

def _v_dev_min_near_two(agg):
    dk = agg["disk"]
    effects, runs = [], set()
    for shape in ("rod", "ellipse"):
        have = _aspects(dk, shape, "v_dev")
        near = [a for a in have if 1.5 <= a <= 3.0]
        if not near:
            continue
        a2 = min(near, key=lambda a: abs(math.log(a / 2.0)))
        v2, n2 = _value_and_noise(dk, "v_dev", shape, a2)
        for b in have:
            if b == a2:
                continue
            vb, nb = _value_and_noise(dk, "v_dev", shape, b)
            effects.append(_effect(f"{shape}: v_dev {vb:.3f} at {b:g} against {v2:.3f} at {a2:g}", vb - v2, combined(nb, n2)))
            runs.add(("disk", shape, b))
        runs.add(("disk", shape, a2))
    return effects, runs, "needs a_d near 2"


def _v_dev_steeper_for_rods(agg):
    dk = agg["disk"]
    both = sorted(set(_aspects(dk, "rod", "v_dev")) & set(_aspects(dk, "ellipse", "v_dev")))
    if len(both) < 2:
        return [], set(), "needs two a_d for both shapes"
    effects = []
    for a in {both[0], both[-1]}:
        vr, nr = _value_and_noise(dk, "v_dev", "rod", a)
        ve, ne = _value_and_noise(dk, "v_dev", "ellipse", a)
        effects.append(_effect(f"a_d={a:g}: v_dev rods {vr:.3f}, ellipses {ve:.3f}", vr - ve, combined(nr, ne)))
    return effects, {("disk", s, a) for s in ("rod", "ellipse") for a in (both[0], both[-1])}, ""


def _global_order(agg):
    dk = agg["disk"]
    both = sorted(set(_aspects(dk, "rod", "xi_global")) & set(_aspects(dk, "ellipse", "xi_global")))
    aniso = [a for a in both if a >= 3.0 or a <= 1.0 / 3.0 + 1e-9] or [a for a in both if a >= 2.0 or a <= 0.5]
    effects = []
    for a in aniso:
        xr_, nr = _value_and_noise(dk, "xi_global", "rod", a)
        xe, ne = _value_and_noise(dk, "xi_global", "ellipse", a)
        effects.append(_effect(f"a_d={a:g}: xi ellipses {xe:.3f}, rods {xr_:.3f}", xe - xr_, combined(nr, ne)))
    return effects, {("disk", s, a) for s in ("rod", "ellipse") for a in aniso}, "needs anisotropic a_d"


def _fit(dk, name, shape, a):
    """A pooled-fit parameter and its ``Noise``: the larger of the fit's standard error
    and, with two or more seeds, the standard error of the seeds' own fits, held to the
    seeds' degrees of freedom whichever is larger (conservative).  For mu the fit's error
    is the distance to the end of its profile interval, one-sided where the fit sits at
    its bound mu = 1.  A zero fit error (a noiseless fit) is no estimate: NaN."""
    v = float(dk[name].sel(shape=shape, a_d=a))
    e = float(dk[f"{name}_err"].sel(shape=shape, a_d=a))
    e = e if e > 0 else math.nan
    per_seed = name.replace("fit_", "corr_")
    n = _n_seeds(dk[per_seed].sel(shape=shape, a_d=a))
    if n >= 2 and f"{per_seed}_seed_std" in dk:
        seeds = _seed_error(dk[f"{per_seed}_seed_std"].sel(shape=shape, a_d=a), n)
        return v, Noise(max(np.nan_to_num(e), seeds.s), "fit and seed standard error", seeds.dof)
    return v, Noise(e, "fit standard error")


def _ellipses_critical(agg):
    dk = agg["disk"]
    effects, runs = [], set()
    for a in _aspects(dk, "ellipse", "fit_mu"):
        if a >= 2.0 or a <= 0.5:
            mu, err = _fit(dk, "fit_mu", "ellipse", a)
            at_bound = "fit_mu_at_bound" in dk and bool(dk["fit_mu_at_bound"].sel(shape="ellipse", a_d=a) == 1)
            shown = f"mu = {mu:.3f} at its bound, - {err.s:.2g}" if at_bound else f"mu = {mu:.3f} ± {err.s:.2g}"
            effects.append(_effect(f"a_d={a:g}: {shown} against 0.95", mu - 0.95, err))
            runs.add(("disk", "ellipse", a))
    return effects, runs, "needs anisotropic a_d"


def _ellipse_decay_grows(agg):
    dk = agg["disk"]
    have = _aspects(dk, "ellipse", "fit_omega")
    if len(have) < 2:
        return [], set(), "needs two a_d"
    iso = min(have, key=lambda a: abs(math.log(a / TRANSITION)))
    effects = []
    w0, err0 = _fit(dk, "fit_omega", "ellipse", iso)
    for a in have:
        if abs(math.log(a / TRANSITION)) > abs(math.log(iso / TRANSITION)) + 0.3 and abs(math.log(a)) >= math.log(2.0):
            w, err = _fit(dk, "fit_omega", "ellipse", a)
            # decay length 1/omega: compare omega (smaller omega, longer correlations)
            effects.append(_effect(f"1/omega {1 / w:.2f} at {a:g} against {1 / w0:.2f} at {iso:g}", w0 - w, combined(err, err0)))
    return effects, {("disk", "ellipse", a) for a in have}, "needs strongly anisotropic a_d"


def _rods_tip_side_peak(agg):
    dk = agg["disk"]
    effects, runs = [], set()
    angle = dk["angle"].values
    for a in _aspects(dk, "rod", "pair_angle_density"):
        if a >= 2.0:
            continue
        d = dk["pair_angle_density"].sel(shape="rod", a_d=a)
        dens = d.mean("seed").values
        mid = (angle > 45) & (angle < 80)
        k = int(np.argmin(np.where(mid, dens, np.inf)))
        n = _n_seeds(d.isel(angle=-1))
        # the seeds' spread of the difference itself: the peak and the dip are measured on the same pairs
        noise = _seed_error((d.isel(angle=-1) - d.isel(angle=k)).std("seed", ddof=1), n) if n >= 2 else NO_NOISE
        effects.append(_effect(f"a_d={a:g}: density {dens[-1]:.4f}/deg at {angle[-1]:g} deg against the dip {dens[k]:.4f} at {angle[k]:g}",
                               dens[-1] - dens[k], noise))
        runs.add(("disk", "rod", a))
    return effects, runs, "needs a_d < 2"


# -- Figure 4 -------------------------------------------------------------------------

def _best_order(pk, shape, a):
    """Order bin of the largest mean packing, and the boxes in it."""
    phi = pk["phi_mean"].sel(shape=shape, a_d=a).values
    n = pk["n"].sel(shape=shape, a_d=a).values
    ok = np.isfinite(phi) & (n >= 20)
    if not ok.any():
        return math.nan, 0
    k = int(np.nanargmax(np.where(ok, phi, -np.inf)))
    return float(pk["xi"].values[k]), int(n[k])


HALF_BIN = Noise(0.025, "half an order bin")  # the margin of an argmax over order bins of 0.05


def _prolate_rods_pack_at_order(agg):
    pk = agg["packing"]
    have = [a for a in _aspects(pk, "rod", "phi_mean") if a >= 4.0]
    effects = []
    for a in have:
        xi, n = _best_order(pk, "rod", a)
        # no error estimate for an argmax: the margin is one order bin (0.05)
        effects.append(_effect(f"a_d={a:g}: densest at xi = {xi:.3f} ({n} boxes) against 0.8", xi - 0.8, HALF_BIN))
    return effects, {(g, "rod", a) for g in ("channel", "disk") for a in have}, "needs a_d >= 4"


def _channel_order_at_or_above_best_packing(agg):
    pk, ch = agg["packing"], agg["channel"]
    effects, runs = [], set()
    for shape in ("rod", "ellipse"):
        for a in _aspects(pk, shape, "phi_mean"):
            if a <= TRANSITION and shape == "rod":
                continue  # the paper: not for oblate rods
            if a not in _aspects(ch, shape, "Q_yy"):
                continue
            xi, _ = _best_order(pk, shape, a)
            q, nq = _q(ch, shape, a)
            effects.append(_effect(f"{shape} a_d={a:g}: |Q_yy| {abs(q):.3f} against densest xi {xi:.3f}",
                                   abs(q) - xi + HALF_BIN.s, combined(nq, HALF_BIN)))
            runs |= {("channel", shape, a), ("disk", shape, a)}
    return effects, runs, ""


# -- Figure 5 -------------------------------------------------------------------------

def _lv(agg, name, shape, a):
    """Seed-pooled local-velocity statistic of the top 1% and its Noise, with the
    degrees of freedom of the seeds behind that point (``{name}_n_seeds``); an aggregate
    written before that variable existed falls back to the grid's seed count."""
    lv = agg["local_velocity"]
    at = dict(shape=shape, a_d=a, subset="top1")
    v = float(lv[name].sel(at))
    key = f"{name}_seed_std"
    count = f"{name}_n_seeds"
    n = int(lv[count].sel(at)) if count in lv else int(lv.sizes.get("seed", 1))
    if key in lv and n >= 2:
        return v, _seed_error(lv[key].sel(at), n)
    return v, NO_NOISE


def _ellipse_ratio_follows_ae(agg):
    lv = agg["local_velocity"]
    effects = []
    have = _aspects(lv, "ellipse", "velocity_ratio")
    for a in have:
        r, err = _lv(agg, "velocity_ratio", "ellipse", a)
        ae = float(lv["a_e"].sel(a_d=a))
        effects.append(_effect(f"a_d={a:g}: ratio {r:.2f}, a_e {ae:.2f}", 0.25 - abs(r / ae - 1.0), scaled(err, 1.0 / ae)))
    return effects, {(g, "ellipse", a) for g in ("channel", "disk") for a in have}, ""


def _rod_ratio(agg):
    lv = agg["local_velocity"]
    effects = []
    have = _aspects(lv, "rod", "velocity_ratio")
    for a in have:
        r, err = _lv(agg, "velocity_ratio", "rod", a)
        ae = float(lv["a_e"].sel(a_d=a))
        dev = abs(math.log(r / ae))
        err_log = scaled(err, 1.0 / r)  # the noise of log r
        if 1.0 < a < 4.0:
            effects.append(_effect(f"a_d={a:g}: ratio {r:.2f}, a_e {ae:.2f} (within 25%?)", math.log(1.25) - dev, err_log))
        else:
            effects.append(_effect(f"a_d={a:g}: ratio {r:.2f}, a_e {ae:.2f} (off by over 1.5x?)", dev - math.log(1.5), err_log))
    return effects, {(g, "rod", a) for g in ("channel", "disk") for a in have}, ""


def _top_order_large(agg):
    lv = agg["local_velocity"]
    effects, runs = [], set()
    for shape in ("rod", "ellipse"):
        have = _aspects(lv, shape, "local_order")
        for a in {a for a in have if a <= 0.5 or a >= 4.0}:
            o, err = _lv(agg, "local_order", shape, a)
            effects.append(_effect(f"{shape} a_d={a:g}: top-1% order {o:.3f} against 0.95", o - 0.95, err))
            runs |= {("channel", shape, a), ("disk", shape, a)}
    return effects, runs, "needs strongly oblate or prolate a_d"


def _ellipse_flux_flat_with_step(agg):
    lv = agg["local_velocity"]
    have = _aspects(lv, "ellipse", "viscous_flux")
    oblate = [a for a in have if a <= 1.0]
    prolate = [a for a in have if a >= 2.0]
    if not oblate or not prolate:
        return [], set(), "needs a_d on both sides of the transition"
    vals = {a: _lv(agg, "viscous_flux", "ellipse", a) for a in have}
    effects = []
    for side, name in ((oblate, "oblate"), (prolate, "prolate")):
        f = [vals[a][0] for a in side]
        if len(f) >= 2:
            spread = (max(f) - min(f)) / np.mean(f)
            noise = scaled(largest(vals[a][1] for a in side), 1.0 / np.mean(f))
            effects.append(_effect(f"{name}: flux {min(f):.2f}-{max(f):.2f}, spread {spread:.0%} under 25%", 0.25 - spread, noise))
    fo, fp = np.mean([vals[a][0] for a in oblate]), np.mean([vals[a][0] for a in prolate])
    noise = scaled(largest(vals[a][1] for a in have), 1.0 / max(fo, fp))
    effects.append(_effect(f"step: oblate {fo:.2f} against prolate {fp:.2f}, over 25%", abs(fo - fp) / max(fo, fp) - 0.25,
                           noise))
    return effects, {(g, "ellipse", a) for g in ("channel", "disk") for a in have}, ""


def _rod_flux_suppressed(agg):
    lv = agg["local_velocity"]
    both = sorted(set(_aspects(lv, "rod", "viscous_flux")) & set(_aspects(lv, "ellipse", "viscous_flux")))
    ends = sorted({a for a in both if a <= 0.5 or a >= 4.0})
    effects = []
    for a in ends:
        fr, nr = _lv(agg, "viscous_flux", "rod", a)
        fe, ne = _lv(agg, "viscous_flux", "ellipse", a)
        effects.append(_effect(f"a_d={a:g}: flux rods {fr:.2f}, ellipses {fe:.2f}", fe - fr, combined(nr, ne)))
    return effects, {(g, s, a) for g in ("channel", "disk") for s in ("rod", "ellipse") for a in ends}, "needs strongly oblate or prolate a_d"


CLAIMS = [
    Claim("Q_yy_sign", "2A", "Q_yy < 0 for oblate and > 0 for prolate growth, the switch close to a_d = 4/3",
          "every a_d < 4/3 has Q_yy < 0 and every a_d > 4/3 has Q_yy > 0, both shapes", "channel.Q_yy", _q_sign),
    Claim("prolate_rods_full_order", "2A", "prolate rods reach maximal channel order for a_d > 4",
          "rods: Q_yy >= 0.9 at every a_d >= 4", "channel.Q_yy", _prolate_rods_order, shapes=('rod',)),
    Claim("oblate_ellipses_mirror", "2A", "oblate ellipses approximately mimic prolate ones at the inverse aspect",
          "|Q_yy(a_d) + Q_yy(1/a_d)| < 0.15 for every pair of reciprocal a_d", "channel.Q_yy", _ellipses_mirror, shapes=('ellipse',)),
    Claim("oblate_rods_disordered", "2A", "oblate rods remain largely disordered and align only a little",
          "|Q_yy| of rods below that of ellipses at every a_d < 1", "channel.Q_yy", _oblate_rods_disordered),
    Claim("ellipse_oblate_excess", "2B", "strongly oblate ellipses: up to 30% excess |sigma_xx|",
          "excess |sigma_xx|/|sigma_yy| - 1 within 30% ± 10% at the smallest a_d < 1", "channel.stress_anisotropy", _ellipse_oblate_excess, shapes=('ellipse',)),
    Claim("ellipse_prolate_excess", "2B", "ellipses: excess drops to 10-15% once a_d > 1",
          "excess within [5%, 20%] at every a_d > 1", "channel.stress_anisotropy", _ellipse_prolate_excess, shapes=('ellipse',)),
    Claim("rods_fall_and_invert", "2C", "rods: roughly linear fall of the excess for 2 < a_d < 4, then negative anisotropy",
          "excess lower at the largest a_d >= 4 than at the smallest a_d in [2, 4), and negative there", "channel.stress_anisotropy",
          _rods_fall_and_invert, shapes=('rod',)),
    Claim("rods_minimum_near_one", "2C", "rods: local minimum of |sigma_xx| near a_d = 1, steep rise below",
          "the excess at the a_d nearest 1 is below its grid neighbours on both sides", "channel.stress_anisotropy",
          _rods_minimum_near_one, shapes=('rod',)),
    Claim("v_dev_min_near_two", "3B", "v_dev is smallest near a_d = 2 for both models and rises in both directions",
          "v_dev at the a_d nearest 2 (within [1.5, 3]) below every other a_d", "disk.v_dev", _v_dev_min_near_two),
    Claim("v_dev_steeper_for_rods", "3B", "v_dev rises steeply for rods, gradually for ellipses",
          "v_dev of rods above that of ellipses at the smallest and the largest a_d", "disk.v_dev", _v_dev_steeper_for_rods),
    Claim("global_order_ellipses", "3C", "large global order for anisotropic ellipses, suppressed for rods",
          "xi_global of ellipses above rods at the most anisotropic a_d (>= 3 or <= 1/3; else >= 2 or <= 0.5)", "disk.xi_global",
          _global_order),
    Claim("rods_tip_side_peak", "3D", "rods with a_d < 2 show a second peak of touching-pair angles at 90 degrees",
          "the density in the last angle bin above its dip between 45 and 80 degrees", "disk.pair_angle_density", _rods_tip_side_peak, shapes=('rod',)),
    Claim("ellipses_critical", "3F", "ellipses' correlations decay overdamped, at critical damping mu = 1",
          "pooled-fit mu >= 0.95 at every a_d >= 2 or <= 0.5", "disk.fit_mu, disk.fit_mu_err, disk.fit_mu_at_bound", _ellipses_critical, shapes=('ellipse',)),
    Claim("ellipse_decay_grows", "3F", "the ellipses' decay length 1/omega grows strongly with anisotropy",
          "pooled-fit omega at |log a_d| >= log 2 below omega at the a_d nearest 4/3", "disk.fit_omega, disk.fit_omega_err",
          _ellipse_decay_grows, shapes=('ellipse',)),
    Claim("prolate_rods_pack_at_order", "4A", "strongly prolate rods pack most efficiently at perfect order",
          "the order bin of the largest mean packing (>= 20 boxes) above 0.8, rods a_d >= 4", "packing.phi_mean, packing.n",
          _prolate_rods_pack_at_order, shapes=('rod',)),
    Claim("order_at_or_above_best_packing", "4B/C", "the channel order of prolate particles and of oblate ellipses is near or above the most packing-efficient order",
          "|Q_yy| + half a bin at or above the densest order bin (not for oblate rods)", "channel.Q_yy, packing.phi_mean",
          _channel_order_at_or_above_best_packing),
    Claim("ellipse_ratio_follows_ae", "5E", "the ellipses' velocity ratio follows the ensemble aspect a_e very closely",
          "top-1% ratio within 25% of a_e at every a_d", "local_velocity.velocity_ratio, local_velocity.a_e", _ellipse_ratio_follows_ae, shapes=('ellipse',)),
    Claim("rod_ratio", "5E", "rods follow a_e approximately for 1 < a_d < 4, strongly anisotropic outside",
          "within 25% of a_e for 1 < a_d < 4, off by more than 1.5x outside", "local_velocity.velocity_ratio, local_velocity.a_e", _rod_ratio, shapes=('rod',)),
    Claim("top_order_large", "5D", "top-1% local order is large for strongly oblate and prolate a_d",
          "top-1% local order >= 0.95 at a_d <= 0.5 and >= 4", "local_velocity.local_order", _top_order_large),
    Claim("ellipse_flux_flat_with_step", "5F", "ellipses' viscous relaxation is nearly independent of a_d, with a step between oblate and prolate",
          "flux varies < 25% on each side of the transition; the sides differ by > 25%", "local_velocity.viscous_flux",
          _ellipse_flux_flat_with_step, shapes=('ellipse',)),
    Claim("rod_flux_suppressed", "5F", "rods' viscous relaxation is suppressed in the strongly ordering regime, oblate and prolate",
          "rods' flux below ellipses' at a_d <= 0.5 and >= 4", "local_velocity.viscous_flux", _rod_flux_suppressed),
]


def load(paths):
    """The aggregates by name (``channel``, ``disk``, ``packing``, ``local_velocity``,
    ``overlap``) from a dict of paths."""
    return {k: xr.load_dataset(p) for k, p in paths.items()}


def flagged_runs(overlap):
    """(geometry, shape, a_d) of every run outside the overlap criterion (any seed)."""
    bad = overlap["overlap_ok"] == 0
    out = set()
    for g in overlap["geometry"].values:
        for s in overlap["shape"].values:
            for a in overlap["a_d"].values:
                if bool(bad.sel(geometry=g, shape=s, a_d=a).any()):
                    out.add((str(g), str(s), float(a)))
    return out


def drifting_runs(agg):
    """(geometry, shape, a_d) -> which quantities drift, for every scene whose statistics
    window is not steady.  ``*_drift`` is the signed difference of the window's halves in
    units of their spreads (``studies.common.window_drift``).  With one seed a scene drifts
    when its halves disagree, ``|drift| > 1``: a trend, or a fluctuation slower than the
    window, whose time spread then understates the error.  With several seeds the claims'
    noise is the error between seeds, which a slow fluctuation is inside of (its sign
    differs from seed to seed); what the seeds do not average away is a drift they share:
    the seeds' mean drift beyond 1 and beyond ``critical(n - 1)`` standard errors, the
    Student's t that every other error between seeds is held to (4.53 for three seeds).
    Twice the error let a null drift through in 18% of scenes with three seeds: the ellipse
    disk at a_d 4 (drifts -1.91, -0.58, -0.85) was marked so, and run to t = 30 each seed
    fluctuates slowly with no trend (docs/ellipse_disk_ad4_seeds_long.md)."""
    out = {}
    for geometry in ("channel", "disk"):
        ds = agg.get(geometry)
        if ds is None:
            continue
        for name in sorted(v for v in ds.data_vars if v.endswith("_drift")):
            for s in ds["shape"].values:
                for a in ds["a_d"].values:
                    v = np.atleast_1d(ds[name].sel(shape=s, a_d=a).values).astype(float)
                    v = v[np.isfinite(v)]
                    if len(v) == 0:
                        continue
                    mean = float(v.mean())
                    if len(v) == 1:
                        drifts, text = abs(mean) > 1.0, f"{name[:-len('_drift')]} {mean:+.2f}"
                    else:
                        err = _seed_error(v.std(ddof=1), len(v))
                        drifts = abs(mean) > 1.0 and abs(mean) > critical(err.dof) * err.s
                        text = f"{name[:-len('_drift')]} {mean:+.2f} ± {err.s:.2f}, mean of {len(v)} seeds"
                    if drifts:
                        key = (geometry, str(s), float(a))
                        out[key] = f"{out[key]}, {text}" if key in out else text
    return out


def breaches(overlap, geometry, shape, a_d):
    """Which bound of the overlap criterion a run broke, at its worst seed, e.g.
    ``largest 0.145 W > 0.1 W``: a flagged run says why it was flagged."""
    run = overlap.sel(geometry=geometry, shape=shape, a_d=a_d)
    largest_bound = overlap.attrs.get("largest_bound")
    checks = [("overlap_median", overlap.attrs.get("median_bound"), "median at the centre")]
    if "overlap_max_settled" in run:  # settled contacts, and those with a partner just born
        checks += [("overlap_max_settled", largest_bound, "largest between settled particles"),
                   ("overlap_max_newborn", float(run["newborn_bound"].max()), "largest with a partner just born")]
    else:  # aggregates of before the split
        checks += [("overlap_max", largest_bound, "largest")]
    out = []
    for name, bound, label in checks:
        if name in run and bound is not None:
            worst = float(run[name].max())
            if worst > bound:
                text = f"{label} {worst:.3g} W > {bound:.3g} W"
                if name in ("overlap_max", "overlap_max_settled") and "n_beyond_largest" in run:  # how many
                    text += (f" in {int(run['n_beyond_largest'].sum())} of {int(run['n_contacts'].sum())} contacts, "
                             f"{int(run['n_beyond_largest_newborn'].sum())} with a partner just born")
                out.append(text)
    if "n_deep" in run and float(run["n_deep"].max()) > 0:
        out.append(f"{int(run['n_deep'].max())} deep contacts")
    return out or ["overlap_ok = 0"]


def seed_counts(agg):
    """The numbers of seeds behind the values of the aggregates that carry a seed spread,
    most first (the report's header names each one's threshold; each effect holds its own
    seeds' degrees of freedom, ``Noise.dof``).  Empty without a seed spread."""
    counts = set()
    for ds in agg.values():
        for name in ds.data_vars:
            if f"{name}_seed_std" in ds and "seed" in ds[name].dims:
                n = np.isfinite(ds[name]).sum("seed").values[np.isfinite(ds[name]).any("seed").values]
                counts |= {int(k) for k in np.atleast_1d(n)}  # only points the grid has
    return sorted(counts, reverse=True)


def _thresholds_text(counts):
    """``: 4.53 s with 3 seeds`` (and ``, 14 s with 2`` where a point lost a run)."""
    counts = [n for n in counts if n >= 2]
    if not counts:
        return ""
    parts = [f"{critical(n - 1):.3g} s with {n} seeds" if i == 0 else f"{critical(n - 1):.3g} s with {n}"
             for i, n in enumerate(counts)]
    return ": " + ", ".join(parts) + (" (each effect with its own values' seeds)" if len(counts) > 1 else "")


def _shapes_run(agg):
    return {str(s) for ds in agg.values() if "shape" in ds.coords for s in ds["shape"].values}


def evaluate(agg):
    """Rows (claim, verdict, reason, effects) for every claim whose aggregates exist, with
    the runs outside the overlap criterion and those whose window drifts (both decide
    verdicts, and the report lists them)."""
    flagged = flagged_runs(agg["overlap"]) if "overlap" in agg else set()
    drifting = drifting_runs(agg)
    have = _shapes_run(agg)
    rows = []
    for claim in CLAIMS:
        missing = [s for s in claim.shapes if s not in have]
        try:
            effects, runs, note = claim.evaluate(agg)
        except KeyError as err:  # an aggregate this grid did not make
            effects, runs, note = [], set(), f"aggregate missing: {err}"
        if missing:
            effects, runs, note = [], set(), f"no {' or '.join(missing)} runs in this grid"
        result = Result(claim, effects, {(g, s, float(a)) for g, s, a in runs}, note)
        verdict, reason = result.verdict_and_reason(flagged, drifting)
        rows.append({"claim": claim, "verdict": verdict, "reason": reason, "effects": effects})
    return rows, flagged, drifting


def _cell(text):
    """Text safe inside a markdown table cell (|x| would end the cell)."""
    return text.replace("|", "\\|")


def report_markdown(agg, grid_note="", source="`snakemake` (rule `claims`, `proliferate.claims`)"):
    """``results/claims.md``: the overlap check, then one row per claim."""
    rows, flagged, drifting = evaluate(agg)
    lines = ["# The paper's claims, tested on this run's aggregates", "",
             f"Generated by {source}; do not edit. "
             "Effects are positive where the paper is right; a verdict needs every effect beyond "
             f"{SIGMAS:g} s (s: the noise named in each row; see `proliferate.claims`), or, where s is a standard "
             "error between seeds, beyond Student's t at the same one-sided level "
             f"({LEVEL:.1%}) with seeds - 1 degrees of freedom"
             + _thresholds_text(seed_counts(agg))
             + ".", ""]
    if grid_note:
        lines += [grid_note, ""]
    counts = {v: sum(r["verdict"] == v for r in rows) for v in (HOLDS, FAILS, OPEN)}
    lines += [f"Of {len(rows)} claims: **{counts[HOLDS]} hold, {counts[FAILS]} do not hold, {counts[OPEN]} not resolved.**", ""]
    lines += ["## Contacts: the overlap criterion", ""]
    if "overlap" in agg:
        ov = agg["overlap"]
        med, big = ov.attrs.get("median_bound", math.nan), ov.attrs.get("largest_bound", math.nan)
        worst = float(ov["overlap_median"].max())
        if "overlap_max_settled" in ov:
            lines.append(f"Median overlap depth at the centre at most {med:g} W; the largest anywhere at most {big:g} W "
                         f"between settled particles, and with a partner just born (g < {ov.attrs.get('newborn_g', math.nan):g}) at most {big:g} W "
                         "plus how far the division sets a daughter out of its mother (`newborn_bound`: 0 for rods); "
                         "no deep contact (`overlap.nc`, figure `diag_overlap`; docs/model.md, *Stiffness*).")
            lines.append(f"Largest median over the grid {worst:.4f} W, largest depth between settled particles "
                         f"{float(ov['overlap_max_settled'].max()):.4f} W, with a partner just born "
                         f"{float(ov['overlap_max_newborn'].max()):.4f} W "
                         "(`overlap.overlap_median`, `overlap.overlap_max_settled`, `overlap.overlap_max_newborn`).")
        else:  # aggregates of before the split
            lines.append(f"Median overlap depth at the centre at most {med:g} W, the largest anywhere at most {big:g} W, "
                         "no deep contact (`overlap.nc`, figure `diag_overlap`).")
            lines.append(f"Largest median over the grid {worst:.4f} W, largest depth {float(ov['overlap_max'].max()):.4f} W "
                         f"(`overlap.overlap_median`, `overlap.overlap_max`).")
        lines.append("Runs outside it: " + ("; ".join(f"{g} {s} a_d={a:g} ({', '.join(breaches(ov, g, s, a))})"
                                                      for g, s, a in sorted(flagged)) or "none") + ".")
    else:
        lines.append("No overlap aggregate: the contacts were not checked.")
    lines += ["", "## Is the statistics window steady?", "",
              "Each run's window is split in two halves in time; a quantity whose halves differ by more than "
              "2 sqrt(s1^2 + s2^2) (s: each half's spread over its frames) drifts, and a claim that uses such a run "
              "is not resolved (`channel.*_drift`, `disk.*_drift`, signed; docs/speed_accuracy.md, *Where a run "
              "becomes steady*). With several seeds a scene drifts when the seeds' mean drift is beyond 1 and beyond "
              "as many of its standard errors as a seed error is held to above (Student's t with seeds - 1 degrees "
              "of freedom): a fluctuation slower than the window has a different sign in each seed and is inside "
              "the error between seeds that the claims then use.",
              "Runs not steady: " + ("; ".join(_run_label(r, drifting[r]) for r in sorted(drifting))
                                    or "none") + "."]
    lines += ["", "## Claims", "", "| figure | the paper | tested here | verdict | why | measured | from |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        c = r["claim"]
        measured = "<br>".join(_cell(e.label) for e in r["effects"]) or "-"
        cells = (c.figure, _cell(c.paper), _cell(c.test), f"**{r['verdict']}**", _cell(r["reason"]), measured, f"`{c.sources}`")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
