"""Kernel gradient correction (KGC) of the pressure term (Bonet & Lok 1999; Randles & Libersky 1996).

On particles that are not a perfect lattice the SPH gradient is not even first-order consistent:
sum_b V_b (r_b - r_a) (x) grad_a W_ab is not the identity.  In a wave that error scatters the
wave's energy into disordered particle motion: with the plain pressure term a linear wave
(kd = 0.98, d/20, the flap deck's physics, ``examples/progressive_wave.py``) loses 9-11 % of its
amplitude per period and travels 2.5 % fast, whatever the viscosity, filter, sound speed, CFL or
resolution (docs/findings.md, "Wave damping"); Schulze et al. (2025) report the same of basic SPH
and cure it with a gradient correction near the surface.  Here the corrected gradient is

    grad~_a W_ab = L_ab grad_a W_ab,   L_ab = (L_a + L_b) / 2,
    L_a = [sum_b V_b (r_b - r_a) (x) grad_a W_ab]^-1        over all neighbours, walls included,

in the pressure term only, d u_a/dt = -sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) L_ab grad_a W_ab.
The pair average keeps the pair forces equal and opposite, so linear momentum is conserved.
Viscosity, SPS stress and XSPH keep the plain gradient.  Continuity keeps it too unless
``physics.gradient_correction.continuity`` is true; then it takes the same corrected gradient,

    d rho_a/dt = sum_b m_b u_ab . L_ab grad_a W_ab,

and the two are a pair that conserves energy: for any G_ab = -G_ba in both,
sum_a m_a u_a . du_a/dt + sum_a m_a P_a/rho_a^2 d rho_a/dt = 0 (walls at rest included), so the
pressure forces do no work that the Tait energy does not pay for.  With the plain gradient in
continuity the two differ by sum_ab m_a m_b (P_a/rho_a^2 + P_b/rho_b^2) u_a . (L_ab - I) grad_a W_ab,
a source or sink of energy wherever the particles are disordered.

At the free surface the kernel is cut by the air, whose pressure is zero: the plain sum there
already stands for that missing half, and the inverse of a half-empty moment would double the
vertical pressure gradient.  So the correction is phased in with the kernel's completeness

    gamma_a = sum_b V_b W_ab  (a included; 1 inside the fluid, about 1/2 on the free surface):
    s = clip((gamma_a - lo) / (hi - lo), 0, 1),   L_a <- I + s (L_a - I),

and where the moment matrix is singular (det below ``DET_MIN`` trace^2, fewer than two
non-collinear neighbours) L_a = I.  Boundary particles carry L = I.  The matrix is computed
from the positions at the start of each step (a neighbour pass of its own) and used by both of
the step's RHS evaluations: nothing is carried from step to step, so a restart needs nothing
more.  (A pass before each evaluation cost 1.70x a plain step on the 20k dam break,
``make bench-diffusion``; the particles move a small fraction of h in half a step.)
"""

import math

from wcsph.engine._jit import njit, prange
from wcsph.engine.kernels import kernel_wf
from wcsph.engine.kinds import FLUID
from wcsph.engine.neighbors import min_image
from wcsph.engine.physics.gradients import moment_add, regular

#: deck ``physics.gradient_correction.kind`` values
KINDS = ("none", "kgc")


@njit(inline="always")
def blended_inverse(mxx, mxy, myy, gamma, lo, hi):
    """L = I + s (M^-1 - I), s = clip((gamma - lo) / (hi - lo), 0, 1); L = I where M is singular."""
    s = (gamma - lo) / (hi - lo)
    if s <= 0.0:
        return 1.0, 0.0, 1.0
    det, ok = regular(mxx, mxy, myy)
    if not ok:
        return 1.0, 0.0, 1.0
    s = min(s, 1.0)
    return 1.0 + s * (myy / det - 1.0), -s * mxy / det, 1.0 + s * (mxx / det - 1.0)


@njit(parallel=True)
def correction_matrix(st, nl, prm, out):
    """L_a of every particle into ``out`` = (lxx, lxy, lyy), blended to the identity by the kernel's
    completeness (module docstring); ``st``: ``state.Arrays``, ``nl``: (nbr, nn), ``prm``: ``params.Params``."""
    x, y, rho, m, kind = st.x, st.y, st.rho, st.m, st.kind
    nbr, nn = nl[0], nl[1]
    lxx, lxy, lyy = out[0], out[1], out[2]
    h, period, kernel, lo, hi = prm.h, prm.period, prm.kernel, prm.kgc_lo, prm.kgc_hi
    support2 = 4.0 * h * h
    inv_h = 1.0 / h
    w_self, _ = kernel_wf(kernel, 0.0, h)
    for a in prange(x.shape[0]):
        if kind[a] != FLUID:
            lxx[a] = 1.0
            lxy[a] = 0.0
            lyy[a] = 1.0
            continue
        mxx = mxy = myy = 0.0
        gamma = m[a] / rho[a] * w_self
        for k in range(nn[a]):
            b = nbr[a, k]
            dx = min_image(x[a] - x[b], period)
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            w, f = kernel_wf(kernel, math.sqrt(r2) * inv_h, h)
            vb = m[b] / rho[b]
            gamma += vb * w
            mxx, mxy, myy = moment_add(mxx, mxy, myy, vb * f, dx, dy)
        lxx[a], lxy[a], lyy[a] = blended_inverse(mxx, mxy, myy, gamma, lo, hi)
