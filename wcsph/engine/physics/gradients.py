"""SPH sums shared by several terms: the first moment of the kernel gradient, and gradients.

    M_a = sum_b V_b (r_b - r_a) (x) grad_a W_ab = - sum_b V_b F_ab r_ab (x) r_ab       (symmetric, >= 0)
    <grad phi>_a = M_a^-1 sum_b V_b (phi_b - phi_a) grad_a W_ab                     (Randles & Libersky 1996)
    grad u_a = sum_b V_b (u_b - u_a) (x) grad_a W_ab                               (the SPS strain)

with ``V_b = m_b / rho_b``.  The kernel gradient correction (``correction.py``), the renormalised density
gradient of Antuono's diffusion (``diffusion.py``, its own pass or lagged in the RHS pass) and the SPS
velocity gradient (``sps.py``, its own pass or lagged) all add their pairs with these functions, so each
formula is written once.  ``M`` is returned as (mxx, mxy, myy).
"""

from wcsph.engine._jit import njit

DET_MIN = 1e-2  # det(M) / trace(M)^2 below this (1/4 for a full support): treated as singular


@njit(inline="always")
def moment_add(mxx, mxy, myy, vf, dx, dy):
    """M += V_b (r_b - r_a) (x) grad_a W_ab with ``vf = V_b F_ab``, r_ab = (dx, dy)."""
    return mxx - vf * dx * dx, mxy - vf * dx * dy, myy - vf * dy * dy


@njit(inline="always")
def difference_add(sx, sy, vf, dphi, dx, dy):
    """s += V_b (phi_b - phi_a) grad_a W_ab with ``vf = V_b F_ab``, ``dphi = phi_b - phi_a``."""
    return sx + vf * dphi * dx, sy + vf * dphi * dy


@njit(inline="always")
def velocity_gradient_add(dudx, dudy, dvdx, dvdy, vf, du, dv, dx, dy):
    """grad u += V_b (u_b - u_a) (x) grad_a W_ab with ``vf = V_b F_ab``, (du, dv) = u_b - u_a."""
    return dudx + vf * du * dx, dudy + vf * du * dy, dvdx + vf * dv * dx, dvdy + vf * dv * dy


@njit(inline="always")
def regular(mxx, mxy, myy):
    """(det M, True) where M can be inverted (det > DET_MIN trace^2), else (det, False)."""
    det = mxx * myy - mxy * mxy
    scale = mxx + myy
    return det, scale > 0.0 and det > DET_MIN * scale * scale


@njit
def solve_gradient(mxx, mxy, myy, sx, sy):
    """M^-1 s for the symmetric M = [[mxx, mxy], [mxy, myy]]; (0, 0) where M is singular."""
    det, ok = regular(mxx, mxy, myy)
    if ok:
        return (myy * sx - mxy * sy) / det, (mxx * sy - mxy * sx) / det
    return 0.0, 0.0
