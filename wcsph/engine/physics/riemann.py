"""Riemann-solver SPH: the dissipation of a linearised (acoustic) Riemann problem between each pair, with the
low-dissipation limiter of Zhang, Hu & Adams (2017, J. Comput. Phys. 335, 605-620; SPHinXsys).

Along the line from a to b, e_ab = (r_b - r_a) / r, the pair is a one-dimensional Riemann problem with the left
state (rho_a, p_a, U_L = u_a . e_ab) and the right state (rho_b, p_b, U_R = u_b . e_ab).  Its linearised
solution with the pair-mean impedance rho_c = ((rho_a + rho_b) / 2) ((c_a + c_b) / 2) is

    U* = (U_L + U_R) / 2 + (p_a - p_b) / (2 rho_c)
    P* = (p_a + p_b) / 2 + beta rho_c (U_L - U_R) / 2,     beta = min(eta max(U_L - U_R, 0) / c_mean, 1)

(eta = 3 in Zhang et al.; a large eta gives beta = 1 in every approach, the plain acoustic solver's dissipation,
which damps waves).  Put into the continuity and momentum sums, each mean is this code's usual central term, so the
scheme is the central one plus two dissipations:

    d rho_a/dt += sum_b (rho_a / rho_b) m_b F_ab r (p_a - p_b - rho0 g . r_ab) / rho_c           continuity
    d u_a/dt   -= sum_b m_b [beta rho_c (U_L - U_R) / (rho_a rho_b)] F_ab r_ab                   momentum

with grad_a W_ab = F_ab r_ab (F < 0), U_L - U_R = -(u_ab . r_ab) / r.  The continuity part is a density
diffusion whose coefficient is the pair's own r c (an equivalent delta of r / 2h, about 0.5, where
delta-SPH uses 0.1); like Fourtakas et al. (2019) it acts on the pressure less its hydrostatic part
(``hydro = rho0``; 0 keeps the hydrostatic difference, and still water then sags as with Molteni's term).
The momentum part is quadratic in the approach speed below c / eta: an artificial viscosity that vanishes for
the slow, smooth motion of a wave and acts in impacts.  The continuity dissipation runs over fluid pairs (the
density of dynamic boundary particles is not a continuation of the fluid's), the momentum dissipation over
every pair of a fluid particle, as the artificial viscosity does.  Both are antisymmetric in a and b up to
rho_a / rho_b, so mass is conserved to that order and momentum exactly.
"""

from wcsph.engine._jit import njit


@njit(inline="always")
def riemann_continuity(mb, rhoa, rhob, dp, rc, r, f):
    """(rho_a / rho_b) m_b F_ab r dp / rho_c: the pair's dissipative density rate; ``dp`` = p_a - p_b less its
    hydrostatic part [Pa], ``rc`` = rho_c [kg/m^2/s], ``r`` = |r_ab|."""
    return rhoa / rhob * mb * f * r * dp / rc


@njit(inline="always")
def riemann_dissipation(eta, vdotr, r, rc, cmean, rhoa, rhob):
    """beta rho_c (U_L - U_R) / (rho_a rho_b) >= 0, to add to the pair's P_a/rho_a^2 + P_b/rho_b^2 (with the
    plain kernel gradient); zero unless the pair approaches (U_L > U_R)."""
    if r <= 0.0:
        return 0.0
    du = -vdotr / r  # U_L - U_R
    if du <= 0.0:
        return 0.0
    beta = min(eta * du / cmean, 1.0)
    return beta * rc * du / (rhoa * rhob)
