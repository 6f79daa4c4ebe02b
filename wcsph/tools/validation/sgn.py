"""A 1D Serre-Green-Naghdi (SGN) reference for solitary-wave shoaling, independent of SPH.

Green's law (H ~ h^(-1/4)) is the linear, long-wave, slowly-varying limit; a solitary
wave of H0/h0 = 0.4 on a 1:15 slope is none of these.  The SGN equations are the
fully nonlinear, weakly dispersive long-wave model whose exact solitary wave is the
Rayleigh profile our decks generate, and which models shoaling up to breaking well
(Grilli et al. 1994 compare it with potential flow), so they say what crest height
to expect along the slope.  What SPH should match is that, not only Green's law.

The equations, for total depth h, depth-mean velocity u, bed b(x), surface zeta = h + b,
with u uniform over the depth and w linear in it (w = -(z - b) u_x + u b_x):

    h_t + (h u)_x = 0
    L[u_t] = -h u u_x - g h zeta_x - (h^3/3 A0 + h^2/2 B0)_x - b_x (h^2/2 A0 + h B0)
    L[v]   = h (1 + b_x^2) v - (h^3/3 v_x)_x + (h^2/2 b_x v)_x - h^2/2 b_x v_x   (Lannes & Bonneton's h + h T)
    A0 = u_x^2 - u u_xx,  B0 = b_x u u_x + u^2 b_xx

(the depth-integrated pressure is g h^2/2 + h^3/3 A + h^2/2 B and the bed pressure
g h + h^2/2 A + h B, with A = A0 - u_xt and B = B0 + b_x u_t the vertical accelerations;
on a flat bed this is Serre's equation).  Second-order central differences on a uniform
grid (the mass flux in conservative form), RK4 in time, a tridiagonal solve for u_t at each stage;
u = 0 at both ends.  Tested
(tests/test_sgn.py) on the exact solitary wave over a flat bed.
"""

import numpy as np

from wcsph.engine._jit import njit

G = 9.81


@njit
def _thomas(lo, di, up, rhs):
    n = di.shape[0]
    c = np.empty(n)
    d = np.empty(n)
    c[0] = up[0] / di[0]
    d[0] = rhs[0] / di[0]
    for i in range(1, n):
        m = di[i] - lo[i] * c[i - 1]
        c[i] = up[i] / m
        d[i] = (rhs[i] - lo[i] * d[i - 1]) / m
    out = np.empty(n)
    out[n - 1] = d[n - 1]
    for i in range(n - 2, -1, -1):
        out[i] = d[i] - c[i] * out[i + 1]
    return out


def _ddx(f, dx):
    d = np.zeros_like(f)
    d[1:-1] = (f[2:] - f[:-2]) / (2 * dx)
    return d


def _divergence(f, dx):
    """(F_i+1/2 - F_i-1/2) / dx with F = the mean of the two nodes and F = 0 through the walls: the
    central difference inside, and the mass sum telescopes exactly."""
    face = np.zeros(f.size + 1)
    face[1:-1] = 0.5 * (f[1:] + f[:-1])
    return (face[1:] - face[:-1]) / dx


def _d2dx(f, dx):
    d = np.zeros_like(f)
    d[1:-1] = (f[2:] - 2 * f[1:-1] + f[:-2]) / dx**2
    return d


class SGN:
    """The SGN equations on x (uniform), bed b(x) with slope bx and curvature bxx; state (h, u)."""

    def __init__(self, x, b, bx, bxx, g=G):
        self.x, self.b, self.bx, self.bxx, self.g = x, b, bx, bxx, g
        self.dx = x[1] - x[0]

    def _operator(self, h):
        """Tridiagonal (lower, diagonal, upper) of L[v] = (h (1 + b_x^2) + c_x) v - (a v_x)_x,
        a = h^3/3, c = h^2 b_x / 2 (since (c v)_x - c v_x = c_x v); v = 0 at both ends."""
        dx = self.dx
        a = h**3 / 3.0
        a_half = 0.5 * (a[1:] + a[:-1])
        n = h.size
        di = h * (1.0 + self.bx**2) + _ddx(0.5 * h**2 * self.bx, dx)
        lo, up = np.zeros(n), np.zeros(n)
        di[1:-1] += (a_half[1:] + a_half[:-1]) / dx**2
        lo[1:-1] = -a_half[:-1] / dx**2
        up[1:-1] = -a_half[1:] / dx**2
        di[0] = di[-1] = 1.0
        return lo, di, up

    def rates(self, h, u):
        dx, bx, bxx, g = self.dx, self.bx, self.bxx, self.g
        ux, uxx = _ddx(u, dx), _d2dx(u, dx)
        a0 = ux**2 - u * uxx
        b0 = bx * u * ux + u**2 * bxx
        rhs = (
            -h * u * ux
            - g * h * _ddx(h + self.b, dx)
            - _ddx(h**3 / 3 * a0 + h**2 / 2 * b0, dx)
            - bx * (h**2 / 2 * a0 + h * b0)
        )
        rhs[0] = rhs[-1] = 0.0
        ut = _thomas(*self._operator(h), rhs)
        return -_divergence(h * u, dx), ut

    def step(self, h, u, dt):
        k1 = self.rates(h, u)
        k2 = self.rates(h + 0.5 * dt * k1[0], u + 0.5 * dt * k1[1])
        k3 = self.rates(h + 0.5 * dt * k2[0], u + 0.5 * dt * k2[1])
        k4 = self.rates(h + dt * k3[0], u + dt * k3[1])
        h = h + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        u = u + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        return h, u


def rayleigh(x, H, h0, x0, g=G):
    """The exact SGN solitary wave (Rayleigh 1876): eta, u at t = 0, crest at x0."""
    kappa = np.sqrt(3 * H / (4 * h0**2 * (h0 + H)))
    c = np.sqrt(g * (h0 + H))
    eta = H / np.cosh(kappa * (x - x0)) ** 2
    return eta, c * eta / (h0 + eta), c


def beach(
    H0,
    h0=0.2,
    slope=1 / 15,
    x_toe=4.0,
    x_start=2.0,
    x_stop=None,
    dx=0.005,
    cfl=0.4,
    smooth=0.02,
    probes=None,
    widths=None,
):
    """Crest track (t, x_crest, eta_crest) of a Rayleigh wave starting at x_start over a flat bed that turns
    into a 1:m slope at x_toe (the kink rounded over ``smooth`` m); runs until the crest passes x_stop
    (default: where the still depth is h0/3). With ``probes`` (positions [m]) also the surface elevation
    there at every step, linearly interpolated: (track, times, eta[time, probe]); with ``widths`` as well (one
    per probe, 0 for none), that elevation smoothed as a mass elevation gauge smooths it (the 1D Wendland weight
    of radius w, ``wcsph.engine.surface.mass_depth``): (track, times, eta, eta_smoothed)."""
    x_stop = x_stop if x_stop is not None else x_toe + (2 / 3) * h0 / slope
    x = np.arange(x_start - 6.0, x_toe + h0 / slope * 0.9, dx)
    s = (x - x_toe) / smooth
    soft = np.where(s > 30, s, np.log1p(np.exp(np.minimum(s, 30))))
    b = slope * smooth * soft  # softplus: the toe kink, rounded
    sig = 1 / (1 + np.exp(-np.clip(s, -30, 30)))
    bx, bxx = slope * sig, slope / smooth * sig * (1 - sig)
    eta, u, c = rayleigh(x, H0, h0, x_start)
    h = np.maximum(h0 + eta - b, 0.0)
    if (h <= 0.05 * h0).any():
        raise ValueError("the grid reaches too near the shoreline")
    model = SGN(x, b, bx, bxx)
    dt = cfl * dx / c
    t, track, series, smooth = 0.0, [], [], []
    weights = None
    if widths is not None:
        weights = np.zeros((len(probes), x.size))
        for j, (xp, w) in enumerate(zip(probes, widths)):
            q = np.abs(x - xp) / w if w > 0 else np.full(x.size, np.inf)
            k = np.where(q < 1.0, (1.0 - q) ** 3 * (1.0 + 3.0 * q), 0.0)
            weights[j] = k / k.sum() if k.sum() > 0 else (np.abs(x - xp) == np.abs(x - xp).min())
    while True:
        zeta = h + b - h0
        if probes is not None:
            series.append(np.interp(probes, x, zeta))
            if weights is not None:
                smooth.append(weights @ zeta)
        i = int(np.argmax(zeta))
        if 0 < i < x.size - 1:  # the crest between grid points, by a parabola
            a_, b_, c_ = zeta[i - 1], zeta[i], zeta[i + 1]
            den = a_ - 2 * b_ + c_
            off = 0.5 * (a_ - c_) / den if den < 0 else 0.0
            track.append((t, x[i] + off * dx, b_ - 0.25 * (a_ - c_) * off))
        if x[i] > x_stop or t > 20.0:
            break
        h, u = model.step(h, u, dt)
        t += dt
    if probes is not None and weights is not None:
        return np.array(track), dt * np.arange(len(series)), np.array(series), np.array(smooth)
    if probes is not None:
        return np.array(track), dt * np.arange(len(series)), np.array(series)
    return np.array(track)


def crest_along_slope(H0, h0, slope, x_toe, dx=0.005):
    """(x, H) of the SGN crest, sorted by x, from 2 m before the toe to where the depth is 0.45 h0."""
    tr = beach(H0, h0=h0, slope=slope, x_toe=x_toe, x_start=x_toe - 2.0, x_stop=x_toe + 0.55 * h0 / slope, dx=dx)
    order = np.argsort(tr[:, 1])
    return tr[order, 1], tr[order, 2]
