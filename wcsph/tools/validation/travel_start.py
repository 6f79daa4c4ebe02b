"""The solitary wave put into still water at t = 0 (``travel --start initial``): the Rayleigh / Serre wave's
elevation, velocity and pressure on the particles (``wcsph.tools.validation.travel``'s module docstring says how)."""

import math

import numpy as np

from wcsph.engine.kinds import FLUID
from wcsph.engine.physics.eos import density_from_pressure
from wcsph.engine.state import FIELD_NAMES, State


def rayleigh_k(H, h0):
    return math.sqrt(3.0 * H / (4.0 * h0 * h0 * (h0 + H)))


def _sgn_fields(x, H, h0, x_c, g):
    """eta, u, u_x and the vertical acceleration per unit height A of the Rayleigh wave, crest at x_c."""
    k, c = rayleigh_k(H, h0), math.sqrt(g * (h0 + H))
    eta = H / np.cosh(k * (x - x_c)) ** 2
    u = c * eta / (h0 + eta)
    eta_x = -2.0 * k * np.tanh(k * (x - x_c)) * eta
    u_x = c * h0 * eta_x / (h0 + eta) ** 2
    eta_xx = 2.0 * k * k * eta * (2.0 - 3.0 * eta / H)  # (sech^2)'' = 2 k^2 sech^2 (2 - 3 sech^2)
    u_xx = c * h0 * (eta_xx / (h0 + eta) ** 2 - 2.0 * eta_x**2 / (h0 + eta) ** 3)
    return eta, u, u_x, u_x**2 + (c - u) * u_xx


def impose(scene, H, h0, bed, x_c, fill="rows"):
    """Reshape the still water into the Rayleigh wave (module docstring); walls get the pressure beneath it.

    ``fill = "rows"``: each of the still water's columns holds round((h0 + eta) / dx) particles, spread evenly
    to the surface (the spacing within 1/(2 n) of dx: a near-isotropic start); ``"stretch"``: the columns'
    particles stretched by (h0 + eta) / h0 (40 % taller spacing under an H0/h0 = 0.4 crest)."""
    s, d = scene.state, scene.derived
    f = {name: getattr(s, name).copy() for name in FIELD_NAMES}
    fluid = f["kind"] == FLUID
    if fill == "rows":
        cols = np.unique(np.round(f["x"][fluid] / (1e-6 * d.dx))) * (1e-6 * d.dx)
        depth = h0 + H / np.cosh(rayleigh_k(H, h0) * (cols - x_c)) ** 2
        n = np.maximum(np.rint(depth / d.dx).astype(np.int64), 1)
        xc_ = np.repeat(cols, n)
        j = np.concatenate([np.arange(m) for m in n])
        dz = np.repeat(depth / n, n)
        new = dict(x=xc_, y=bed + (j + 0.5) * dz, kind=np.zeros(xc_.size, np.int8))
        f = {
            name: np.concatenate([new.get(name, np.zeros(xc_.size, f[name].dtype)), f[name][~fluid]])
            for name in FIELD_NAMES
        }
        f["id"] = np.arange(f["x"].size)
        fluid = f["kind"] == FLUID
        vol_fluid = np.concatenate([dz * d.dx, np.zeros((~fluid).sum())])
    else:
        stretch = np.where(fluid, 1.0 + H / np.cosh(rayleigh_k(H, h0) * (f["x"] - x_c)) ** 2 / h0, 1.0)
        f["y"] = np.where(fluid, bed + (f["y"] - bed) * stretch, f["y"])
        vol_fluid = d.dx**2 * stretch
    eta, u, u_x, A = _sgn_fields(f["x"], H, h0, x_c, d.g)
    z = f["y"] - bed
    zeta = h0 + eta
    p = d.rho0 * d.g * (zeta - z) + d.rho0 * A * (zeta**2 - np.maximum(z, 0.0) ** 2) / 2.0
    rho = density_from_pressure(np.maximum(p, 0.0), d.rho0, d.B, d.gamma)
    f["y_ref"] = f["y"].copy()
    f["x_ref"] = f["x"].copy()
    f["m"] = np.where(fluid, rho * vol_fluid, f["m"] * rho / np.where(fluid, rho, f["rho"]))
    f["rho"] = rho
    f["u"] = np.where(fluid, u, 0.0)
    f["v"] = np.where(fluid, -z * u_x, 0.0)
    scene.state = State(**f)
    d.n_fluid = int(fluid.sum())
    d.n_particles = int(fluid.size)
