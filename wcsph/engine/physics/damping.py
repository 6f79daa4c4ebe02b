"""Damping zones: fluid velocity relaxed to rest across a band of x, a numerical beach.

A zone ``x = [start, end]`` damps the fluid particles between the two after every step,

    u_a <- u_a exp(-rate s^2 dt),   s = (x_a - start) / (end - start)  clipped to [0, 1],

so the damping grows smoothly from nothing at ``start`` to ``rate`` [1/s] at ``end`` (``end`` may
lie left of ``start``, for a zone at the left end of a flume).  A wave that enters is taken out
over a few wavelengths of zone instead of reflecting from the flume's end, as with the damping
zones of DualSPHysics (Altomare et al. 2017), which scale the velocity the same way.  The
exponential keeps the factor in (0, 1] for any step; a smooth s^2 ramp reflects little at the
zone's edge (a sudden rate would itself reflect).  Positions and densities are left alone.
"""

import math

from wcsph.engine._jit import njit, prange
from wcsph.engine.kinds import FLUID


@njit(parallel=True)
def damp(x, u, v, kind, start, end, rate, dt):
    """Relax the velocity of the fluid particles in the zone [start, end] (see the module text)."""
    inv = 1.0 / (end - start)
    for a in prange(x.shape[0]):
        if kind[a] != FLUID:
            continue
        s = (x[a] - start) * inv
        if s <= 0.0:
            continue
        if s > 1.0:
            s = 1.0
        f = math.exp(-rate * s * s * dt)
        u[a] *= f
        v[a] *= f
