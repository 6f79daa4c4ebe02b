"""Wavemakers: boundary particles (kind 2) that follow a prescribed law.

A piston translates rigidly: x = x_ref + X(t), u = U(t).  A flap rotates
rigidly about its hinge (x_h, y_h) at the bed by the angle theta(t), positive
towards the fluid (+x):
    x = x_h + px cos(theta) + py sin(theta),  y = y_h - px sin(theta) + py cos(theta),
    u = omega (y - y_h),  v = -omega (x - x_h),   (px, py) = reference offset from the hinge.
Laws (registry :data:`LAWS`, keyed by the deck's ``wavemaker.kind``):
  piston_solitary  Goring (1978), X(t) from the exact implicit integral (see wcsph.engine.boundaries.waves)
  piston_regular   X = (S/2) r(t) sin(omega t), S = H / (H/S)_piston(kd)   (Biesel)
  flap_regular     theta = atan((S/2) r(t) sin(omega t) / d), S = H / (H/S)_flap(kd)
  file             piecewise-linear X(t) or theta(t) from a CSV
r(t) is a cosine ramp over ``ramp_periods`` periods.  Every law is a pure
function of time, so a resumed run places the paddle exactly as a straight one.
"""

import math
import os
from pathlib import Path

import numpy as np

from wcsph.engine._jit import njit, prange
from wcsph.engine.boundaries import waves
from wcsph.engine.kinds import PADDLE
from wcsph.errors import DeckError


class Law:
    """``motion`` is 'piston' or 'flap'; ``at(t)`` returns (X, U) or (theta, omega)."""

    motion = "piston"
    derived: dict = {}

    def __init__(self, spec):
        self.start = spec.start

    def at(self, t):
        return self._at(t - self.start) if t > self.start else self._at(0.0)

    def swept(self):
        """(min, max) of X (or theta) over the motion."""
        ts = np.linspace(0.0, self.span(), 2001)
        vals = [self._at(t)[0] for t in ts]
        return min(vals), max(vals)


class SolitaryPiston(Law):
    def __init__(self, spec, g):
        super().__init__(spec)
        self.law = waves.Goring(spec.height, spec.depth, g=g, form=spec.wavenumber, k_lam=spec.k_lambda)
        self.derived = dict(
            stroke=self.law.stroke, k=self.law.k, celerity=self.law.c, lam=self.law.lam, duration=self.law.duration
        )

    def _at(self, t):
        return self.law.displacement(t), self.law.velocity(t)

    def span(self):
        return self.law.duration * 1.2


def _ramp(t, length):
    if length <= 0.0 or t >= length:
        return 1.0, 0.0
    return 0.5 * (1.0 - math.cos(math.pi * t / length)), 0.5 * math.pi / length * math.sin(math.pi * t / length)


class Regular(Law):
    def __init__(self, spec, g, motion):
        super().__init__(spec)
        self.motion = motion
        self.omega = 2.0 * math.pi / spec.period
        self.g = g
        self.k = waves.wavenumber(spec.period, spec.depth, g)
        kd = self.k * spec.depth
        self.ratio = waves.BIESEL[motion](kd)
        self.stroke = spec.height / self.ratio
        self.depth = spec.depth
        self.ramp = spec.ramp_periods * spec.period
        self.period = spec.period
        self.derived = dict(
            stroke=self.stroke,
            k=self.k,
            kd=kd,
            wavelength=2 * math.pi / self.k,
            celerity=self.omega / self.k,
            H_over_S=self.ratio,
        )

    def _at(self, t):
        r, dr = _ramp(t, self.ramp)
        a = 0.5 * self.stroke
        s, c = math.sin(self.omega * t), math.cos(self.omega * t)
        X = a * r * s
        U = a * (dr * s + r * self.omega * c)
        if self.motion == "piston":
            return X, U
        f = X / self.depth
        return math.atan(f), (U / self.depth) / (1.0 + f * f)

    def span(self):
        return self.ramp + 2.0 * self.period

    def linear_wave(self, distance, t_end):
        """(t, eta) of linear theory ``distance`` from the paddle up to ``t_end``, with the dispersive start-up
        of this law's ramped motion (:func:`wcsph.engine.boundaries.waves.paddle_wave`), sampled every T/200."""
        dt = self.period / 200.0
        q = np.array([self.at(t)[0] for t in np.arange(int(t_end / dt) + 2) * dt])
        stroke = self.depth * np.tan(q) if self.motion == "flap" else q  # the flap's at the still-water level
        return waves.paddle_wave(stroke, self.motion, self.depth, distance, t_end, dt, self.g)


class FromFile(Law):
    def __init__(self, spec, deck_dir):
        super().__init__(spec)
        self.motion = spec.motion
        col = "x" if spec.motion == "piston" else "theta"
        path = Path(spec.path)
        if not path.is_absolute():
            path = Path(os.path.abspath(Path(deck_dir) / path))  # absolute: resolved.toml runs from anywhere
        self.t, self.q = _read_motion(path, col)
        self.derived = dict(file=str(path), samples=int(self.t.size))

    def _at(self, t):
        t = t + self.t[0]
        if t <= self.t[0]:
            return float(self.q[0]), 0.0
        if t >= self.t[-1]:
            return float(self.q[-1]), 0.0
        i = int(np.searchsorted(self.t, t, side="right")) - 1
        slope = (self.q[i + 1] - self.q[i]) / (self.t[i + 1] - self.t[i])
        return float(self.q[i] + slope * (t - self.t[i])), float(slope)

    def span(self):
        return float(self.t[-1] - self.t[0])

    def swept(self):
        return float(self.q.min()), float(self.q.max())


def _read_motion(path, col):
    key = "wavemaker.path"
    try:
        lines = path.read_text(encoding="utf-8-sig").splitlines()  # -sig: a spreadsheet's byte-order mark
    except FileNotFoundError:
        raise DeckError((key, str(path), "motion file not found")) from None
    except (OSError, UnicodeDecodeError) as e:
        raise DeckError((key, str(path), f"cannot read the motion file: {e}")) from None
    rows = [(n, ln.strip()) for n, ln in enumerate(lines, start=1) if ln.strip() and not ln.lstrip().startswith("#")]
    want = ["t", col]
    if not rows or [c.strip() for c in rows[0][1].split(",")] != want:
        raise DeckError((key, str(path), f"the first non-comment row must be the header '{','.join(want)}'"))
    t, q = [], []
    for n, row in rows[1:]:
        parts = row.split(",")
        try:
            a, b = (float(p) for p in parts)
        except ValueError:
            raise DeckError((key, str(path), f"line {n} '{row}': two numbers expected")) from None
        if not (math.isfinite(a) and math.isfinite(b)):
            raise DeckError((key, str(path), f"line {n} '{row}': values must be finite"))
        t.append(a), q.append(b)
    t, q = np.array(t), np.array(q)
    if t.size < 2:
        raise DeckError((key, str(path), "at least two data rows are needed"))
    if np.any(np.diff(t) <= 0):
        n = rows[1 + int(np.argmax(np.diff(t) <= 0)) + 1][0]
        raise DeckError((key, str(path), f"time must increase strictly (line {n})"))
    return t, q


def make_law(spec, g, deck_dir="."):
    if spec.kind == "piston_solitary":
        return SolitaryPiston(spec, g)
    if spec.kind == "piston_regular":
        return Regular(spec, g, "piston")
    if spec.kind == "flap_regular":
        return Regular(spec, g, "flap")
    return FromFile(spec, deck_dir)


LAWS = ("piston_solitary", "piston_regular", "flap_regular", "file")


@njit(parallel=True)
def place(kind, x_ref, y_ref, flap, q, rate, xh, yh, x, y, u, v):
    """Put every paddle particle where the law says at this instant (q = X or theta, rate = U or omega)."""
    c = math.cos(q)
    s = math.sin(q)
    for i in prange(kind.shape[0]):
        if kind[i] != PADDLE:
            continue
        if flap:
            px = x_ref[i] - xh
            py = y_ref[i] - yh
            x[i] = xh + px * c + py * s
            y[i] = yh - px * s + py * c
            u[i] = rate * (y[i] - yh)
            v[i] = -rate * (x[i] - xh)
        else:
            x[i] = x_ref[i] + q
            y[i] = y_ref[i]
            u[i] = rate
            v[i] = 0.0
