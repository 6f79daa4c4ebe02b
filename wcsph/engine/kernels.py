"""Smoothing kernels in 2D, support radius 2h, q = r/h.

Each kernel provides ``W(q, h)`` and the gradient factor ``F(q, h)`` with
``grad_a W_ab = F(q, h) * r_ab`` (so ``F = (dW/dr) / r``), which avoids a
division by ``r`` in the pair loop and is finite at ``r = 0``.

Kernels are selected inside the numba loops by a small integer taken from
:data:`KERNELS` (a registry keyed by the deck's ``physics.kernel.kind``);
the branch is loop-invariant.
"""

import math

from wcsph.engine._jit import njit

CUBIC_SPLINE = 0
WENDLAND_C2 = 1

#: deck ``physics.kernel.kind`` -> internal id
KERNELS = {"cubic_spline": CUBIC_SPLINE, "wendland_c2": WENDLAND_C2}


@njit(inline="always")
def cubic_w(q, h):
    """Cubic spline, Monaghan & Lattanzio (1985), 2D: sigma = 10 / (7 pi h^2).

    W = sigma (1 - 1.5 q^2 + 0.75 q^3) for q < 1, sigma/4 (2 - q)^3 for q < 2.  [1/m^2]
    """
    s = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return 0.25 * s * t * t * t
    return 0.0


@njit(inline="always")
def cubic_f(q, h):
    """(dW/dr)/r of the cubic spline: sigma/h^2 (-3 + 2.25 q) for q < 1, -0.75 sigma (2-q)^2/(h^2 q)."""
    s = 10.0 / (7.0 * math.pi * h * h * h * h)
    if q < 1.0:
        return s * (-3.0 + 2.25 * q)
    if q < 2.0:
        t = 2.0 - q
        return -0.75 * s * t * t / q
    return 0.0


@njit(inline="always")
def wendland_w(q, h):
    """Wendland C2 (Wendland 1995), 2D: W = 7/(4 pi h^2) (1 - q/2)^4 (2 q + 1) for q < 2.  [1/m^2]"""
    if q < 2.0:
        t = 1.0 - 0.5 * q
        return 7.0 / (4.0 * math.pi * h * h) * t * t * t * t * (2.0 * q + 1.0)
    return 0.0


@njit(inline="always")
def wendland_f(q, h):
    """(dW/dr)/r of Wendland C2: -5 sigma (1 - q/2)^3 / h^2."""
    if q < 2.0:
        t = 1.0 - 0.5 * q
        return -5.0 * 7.0 / (4.0 * math.pi * h * h * h * h) * t * t * t
    return 0.0


@njit(inline="always")
def kernel_w(kind, q, h):
    if kind == WENDLAND_C2:
        return wendland_w(q, h)
    return cubic_w(q, h)


@njit(inline="always")
def kernel_f(kind, q, h):
    if kind == WENDLAND_C2:
        return wendland_f(q, h)
    return cubic_f(q, h)


@njit(inline="always")
def cubic_wf(q, h):
    """(W, F) of the cubic spline sharing one branch (the pair loop needs both for XSPH)."""
    hh = 1.0 / (h * h)
    s = 10.0 / (7.0 * math.pi) * hh
    if q < 1.0:
        return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q), s * hh * (-3.0 + 2.25 * q)
    if q < 2.0:
        t = 2.0 - q
        return 0.25 * s * t * t * t, -0.75 * s * hh * t * t / q
    return 0.0, 0.0


@njit(inline="always")
def wendland_wf(q, h):
    """(W, F) of Wendland C2."""
    if q < 2.0:
        hh = 1.0 / (h * h)
        t = 1.0 - 0.5 * q
        s = 7.0 / (4.0 * math.pi) * hh * t * t * t
        return s * t * (2.0 * q + 1.0), -5.0 * s * hh
    return 0.0, 0.0


@njit(inline="always")
def kernel_wf(kind, q, h):
    if kind == WENDLAND_C2:
        return wendland_wf(q, h)
    return cubic_wf(q, h)
