"""The pressure term of the momentum equation (Monaghan 1992), with the artificial viscosity's Pi_ab.

    d u_a/dt = - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2 + Pi_ab) grad_a W_ab                 [m/s^2]

``pr2 = P / rho^2`` comes from the EOS pass.  With the kernel gradient correction (``correction.py``)
the pressure part's gradient is ``L_ab grad_a W_ab`` and Pi_ab keeps the plain one:

    d u_a/dt = - sum_b m_b [(P_a/rho_a^2 + P_b/rho_b^2) L_ab r_ab + Pi_ab r_ab] F_ab

Both forms are antisymmetric in a, b (L_ab is the pair average), so momentum is conserved.
"""

from wcsph.engine._jit import njit


@njit(inline="always")
def pressure(mb, coef, f, dx, dy):
    """m_b coef F_ab r_ab, to subtract from the acceleration; ``coef = pr2_a + pr2_b + Pi_ab``."""
    return mb * coef * f * dx, mb * coef * f * dy


@njit(inline="always")
def pressure_corrected(mb, coef, pi_ab, f, dx, dy, cxx, cxy, cyy):
    """m_b (coef L_ab r_ab + Pi_ab r_ab) F_ab, to subtract; ``coef = pr2_a + pr2_b``,
    L_ab = [[cxx, cxy], [cxy, cyy]]."""
    return (mb * (coef * (cxx * dx + cxy * dy) + pi_ab * dx) * f, mb * (coef * (cxy * dx + cyy * dy) + pi_ab * dy) * f)
