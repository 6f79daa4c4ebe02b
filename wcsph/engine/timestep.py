"""Variable time step.

``monaghan`` (SPHysics 2D; Monaghan & Kos 1999):
    dt = CFL * min(dt_f, dt_cv),  dt_f = min_a sqrt(h / |f_a|),
    dt_cv = min_a h / (c_a + max_b |h u_ab.r_ab / (r_ab^2 + eta^2)|)
With laminar viscosity or SPS on, the viscous limit 0.125 h^2 / max(nu0 + nu_t)
also applies (Morris et al. 1997).
``courant`` (the paper's written form, dt <= C dx / V_max, with the sound speed
included so that it is an acoustic limit):
    dt = CFL * h / max_a (c_a + |u_a|)

Both are reduced over fluid particles.  ``step_limit`` returns the step, the
criterion that limited it (0 force, 1 viscous/acoustic) and the particle.
"""

import math

import numpy as np

from wcsph.engine._jit import njit
from wcsph.engine.kinds import FLUID

#: deck ``time.dt_criterion`` -> internal id
CRITERIA = {"monaghan": 0, "courant": 1}
LIMITERS = ("force", "acoustic", "viscous")


@njit
def step_limit(ax, ay, u, v, xu, xv, c, vsig, kind, h, cfl, criterion, nu_max):
    """(dt, limiter, particle index) over fluid particles, and max position rate |U| over all."""
    umax2 = 0.0
    dt_f = np.inf
    dt_c = np.inf
    i_f = -1
    i_c = -1
    for a in range(ax.shape[0]):
        s = xu[a] * xu[a] + xv[a] * xv[a]  # every particle: a paddle moves too
        if s > umax2:
            umax2 = s
        if kind[a] != FLUID:
            continue
        if criterion == 0:
            f = math.sqrt(ax[a] * ax[a] + ay[a] * ay[a])
            if f > 0.0:
                t = math.sqrt(h / f)
                if t < dt_f:
                    dt_f = t
                    i_f = a
            t = h / (c[a] + vsig[a])
        else:
            t = h / (c[a] + math.sqrt(u[a] * u[a] + v[a] * v[a]))
        if t < dt_c:
            dt_c = t
            i_c = a
    if nu_max > 0.0:
        t_v = 0.125 * h * h / nu_max
        if t_v < dt_f and t_v < dt_c:
            return cfl * t_v, 2, i_c, math.sqrt(umax2)
    if dt_f < dt_c:
        return cfl * dt_f, 0, i_f, math.sqrt(umax2)
    return cfl * dt_c, 1, i_c, math.sqrt(umax2)


def first_step_estimate(h, c0, g, cfl, criterion):
    """dt of the first step for a fluid at rest: only gravity and the sound speed act."""
    t_c = h / c0
    if criterion == "monaghan" and g > 0:
        return cfl * min(math.sqrt(h / g), t_c)
    return cfl * t_c


@njit
def max_rate(xu, xv):
    """max_a |(xu, xv)_a|: bounds how far any particle moved in a step per unit dt."""
    big = 0.0
    for a in range(xu.shape[0]):
        s = xu[a] * xu[a] + xv[a] * xv[a]
        if s > big:
            big = s
    return math.sqrt(big)
