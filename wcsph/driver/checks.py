"""Run-time health checks: the run stops loudly instead of producing garbage.

``first_bad`` scans the particles once (O(N), serial, ~20 us per 20k) and
returns the first violation: non-finite position, velocity or density, density
outside the deck's band ``checks.rho_band`` (times rho0), or a particle outside
the domain.  The driver turns the code into a message naming the step, the
time, the particle id, the quantity and its value; ``sound_advice``, ``band_advice`` and ``band_detail`` add
what to change to that message.
"""

import math
from enum import IntEnum

import numpy as np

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


#: a Mach number speed / c0 above this (density varying by its square, 9 %) names c0 as a failure's cause
MACH_TOO_HIGH = 0.3


def sound_advice(s, d, deck):
    """Where c0 is under 10 sqrt(g H) (the set-up's warning) or the fluid moves faster than MACH_TOO_HIGH c0, the
    sound speed is too low for the flow: say so ("" if not; a dam break's front at 2 sqrt(g H) is Mach 0.2 on the
    shipped coef = 10)."""
    fl = s.kind == FLUID
    speed = float(np.sqrt(np.max(s.u[fl] ** 2 + s.v[fl] ** 2))) if fl.any() else 0.0
    static = 10.0 * math.sqrt(abs(d.gy) * d.h_ref)
    if speed > MACH_TOO_HIGH * d.c0:
        why = f"the fluid moves at up to {speed:.4g} m/s, Mach {speed / d.c0:.2g} (over {MACH_TOO_HIGH:g})"
    elif d.c0 < static * (1 - 1e-9):
        why = f"c0 is under 10 sqrt(g H) = {static:.4g} m/s"
    else:
        return ""
    return (
        f"; {why}: c0 = {d.c0:.4g} m/s is too low for this flow, raise physics.eos.coef (now "
        f"{deck.physics.eos.coef:g}) or physics.eos.v_max (now {d.v_max:.4g} m/s)"
    )


def band_advice(s, d, deck):
    """What to change when a fluid density leaves the band: a sound speed too low for the flow (removing the
    particles would hide that), else removal is an option."""
    return sound_advice(s, d, deck) or '; checks.out_of_band = "remove" would take such fluid out and go on'


def band_detail(code, lo, hi, domain):
    if code == 4:
        return f"allowed [{lo:g}, {hi:g}] kg/m^3"
    if code == 5:
        return f"domain x {domain[0]:.4g}..{domain[1]:.4g}, y {domain[2]:.4g}..{domain[3]:.4g} m"
    return ""
