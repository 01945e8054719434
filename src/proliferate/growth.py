"""Population growth of cells whose rates gamma are uniform on [gamma_min, gamma_max]
(MODEL.md, Growth and division), from the bounds a run was configured with.

A cell divides at g = 1, so one of rate gamma lives 1/gamma; in steady exponential
growth N ~ exp(Lambda t), Lambda solves ``2 E[exp(-Lambda / gamma)] = 1``.  Cells of
rate gamma now at progress g were born g/gamma ago, when births were exp(-Lambda g /
gamma) as frequent, and their density in g is 1/gamma times that, so

    <g> = E[ (1/gamma) int_0^1 g exp(-Lambda g/gamma) dg ] / E[ (1/gamma) int_0^1 exp(-Lambda g/gamma) dg ].

For [3/4, 5/4] these give Lambda = 0.6836 and <g> = 0.4414 (the paper's value); for the
printed [3/4, 4/5], <g> = 0.4427.
"""

import functools

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq


@functools.lru_cache(maxsize=None)
def population_growth_rate(gamma_min, gamma_max):
    """Lambda of N ~ exp(Lambda t) for growth rates uniform on [gamma_min, gamma_max]."""
    mean_survival = lambda lam: quad(lambda gm: np.exp(-lam / gm), gamma_min, gamma_max)[0] / (gamma_max - gamma_min)
    return brentq(lambda lam: 2.0 * mean_survival(lam) - 1.0, 1e-6, 10.0 * gamma_max, xtol=1e-14)


@functools.lru_cache(maxsize=None)
def mean_growth_progress(gamma_min, gamma_max):
    """Population mean <g> in steady exponential growth (module docstring)."""
    lam = population_growth_rate(gamma_min, gamma_max)
    # int_0^1 exp(-c g) dg and int_0^1 g exp(-c g) dg in closed form, c = lam / gamma
    norm = lambda c: -np.expm1(-c) / c
    first = lambda c: (1.0 - (1.0 + c) * np.exp(-c)) / (c * c)
    num = quad(lambda gm: first(lam / gm) / gm, gamma_min, gamma_max)[0]
    den = quad(lambda gm: norm(lam / gm) / gm, gamma_min, gamma_max)[0]
    return num / den
