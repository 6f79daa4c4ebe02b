"""Brute-force O(N^2) NumPy twins of the numba kernels: readable, slow, independent.

They share no code with wcsph's kernels: formulas are written again from the
docstrings / the paper, so a slip in one is caught by the other.
"""

import numpy as np

SIG_CUBIC = 10.0 / (7.0 * np.pi)
SIG_WENDLAND = 7.0 / (4.0 * np.pi)


def kernel_W(kind, r, h):
    q = np.asarray(r, float) / h
    if kind == "cubic_spline":
        w = np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
        return SIG_CUBIC / h**2 * w
    w = np.where(q < 2, (1 - q / 2) ** 4 * (2 * q + 1), 0.0)
    return SIG_WENDLAND / h**2 * w


def kernel_dWdr(kind, r, h):
    q = np.asarray(r, float) / h
    if kind == "cubic_spline":
        d = np.where(q < 1, -3 * q + 2.25 * q**2, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))
        return SIG_CUBIC / h**3 * d
    d = np.where(q < 2, -5 * q * (1 - q / 2) ** 3, 0.0)
    return SIG_WENDLAND / h**3 * d


def pairs(x, y, radius):
    """All ordered pairs (a, b), a != b, closer than radius."""
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    r = np.hypot(dx, dy)
    mask = (r < radius) & ~np.eye(len(x), dtype=bool)
    return dx, dy, r, mask


def rates(x, y, u, v, rho, m, kind, h, kernel, alpha, eta2, eps, g, rho0, B, gamma, c0, ddt=None, L=None):
    """Continuity, momentum (pressure + Monaghan AV + gravity), XSPH, max |mu| of the paper.

    ``ddt = (delta, kind)``: delta-SPH density diffusion over fluid pairs, the Laplacian of rho
    ("molteni"), less its hydrostatic part ("fourtakas") or its renormalised linear part ("antuono").
    ``L``: (n, 2, 2) gradient corrections; the pressure part then uses (L_a + L_b)/2 grad_a W_ab."""
    p = B * ((rho / rho0) ** gamma - 1)
    c = c0 * (rho / rho0) ** ((gamma - 1) / 2)
    dx, dy, r, mask = pairs(x, y, 2 * h)
    rs = np.where(mask, r, 1.0)
    dW = np.where(mask, kernel_dWdr(kernel, rs, h), 0.0)
    gx, gy = dW * dx / rs, dW * dy / rs  # grad_a W_ab
    W = np.where(mask, kernel_W(kernel, rs, h), 0.0)
    dux = u[:, None] - u[None, :]
    duy = v[:, None] - v[None, :]
    vdotr = dux * dx + duy * dy
    drho = np.sum(m[None, :] * (dux * gx + duy * gy), axis=1)
    if ddt is not None:
        delta, how = ddt
        psi = rho[:, None] - rho[None, :]
        if how == "fourtakas":
            psi = psi - rho0 / c0**2 * (g[0] * dx + g[1] * dy)
        if how == "antuono":
            G = density_gradient(x, y, rho, m, kind, h, kernel)
            psi = psi - 0.5 * ((G[:, 0][:, None] + G[:, 0][None, :]) * dx + (G[:, 1][:, None] + G[:, 1][None, :]) * dy)
        # 2 delta h c0 sum_b V_b psi_ab (r_ab . grad_a W_ab) / r_ab^2
        lap = 2 * delta * h * c0 * (m / rho)[None, :] * psi * (dx * gx + dy * gy) / rs**2
        fluid_pair = (kind == 0)[:, None] & (kind == 0)[None, :] & mask
        drho = drho + np.sum(np.where(fluid_pair, lap, 0.0), axis=1)
    mu = h * vdotr / (r**2 + eta2)
    rho_ab = 0.5 * (rho[:, None] + rho[None, :])
    c_ab = 0.5 * (c[:, None] + c[None, :])
    Pi = np.where(vdotr < 0, -alpha * c_ab * mu / rho_ab, 0.0)
    pres = p[:, None] / rho[:, None] ** 2 + p[None, :] / rho[None, :] ** 2
    cx, cy = gx, gy
    if L is not None:  # (L_a + L_b)/2 applied to grad_a W_ab
        Lab = 0.5 * (L[:, None] + L[None, :])  # (n, n, 2, 2)
        cx = Lab[..., 0, 0] * gx + Lab[..., 0, 1] * gy
        cy = Lab[..., 1, 0] * gx + Lab[..., 1, 1] * gy
    ax = -np.sum(m[None, :] * (pres * cx + Pi * gx), axis=1) + g[0]
    ay = -np.sum(m[None, :] * (pres * cy + Pi * gy), axis=1) + g[1]
    fluid_b = (kind == 0)[None, :]
    xs = eps * np.sum(np.where(fluid_b, m[None, :] / rho_ab * W, 0.0) * -dux, axis=1)
    ys = eps * np.sum(np.where(fluid_b, m[None, :] / rho_ab * W, 0.0) * -duy, axis=1)
    vsig = np.max(np.where(mask, np.abs(mu), 0.0), axis=1)
    wall = kind != 0
    ax[wall] = 0.0
    ay[wall] = 0.0
    xu = np.where(wall, u, u + xs)
    xv = np.where(wall, v, v + ys)
    return dict(drho=drho, ax=ax, ay=ay, xu=xu, xv=xv, vsig=np.where(wall, 0.0, vsig))


def density_gradient(x, y, rho, m, kind, h, kernel):
    """Renormalised gradient of rho over fluid neighbours, (n, 2); zero for walls or a singular matrix."""
    dx, dy, r, mask = pairs(x, y, 2 * h)
    fluid = kind == 0
    mask = mask & fluid[None, :]
    rs = np.where(mask, r, 1.0)
    dW = np.where(mask, kernel_dWdr(kernel, rs, h), 0.0)
    grad = np.stack([dW * dx / rs, dW * dy / rs], axis=-1)  # grad_a W_ab, (n, n, 2)
    V = m / rho
    rel = -np.stack([dx, dy], axis=-1)  # r_b - r_a
    out = np.zeros((len(x), 2))
    for a in np.flatnonzero(fluid):
        M = np.einsum("b,bi,bj->ij", V, rel[a], grad[a])
        s = np.einsum("b,b,bi->i", V, rho - rho[a], grad[a])
        if np.linalg.det(M) > 1e-2 * np.trace(M) ** 2:
            out[a] = np.linalg.solve(M, s)
    return out


def correction_matrix(x, y, rho, m, kind, h, kernel, lo, hi):
    """Kernel gradient correction L_a, (n, 2, 2): the inverse of sum_b V_b (r_b - r_a) (x) grad_a W_ab over all
    neighbours, phased in from the identity as gamma_a = sum_b V_b W_ab (a included) goes from lo to hi;
    the identity for walls and where the moment matrix is singular."""
    dx, dy, r, mask = pairs(x, y, 2 * h)
    rs = np.where(mask, r, 1.0)
    dW = np.where(mask, kernel_dWdr(kernel, rs, h), 0.0)
    grad = np.stack([dW * dx / rs, dW * dy / rs], axis=-1)
    V = m / rho
    W = np.where(mask, kernel_W(kernel, rs, h), 0.0)
    completeness = W @ V + V * kernel_W(kernel, 0.0, h)
    rel = -np.stack([dx, dy], axis=-1)
    out = np.tile(np.eye(2), (len(x), 1, 1))
    for a in np.flatnonzero(kind == 0):
        M = np.einsum("b,bi,bj->ij", V, rel[a], grad[a])
        s = np.clip((completeness[a] - lo) / (hi - lo), 0.0, 1.0)
        if s > 0 and np.linalg.det(M) > 1e-2 * np.trace(M) ** 2:
            out[a] = np.eye(2) + s * (np.linalg.inv(M) - np.eye(2))
    return out, completeness


def shepard(x, y, rho, m, kind, h, kernel):
    dx, dy, r, mask = pairs(x, y, 2 * h)
    W = np.where(mask | np.eye(len(x), dtype=bool), kernel_W(kernel, r, h), 0.0)
    new = (W @ m) / (W @ (m / rho))
    return np.where(kind == 0, new, rho)


def mls(x, y, rho, m, kind, h, kernel):
    dx, dy, r, mask = pairs(x, y, 2 * h)
    W = np.where(mask | np.eye(len(x), dtype=bool), kernel_W(kernel, r, h), 0.0)
    V = m / rho
    out = rho.copy()
    for a in np.flatnonzero(kind == 0):
        P = np.stack([np.ones(len(x)), dx[a], dy[a]])  # basis at x_ab
        A = (P * (W[a] * V)) @ P.T
        beta = np.linalg.solve(A, [1.0, 0.0, 0.0])
        out[a] = np.sum(m * (beta @ P) * W[a])
    return out


def pressure_deviation(x, y, p, m, rho, kind, h, kernel):
    """p_a minus the kernel average of the fluid pressures around a (a included), fluid a only."""
    dx, dy, r, mask = pairs(x, y, 2 * h)
    fluid = kind == 0
    W = np.where((mask | np.eye(len(x), dtype=bool)) & fluid[None, :], kernel_W(kernel, r, h), 0.0)
    vol = m / rho
    mean = (W @ (vol * p)) / (W @ vol)
    return np.where(fluid, p - mean, 0.0)


def shift_vectors(x, y, u, v, rho, m, kind, h, kernel, coef, dt, threshold, cap):
    """Fickian shifting, (n, 2): -coef h |u| dt grad C over fluid neighbours, its wall-normal part removed
    where walls are near, its surface-normal part removed where div r < threshold or a fluid particle within
    2h has div r < threshold (the surface's vicinity), none on the surface below threshold/2, nor where the surface or
    its vicinity meets a wall."""
    dx, dy, r, mask = pairs(x, y, 2 * h)
    rs = np.where(mask, r, 1.0)
    dW = np.where(mask, kernel_dWdr(kernel, rs, h), 0.0)
    V = m / rho
    gradW = np.stack([dW * dx / rs, dW * dy / rs], axis=-1)  # grad_a W_ab, (n, n, 2)
    fluid = kind == 0
    gc = np.einsum("b,abi->ai", V * fluid, gradW)
    gw = np.einsum("b,abi->ai", V * ~fluid, gradW)
    div_r = -np.einsum("b,ab->a", V, dx * gradW[..., 0] + dy * gradW[..., 1])
    surface = fluid & (div_r < threshold)
    out = np.zeros((len(x), 2))
    for a in np.flatnonzero(fluid):
        near = surface[a] or bool(np.any(surface & mask[a] & (np.arange(len(x)) != a)))
        s = -coef * h * np.hypot(u[a], v[a]) * dt * gc[a]
        for normal, on in ((gw[a], np.linalg.norm(gw[a]) > 0), (gc[a] + gw[a], near)):
            if on and np.linalg.norm(normal) > 0:
                nn = normal / np.linalg.norm(normal)
                s = s - (s @ nn) * nn
        flat = np.linalg.norm(gc[a] + gw[a]) == 0.0  # a surface particle with no normal
        if (surface[a] and (div_r[a] < 0.5 * threshold or flat)) or (near and np.linalg.norm(gw[a]) > 0):
            s = np.zeros(2)
        if np.linalg.norm(s) > cap * h:
            s = s * cap * h / np.linalg.norm(s)
        out[a] = s
    return out
