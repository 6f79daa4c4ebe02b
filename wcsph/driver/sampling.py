"""Shepard sampling of the fluid at a point: the probes' (``gauges.py``) and the wall sensors' (``loads.py``)."""

import numpy as np

from wcsph.engine._jit import njit
from wcsph.engine.kernels import kernel_w
from wcsph.engine.kinds import FLUID


@njit
def _probe_at(x, y, kind, p, u, v, m, rho, xp, yp, h, kernel, cx=0.0, cy=0.0, rgx=0.0, rgy=0.0):
    """Shepard-interpolated (p, u, v) of the fluid at (xp, yp), NaN where no fluid is within 2h, and the
    sample's support: the kernel sum of the fluid's volume m/rho (1 inside the fluid, about 1/2 on a wall
    face or the free surface, 0 dry).  With (rgx, rgy) = rho0 g each pressure is carried hydrostatically to
    (cx, cy) first, p_i + rho0 g . (r_c - r_i) (a wall sensor's point on the face, ``loads.py``)."""
    sw = 0.0
    sp = 0.0
    su = 0.0
    sv = 0.0
    vol = 0.0
    for i in range(x.shape[0]):
        if kind[i] != FLUID:
            continue
        r = np.hypot(x[i] - xp, y[i] - yp) / h
        if r < 2.0:
            w = kernel_w(kernel, r, h)
            sw += w
            sp += w * (p[i] + (rgx * (cx - x[i]) + rgy * (cy - y[i])))
            su += w * u[i]
            sv += w * v[i]
            vol += w * m[i] / rho[i]
    if sw == 0.0:
        return np.nan, np.nan, np.nan, 0.0
    return sp / sw, su / sw, sv / sw, vol
