"""Density diffusion (delta-SPH) in the continuity equation, over fluid pairs.

    d rho_a/dt += 2 delta h c0 sum_b (m_b/rho_b) psi_ab F_ab,    grad_a W_ab = F_ab r_ab,  r_ab = r_a - r_b

``psi_ab`` is the density difference less what a smooth field explains; the kinds:

    molteni    psi_ab = rho_a - rho_b                                     (Molteni & Colagrossi 2009)
    fourtakas  psi_ab = rho_a - rho_b - (rho0/c0^2) g . r_ab              (Fourtakas et al. 2019: the
               hydrostatic gradient taken out, so still water stays hydrostatic)
    antuono    psi_ab = rho_a - rho_b - (<grad rho>_a + <grad rho>_b) . r_ab / 2    (Antuono et al. 2010,
               Marrone et al. 2011: any linear density field, hydrostatic or dynamic, is left alone,
               so the term is consistent at the free surface, where the kernel is truncated)

with the renormalised gradient (Randles & Libersky 1996) over the fluid neighbours

    <grad rho>_a = L_a sum_b V_b (rho_b - rho_a) grad_a W_ab,   L_a = [sum_b V_b (r_b - r_a) (x) grad_a W_ab]^-1

which ``density_gradient`` computes in its own neighbour pass before each RHS evaluation
(``gradient = "exact"``), or the RHS pass sums it for the next evaluation, half a time step
later (``"lagged"``, the default: no second pass, as the lagged SPS stress).  It is exact for
a linear field, and zero where L_a is singular (fewer than two non-collinear neighbours),
which leaves Molteni's term there.  Only fluid pairs diffuse: the density of
dynamic boundary particles is not a continuation of the fluid's.
"""
import math

from wcsph.engine._jit import njit, prange
from wcsph.engine.kernels import kernel_wf
from wcsph.engine.neighbors import min_image

#: deck ``physics.density_diffusion.kind`` values
KINDS = ("none", "molteni", "fourtakas", "antuono")

DET_MIN = 1e-2   # det(L^-1) / trace(L^-1)^2 below this (1/4 for a full support): treated as singular


@njit(parallel=True)
def density_gradient(x, y, rho, m, kind, nbr, nn, h, kernel, period, grx, gry):
    support2 = 4.0 * h * h
    inv_h = 1.0 / h
    for a in prange(x.shape[0]):
        grx[a] = 0.0
        gry[a] = 0.0
        if kind[a] != 0:
            continue
        rhoa = rho[a]
        mxx = 0.0
        mxy = 0.0
        myy = 0.0
        sx = 0.0
        sy = 0.0
        for k in range(nn[a]):
            b = nbr[a, k]
            if kind[b] != 0:
                continue
            dx = min_image(x[a] - x[b], period)
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            _, f = kernel_wf(kernel, math.sqrt(r2) * inv_h, h)
            vf = m[b] / rho[b] * f
            # (r_b - r_a) (x) grad_a W = -f r_ab (x) r_ab: symmetric, positive semi-definite
            mxx -= vf * dx * dx
            mxy -= vf * dx * dy
            myy -= vf * dy * dy
            drb = rho[b] - rhoa
            sx += vf * drb * dx
            sy += vf * drb * dy
        grx[a], gry[a] = solve_gradient(mxx, mxy, myy, sx, sy)


@njit
def solve_gradient(mxx, mxy, myy, sx, sy):
    """L s for the symmetric moment matrix [[mxx, mxy], [mxy, myy]] = L^-1; (0, 0) where it is singular."""
    det = mxx * myy - mxy * mxy
    scale = mxx + myy
    if scale > 0.0 and det > DET_MIN * scale * scale:
        return (myy * sx - mxy * sy) / det, (mxx * sy - mxy * sx) / det
    return 0.0, 0.0
