"""Run-time health checks: the run stops loudly instead of producing garbage.

``first_bad`` scans the particles once (O(N), serial, ~20 us per 20k) and
returns the first violation: non-finite position, velocity or density, density
outside the deck's band ``checks.rho_band`` (times rho0), or a particle outside
the domain.  The driver turns the code into a message naming the step, the
time, the particle id, the quantity and its value.
"""

import math
from enum import IntEnum

from wcsph.engine._jit import njit
from wcsph.engine.kinds import FLUID


class Check(IntEnum):
    """What ``first_bad`` found (its first return value)."""

    OK = 0
    POSITION = 1  # non-finite position
    VELOCITY = 2  # non-finite velocity
    DENSITY = 3  # non-finite density
    DENSITY_BAND = 4  # density outside checks.rho_band
    OUTSIDE = 5  # position outside the domain


#: what the driver's message says for each code
QUANTITY = {
    Check.POSITION: "position (non-finite)",
    Check.VELOCITY: "velocity (non-finite)",
    Check.DENSITY: "density (non-finite)",
    Check.DENSITY_BAND: "density outside checks.rho_band",
    Check.OUTSIDE: "position outside the domain",
}
OK, POSITION, VELOCITY, DENSITY, DENSITY_BAND, OUTSIDE = (int(c) for c in Check)  # the ints numba compiles in


@njit
def first_bad(x, y, u, v, rho, kind, xmin, xmax, ymin, ymax, rho_lo, rho_hi):
    """(code, index, value) of the first unhealthy particle, (0, -1, 0.0) if none."""
    for i in range(x.shape[0]):
        if not (math.isfinite(x[i]) and math.isfinite(y[i])):
            return POSITION, i, x[i] if not math.isfinite(x[i]) else y[i]
        if not (math.isfinite(u[i]) and math.isfinite(v[i])):
            return VELOCITY, i, u[i] if not math.isfinite(u[i]) else v[i]
        if not math.isfinite(rho[i]):
            return DENSITY, i, rho[i]
        if kind[i] == FLUID and (rho[i] < rho_lo or rho[i] > rho_hi):
            return DENSITY_BAND, i, rho[i]
        if x[i] < xmin or x[i] > xmax:
            return OUTSIDE, i, x[i]
        if y[i] < ymin or y[i] > ymax:
            return OUTSIDE, i, y[i]
    return OK, -1, 0.0
