"""XSPH: particles move with a velocity smoothed over their fluid neighbours (Monaghan 1989).

    d r_a/dt = u_a + eps sum_b (m_b / rho_ab) (u_b - u_a) W_ab,   rho_ab = (rho_a + rho_b)/2      [m/s]

The paper takes eps = 0.5.  Boundary neighbours are left out (their velocity is not the fluid's).
"""

from wcsph.engine._jit import njit


@njit(inline="always")
def xsph_weight(mb, w, inv_rho_ab):
    """m_b W_ab / rho_ab: the weight of u_b - u_a in the XSPH sum [1/m^0 per unit eps]."""
    return mb * w * inv_rho_ab
