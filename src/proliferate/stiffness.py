"""Contact stiffness that follows the scene (MODEL.md: overlaps stay small in every
scene).

The stiffness keys (``rod_stiffness``, ``ellipse_stiffness``) were chosen on the default
channel (20 x 30, docs/model.md).  The force a contact carries grows with the pressure,
and both contact laws give the same overlap for the same force over stiffness (Hertz
``F ~ Y h^{3/2}``, chord law ``F ~ k_e sqrt(h)``), so scaling the stiffness with the
mean-field central pressure keeps the overlap at the centre what it was on the default
channel:

    stiffness = stiffness key x P_centre(scene) / P_centre(default channel)

with ``P_centre`` of ``Domain.central_pressure`` (channel ``zeta Lambda (L/2)^2 / 2``, disk
``zeta Lambda R^2 / 4``) and ``Lambda`` from the growth-rate bounds.  The default disk
(R = 15) has half the default channel's central pressure.  ``stiffness_scaling: fixed``
(the default) uses the keys as given.

Both shapes also scale their key with the division aspect (``Shape.aspect_stiffness``,
``shapes.common.long_aspect_stiffness``): by ``a_d / 4`` above a_d = 4, where their
overlaps outgrow the criterion at the key's value; 1 for every a_d of the default grid,
so those runs are unchanged.
"""

from .domains import domain
from .growth import population_growth_rate
from .shapes import shape as shape_of

# the scene the stiffness keys were chosen on: the default channel, default growth law
REFERENCE_HALF_LENGTH = 15.0
REFERENCE_RATES = (0.75, 1.25)
REFERENCE_FRICTION = 1.0


def reference_pressure():
    return REFERENCE_FRICTION * population_growth_rate(*REFERENCE_RATES) * REFERENCE_HALF_LENGTH ** 2 / 2.0


def pressure_factor(cfg):
    """P_centre of the run's scene over that of the reference (1 when fixed)."""
    if cfg.get("stiffness_scaling", "fixed") == "fixed":
        return 1.0
    rate = population_growth_rate(float(cfg["growth_rate_min"]), float(cfg["growth_rate_max"]))
    return domain(cfg).central_pressure(rate, float(cfg["friction"])) / reference_pressure()


def effective_stiffness(cfg):
    """The stiffness the engine uses for a validated config: the key, times the shape's
    factor for its division aspect (1 for the default grid's a_d), times the pressure
    factor."""
    sh = shape_of(cfg["shape"])
    return float(cfg[sh.stiffness_key]) * sh.aspect_stiffness(cfg["aspect"]) * pressure_factor(cfg)
