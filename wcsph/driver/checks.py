"""Run-time health checks: the run stops loudly instead of producing garbage.

``first_bad`` scans the particles once (O(N), serial, ~20 us per 20k) and
returns the first violation: non-finite position, velocity or density, density
outside the deck's band ``checks.rho_band`` (times rho0), or a particle outside
the domain.  The driver turns the code into a message naming the step, the
time, the particle id, the quantity and its value.
"""
import math

from wcsph.engine._jit import njit

OK = 0
QUANTITY = {
    1: "position (non-finite)",
    2: "velocity (non-finite)",
    3: "density (non-finite)",
    4: "density outside checks.rho_band",
    5: "position outside the domain",
}


@njit
def first_bad(x, y, u, v, rho, kind, xmin, xmax, ymin, ymax, rho_lo, rho_hi):
    """(code, index, value) of the first unhealthy particle, (0, -1, 0.0) if none."""
    for i in range(x.shape[0]):
        if not (math.isfinite(x[i]) and math.isfinite(y[i])):
            return 1, i, x[i] if not math.isfinite(x[i]) else y[i]
        if not (math.isfinite(u[i]) and math.isfinite(v[i])):
            return 2, i, u[i] if not math.isfinite(u[i]) else v[i]
        if not math.isfinite(rho[i]):
            return 3, i, rho[i]
        if kind[i] == 0 and (rho[i] < rho_lo or rho[i] > rho_hi):
            return 4, i, rho[i]
        if x[i] < xmin or x[i] > xmax:
            return 5, i, x[i]
        if y[i] < ymin or y[i] > ymax:
            return 5, i, y[i]
    return OK, -1, 0.0
