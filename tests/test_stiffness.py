"""Stiffness that follows the scene (``proliferate.stiffness``)."""

import pytest

from proliferate.config import ConfigError, validate
from proliferate.engine.model import build
from proliferate.growth import population_growth_rate
from proliferate.stiffness import effective_stiffness, pressure_factor


def _cfg(**kw):
    return validate(dict(stiffness_scaling="central_pressure", **kw))


def test_pressure_factor_is_the_mean_field_pressure_ratio():
    """Written out: channel zeta Lambda (L/2)^2 / 2, disk zeta Lambda R^2 / 4, against the
    default channel (L = 30, rates on [3/4, 5/4], zeta = 1)."""
    lam = population_growth_rate(0.75, 1.25)
    ref = lam * 15.0 ** 2 / 2
    assert pressure_factor(_cfg(geometry="channel")) == pytest.approx(1.0)
    assert pressure_factor(_cfg(geometry="channel", channel_length=100.0, channel_width=40.0)) == pytest.approx(lam * 50 ** 2 / 2 / ref)
    assert pressure_factor(_cfg(geometry="disk")) == pytest.approx(lam * 15 ** 2 / 4 / ref)
    assert pressure_factor(_cfg(geometry="disk", disk_radius=50.0)) == pytest.approx(lam * 50 ** 2 / 4 / ref)
    assert pressure_factor(_cfg(geometry="channel", friction=2.0)) == pytest.approx(2.0)
    faster = population_growth_rate(1.0, 2.0)
    assert pressure_factor(_cfg(geometry="channel", growth_rate_min=1.0, growth_rate_max=2.0)) == pytest.approx(faster / lam)
    assert pressure_factor(validate(dict(geometry="disk", disk_radius=50.0))) == 1.0  # fixed: the key as given


@pytest.mark.parametrize("shape, key", [("rod", "rod_stiffness"), ("ellipse", "ellipse_stiffness")])
def test_the_engine_uses_the_scaled_stiffness(shape, key):
    cfg = _cfg(shape=shape, geometry="channel", channel_length=60.0)
    model, _grid = build(cfg)
    assert model.stiffness == pytest.approx(4.0 * cfg[key]) == pytest.approx(effective_stiffness(cfg))
    fixed, _grid = build(validate(dict(shape=shape, geometry="channel", channel_length=60.0)))
    assert fixed.stiffness == cfg[key]


def test_a_free_colony_cannot_scale_by_pressure():
    with pytest.raises(ConfigError, match="stiffness_scaling.*free colony has no boundary"):
        validate(dict(geometry="colony", stiffness_scaling="central_pressure"))


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_long_particles_get_a_stiffer_key_and_nothing_else_changes(shape):
    """Above a_d = 4 both shapes use their key x a_d / 4 (their overlaps outgrow the
    criterion at the key's value); every a_d of the default grid uses the key as it is,
    bit for bit, so those runs are unchanged."""
    key = f"{shape}_stiffness"
    for a_d in (0.25, 0.5, 1.0, 2.0, 4.0):
        cfg = validate(dict(shape=shape, aspect=a_d))
        assert effective_stiffness(cfg) == cfg[key]
    for a_d, factor in ((5.0, 1.25), (6.0, 1.5), (8.0, 2.0), (16.0, 4.0)):
        cfg = validate(dict(shape=shape, aspect=a_d))
        assert effective_stiffness(cfg) == pytest.approx(factor * cfg[key], rel=1e-15)
        model, _grid = build(cfg)
        assert model.stiffness == pytest.approx(factor * cfg[key], rel=1e-15)
        # with the pressure scaling on top: the two factors multiply
        scaled = _cfg(shape=shape, aspect=a_d, geometry="channel", channel_length=60.0)
        assert effective_stiffness(scaled) == pytest.approx(4.0 * factor * cfg[key], rel=1e-12)
