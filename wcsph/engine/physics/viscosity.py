"""Viscosity terms of the momentum equation: Monaghan's artificial viscosity and the laminar term.

Artificial viscosity (Monaghan 1992), as used by the paper and SPHysics 2D, enters the pressure term:
    Pi_ab = -alpha c_ab mu_ab / rho_ab    if u_ab . r_ab < 0, else 0              [m^2/s^2 / (kg/m^3)]
    mu_ab = h u_ab . r_ab / (r_ab^2 + eta^2),  eta^2 = 0.01 h^2                    [m/s]
    c_ab = (c_a + c_b)/2,  rho_ab = (rho_a + rho_b)/2
The paper takes alpha = 0.3 for the dam break.  ``mu_ab`` is also the viscous-diffusion speed of the
Monaghan time-step criterion.

Laminar viscosity (Lo & Shao 2002), added to d u_a/dt:
    sum_b m_b 4 nu0 (r_ab . grad_a W_ab) / ((rho_a + rho_b)(r_ab^2 + eta^2)) u_ab          [m/s^2]
Morris et al. (1997), with mu = rho nu0:
    sum_b m_b (mu_a + mu_b) / (rho_a rho_b) (r_ab . grad_a W_ab) / (r_ab^2 + eta^2) u_ab   [m/s^2]
(the two agree where rho_a = rho_b).
"""

from wcsph.engine._jit import njit

#: deck ``physics.viscosity.kind`` -> the viscous term ``rhs.py`` compiles (``Terms.viscosity``); the term's
#: numbers come from the deck's fields of the same name as ``Params``' (alpha, nu0)
TERM = {"none": "none", "artificial": "artificial", "laminar_sps": "laminar", "morris": "morris"}


@njit(inline="always")
def mu_ab(h, vdotr, inv_r2e):
    """mu_ab = h u_ab.r_ab / (r_ab^2 + eta^2)  [m/s], given inv_r2e = 1 / (r_ab^2 + eta^2)."""
    return h * vdotr * inv_r2e


@njit(inline="always")
def monaghan_pi(alpha, mu_neg, c_a, c_b, inv_rho_ab):
    """Pi_ab of Monaghan (1992); ``mu_neg = min(mu_ab, 0)`` so separating pairs give 0."""
    return -alpha * 0.5 * (c_a + c_b) * mu_neg * inv_rho_ab


@njit(inline="always")
def artificial(alpha, mu, c_a, c_b, inv_rho_ab):
    """Pi_ab: acts on approaching pairs only (mu_ab < 0), written with min() rather than a branch, which
    mispredicts half the time in a flow."""
    return monaghan_pi(alpha, min(mu, 0.0), c_a, c_b, inv_rho_ab)


@njit(inline="always")
def laminar(nu0, mb, f, r2, inv_rho_ab, inv_r2e):
    """The coefficient of u_ab in the laminar term: 4 nu0 m_b F_ab r_ab^2 / ((rho_a + rho_b)(r_ab^2 + eta^2))
    (r_ab . grad_a W_ab = F_ab r_ab^2; ``inv_rho_ab = 2 / (rho_a + rho_b)``)."""
    return 2.0 * nu0 * mb * f * r2 * inv_rho_ab * inv_r2e


@njit(inline="always")
def morris(nu0, mb, f, r2, rhoa, rhob, inv_r2e):
    """The coefficient of u_ab in Morris' term:
    m_b nu0 (rho_a + rho_b) / (rho_a rho_b) F_ab r_ab^2 / (r_ab^2 + eta^2)."""
    return nu0 * mb * (rhoa + rhob) / (rhoa * rhob) * f * r2 * inv_r2e
