"""Laminar viscosity and SPS turbulence: NumPy twins, rigid rotation, linear fields.

The RHS pass reads the carried stress tau/rho^2 and writes the one of this
evaluation (``physics/sps.py``): ``_strain`` calls it once on zero carried stress
and takes what it wrote; ``_full_rates`` calls it with the twin's stress carried.
"""

import numpy as np
import pytest

from tests import twins
from tests.conftest import sorted_search
from tests.engine_call import RHS_KERNELS, Terms, arrays, call_rates, params
from wcsph.engine.physics.eos import tait_B
from wcsph.engine.physics.sps import strain

DX = 0.01
H = 1.3 * DX
RHO0, GAMMA, C0 = 1000.0, 7.0, 10.0
B = tait_B(C0, RHO0, GAMMA)
CSD2 = (0.12 * DX) ** 2
CID2 = 0.0066 * DX * DX


def _lattice(n=16, jitter=0.0, seed=0):
    rng = np.random.default_rng(seed)
    g = (np.arange(n) + 0.5) * DX
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    x = x + rng.uniform(-jitter, jitter, x.size) * DX
    y = y + rng.uniform(-jitter, jitter, y.size) * DX
    f, ns = sorted_search(dict(x=x, y=y), H)
    return f["x"], f["y"], ns


def _flow(seed):
    """A jittered lattice with random velocities and densities, two bottom rows of wall:
    x, y, ns, u, v, rho, m, kind."""
    x, y, ns = _lattice(jitter=0.2, seed=seed)
    rng = np.random.default_rng(seed + 1)
    u, v = rng.normal(0, 0.1, x.size), rng.normal(0, 0.1, x.size)
    rho = 1000 * (1 + rng.uniform(0, 0.01, x.size))
    m = rho * DX * DX
    kind = (y < 2 * DX).astype(np.int8)
    return x, y, ns, u, v, rho, m, kind


def _call_rates(x, y, u, v, rho, m, kind, ns, nu0, use_sps, tau_in, kernel="cubic_spline"):
    """(ax, ay, drho, xu, xv, vsig), (tau/rho^2 xx, xy, yy written, nu_t): the compiled RHS with the laminar
    term ``nu0`` and, with ``use_sps``, the SPS stress ``tau_in`` (tau/rho^2) carried in."""
    f = dict(x=x, y=y, u=u, v=v, rho=rho, m=m, kind=kind)
    terms = Terms(kernel=kernel, viscosity="laminar", sps=use_sps, xsph=False)
    prm = params(H, kernel, c0=C0, nu0=nu0, cs_delta2=CSD2, ci_delta2=CID2)
    out = call_rates(f, ns, terms, prm, txx=tau_in[0], txy=tau_in[1], tyy=tau_in[2])
    return (
        [out[k] for k in ("ax", "ay", "drho", "xu", "xv", "vsig")],
        [out[k] for k in ("txx_new", "txy_new", "tyy_new", "nu_t")],
    )


def _strain(x, y, u, v, rho, m, kind, ns, kernel="cubic_spline"):
    """tau/rho (xx, xy, yy) and nu_t as the RHS pass writes them for the next evaluation."""
    zero = [np.zeros(x.size) for _ in range(3)]
    _, (txx, txy, tyy, nut) = _call_rates(x, y, u, v, rho, m, kind, ns, 0.0, True, zero, kernel)
    return [txx * rho, txy * rho, tyy * rho, nut]


def _twin_strain(x, y, u, v, rho, m, kind, kernel="cubic_spline"):
    dx, dy, r, mask = twins.pairs(x, y, 2 * H)
    rs = np.where(mask, r, 1.0)
    dW = np.where(mask, twins.kernel_dWdr(kernel, rs, H), 0.0)
    gx, gy = dW * dx / rs, dW * dy / rs
    V = (m / rho)[None, :]
    du = u[None, :] - u[:, None]
    dv = v[None, :] - v[:, None]
    dudx, dudy = np.sum(V * du * gx, 1), np.sum(V * du * gy, 1)
    dvdx, dvdy = np.sum(V * dv * gx, 1), np.sum(V * dv * gy, 1)
    sxx, syy, sxy = dudx, dvdy, 0.5 * (dudy + dvdx)
    S2 = 2 * (sxx**2 + syy**2 + 2 * sxy**2)
    nut = CSD2 * np.sqrt(S2)
    tr = (sxx + syy) / 3
    txx = 2 * nut * (sxx - tr) - 2 / 3 * CID2 * S2
    tyy = 2 * nut * (syy - tr) - 2 / 3 * CID2 * S2
    txy = 2 * nut * sxy
    wall = kind != 0
    return [np.where(wall, 0.0, a) for a in (txx, txy, tyy, nut)]


@pytest.mark.parametrize("kernel", RHS_KERNELS)
def test_strain_matches_twin(kernel):
    x, y, ns, u, v, rho, m, kind = _flow(1)
    got = _strain(x, y, u, v, rho, m, kind, ns, kernel)
    want = _twin_strain(x, y, u, v, rho, m, kind, kernel)
    for g, w in zip(got, want):
        assert np.allclose(g, w, rtol=1e-10, atol=1e-14 * np.abs(w).max())


@pytest.mark.parametrize("kernel", RHS_KERNELS)
def test_exact_strain_pass_gives_what_the_rhs_pass_writes(kernel):
    """stress = "exact" (a second pass, this evaluation's stress) and "lagged" compute one tensor."""
    x, y, ns, u, v, rho, m, kind = _flow(5)
    out = [np.full(x.size, np.nan) for _ in range(3)]
    prm = params(H, kernel, c0=C0, cs_delta2=CSD2, ci_delta2=CID2)
    f = dict(x=x, y=y, u=u, v=v, rho=rho, m=m, kind=kind)
    strain(arrays(f, prm)[0], (ns.nbr, ns.nn), prm, tuple(out))
    want = _strain(x, y, u, v, rho, m, kind, ns, kernel)[:3]
    for g, w in zip(out, want):
        assert np.abs(w).max() > 0
        assert np.allclose(g * rho, w, rtol=1e-12, atol=1e-15 * np.abs(w).max())


def test_rigid_rotation_has_no_strain_and_no_eddy_viscosity():
    x, y, ns = _lattice(n=20)
    omega = 3.0
    xc, yc = x.mean(), y.mean()
    u, v = -omega * (y - yc), omega * (x - xc)
    rho = np.full(x.size, 1000.0)
    m = rho * DX * DX
    kind = np.zeros(x.size, np.int8)
    txx, txy, tyy, nut = _strain(x, y, u, v, rho, m, kind, ns)
    interior = (np.abs(x - xc) < 0.06) & (np.abs(y - yc) < 0.06)
    scale = CSD2 * omega  # nu_t of a shear of rate omega
    assert np.abs(nut[interior]).max() < 1e-9 * scale
    assert np.abs(txy[interior]).max() < 1e-9 * scale * omega
    # a pure shear of the same rate does have eddy viscosity (the test can fail)
    _, _, _, nut_shear = _strain(x, y, omega * (y - yc), 0 * x, rho, m, kind, ns)
    assert nut_shear[interior].min() > 0.5 * scale


def _full_rates(x, y, u, v, rho, m, kind, ns, nu0, use_sps):
    """Rates with the stress of the twin carried in (tau/rho^2), and that stress as tau/rho."""
    n = x.size
    tau = _twin_strain(x, y, u, v, rho, m, kind)[:3] if use_sps else [np.zeros(n)] * 3
    out, _ = _call_rates(x, y, u, v, rho, m, kind, ns, nu0, use_sps, [t / rho for t in tau])
    return out, tau


def test_laminar_and_sps_terms_match_twin():
    x, y, ns, u, v, rho, m, kind = _flow(3)
    u[kind == 1] = v[kind == 1] = 0.0
    nu0 = 1e-3
    (ax, ay, *_), tau = _full_rates(x, y, u, v, rho, m, kind, ns, nu0, True)
    (ax0, ay0, *_), _ = _full_rates(x, y, u, v, rho, m, kind, ns, 0.0, False)
    dx, dy, r, mask = twins.pairs(x, y, 2 * H)
    rs = np.where(mask, r, 1.0)
    dW = np.where(mask, twins.kernel_dWdr("cubic_spline", rs, H), 0.0)
    gx, gy = dW * dx / rs, dW * dy / rs
    rdotg = dx * gx + dy * gy
    lam = m[None, :] * 4 * nu0 * rdotg / ((rho[:, None] + rho[None, :]) * (r**2 + 0.01 * H * H))
    lx = np.sum(lam * (u[:, None] - u[None, :]), 1)
    ly = np.sum(lam * (v[:, None] - v[None, :]), 1)
    txx, txy, tyy = (t / rho for t in tau)
    sxx, sxy, syy = (t[:, None] + t[None, :] for t in (txx, txy, tyy))
    px = np.sum(m[None, :] * (sxx * gx + sxy * gy), 1)
    py = np.sum(m[None, :] * (sxy * gx + syy * gy), 1)
    fl = kind == 0
    assert np.allclose((ax - ax0)[fl], (lx + px)[fl], rtol=1e-9, atol=1e-12 * np.abs(lx + px).max())
    assert np.allclose((ay - ay0)[fl], (ly + py)[fl], rtol=1e-9, atol=1e-12 * np.abs(ly + py).max())


def test_laminar_operator_vanishes_on_a_linear_field_in_the_interior():
    x, y, ns = _lattice(n=20)
    u = 0.3 + 2.0 * x - 1.0 * y
    v = -0.1 + 0.5 * x + 3.0 * y
    rho = np.full(x.size, 1000.0)
    m = rho * DX * DX
    kind = np.zeros(x.size, np.int8)
    nu0 = 1e-3
    (ax, ay, *_), _ = _full_rates(x, y, u, v, rho, m, kind, ns, nu0, False)
    (ax0, ay0, *_), _ = _full_rates(x, y, u, v, rho, m, kind, ns, 0.0, False)
    interior = (x > 4 * H) & (x < x.max() - 4 * H) & (y > 4 * H) & (y < y.max() - 4 * H)
    # scale: the operator on a quadratic field of the same size (the test can fail)
    (aq, _, *_), _ = _full_rates(x, y, 100.0 * x * x, v, rho, m, kind, ns, nu0, False)
    (aq0, _, *_), _ = _full_rates(x, y, 100.0 * x * x, v, rho, m, kind, ns, 0.0, False)
    quad = np.abs((aq - aq0)[interior]).mean()
    assert quad == pytest.approx(2 * nu0 * 100.0, rel=0.1)  # nu0 d2u/dx2 = 2 nu0 * 100
    assert np.abs((ax - ax0)[interior]).max() < 1e-9 * quad
    assert np.abs((ay - ay0)[interior]).max() < 1e-9 * quad
