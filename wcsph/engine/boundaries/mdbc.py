"""Modified dynamic boundary conditions (mDBC; English et al. 2022): wall densities from the fluid.

Each static wall particle b has a ghost node g, its mirror image through the wall's face (through the corner
point for a particle in a corner's wedge), ``r_g = r_b + o_b`` with the offset o_b fixed at set-up
(``scene.ghosts``, indexed by particle id).  At g the fluid's density and its gradient come from the
first-order corrected (linear) kernel fit over the fluid j within 2h of g,

    [ sum V_j W_gj        sum V_j x_jg W_gj        sum V_j y_jg W_gj      ] [ rho_g      ]   [ sum m_j W_gj   ]
    [ sum V_j dW_x        sum V_j x_jg dW_x        sum V_j y_jg dW_x      ] [ d rho / dx ] = [ sum m_j dW_x   ]
    [ sum V_j dW_y        sum V_j x_jg dW_y        sum V_j y_jg dW_y      ] [ d rho / dy ]   [ sum m_j dW_y   ]

(V_j = m_j / rho_j, x_jg = x_j - x_g, dW = grad_g W_gj), and the wall particle takes the density extrapolated
to it, rho_b = rho_g + (r_b - r_g) . grad rho.  Where the matrix is near singular (|det| < DET_MIN; the
determinant is dimensionless, about 1 inside the fluid) it falls back to the Shepard mean
rho_g = sum m_j W / sum V_j W, and where no fluid is within 2h of g to rho0.  With the deck's
``clamp_density`` the result is kept >= rho0 as DBC's is.  Applied before every RHS evaluation and at the end
of each step, so the pair loop, the frames and the gauges see it; the wall particles' continuity rate is then
unused.  The paddle's particles keep DBC.
"""

import math

import numpy as np

from wcsph.engine._jit import njit
from wcsph.engine.kernels import kernel_wf
from wcsph.engine.kinds import FLUID, WALL
from wcsph.engine.physics.eos import tait_one

#: below this |det| of the (dimensionless) fit matrix the Shepard mean is used (DualSPHysics' DetermLimit)
DET_MIN = 1e-3


@njit
def _bins(x, y, kind, x0, y0, cell, ncx, ncy):
    """A linked list of the fluid particles per cell: (head per cell, next per particle)."""
    head = -np.ones(ncx * ncy, np.int64)
    nxt = -np.ones(x.shape[0], np.int64)
    for i in range(x.shape[0]):
        if kind[i] != FLUID:
            continue
        cx = min(max(int((x[i] - x0) / cell), 0), ncx - 1)
        cy = min(max(int((y[i] - y0) / cell), 0), ncy - 1)
        k = cy * ncx + cx
        nxt[i] = head[k]
        head[k] = i
    return head, nxt


@njit
def ghost_density(x, y, rho, m, kind, pid, gox, goy, h, kernel, rho0, B, gamma, c0, clamp, p, c, pr2):
    """Every static wall particle's density from its ghost node's linear fit (module docstring), then its p, c,
    p / rho^2; returns how many fell back to the Shepard mean and how many saw no fluid."""
    cell = 2.0 * h
    x0 = x.min() - cell
    y0 = y.min() - cell
    ncx = int((x.max() - x0) / cell) + 2
    ncy = int((y.max() - y0) / cell) + 2
    head, nxt = _bins(x, y, kind, x0, y0, cell, ncx, ncy)
    support2 = cell * cell
    inv_h = 1.0 / h
    shepard = 0
    dry = 0
    for b in range(x.shape[0]):
        if kind[b] != WALL:
            continue
        ox = gox[pid[b]]
        oy = goy[pid[b]]
        if not (math.isfinite(ox) and math.isfinite(oy)):
            continue
        xg = x[b] + ox
        yg = y[b] + oy
        a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
        r0 = r1 = r2 = 0.0
        cx = int((xg - x0) / cell)
        cy = int((yg - y0) / cell)
        for jy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for jx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                j = head[jy * ncx + jx]
                while j >= 0:
                    dx = x[j] - xg
                    dy = y[j] - yg
                    d2 = dx * dx + dy * dy
                    if d2 < support2:
                        w, f = kernel_wf(kernel, math.sqrt(d2) * inv_h, h)
                        gx = -f * dx  # grad_g W_gj = F (r_g - r_j)
                        gy = -f * dy
                        vol = m[j] / rho[j]
                        a00 += vol * w
                        a01 += vol * dx * w
                        a02 += vol * dy * w
                        a10 += vol * gx
                        a11 += vol * dx * gx
                        a12 += vol * dy * gx
                        a20 += vol * gy
                        a21 += vol * dx * gy
                        a22 += vol * dy * gy
                        r0 += m[j] * w
                        r1 += m[j] * gx
                        r2 += m[j] * gy
                    j = nxt[j]
        if a00 <= 0.0:
            rb = rho0
            dry += 1
        else:
            det = a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) + a02 * (a10 * a21 - a11 * a20)
            if abs(det) >= DET_MIN:
                rg = (r0 * (a11 * a22 - a12 * a21) - a01 * (r1 * a22 - a12 * r2) + a02 * (r1 * a21 - a11 * r2)) / det
                gdx = (a00 * (r1 * a22 - a12 * r2) - r0 * (a10 * a22 - a12 * a20) + a02 * (a10 * r2 - r1 * a20)) / det
                gdy = (a00 * (a11 * r2 - r1 * a21) - a01 * (a10 * r2 - r1 * a20) + r0 * (a10 * a21 - a11 * a20)) / det
                rb = rg - (ox * gdx + oy * gdy)  # r_b - r_g = -o_b
            else:
                rb = r0 / a00
                shepard += 1
        if clamp and rb < rho0:
            rb = rho0
        rho[b] = rb
        p[b], c[b], pr2[b] = tait_one(rb, rho0, B, gamma, c0)
    return shepard, dry
