"""Density filters, applied to fluid particles every N steps.

Shepard (zeroth order):
    rho_a = sum_b m_b W_ab / sum_b (m_b/rho_b) W_ab                    (self included)

Moving least squares, first order (Colagrossi & Landrini 2003; Dilts 1999):
    rho_a = sum_b m_b W^MLS_ab,   W^MLS_ab = (beta0 + beta1 x_ab + beta2 y_ab) W_ab
    (beta0, beta1, beta2) = A^-1 (1, 0, 0),
    A = sum_b W_ab (m_b/rho_b) [[1, x_ab, y_ab], [x_ab, x_ab^2, x_ab y_ab], [y_ab, x_ab y_ab, y_ab^2]]
with x_ab = x_a - x_b.  It reproduces a linear density field exactly.  Where A
is (nearly) singular, e.g. a particle with few one-sided neighbours at the
free surface, the Shepard value is used instead.  Coordinates are scaled by h
inside so the singularity test ``det(A) < det_min`` is dimensionless.

Both read ``rho`` and write ``rho_new`` (gather form, race-free); the driver
swaps.  The MLS kernel returns how many particles fell back to Shepard.
"""

import math

from wcsph.engine._jit import njit, prange
from wcsph.engine.kernels import kernel_w
from wcsph.engine.kinds import FLUID
from wcsph.engine.neighbors import min_image

#: deck ``physics.density_filter.kind`` values
FILTERS = ("none", "shepard", "mls")

DET_MIN = 1e-6


@njit(parallel=True)
def shepard(x, y, rho, m, kind, nbr, nn, h, kernel, period, rho_new):
    w0 = kernel_w(kernel, 0.0, h)
    support2 = 4.0 * h * h
    for a in prange(x.shape[0]):
        if kind[a] != FLUID:
            rho_new[a] = rho[a]
            continue
        num = m[a] * w0
        den = m[a] / rho[a] * w0
        for k in range(nn[a]):
            b = nbr[a, k]
            dx = min_image(x[a] - x[b], period)
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            w = kernel_w(kernel, math.sqrt(r2) / h, h)
            num += m[b] * w
            den += m[b] / rho[b] * w
        rho_new[a] = num / den


@njit(parallel=True)
def mls(x, y, rho, m, kind, nbr, nn, h, kernel, period, rho_new, fallback):
    w0 = kernel_w(kernel, 0.0, h)
    support2 = 4.0 * h * h
    inv_h = 1.0 / h
    for a in prange(x.shape[0]):
        fallback[a] = 0
        if kind[a] != FLUID:
            rho_new[a] = rho[a]
            continue
        va = m[a] / rho[a] * w0
        a00 = va
        a01 = 0.0
        a02 = 0.0
        a11 = 0.0
        a12 = 0.0
        a22 = 0.0
        for k in range(nn[a]):
            b = nbr[a, k]
            dx = min_image(x[a] - x[b], period)
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            vw = m[b] / rho[b] * kernel_w(kernel, math.sqrt(r2) * inv_h, h)
            sx = dx * inv_h
            sy = dy * inv_h
            a00 += vw
            a01 += vw * sx
            a02 += vw * sy
            a11 += vw * sx * sx
            a12 += vw * sx * sy
            a22 += vw * sy * sy
        # first column of A^-1 by cofactors (A symmetric)
        c00 = a11 * a22 - a12 * a12
        c01 = a02 * a12 - a01 * a22
        c02 = a01 * a12 - a02 * a11
        det = a00 * c00 + a01 * c01 + a02 * c02
        num = 0.0
        if abs(det) > DET_MIN * a00 * a00 * a00:
            b0 = c00 / det
            b1 = c01 / det * inv_h
            b2 = c02 / det * inv_h
            num = m[a] * b0 * w0
            for k in range(nn[a]):
                b = nbr[a, k]
                dx = min_image(x[a] - x[b], period)
                dy = y[a] - y[b]
                r2 = dx * dx + dy * dy
                if r2 >= support2:
                    continue
                w = kernel_w(kernel, math.sqrt(r2) * inv_h, h)
                num += m[b] * (b0 + b1 * dx + b2 * dy) * w
            rho_new[a] = num
        else:
            fallback[a] = 1
            num = m[a] * w0
            for k in range(nn[a]):
                b = nbr[a, k]
                dx = min_image(x[a] - x[b], period)
                dy = y[a] - y[b]
                r2 = dx * dx + dy * dy
                if r2 >= support2:
                    continue
                num += m[b] * kernel_w(kernel, math.sqrt(r2) * inv_h, h)
            rho_new[a] = num / a00
