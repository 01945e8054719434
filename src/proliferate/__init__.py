"""proliferate: proliferating rods and ellipses, from contacts to the paper's figures."""

__version__ = "0.1.0"
