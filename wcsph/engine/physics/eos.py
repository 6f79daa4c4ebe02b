"""Tait equation of state (Batchelor 1967; Monaghan 1994).

    P = B ((rho/rho0)^gamma - 1),   B = c0^2 rho0 / gamma          [Pa]
    c = c0 (rho/rho0)^((gamma - 1)/2)                              [m/s]

c0 follows the paper's rule c0 = coef * v_max (coef 10 to 40), with
v_max = sqrt(g H_ref) (H_ref the column height of a dam break, H + d for waves).
"""

import math

import numpy as np

from wcsph.engine._jit import njit, prange


def tait_B(c0, rho0, gamma):
    """B = c0^2 rho0 / gamma  [Pa]."""
    return c0 * c0 * rho0 / gamma


def density_from_pressure(p, rho0, B, gamma):
    """Inverse Tait: rho = rho0 (1 + P/B)^(1/gamma) (used for the hydrostatic start)."""
    return rho0 * np.power(1.0 + np.asarray(p, dtype=np.float64) / B, 1.0 / gamma)


@njit(parallel=True)
def tait(rho, rho0, B, gamma, c0, p, c, pr2):
    """Pressure ``p``, sound speed ``c`` and ``pr2 = p / rho^2`` of every particle."""
    for i in prange(rho.shape[0]):
        p[i], c[i], pr2[i] = tait_one(rho[i], rho0, B, gamma, c0)


@njit(inline="always")
def tait_one(rho, rho0, B, gamma, c0):
    r = rho / rho0
    rg = r**gamma
    p = B * (rg - 1.0)
    return p, c0 * math.sqrt(rg / r), p / (rho * rho)
