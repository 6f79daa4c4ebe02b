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

which ``density_gradient`` computes (``gradients.py``'s sums) in its own neighbour pass before each RHS evaluation
(``gradient = "exact"``), or the RHS pass sums it for the next evaluation, half a time step
later (``"lagged"``, the default: no second pass, as the lagged SPS stress).  It is exact for
a linear field, and zero where L_a is singular (fewer than two non-collinear neighbours),
which leaves Molteni's term there.  Only fluid pairs diffuse: the density of
dynamic boundary particles is not a continuation of the fluid's.
"""

import math

from wcsph.engine._jit import njit, prange
from wcsph.engine.kernels import kernel_wf
from wcsph.engine.kinds import FLUID
from wcsph.engine.neighbors import min_image
from wcsph.engine.physics.gradients import difference_add, moment_add, solve_gradient

#: deck ``physics.density_diffusion.kind`` values -> the id ``rhs.py`` specialises on
PSI = {"none": 0, "molteni": 1, "fourtakas": 2, "antuono": 3}
KINDS = tuple(PSI)


@njit(inline="always")
def diffusion(ddt, mb, rhob, psi, f):
    """2 delta h c0 (m_b/rho_b) psi_ab F_ab: the pair's diffusive density rate (``ddt = 2 delta h c0``)."""
    return ddt * mb / rhob * psi * f


@njit(inline="always")
def psi_molteni(rhoa, rhob):
    """psi_ab = rho_a - rho_b (Molteni & Colagrossi 2009)."""
    return rhoa - rhob


@njit(inline="always")
def psi_fourtakas(rhoa, rhob, hgx, hgy, dx, dy):
    """psi_ab = rho_a - rho_b - (rho0/c0^2) g . r_ab, with (hgx, hgy) = (rho0/c0^2) g (Fourtakas et al. 2019)."""
    return rhoa - rhob - (hgx * dx + hgy * dy)


@njit(inline="always")
def psi_antuono(rhoa, rhob, gsumx, gsumy, dx, dy):
    """psi_ab = rho_a - rho_b - (<grad rho>_a + <grad rho>_b) . r_ab / 2, given the pair sum of the renormalised
    gradients (Antuono et al. 2010)."""
    return rhoa - rhob - 0.5 * (gsumx * dx + gsumy * dy)


@njit(parallel=True)
def density_gradient(st, nl, prm, out):
    """The renormalised density gradient of every fluid particle over its fluid neighbours into ``out`` =
    (grx, gry); 0 on boundaries and where the moment matrix is singular."""
    x, y, rho, m, kind = st.x, st.y, st.rho, st.m, st.kind
    nbr, nn = nl[0], nl[1]
    grx, gry = out[0], out[1]
    h, period, kernel = prm.h, prm.period, prm.kernel
    support2 = 4.0 * h * h
    inv_h = 1.0 / h
    for a in prange(x.shape[0]):
        grx[a] = 0.0
        gry[a] = 0.0
        if kind[a] != FLUID:
            continue
        rhoa = rho[a]
        mxx = mxy = myy = sx = sy = 0.0
        for k in range(nn[a]):
            b = nbr[a, k]
            if kind[b] != FLUID:
                continue
            dx = min_image(x[a] - x[b], period)
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            _, f = kernel_wf(kernel, math.sqrt(r2) * inv_h, h)
            vf = m[b] / rho[b] * f
            mxx, mxy, myy = moment_add(mxx, mxy, myy, vf, dx, dy)
            sx, sy = difference_add(sx, sy, vf, rho[b] - rhoa, dx, dy)
        grx[a], gry[a] = solve_gradient(mxx, mxy, myy, sx, sy)
