"""The record every configuration key is declared with (``config.PARAMETERS`` gathers
them; shapes and domains declare their own keys with it)."""

import dataclasses


class ConfigError(ValueError):
    """A configuration key or value that is not allowed; the message names both."""


@dataclasses.dataclass(frozen=True)
class Param:
    default: object
    kind: type
    help: str
    unit: str = "1"
    choices: tuple = ()
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    ours: bool = False  # a modelling choice the paper leaves open (MODEL.md "(ours)")
