"""Continuity: the density rate of a pair (Monaghan 1992; the paper's eq. of mass).

    d rho_a/dt = sum_b m_b u_ab . grad_a W_ab = sum_b m_b (u_ab . r_ab) F_ab        [kg/m^3/s]

with ``grad_a W_ab = F_ab r_ab`` (``kernels.py``).  Every particle, fluid or boundary, has it: the
dynamic boundary particles' density follows the fluid's approach (Crespo et al. 2007).
"""

from wcsph.engine._jit import njit


@njit(inline="always")
def continuity(mb, vdotr, f):
    """m_b (u_ab . r_ab) F_ab  [kg/m^3/s]."""
    return mb * vdotr * f
