"""Domains: one module per domain (``channel`` with periodic sides or walls, ``disk``,
the free ``colony``), registered here.  ``domain(cfg)`` gives the record the engine and the analysis both
take, so the two cannot disagree (a walled channel was once analysed as periodic
because periodicity was read off the word "channel").

Adding a domain: a module with a :class:`Domain` subclass, one line in ``DOMAINS``
below, and, if it removes particles, a branch in ``kernels.keeps``.
"""

from ..param import ConfigError
from .channel import Channel
from .colony import Colony
from .common import Domain
from .disk import Disk

DOMAINS = {d.geometry: d for d in (Channel, Disk, Colony)}
NAMES = tuple(DOMAINS)


def domain_class(geometry):
    try:
        return DOMAINS[str(geometry)]
    except KeyError:
        raise ConfigError(f"config key 'geometry': {geometry!r} is not allowed; allowed values: {', '.join(NAMES)}") from None


def domain(cfg):
    """The domain of a run's config (a dict with at least ``geometry`` and the domain's
    own keys)."""
    return domain_class(cfg["geometry"])(cfg)


def period_x(cfg):
    """Period across the domain (x) of a run's config, or None."""
    return domain(cfg).period_x


__all__ = ["DOMAINS", "NAMES", "Domain", "domain", "domain_class", "period_x"]
