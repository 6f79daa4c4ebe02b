"""Kernel gradient correction of the pressure term (``wcsph/engine/physics/correction.py``) against its NumPy twin,
its consistency on a linear field, its free-surface blend, and momentum conservation with it on."""

import numpy as np
import pytest

from tests import twins
from tests.conftest import perturbed_lattice, sorted_search
from tests.engine_call import RHS_KERNELS, Terms, arrays, call_rates, params
from tests.test_physics_twins import C0, DX, GAMMA, RHO0, B, _numba_rates
from wcsph.engine.kernels import KERNELS
from wcsph.engine.physics.correction import correction_matrix

BLEND = (0.8, 0.95)


def _setup(h, walls=True, seed=0, jitter=0.2):
    return sorted_search(perturbed_lattice(n=14, dx=DX, seed=seed, walls=walls, jitter=jitter), h, hi=0.2)


def _matrix(f, ns, h, kernel, blend=BLEND):
    n = len(f["x"])
    lxx, lxy, lyy = (np.full(n, np.nan) for _ in range(3))
    prm = params(h, kernel, c0=C0, kgc_lo=blend[0], kgc_hi=blend[1])
    correction_matrix(arrays(f, prm)[0], (ns.nbr, ns.nn), prm, (lxx, lxy, lyy))
    return lxx, lxy, lyy


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_correction_matrix_matches_twin(kernel):
    h = 1.3 * DX
    f, ns = _setup(h, seed=4)
    lxx, lxy, lyy = _matrix(f, ns, h, kernel)
    want, gamma = twins.correction_matrix(f["x"], f["y"], f["rho"], f["m"], f["kind"], h, kernel, *BLEND)
    assert np.abs(lxx - want[:, 0, 0]).max() < 1e-10
    assert np.abs(lxy - want[:, 0, 1]).max() < 1e-10
    assert np.abs(lyy - want[:, 1, 1]).max() < 1e-10
    fluid = f["kind"] == 0
    full, none = fluid & (gamma >= BLEND[1]), fluid & (gamma <= BLEND[0])
    part = fluid & ~full & ~none
    assert full.sum() > 20 and none.sum() > 5 and part.sum() > 5  # every branch of the blend is tested
    assert np.abs(lxx[full] - 1.0).max() > 0.02  # the correction does something
    # walls and the cut-off edge of the cloud (the free surface) keep the plain gradient
    for arr, one in ((lxx, 1.0), (lxy, 0.0), (lyy, 1.0)):
        assert np.all(arr[~fluid] == one) and np.all(arr[none] == one)


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_corrected_gradient_is_exact_on_a_linear_field_inside(kernel):
    # where the correction is full, L_a sum_b V_b (p_b - p_a) grad_a W_ab is the gradient of any linear p,
    # on jittered particles, walls among the neighbours; the plain sum is off by the first-moment error
    h = 1.3 * DX
    f, ns = _setup(h, seed=8, jitter=0.3)
    lxx, lxy, lyy = _matrix(f, ns, h, kernel)
    _, gamma = twins.correction_matrix(f["x"], f["y"], f["rho"], f["m"], f["kind"], h, kernel, *BLEND)
    p = 5.0e3 + 2.0e4 * f["x"] - 9.81e3 * f["y"] * 10
    dx, dy, r, mask = twins.pairs(f["x"], f["y"], 2 * h)
    rs = np.where(mask, r, 1.0)
    dW = np.where(mask, twins.kernel_dWdr(kernel, rs, h), 0.0)
    vol = f["m"] / f["rho"]
    sx = np.sum(vol[None, :] * (p[None, :] - p[:, None]) * dW * dx / rs, axis=1)
    sy = np.sum(vol[None, :] * (p[None, :] - p[:, None]) * dW * dy / rs, axis=1)
    inside = (f["kind"] == 0) & (gamma >= BLEND[1])
    gx, gy = lxx * sx + lxy * sy, lxy * sx + lyy * sy
    assert np.allclose(gx[inside], 2.0e4, rtol=1e-9) and np.allclose(gy[inside], -9.81e4, rtol=1e-9)
    assert np.abs(sy[inside] / -9.81e4 - 1.0).max() > 0.01


@pytest.mark.parametrize("kernel", RHS_KERNELS)
def test_corrected_rates_match_twin_and_touch_only_the_pressure_term(kernel):
    h = 1.3 * DX
    f, ns = _setup(h, seed=6)
    L = _matrix(f, ns, h, kernel)
    got, _, _ = _numba_rates(f, ns, h, kernel, 0.3, 0.5, (0.0, -9.81), kgc=L)
    Lm = np.stack([np.stack([L[0], L[1]], -1), np.stack([L[1], L[2]], -1)], -2)
    want = twins.rates(
        f["x"],
        f["y"],
        f["u"],
        f["v"],
        f["rho"],
        f["m"],
        f["kind"],
        h,
        kernel,
        0.3,
        0.01 * h * h,
        0.5,
        (0.0, -9.81),
        RHO0,
        B,
        GAMMA,
        C0,
        L=Lm,
    )
    plain, _, _ = _numba_rates(f, ns, h, kernel, 0.3, 0.5, (0.0, -9.81))
    for key in ("ax", "ay"):
        scale = np.abs(want[key]).max()
        assert np.abs(got[key] - want[key]).max() <= 1e-10 * scale, key
        assert np.abs(got[key] - plain[key]).max() > 1e-3 * scale, key  # the correction is there
    for key in ("drho", "xu", "xv", "vsig"):
        assert np.array_equal(got[key], plain[key]), key


@pytest.mark.parametrize("kernel", RHS_KERNELS)
def test_corrected_pressure_term_conserves_momentum(kernel):
    # the pair average (L_a + L_b)/2 keeps every pair's forces equal and opposite (with XSPH on, which moves no
    # force: the terms of the rates twin above, one compiled RHS for both)
    h = 1.3 * DX
    f, ns = _setup(h, walls=False, seed=3)
    L = _matrix(f, ns, h, kernel, blend=(0.5, 0.9))
    got, _, _ = _numba_rates(f, ns, h, kernel, 0.5, 0.5, (0.0, 0.0), kgc=L)
    m = f["m"]
    assert abs(np.sum(m * got["ax"])) < 1e-12 * np.sum(m * np.abs(got["ax"]))
    assert abs(np.sum(m * got["ay"])) < 1e-12 * np.sum(m * np.abs(got["ay"]))


def _corrected_rates(f, ns, h, kernel, L, continuity):
    terms = Terms(kernel=kernel, viscosity="none", xsph=False, kgc=True, kgc_continuity=continuity)
    return call_rates(f, ns, terms, params(h, kernel, c0=C0), kgc=L)


@pytest.mark.parametrize("kernel", RHS_KERNELS)
def test_corrected_continuity_matches_twin_and_makes_the_pair_conserve_energy(kernel):
    # physics.gradient_correction.continuity: continuity takes the pressure term's L_ab grad_a W_ab, so that
    # sum_a m_a u_a . a_a + sum_a m_a P_a / rho_a^2 d rho_a/dt (the power of the pressure forces against the
    # rate of the Tait energy) is zero pair by pair, walls at rest included; with the plain continuity it is not
    h = 1.3 * DX
    f, ns = _setup(h, seed=5)
    L = _matrix(f, ns, h, kernel)
    got = _corrected_rates(f, ns, h, kernel, L, True)
    plain = _corrected_rates(f, ns, h, kernel, L, False)
    dx, dy, r, mask = twins.pairs(f["x"], f["y"], 2 * h)
    F = np.where(mask, twins.kernel_dWdr(kernel, np.where(mask, r, 1.0), h) / np.where(mask, r, 1.0), 0.0)
    cxx, cxy, cyy = (0.5 * (q[:, None] + q[None, :]) for q in L)
    du, dv = f["u"][:, None] - f["u"][None, :], f["v"][:, None] - f["v"][None, :]
    want = np.sum(f["m"][None, :] * (du * (cxx * dx + cxy * dy) + dv * (cxy * dx + cyy * dy)) * F, axis=1)
    scale = np.abs(want).max()
    assert np.abs(got["drho"] - want).max() <= 1e-10 * scale
    assert np.abs(got["drho"] - plain["drho"]).max() > 1e-3 * scale  # the correction is in continuity
    for key in ("ax", "ay"):
        assert np.array_equal(got[key], plain[key]), key  # momentum is as before
    m, pr2 = f["m"], got["p"] / f["rho"] ** 2
    fluid = f["kind"] == 0

    def power(r):
        kinetic = np.sum((m * (f["u"] * r["ax"] + f["v"] * r["ay"]))[fluid])
        internal = np.sum(m * pr2 * r["drho"])
        return kinetic + internal, abs(kinetic) + abs(internal)

    net, size = power(got)
    assert abs(net) < 1e-11 * size
    net_plain, size_plain = power(plain)
    assert abs(net_plain) > 1e-3 * size_plain  # the plain continuity's mismatch: what the option removes


def test_correction_in_continuity_without_the_correction_is_refused():
    from tests.cli_call import wcsph
    from wcsph.deck.load import load_deck
    from wcsph.errors import DeckError
    from wcsph.scene.build import build

    sets = ["particles.dx=0.0057", "physics.gradient_correction.continuity=true"]
    with pytest.raises(DeckError, match="physics.gradient_correction.continuity"):
        build(load_deck("decks/dam_break_martin_moyce.toml", sets))
    res = wcsph("check", "decks/dam_break_martin_moyce.toml", *sum((["--set", s] for s in sets), []))
    assert res.returncode == 2 and "kgc" in res.stderr + res.stdout and "Traceback" not in res.stderr
    build(load_deck("decks/dam_break_martin_moyce.toml", [*sets, 'physics.gradient_correction.kind="kgc"']))
