"""Particle shifting: fluid particles moved, after each step, down the gradient of particle concentration.

Fickian shifting (Lind et al. 2012, with the velocity-scaled coefficient of Skillen et al. 2013, as
in DualSPHysics):

    delta r_a = -A h |u_a| dt grad C_a,      grad C_a = sum_b (m_b/rho_b) grad_a W_ab   over fluid b

It moves particles from crowded to sparse places, so the lattice does not collapse into noisy
clumps and stripes (the disorder that a wave travelling into still water sets off).  The
velocity, density and mass go with the particle unchanged (no Taylor correction: the shift is a
small fraction of h per step).  Two restrictions keep it from carrying particles out of the fluid:

* near a wall (any boundary neighbour): the part of the shift along the wall normal
  n_w = sum_walls V_b grad_a W_ab / |.| is removed, so particles slide along walls but neither
  leave nor enter them (the two boundary layers are thinner than the kernel support, so the
  concentration over all neighbours would pull particles into the wall);
* near the free surface, where div r_a = -sum_b V_b r_ab . grad_a W_ab (all neighbours; 2 in the
  interior in 2D) is below ``threshold``: the part along the surface normal grad C_a / |grad C_a|
  (over all neighbours) is removed; below threshold/2 (a splash, a thin jet), or where the surface
  meets a wall (two normals: nothing left in 2D), no shift at all.

Each shift is capped at ``cap`` h.  As in DualSPHysics, only particles with div r below the
threshold count as the surface: the row below it (div r ~ 1.9 on a lattice) sees the surface's
concentration deficit and drifts outward, slowly (pressure pushes it back), which makes the top
two rows slightly denser than the interior.  The concentration gradient is exact: zero on a uniform
lattice in the interior, whatever the kernel.
"""
import math

from wcsph._jit import njit, prange
from wcsph.kernels import kernel_wf
from wcsph.neighbors import min_image

#: deck ``physics.shifting.kind`` values
KINDS = ("none", "fickian")


@njit(parallel=True)
def shift_vectors(x, y, u, v, rho, m, kind, nbr, nn, h, kernel, period, coef, dt, threshold, cap, sx, sy):
    """The shift of every particle (0 for boundary particles) into ``sx, sy``; returns max |shift|."""
    support2 = 4.0 * h * h
    inv_h = 1.0 / h
    limit = cap * h
    n = x.shape[0]
    for a in prange(n):
        sx[a] = 0.0
        sy[a] = 0.0
        if kind[a] != 0:
            continue
        gcx = 0.0       # grad C over fluid neighbours
        gcy = 0.0
        gwx = 0.0       # the same over boundary neighbours
        gwy = 0.0
        div_r = 0.0
        for k in range(nn[a]):
            b = nbr[a, k]
            if b == a:
                continue
            dx = min_image(x[a] - x[b], period)
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            _, f = kernel_wf(kernel, math.sqrt(r2) * inv_h, h)
            vf = m[b] / rho[b] * f
            if kind[b] == 0:
                gcx += vf * dx
                gcy += vf * dy
            else:
                gwx += vf * dx
                gwy += vf * dy
            div_r -= vf * r2
        d = coef * h * math.sqrt(u[a] * u[a] + v[a] * v[a]) * dt
        ax = -d * gcx
        ay = -d * gcy
        gw = math.sqrt(gwx * gwx + gwy * gwy)
        if gw > 0.0:                                 # along the wall only
            nx = gwx / gw
            ny = gwy / gw
            dn = ax * nx + ay * ny
            ax -= dn * nx
            ay -= dn * ny
        if div_r < threshold:
            tx = gcx + gwx
            ty = gcy + gwy
            g = math.sqrt(tx * tx + ty * ty)
            if div_r < 0.5 * threshold or g == 0.0 or gw > 0.0:  # a splash, or where the surface meets a wall
                ax = 0.0
                ay = 0.0
            else:                                    # along the free surface only
                nx = tx / g
                ny = ty / g
                dn = ax * nx + ay * ny
                ax -= dn * nx
                ay -= dn * ny
        s = math.sqrt(ax * ax + ay * ay)
        if s > limit:
            ax *= limit / s
            ay *= limit / s
        sx[a] = ax
        sy[a] = ay
    biggest = 0.0
    for a in range(n):
        biggest = max(biggest, sx[a] * sx[a] + sy[a] * sy[a])
    return math.sqrt(biggest)
