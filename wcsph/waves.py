"""Water-wave theory used to drive and to check wavemakers.

Linear dispersion (Airy):      omega^2 = g k tanh(k d)
Biesel transfer functions (Biesel & Suquet 1951; Dean & Dalrymple 1991, ch. 6),
wave height H per full stroke S at the still-water level:
    piston:  H/S = 4 sinh^2(kd) / (sinh 2kd + 2kd)
    flap (hinged at the bed):  H/S = 4 (sinh kd / kd) (kd sinh kd - cosh kd + 1) / (sinh 2kd + 2kd)
Solitary wave (Boussinesq 1872; Rayleigh 1876):
    eta = H sech^2(k (x - c t - x0)),  c = sqrt(g (d + H)),
    k = sqrt(3 H / (4 d^3))            (Boussinesq, Goring 1978)
    k = sqrt(3 H / (4 d^2 (d + H)))    (Rayleigh / Serre, Guizien & Barthelemy 2002)
Goring's (1978) piston law dX/dt = c eta(X, t) / (d + eta(X, t)) integrates exactly to
    X(t) = (H / (k d)) [tanh(k (c t - X - lam)) + tanh(k lam)],   k lam = 3.8,
solved for X by Newton's method at each time; the full stroke is S = 2 H / (k d).
All lengths in m, times in s.
"""
import math

import numpy as np


def wavenumber(period, depth, g=9.81):
    """k [1/m] of the linear dispersion relation for the given period [s] and depth [m]."""
    omega = 2.0 * math.pi / period
    k = omega * omega / g / math.sqrt(math.tanh(omega * omega * depth / g))  # Eckart's start, < 5 % off
    for _ in range(50):
        t = math.tanh(k * depth)
        f = g * k * t - omega * omega
        df = g * t + g * k * depth * (1.0 - t * t)
        step = f / df
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return k


def biesel_piston(kd):
    return 4.0 * math.sinh(kd) ** 2 / (math.sinh(2 * kd) + 2 * kd)


def biesel_flap(kd):
    return 4.0 * (math.sinh(kd) / kd) * (kd * math.sinh(kd) - math.cosh(kd) + 1.0) / (math.sinh(2 * kd) + 2 * kd)


BIESEL = {"piston": biesel_piston, "flap": biesel_flap}


def solitary_k(height, depth, form="boussinesq"):
    if form == "rayleigh":
        return math.sqrt(3.0 * height / (4.0 * depth * depth * (depth + height)))
    return math.sqrt(3.0 * height / (4.0 * depth ** 3))


def solitary_celerity(height, depth, g=9.81):
    return math.sqrt(g * (depth + height))


def solitary_eta(x, t, height, k, c, x0):
    """eta [m] of a solitary wave whose crest is at x0 at t = 0."""
    return height / np.cosh(k * (np.asarray(x, float) - c * t - x0)) ** 2


class Goring:
    """Piston displacement X(t) and velocity U(t) for a solitary wave (Goring 1978).

    ``lam`` is the initial distance of the crest behind the paddle (k lam = 3.8 by
    default, where eta = 0.002 H).  The crest of the generated wave is at
    ``x_paddle0 + c t - lam`` in the wave's own frame.
    """

    def __init__(self, height, depth, g=9.81, form="boussinesq", k_lam=3.8):
        self.H, self.d = height, depth
        self.k = solitary_k(height, depth, form)
        self.c = solitary_celerity(height, depth, g)
        self.lam = k_lam / self.k
        self.A = height / (self.k * depth)
        self.stroke = 2.0 * self.A
        self.duration = 2.0 / (self.k * self.c) * (k_lam + height / depth)
        self._X = 0.0

    def displacement(self, t):
        A, k, c, lam = self.A, self.k, self.c, self.lam
        X = self._X if abs(self._X) <= self.stroke else 0.0
        for _ in range(60):
            th = math.tanh(k * (c * t - X - lam))
            f = X - A * (th + math.tanh(k * lam))
            df = 1.0 + A * k * (1.0 - th * th)
            step = f / df
            X -= step
            if abs(step) < 1e-14 * max(self.stroke, 1e-12):
                break
        self._X = X
        return X

    def velocity(self, t):
        X = self.displacement(t)
        eta = self.H / math.cosh(self.k * (self.c * t - X - self.lam)) ** 2
        return self.c * eta / (self.d + eta)
