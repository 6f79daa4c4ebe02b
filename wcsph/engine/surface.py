"""The free surface read from the particles: where the fluid's kernel-summed volume fraction is 1/2.

    phi(x, y) = sum_b (m_b / rho_b) W(|(x, y) - r_b|, h)      over fluid particles b

is 1 inside the fluid (the kernel's partition of unity) and falls to 1/2 where
the kernel support is half filled, which on a continuum is exactly the
surface (by the kernel's symmetry).  The elevation of a column x is the
highest y at which phi crosses 1/2 from below: stepped down from 2h above the
column's top particle in steps of h/8, then refined by bisection (phi is
continuous: the kernels are C1 or smoother).  Unlike "the top particle + dx/2"
(``method = "top"``), this does not jump by a fraction of dx each time another
particle becomes the highest one, so gauges, crests and profiles are smooth at
the cost of a few hundred kernel evaluations per column.  Free-surface gauges
that threshold a kernel-summed mass (DualSPHysics' water-level gauges) rest on
the same idea.

``column_surface`` is the kernel; ``surface_along`` maps it over many x. ``connected_surface`` reads the
surface of the water standing on the bed instead of the highest one: stepping up from the bed with walls
counted in phi, the first crossing of 1/2 (spray over an air gap is ignored).

``mass_depth`` reads the water column another way, for mean levels: the fluid's
mass per unit length over rho0 at x, smoothed in x with a 1D Wendland C2 weight
of radius w,

    D(x) = sum_b (m_b / rho0) K(|x - x_b| / w) / w,   K(s) = 5/4 (1 - s)^3 (1 + 3 s),  s < 1,

so that a change of D is the change of the column's mass (exact in the mean: mass
is conserved), whatever the particles' arrangement at the surface.  The kernel
surface is not: as the surface layer grows disordered its 1/2 level creeps up
(a fifth to a third of dx over 60 s of the flap deck at d/20), while the column's
mass does not.  The weight takes ~(k w)^2 / 21 off a wave of wavenumber k.
"""

import numpy as np

from wcsph.engine._jit import njit, prange
from wcsph.engine.kernels import kernel_w
from wcsph.engine.kinds import FLUID

HALF = 0.5
STEPS_PER_H = 8
BISECTIONS = 30


@njit
def _phi(cx, cy, cv, n, xp, yp, h, kernel):
    s = 0.0
    inv_h = 1.0 / h
    for j in range(n):
        q = np.hypot(cx[j] - xp, cy[j] - yp) * inv_h
        if q < 2.0:
            s += cv[j] * kernel_w(kernel, q, h)
    return s


@njit
def _bisect_half(cx, cy, cv, n, xp, lo, hi, h, kernel):
    """The y in [lo, hi] where phi(xp, y) = 1/2, given phi(lo) >= 1/2 > phi(hi) (bisection)."""
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        if _phi(cx, cy, cv, n, xp, mid, h, kernel) >= HALF:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@njit
def _column(x, y, vol, kind, xp, h):
    """The fluid particles within 2h of the vertical line x = xp, and their number."""
    n = 0
    for i in range(x.shape[0]):
        if kind[i] == FLUID and abs(x[i] - xp) < 2.0 * h:
            n += 1
    cx = np.empty(n)
    cy = np.empty(n)
    cv = np.empty(n)
    k = 0
    for i in range(x.shape[0]):
        if kind[i] == FLUID and abs(x[i] - xp) < 2.0 * h:
            cx[k] = x[i]
            cy[k] = y[i]
            cv[k] = vol[i]
            k += 1
    return cx, cy, cv, n


@njit
def column_surface(x, y, vol, kind, xp, h, kernel):
    """Highest y where phi(xp, y) = 1/2 (phi rising below it); NaN where the column is dry.

    ``vol`` is each particle's volume m / rho.  The search runs from 2h above the
    column's highest particle down to 2h below its lowest, in steps of h/8.
    """
    cx, cy, cv, n = _column(x, y, vol, kind, xp, h)
    if n == 0:
        return np.nan
    top = cy.max() + 2.0 * h
    bottom = cy.min() - 2.0 * h
    step = h / STEPS_PER_H
    hi = top
    f_hi = _phi(cx, cy, cv, n, xp, hi, h, kernel)
    lo = hi - step
    while lo > bottom:
        f_lo = _phi(cx, cy, cv, n, xp, lo, h, kernel)
        if f_lo >= HALF and f_hi < HALF:
            return _bisect_half(cx, cy, cv, n, xp, lo, hi, h, kernel)
        hi = lo
        f_hi = f_lo
        lo = hi - step
    return np.nan


@njit
def connected_surface(x, y, vol, kind, xp, h, kernel, bed):
    """The surface of the water standing on the bed at xp, not of spray above it: stepping up from ``bed`` (the
    wall's y under xp) in steps of h/8, the first y where phi, summed over fluid and wall particles alike,
    falls below 1/2 (refined by bisection); NaN where no fluid lies within 2h of the column's bottom.

    Counting the walls makes phi about 1 from inside the bed up to the free surface, so the first crossing is
    the surface of the water connected to the bed; drops or a jet above an air gap are further crossings."""
    n = 0
    for i in range(x.shape[0]):
        if abs(x[i] - xp) < 2.0 * h:
            n += 1
    cx, cy, cv = np.empty(n), np.empty(n), np.empty(n)
    k, wet = 0, False
    for i in range(x.shape[0]):
        if abs(x[i] - xp) < 2.0 * h:
            cx[k], cy[k], cv[k] = x[i], y[i], vol[i]
            k += 1
            if kind[i] == FLUID and y[i] < bed + 2.0 * h:
                wet = True
    if not wet:
        return np.nan
    step = h / STEPS_PER_H
    lo = bed
    top = cy.max() + 2.0 * h
    if _phi(cx, cy, cv, n, xp, lo, h, kernel) < HALF:
        return np.nan
    while lo < top:
        hi = lo + step
        if _phi(cx, cy, cv, n, xp, hi, h, kernel) < HALF:
            return _bisect_half(cx, cy, cv, n, xp, lo, hi, h, kernel)
        lo = hi
    return np.nan


@njit
def mass_depth(x, kind, m, xp, w, rho0):
    """D(xp) above, or NaN where no fluid lies within w of xp."""
    s = 0.0
    found = False
    inv_w = 1.0 / w
    for i in range(x.shape[0]):
        if kind[i] == FLUID:
            q = abs(x[i] - xp) * inv_w
            if q < 1.0:
                found = True
                s += m[i] * (1.0 - q) ** 3 * (1.0 + 3.0 * q)
    return 1.25 * s * inv_w / rho0 if found else np.nan


@njit(parallel=True)
def surface_along(x, y, vol, kind, xs, h, kernel):
    """column_surface at every x in ``xs`` (NaN where dry)."""
    out = np.empty(xs.shape[0])
    for i in prange(xs.shape[0]):
        out[i] = column_surface(x, y, vol, kind, xs[i], h, kernel)
    return out


def crest_near(x, y, vol, kind, x_top, h, kernel, dx):
    """(x, y) of the highest point of the kernel surface within 2h of ``x_top`` (the top particle's x).

    The surface is sampled every dx/4 and the maximum refined by a parabola
    through it and its two neighbours.
    """
    n = int(np.ceil(8.0 * h / dx))
    xs = x_top + np.arange(-n, n + 1) * 0.25 * dx
    near = np.flatnonzero((kind == FLUID) & (np.abs(x - x_top) < 4.0 * h + 0.25 * n * dx))  # one pass, not 2n + 1
    eta = surface_along(x[near], y[near], vol[near], kind[near], xs, h, kernel)
    if not np.isfinite(eta).any():
        return np.nan, np.nan
    i = int(np.nanargmax(eta))
    if 0 < i < xs.size - 1 and np.isfinite(eta[i - 1]) and np.isfinite(eta[i + 1]):
        a, b, c = eta[i - 1], eta[i], eta[i + 1]
        den = a - 2.0 * b + c
        if den < 0.0:
            s = 0.5 * (a - c) / den
            step = xs[1] - xs[0]
            return float(xs[i] + s * step), float(b - 0.25 * (a - c) * s)
    return float(xs[i]), float(eta[i])


def bed_under(state, xp, dx):
    """The top of the wall particles under xp (within dx of it, below the lowest fluid particle there): where a
    connected gauge starts stepping up."""
    near = np.abs(state.x - xp) < dx
    fluid_low = state.y[near & (state.kind == FLUID)].min() if np.any(near & (state.kind == FLUID)) else np.inf
    below = near & (state.kind != FLUID) & (state.y < fluid_low)
    return float(state.y[below].max()) if below.any() else np.nan
