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
A paddle's linear wave (``paddle_wave``): each Fourier component of its motion through the
transfer function, carried at its own phase speed, so the start-up transient is the dispersive one.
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


def wavenumbers(omega, depth, g=9.81):
    """k [1/m] of the dispersion relation for each angular frequency in ``omega`` (0 where omega = 0)."""
    w2 = np.asarray(omega, float) ** 2
    k = np.where(w2 > 0, w2 / g / np.sqrt(np.tanh(np.maximum(w2 * depth / g, 1e-300))), 0.0)
    for _ in range(50):
        t = np.tanh(k * depth)
        df = g * t + g * k * depth * (1.0 - t * t)
        step = np.where(w2 > 0, (g * k * t - w2) / np.where(df > 0, df, 1.0), 0.0)
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * np.maximum(k, 1e-300)):
            break
    return k


def _biesel_array(motion, kd):
    """H/S of :data:`BIESEL` for an array of kd (0 at kd = 0): the formulas as written up to kd = 1, above
    it divided through by exp(2 kd), so that deep-water components do not overflow."""
    kd = np.asarray(kd, float)
    out = np.zeros_like(kd)
    lo, hi = (kd > 0) & (kd <= 1.0), kd > 1.0
    k = kd[lo]
    sh, ch, den = np.sinh(k), np.cosh(k), np.sinh(2 * k) + 2 * k
    out[lo] = 4 * sh * sh / den if motion == "piston" else 4 * (sh / k) * (k * sh - ch + 1.0) / den
    k = kd[hi]
    e1, e2 = np.exp(-k), np.exp(-2 * k)
    den = (1.0 - e2 * e2) + 4 * k * e2  # (sinh 2kd + 2kd) 2 exp(-2kd)
    if motion == "piston":
        out[hi] = 2 * (1.0 - e2) ** 2 / den
    else:
        out[hi] = 2 * (1.0 - e2) * (k * (1.0 - e2) - 1.0 - e2 + 2 * e1) / (k * den)
    return out


def paddle_wave(displacement, motion, depth, x, t_end, dt, g=9.81):
    """(t, eta): the linear wave a paddle moving by ``displacement(t)`` (its stroke at the still-water level,
    the array for times 0, dt, 2 dt, ..., at rest before 0) makes at distance ``x`` from its rest position, up to
    ``t_end``: every Fourier component of the motion through the Biesel transfer function of ``motion``
    ("piston" or "flap"), in phase with the paddle's velocity, carried to x at its own phase speed.  So the
    start-up transient is the dispersive one (a front that spreads, the first waves of a ramped train above
    and below the steady height), which a ramp envelope moving at the group velocity is not.  Evanescent
    modes are left out: they decay as exp(-k_1 x) with k_1 d > pi/2, to under 5 % of their amplitude two
    depths from the paddle.  No reflections: a flume without end."""
    X = np.asarray(displacement, float)
    n_end = X.size
    # a record long enough that the wave of the motion's end, and its periodic image, arrive after t_end
    n = 1 << int(math.ceil(math.log2(8 * n_end)))
    taper = min(n_end, n_end // 8 + 1)
    rec = np.zeros(n)
    rec[:n_end] = X
    rec[n_end : n_end + taper] = X[-1] * 0.5 * (1 + np.cos(np.pi * np.arange(taper) / taper))
    omega = 2 * np.pi * np.fft.rfftfreq(n, dt)
    k = wavenumbers(omega, depth, g)
    spec = np.fft.rfft(rec) * 1j * _biesel_array(motion, k * depth) * np.exp(-1j * k * x)
    t = np.arange(int(round(t_end / dt)) + 1) * dt
    return t, np.fft.irfft(spec, n)[: t.size]


def solitary_k(height, depth, form="boussinesq"):
    if form == "rayleigh":
        return math.sqrt(3.0 * height / (4.0 * depth * depth * (depth + height)))
    return math.sqrt(3.0 * height / (4.0 * depth**3))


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
