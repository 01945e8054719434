"""The claims report (``proliferate.claims``) on aggregates built by hand."""

import math

import numpy as np
import xarray as xr

from proliferate import claims as C
from proliferate.studies.aggregate import with_seed_spread

ASPECTS = [0.5, 1.0, 2.0, 4.0]


def _channel(q_of, seeds=(0, 1, 2), jitter=0.01, time_std=0.05):
    """A channel aggregate with Q_yy = q_of(shape, a_d) + seed jitter."""
    shapes = ["ellipse", "rod"]
    rng = np.random.default_rng(0)
    q = np.array([[[q_of(s, a) + jitter * rng.standard_normal() for _ in seeds] for a in ASPECTS] for s in shapes])
    ones = np.ones_like(q)
    ds = xr.Dataset({"Q_yy": (("shape", "a_d", "seed"), q), "Q_yy_time_std": (("shape", "a_d", "seed"), time_std * ones),
                     "sigma_xx": (("shape", "a_d", "seed"), -80 * ones), "sigma_yy": (("shape", "a_d", "seed"), -70 * ones),
                     "sigma_xx_time_std": (("shape", "a_d", "seed"), ones), "sigma_yy_time_std": (("shape", "a_d", "seed"), ones)},
                    coords={"shape": shapes, "a_d": ASPECTS, "seed": list(seeds)})
    ds["stress_anisotropy"] = ds["sigma_xx"] / ds["sigma_yy"]
    return with_seed_spread(ds, ["Q_yy", "sigma_xx", "sigma_yy", "stress_anisotropy"])


def _overlap(bad=()):
    shapes, geoms = ["ellipse", "rod"], ["channel", "disk"]
    ok = np.ones((2, 2, len(ASPECTS), 1))
    for g, s, a in bad:
        ok[geoms.index(g), shapes.index(s), ASPECTS.index(a), 0] = 0
    # a flagged run broke the bound on the largest overlap
    ds = xr.Dataset({"overlap_ok": (("geometry", "shape", "a_d", "seed"), ok),
                     "overlap_median": (("geometry", "shape", "a_d", "seed"), 0.01 * np.ones_like(ok)),
                     "overlap_max": (("geometry", "shape", "a_d", "seed"), np.where(ok == 1, 0.05, 0.145))},
                    coords={"geometry": geoms, "shape": shapes, "a_d": ASPECTS, "seed": [0]})
    ds.attrs.update(median_bound=0.02, largest_bound=0.1)
    return ds


def _row(rows, key):
    return next(r for r in rows if r["claim"].key == key)


def _q_sign(shape, a):
    return 0.8 if a > 4 / 3 else -0.6


def test_effects_decide_by_twice_the_noise():
    assert C.Effect("x", 0.3, 0.1, "k").verdict == C.HOLDS
    assert C.Effect("x", -0.3, 0.1, "k").verdict == C.FAILS
    assert C.Effect("x", 0.15, 0.1, "k").verdict == C.OPEN
    assert C.Effect("x", 0.3, np.nan, "k").verdict == C.OPEN  # no noise estimate: never a verdict


def test_a_seed_error_is_held_to_students_t_at_the_level_of_two_normal_errors():
    """Closed forms of Student's t: with one degree of freedom its quantile is
    tan(pi (p - 1/2)); with two, t^2 = 2 u^2 / (1 - u^2), u = 2 p - 1."""
    p = 0.5 * (1.0 + math.erf(2.0 / math.sqrt(2.0)))  # the normal CDF at 2
    assert C.critical(math.inf) == 2.0
    assert math.isclose(C.critical(1), math.tan(math.pi * (p - 0.5)), rel_tol=1e-9)
    u = 2.0 * p - 1.0
    assert math.isclose(C.critical(2), math.sqrt(2.0 * u * u / (1.0 - u * u)), rel_tol=1e-9)
    assert 2.0 < C.critical(30) < C.critical(9) < C.critical(2)
    # three standard errors: enough for a noise known from many frames, not from three seeds
    assert C.Effect("x", 0.3, 0.1, "time std of one run").verdict == C.HOLDS
    assert C.Effect("x", 0.3, 0.1, "seed standard error", dof=2).verdict == C.OPEN
    assert C.Effect("x", -0.3, 0.1, "seed standard error", dof=2).verdict == C.OPEN
    assert C.Effect("x", -0.5, 0.1, "seed standard error", dof=2).verdict == C.FAILS


def test_with_three_seeds_a_three_error_effect_is_not_resolved_and_the_row_says_why():
    ch = _channel(_q_sign, jitter=0.0)
    rod2 = dict(shape="rod", a_d=2.0)
    ch["Q_yy"].loc[rod2] = [0.02, 0.05, 0.08]  # mean 0.05, seed standard error 0.0173: 2.9 errors
    ch = with_seed_spread(ch, ["Q_yy"])
    r = _row(C.evaluate({"channel": ch})[0], "Q_yy_sign")
    assert r["verdict"] == C.OPEN and "within 4.53 s: rod a_d=2" in r["reason"]
    assert "4.53 s with 3 seeds" in C.report_markdown({"channel": ch})
    ch["Q_yy"].loc[rod2] = [0.09, 0.10, 0.11]  # 8.7 errors
    ch = with_seed_spread(ch, ["Q_yy"])
    r = _row(C.evaluate({"channel": ch})[0], "Q_yy_sign")
    assert r["verdict"] == C.HOLDS and "beyond 4.53 s" in r["reason"]


def test_the_header_names_the_threshold_of_every_seed_count_the_values_have():
    ch = _channel(_q_sign)
    assert C.seed_counts({"channel": ch}) == [3]
    assert "4.53 s with 3 seeds." in C.report_markdown({"channel": ch})
    ch["Q_yy"].loc[dict(shape="rod", a_d=2.0, seed=2)] = np.nan  # one run lost
    ch = with_seed_spread(ch, ["Q_yy"])
    assert C.seed_counts({"channel": ch}) == [3, 2]
    assert "4.53 s with 3 seeds, 14 s with 2 (each effect with its own values' seeds)." in C.report_markdown({"channel": ch})
    one = _channel(_q_sign, seeds=(0,))
    assert C.seed_counts({"channel": one}) == [1] and "seeds - 1 degrees of freedom." in C.report_markdown({"channel": one})


def test_a_lost_run_lowers_the_degrees_of_freedom_only_of_the_effects_that_use_it():
    """Each effect holds its own seeds' degrees of freedom: a run lost at one point makes
    that point's seed error a two-seed one (t = 14.0), and leaves every other effect at
    three seeds' 4.53."""
    ch = _channel(_q_sign, jitter=0.0)
    ch["Q_yy"].loc[dict(shape="rod", a_d=2.0)] = [0.02, 0.05, 0.08]  # 2.9 errors of three seeds
    ch["Q_yy"].loc[dict(shape="ellipse", a_d=4.0)] = [0.45, 0.55, np.nan]  # 9 errors of two seeds
    ch = with_seed_spread(ch, ["Q_yy"])
    effects = {e.label.split(":")[0]: e for e in _row(C.evaluate({"channel": ch})[0], "Q_yy_sign")["effects"]}
    assert effects["ellipse a_d=4"].dof == 1 and effects["ellipse a_d=4"].verdict == C.OPEN  # 9 < 14.0
    assert effects["rod a_d=2"].dof == 2 and effects["rod a_d=4"].dof == 2
    assert all(e.verdict == C.HOLDS for k, e in effects.items() if k not in ("ellipse a_d=4", "rod a_d=2"))
    # the same two-seed effect without the lost run's company: 9 errors of three seeds hold
    ch["Q_yy"].loc[dict(shape="ellipse", a_d=4.0)] = [0.45, 0.55, 0.50]
    ch = with_seed_spread(ch, ["Q_yy"])
    effects = {e.label.split(":")[0]: e for e in _row(C.evaluate({"channel": ch})[0], "Q_yy_sign")["effects"]}
    assert effects["ellipse a_d=4"].dof == 2 and effects["ellipse a_d=4"].verdict == C.HOLDS


def test_combined_noises_add_in_quadrature_and_keep_the_fewest_degrees_of_freedom():
    a = C.Noise(0.3, "seed standard error", 2)
    b = C.Noise(0.4, "seed standard error", 4)
    c = C.combined(a, b)
    assert math.isclose(c.s, 0.5) and c.dof == 2 and c.kind == "seed standard error"
    d = C.combined(a, C.Noise(0.025, "half an order bin"))
    assert d.kind == "seed standard error and half an order bin" and d.dof == 2
    assert C.combined(C.Noise(0.1, "fit standard error"), C.Noise(0.1, "fit standard error")).dof == math.inf
    assert math.isclose(C.scaled(a, -2.0).s, 0.6) and C.scaled(a, -2.0).dof == 2
    top = C.largest([C.Noise(0.1, "x", 9), C.Noise(0.2, "y", math.inf)])
    assert top.s == 0.2 and top.kind == "y" and top.dof == 9
    assert not np.isfinite(C.combined(a, C.NO_NOISE).s)  # an unknown noise stays unknown


def test_sign_claim_holds_fails_and_is_open_as_the_data_say():
    rows, _, _ = C.evaluate({"channel": _channel(_q_sign)})
    assert _row(rows, "Q_yy_sign")["verdict"] == C.HOLDS
    # the rods' Q_yy at a_d = 2 has the wrong sign, far beyond the seed spread
    rows, _, _ = C.evaluate({"channel": _channel(lambda s, a: -0.5 if (s, a) == ("rod", 2.0) else _q_sign(s, a))})
    r = _row(rows, "Q_yy_sign")
    assert r["verdict"] == C.FAILS and "rod a_d=2" in r["reason"]
    # a wrong sign within the seed spread: not resolved
    rows, _, _ = C.evaluate({"channel": _channel(lambda s, a: -0.005 if (s, a) == ("rod", 2.0) else _q_sign(s, a), jitter=0.05)})
    assert _row(rows, "Q_yy_sign")["verdict"] == C.OPEN


def test_one_seed_uses_the_time_spread_and_says_so():
    rows, _, _ = C.evaluate({"channel": _channel(_q_sign, seeds=(0,))})
    r = _row(rows, "Q_yy_sign")
    assert r["verdict"] == C.HOLDS and "time std of one run" in r["reason"]
    rows, _, _ = C.evaluate({"channel": _channel(_q_sign, seeds=(0,), time_std=0.5)})  # noisy runs
    assert _row(rows, "Q_yy_sign")["verdict"] == C.OPEN


def test_a_claim_using_a_flagged_run_is_not_resolved():
    agg = {"channel": _channel(_q_sign), "overlap": _overlap(bad=[("channel", "rod", 4.0)])}
    rows, flagged, _ = C.evaluate(agg)
    assert flagged == {("channel", "rod", 4.0)}
    r = _row(rows, "Q_yy_sign")
    assert r["verdict"] == C.OPEN and "outside the overlap criterion" in r["reason"]
    text = C.report_markdown(agg)
    assert "Runs outside it: channel rod a_d=4 (largest 0.145 W > 0.1 W)." in text


def test_a_flagged_run_names_every_bound_it_broke():
    ov = _overlap(bad=[("disk", "ellipse", 1.0)])
    assert C.breaches(ov, "disk", "ellipse", 1.0) == ["largest 0.145 W > 0.1 W"]
    ov["overlap_median"].loc[dict(geometry="disk", shape="ellipse", a_d=1.0)] = 0.03
    ov["n_deep"] = xr.zeros_like(ov["overlap_ok"])
    ov["n_deep"].loc[dict(geometry="disk", shape="ellipse", a_d=1.0)] = 2
    assert C.breaches(ov, "disk", "ellipse", 1.0) == ["median at the centre 0.03 W > 0.02 W", "largest 0.145 W > 0.1 W",
                                                      "2 deep contacts"]
    # with the counts of the overlap study: how many contacts, how many with a newborn
    for name, value in (("n_contacts", 40000), ("n_beyond_largest", 2), ("n_beyond_largest_newborn", 1)):
        ov[name] = xr.full_like(ov["overlap_ok"], value)
    assert C.breaches(ov, "disk", "ellipse", 1.0)[1] == ("largest 0.145 W > 0.1 W in 2 of 40000 contacts, "
                                                         "1 with a partner just born")
    # flagged at study time, inside the bounds these attributes state: it says only that
    ov = _overlap(bad=[("channel", "rod", 2.0)])
    ov.attrs["largest_bound"] = 0.2
    assert C.breaches(ov, "channel", "rod", 2.0) == ["overlap_ok = 0"]


def test_settled_and_newborn_contacts_are_held_to_their_own_bounds():
    """Aggregates with the split: a newborn contact past 0.1 W but inside its bound (0.1 W
    plus the birth protrusion) breaks nothing; past it, or a settled contact past 0.1 W,
    is named with its own bound."""
    ov = _overlap(bad=[("channel", "ellipse", 2.0)])
    ov["overlap_max_settled"] = xr.full_like(ov["overlap_median"], 0.06)
    ov["overlap_max_newborn"] = xr.full_like(ov["overlap_median"], 0.15)
    ov["newborn_bound"] = xr.full_like(ov["overlap_median"], 0.19)
    ov.attrs["newborn_g"] = 0.05
    assert C.breaches(ov, "channel", "ellipse", 2.0) == ["overlap_ok = 0"]
    ov["overlap_max_newborn"].loc[dict(geometry="channel", shape="ellipse", a_d=2.0)] = 0.21
    assert C.breaches(ov, "channel", "ellipse", 2.0) == ["largest with a partner just born 0.21 W > 0.19 W"]
    ov["overlap_max_settled"].loc[dict(geometry="channel", shape="ellipse", a_d=2.0)] = 0.12
    assert C.breaches(ov, "channel", "ellipse", 2.0)[0] == "largest between settled particles 0.12 W > 0.1 W"
    text = C.report_markdown({"overlap": ov})
    assert "with a partner just born (g < 0.05) at most 0.1 W plus" in text
    assert "largest depth between settled particles 0.1200 W, with a partner just born 0.2100 W" in text


def test_a_claim_using_a_run_not_steady_in_its_window_is_not_resolved():
    ch = _channel(_q_sign)
    drift = np.full((2, len(ASPECTS), 3), 0.3)
    drift[1, ASPECTS.index(2.0), :] = [1.3, 1.5, 1.4]  # the rods at a_d 2: every seed's second half higher
    ch["Q_yy_drift"] = (("shape", "a_d", "seed"), drift)
    rows, _, _ = C.evaluate({"channel": ch})
    label = "Q_yy +1.40 ± 0.06, mean of 3 seeds"
    assert C.drifting_runs({"channel": ch}) == {("channel", "rod", 2.0): label}
    r = _row(rows, "Q_yy_sign")
    assert r["verdict"] == C.OPEN and f"not steady in the statistics window: channel rod a_d=2 ({label})" in r["reason"]
    assert f"Runs not steady: channel rod a_d=2 ({label})." in C.report_markdown({"channel": ch})
    ch["Q_yy_drift"] = (("shape", "a_d", "seed"), np.minimum(drift, 0.9))  # every half agrees: decided as before
    assert _row(C.evaluate({"channel": ch})[0], "Q_yy_sign")["verdict"] == C.HOLDS
    assert "Runs not steady: none." in C.report_markdown({"channel": ch})


def test_with_several_seeds_only_a_drift_they_share_marks_a_run():
    """A fluctuation slower than the window moves each seed's halves its own way and is
    inside the error between seeds; a trend moves them all the same way."""
    ch = _channel(_q_sign)
    drift = np.full((2, len(ASPECTS), 3), 0.3)
    rods2 = (1, ASPECTS.index(2.0))
    for seeds, marked in (([1.4, 0.3, 0.3], False),  # one seed's excursion: mean 0.67
                          ([1.6, -1.5, 1.4], False),  # large, but of both signs: mean 0.5
                          ([3.0, -0.6, 2.4], False),  # mean 1.6, but within twice its error (1.11)
                          # session 22's ellipse disk at a_d 4: mean -1.11 +- 0.41, 2.7 errors, short of
                          # Student's t (4.53 with three seeds); run to t = 30 each seed fluctuates, no trend
                          ([-1.91, -0.58, -0.85], False),
                          ([-1.2, -1.6, -1.3], True)):  # losing order in every seed: 11 errors
        drift[rods2] = seeds
        ch["Q_yy_drift"] = (("shape", "a_d", "seed"), drift.copy())
        assert (("channel", "rod", 2.0) in C.drifting_runs({"channel": ch})) == marked, seeds
    two = ch.isel(seed=[0, 1]).copy()  # two seeds: held to Student's t with one degree of freedom (14.0)
    two["Q_yy_drift"][rods2 + (slice(None),)] = [-1.30, -1.36]  # mean -1.33 +- 0.03: 44 errors
    assert ("channel", "rod", 2.0) in C.drifting_runs({"channel": two})
    two["Q_yy_drift"][rods2 + (slice(None),)] = [-1.1, -2.1]  # mean -1.6 +- 0.5: beyond 2, short of 14
    assert ("channel", "rod", 2.0) not in C.drifting_runs({"channel": two})
    one = ch.isel(seed=[0]).copy()
    one["Q_yy_drift"] = (("shape", "a_d", "seed"), np.full((2, len(ASPECTS), 1), 0.3))
    one["Q_yy_drift"][rods2 + (0,)] = -1.4  # one seed: its halves disagree, whichever way
    assert C.drifting_runs({"channel": one}) == {("channel", "rod", 2.0): "Q_yy -1.40"}


def test_report_has_one_row_per_claim_and_survives_missing_aggregates():
    text = C.report_markdown({"channel": _channel(_q_sign), "overlap": _overlap()})
    table = [line for line in text.splitlines() if line.startswith("| ") and not line.startswith("| figure")]
    assert len(table) == len(C.CLAIMS)
    for line in table:  # every row has its seven cells: pipes in the text are escaped
        assert len([c for c in line.replace("\\|", "").split("|")]) == 9
    assert "aggregate missing" in text  # no disk, packing or local-velocity aggregate here


def _disk_fit(mu, mu_low, at_bound, seeds=(0,)):
    """A disk aggregate holding only the ellipses' pooled fit of mu (rods at mu = 0.5)."""
    shapes = ["ellipse", "rod"]
    grid = lambda v: np.array([[v if s == "ellipse" else 0.5 for _ in ASPECTS] for s in shapes])  # noqa: E731
    ds = xr.Dataset({"fit_mu": (("shape", "a_d"), grid(mu)), "fit_mu_err": (("shape", "a_d"), grid(mu - mu_low)),
                     "fit_mu_low": (("shape", "a_d"), grid(mu_low)), "fit_mu_at_bound": (("shape", "a_d"), grid(float(at_bound))),
                     "corr_mu": (("shape", "a_d", "seed"), grid(mu)[..., None] * np.ones(len(seeds)))},
                    coords={"shape": shapes, "a_d": ASPECTS, "seed": list(seeds)})
    return ds


def test_critical_damping_at_the_bound_is_decided_by_its_one_sided_limit():
    """mu = 1 at its bound: the one-sided profile limit decides, and the row says the fit
    sits at its bound instead of printing a symmetric error."""
    rows, _, _ = C.evaluate({"disk": _disk_fit(1.0, 0.99, True)})
    r = _row(rows, "ellipses_critical")
    assert r["verdict"] == C.HOLDS and all("at its bound, - 0.01" in e.label for e in r["effects"])
    rows, _, _ = C.evaluate({"disk": _disk_fit(1.0, 0.94, True)})
    assert _row(rows, "ellipses_critical")["verdict"] == C.OPEN  # 0.05 above 0.95, within 2 x 0.06
    rows, _, _ = C.evaluate({"disk": _disk_fit(0.80, 0.78, False)})
    r = _row(rows, "ellipses_critical")
    assert r["verdict"] == C.FAILS and "±" in r["effects"][0].label


def test_a_fit_names_its_noise_and_with_seeds_takes_their_degrees_of_freedom():
    r = _row(C.evaluate({"disk": _disk_fit(1.0, 0.99, True)})[0], "ellipses_critical")
    assert {e.noise_kind for e in r["effects"]} == {"fit standard error"} and all(e.dof == math.inf for e in r["effects"])
    disk = with_seed_spread(_disk_fit(1.0, 0.99, True, seeds=(0, 1, 2)), ["corr_mu"])
    r = _row(C.evaluate({"disk": disk})[0], "ellipses_critical")
    assert {e.noise_kind for e in r["effects"]} == {"fit and seed standard error"} and all(e.dof == 2 for e in r["effects"])


def _disk_flow(v_dev, xi, time_std=None):
    """A one-seed disk aggregate with v_dev and the global order at every (shape, a_d),
    and, if given, their spread over the run's frames (``*_time_std``)."""
    shapes = ["ellipse", "rod"]
    grid = lambda f: np.array([[[f(s, a)] for a in ASPECTS] for s in shapes])  # noqa: E731
    dims = ("shape", "a_d", "seed")
    ds = xr.Dataset({"v_dev": (dims, grid(v_dev)), "xi_global": (dims, grid(xi))},
                    coords={"shape": shapes, "a_d": ASPECTS, "seed": [0]})
    if time_std is not None:
        ds["v_dev_time_std"] = (dims, grid(lambda s, a: time_std))
        ds["xi_global_time_std"] = (dims, grid(lambda s, a: time_std))
    return ds


def test_disk_claims_take_the_runs_spread_over_time_as_their_noise_with_one_seed():
    """With one seed the disk's v_dev and global order are judged against their spread over
    the run's frames, as the channel's Q_yy is; without that spread they stay open."""
    v_dev = lambda s, a: 1.5 if s == "rod" else 1.0  # noqa: E731  rods above ellipses by 0.5
    xi = lambda s, a: 0.6 if s == "ellipse" else 0.1  # noqa: E731  ellipses above rods by 0.5
    for key in ("v_dev_steeper_for_rods", "global_order_ellipses"):
        rows, _, _ = C.evaluate({"disk": _disk_flow(v_dev, xi)})
        assert _row(rows, key)["verdict"] == C.OPEN and "no noise estimate" in _row(rows, key)["reason"]
        rows, _, _ = C.evaluate({"disk": _disk_flow(v_dev, xi, time_std=0.1)})  # 0.5 against 2 x 0.14
        r = _row(rows, key)
        assert r["verdict"] == C.HOLDS and "time std of one run" in r["reason"]
        rows, _, _ = C.evaluate({"disk": _disk_flow(v_dev, xi, time_std=0.3)})  # 0.5 against 2 x 0.42
        assert _row(rows, key)["verdict"] == C.OPEN
        flipped = {"disk": _disk_flow(lambda s, a: 2.5 - v_dev(s, a), lambda s, a: 0.7 - xi(s, a), time_std=0.1)}
        assert _row(C.evaluate(flipped)[0], key)["verdict"] == C.FAILS
