"""The plain-loop probe of ``../shared/PERFORMANCE.md``, rebuilt: what a bare numba gather loop of the same pair
physics reaches on this machine, for ``make bench`` to set wcsph's core against in the same process.

One probe step: bin and counting-sort the particles into cells of side 2h, permute the arrays, the Tait EOS,
one right-hand side (continuity, pressure with Monaghan's artificial viscosity, XSPH; cubic spline; the 3x3
stencil as three contiguous index ranges of the sorted arrays, unsigned indices), an explicit Euler update.
No neighbour list, no boundary rules, no checks: the floor a solver on the same loop can reach.  A
predictor-corrector step makes two RHS evaluations, so the probe's PC-equivalent rate is half its own.
"""

import math
import time

import numpy as np

from wcsph.engine._jit import njit, prange


@njit(parallel=True)
def _bin(x, y, xmin, ymin, inv_cell, ncx, ncy, cell):
    for i in prange(x.shape[0]):
        cx = min(max(int((x[i] - xmin) * inv_cell), 0), ncx - 1)
        cy = min(max(int((y[i] - ymin) * inv_cell), 0), ncy - 1)
        cell[i] = cy * ncx + cx


@njit
def _sort(cell, start, fill, perm):
    start[:] = 0
    for i in range(cell.shape[0]):
        start[cell[i] + 1] += 1
    for c in range(start.shape[0] - 1):
        start[c + 1] += start[c]
    fill[:] = start[:-1]
    for i in range(cell.shape[0]):
        perm[fill[cell[i]]] = i
        fill[cell[i]] += 1


@njit(parallel=True)
def _permute(perm, x, y, u, v, rho, m, kind, x2, y2, u2, v2, rho2, m2, kind2):
    for k in prange(perm.shape[0]):
        j = perm[k]
        x2[k], y2[k], u2[k], v2[k], rho2[k], m2[k], kind2[k] = x[j], y[j], u[j], v[j], rho[j], m[j], kind[j]


@njit(parallel=True)
def _eos(rho, rho0, B, c0, pr2, c):
    for i in prange(rho.shape[0]):
        r = rho[i] / rho0
        pr2[i] = B * (r**7 - 1.0) / (rho[i] * rho[i])
        c[i] = c0 * r**3


@njit(parallel=True)
def _rhs(
    x,
    y,
    u,
    v,
    rho,
    pr2,
    c,
    m,
    kind,
    start,
    xmin,
    ymin,
    inv_cell,
    ncx,
    ncy,
    h,
    alpha,
    eta2,
    eps,
    gy,
    ax,
    ay,
    drho,
    xu,
    xv,
):
    inv_h = 1.0 / h
    s = 10.0 / (7.0 * math.pi * h * h)
    sf = s / (h * h)
    support2 = 4.0 * h * h
    for a in prange(x.shape[0]):
        xa, ya, ua, va, ra = x[a], y[a], u[a], v[a], rho[a]
        cx = min(max(int((xa - xmin) * inv_cell), 0), ncx - 1)
        cy = min(max(int((ya - ymin) * inv_cell), 0), ncy - 1)
        fx = 0.0
        fy = 0.0
        dr = 0.0
        sx = 0.0
        sy = 0.0
        for yy in range(max(cy - 1, 0), min(cy + 1, ncy - 1) + 1):
            b0 = np.uint64(start[yy * ncx + max(cx - 1, 0)])
            b1 = np.uint64(start[yy * ncx + min(cx + 1, ncx - 1) + 1])
            for b in range(b0, b1):
                dx = xa - x[b]
                dy = ya - y[b]
                r2 = dx * dx + dy * dy
                if r2 >= support2 or r2 == 0.0:
                    continue
                q = math.sqrt(r2) * inv_h
                if q < 1.0:
                    w = s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
                    f = sf * (-3.0 + 2.25 * q)
                else:
                    t = 2.0 - q
                    w = 0.25 * s * t * t * t
                    f = -0.75 * sf * t * t / q
                dux = ua - u[b]
                duy = va - v[b]
                vr = dux * dx + duy * dy
                mb = m[b]
                dr += mb * vr * f
                inv_rab = 2.0 / (ra + rho[b])
                mu = h * vr / (r2 + eta2)
                coef = mb * (pr2[a] + pr2[b] - alpha * 0.5 * (c[a] + c[b]) * min(mu, 0.0) * inv_rab) * f
                fx -= coef * dx
                fy -= coef * dy
                if kind[b] == 0:
                    wx = mb * w * inv_rab
                    sx -= wx * dux
                    sy -= wx * duy
        drho[a] = dr
        if kind[a] == 0:
            ax[a] = fx
            ay[a] = fy + gy
            xu[a] = ua + eps * sx
            xv[a] = va + eps * sy
        else:
            ax[a] = 0.0
            ay[a] = 0.0
            xu[a] = 0.0
            xv[a] = 0.0


@njit(parallel=True)
def _euler(x, y, u, v, rho, ax, ay, drho, xu, xv, dt):
    for i in prange(x.shape[0]):
        x[i] += dt * xu[i]
        y[i] += dt * xv[i]
        u[i] += dt * ax[i]
        v[i] += dt * ay[i]
        rho[i] += dt * drho[i]


def probe(state, h, domain, rho0, B, c0, gy, steps=50, repeats=3, alpha=0.3, eps=0.5):
    """Median single-RHS particle-steps/s of the probe on a copy of ``state`` (x, y, u, v, rho, m, kind)."""
    a = [
        np.array(getattr(state, k), dtype=np.float64 if k != "kind" else np.int8)
        for k in ("x", "y", "u", "v", "rho", "m", "kind")
    ]
    b = [np.empty_like(z) for z in a]
    n = a[0].shape[0]
    cell_side = 2.0 * h
    xmin, xmax, ymin, ymax = domain
    ncx, ncy = int(math.ceil((xmax - xmin) / cell_side)), int(math.ceil((ymax - ymin) / cell_side))
    cell, perm = np.empty(n, np.int64), np.empty(n, np.int64)
    start, fill = np.empty(ncx * ncy + 1, np.int64), np.empty(ncx * ncy, np.int64)
    pr2, c, ax, ay, drho, xu, xv = (np.zeros(n) for _ in range(7))
    dt = 0.1 * h / c0 * 1e-3  # tiny: the probe times the loop, the particles barely move

    def step():
        nonlocal a, b
        _bin(a[0], a[1], xmin, ymin, 1.0 / cell_side, ncx, ncy, cell)
        _sort(cell, start, fill, perm)
        _permute(perm, *a, *b)
        a, b = b, a
        _eos(a[4], rho0, B, c0, pr2, c)
        _rhs(
            *a[:5],
            pr2,
            c,
            a[5],
            a[6],
            start,
            xmin,
            ymin,
            1.0 / cell_side,
            ncx,
            ncy,
            h,
            alpha,
            0.01 * h * h,
            eps,
            gy,
            ax,
            ay,
            drho,
            xu,
            xv,
        )
        _euler(*a[:5], ax, ay, drho, xu, xv, dt)

    step()  # compile
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            step()
        rates.append(n * steps / (time.perf_counter() - t0))
    return float(np.median(rates)), rates
