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
  interior in 2D) is below ``threshold``, and within the kernel support of such a particle (the
  "vicinity" of Sun et al. 2017, delta+SPH): the part along the normal grad C_a / |grad C_a| (over
  all neighbours) is removed; on the surface itself below threshold/2 (a splash, a thin jet), and
  where the surface or its vicinity meets a wall (two normals: nothing left in 2D), no shift at all.

Each shift is capped at ``cap`` h.  Without the vicinity rule (only particles with div r below the
threshold counting as the surface, as DualSPHysics does) the rows below the surface see its
concentration deficit and drift outward into the surface layer, where they can only move along
it: in 60 s of the flap deck at d/20 that layer crowded to half the lattice spacing, the kernel
surface rose 0.44 m (2.2 dx) above the water's mass level two depths out, and the wavy part of the
flume lost 7 cm more of its level to the far end than without shifting.  With the rule: 0.18 m and
3.4 cm (docs/notes.md, "Particle shifting").  The concentration gradient is exact: zero on a uniform
lattice in the interior, whatever the kernel.
"""

import math

from wcsph.engine._jit import njit, prange
from wcsph.engine.kernels import kernel_wf
from wcsph.engine.kinds import FLUID
from wcsph.engine.neighbors import min_image

#: deck ``physics.shifting.kind`` values
KINDS = ("none", "fickian")


@njit(parallel=True)
def shift_vectors(
    x,
    y,
    u,
    v,
    rho,
    m,
    kind,
    nbr,
    nn,
    h,
    kernel,
    period,
    coef,
    dt,
    threshold,
    cap,
    sx,
    sy,
    gcx,
    gcy,
    gwx,
    gwy,
    div_r,
    near,
):
    """The shift of every particle (0 for boundary particles) into ``sx, sy``; returns max |shift|.

    ``gcx ... near``: scratch arrays of n (preallocated: allocating them here cost 30 % more per call)."""
    support2 = 4.0 * h * h
    inv_h = 1.0 / h
    limit = cap * h
    n = x.shape[0]
    for a in prange(n):  # grad C over fluid neighbours, over boundary ones, and div r
        near[a] = 0.0
        gcx[a] = gcy[a] = gwx[a] = gwy[a] = 0.0
        div_r[a] = 2.0  # boundary particles: never the surface
        if kind[a] != FLUID:
            continue
        d_r = 0.0
        cx = 0.0
        cy = 0.0
        wx = 0.0
        wy = 0.0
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
            if kind[b] == FLUID:
                cx += vf * dx
                cy += vf * dy
            else:
                wx += vf * dx
                wy += vf * dy
            d_r -= vf * r2
        gcx[a] = cx
        gcy[a] = cy
        gwx[a] = wx
        gwy[a] = wy
        div_r[a] = d_r
    for a in prange(n):  # near: on the free surface or within its support, marked from the few surface particles
        if kind[a] == FLUID and div_r[a] < threshold:
            near[a] = 1.0
            for k in range(nn[a]):
                b = nbr[a, k]
                if kind[b] == FLUID:
                    dx = min_image(x[a] - x[b], period)
                    dy = y[a] - y[b]
                    if dx * dx + dy * dy < support2:
                        near[b] = 1.0  # every writer writes 1: a benign race
    for a in prange(n):
        sx[a] = 0.0
        sy[a] = 0.0
        if kind[a] != FLUID:
            continue
        d = coef * h * math.sqrt(u[a] * u[a] + v[a] * v[a]) * dt
        ax = -d * gcx[a]
        ay = -d * gcy[a]
        gwn = math.sqrt(gwx[a] * gwx[a] + gwy[a] * gwy[a])
        if gwn > 0.0:  # along the wall only
            nx = gwx[a] / gwn
            ny = gwy[a] / gwn
            dn = ax * nx + ay * ny
            ax -= dn * nx
            ay -= dn * ny
        surface = div_r[a] < threshold
        if near[a] > 0.0:
            tx = gcx[a] + gwx[a]
            ty = gcy[a] + gwy[a]
            g = math.sqrt(tx * tx + ty * ty)
            if gwn > 0.0 or (surface and (div_r[a] < 0.5 * threshold or g == 0.0)):
                ax = 0.0  # a splash, or where the surface (or its vicinity) meets a wall
                ay = 0.0
            elif g > 0.0:  # along the free surface only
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
