"""Artificial viscosity (Monaghan 1992), as used by the paper and SPHysics 2D.

    Pi_ab = -alpha c_ab mu_ab / rho_ab    if u_ab . r_ab < 0, else 0     [m^2/s^2 / (kg/m^3) ... enters like P/rho^2]
    mu_ab = h u_ab . r_ab / (r_ab^2 + eta^2),  eta^2 = 0.01 h^2          [m/s]
    c_ab = (c_a + c_b)/2,  rho_ab = (rho_a + rho_b)/2

The paper takes alpha = 0.3 for the dam break.  ``mu_ab`` is also the
viscous-diffusion speed of the Monaghan time-step criterion.
"""
from wcsph.engine._jit import njit

#: deck ``physics.viscosity.kind`` -> internal id
VISCOSITY = {"none": 0, "artificial": 1}


@njit(inline="always")
def mu_ab(h, vdotr, inv_r2e):
    """mu_ab = h u_ab.r_ab / (r_ab^2 + eta^2)  [m/s], given inv_r2e = 1 / (r_ab^2 + eta^2)."""
    return h * vdotr * inv_r2e


@njit(inline="always")
def monaghan_pi(alpha, mu_neg, c_a, c_b, inv_rho_ab):
    """Pi_ab of Monaghan (1992); ``mu_neg = min(mu_ab, 0)`` so separating pairs give 0."""
    return -alpha * 0.5 * (c_a + c_b) * mu_neg * inv_rho_ab
