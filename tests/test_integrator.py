"""The integrators' kernels: second order on an ODE, and the fused pass equals its parts."""

import numpy as np
import pytest

from wcsph.engine.integrators import advance, extrapolate, finish, half_step, verlet


def _pc_solve(dt, t_end=1.0):
    # oscillator x'' = -x as two "fields" advanced exactly as the solver does:
    # predictor (half step with rates at n), corrector (half step with rates at n+1/2), 2 q - q0
    q = np.array([1.0, 0.0])  # x, v
    for _ in range(int(round(t_end / dt))):
        q0 = q.copy()
        rate = np.array([q[1], -q[0]])
        half = np.empty(2)
        half_step(q0, rate, dt / 2, half)
        rate = np.array([half[1], -half[0]])
        half_step(q0, rate, dt / 2, half)
        extrapolate(half, q0)
        q = half
    return q


def test_second_order():
    exact = np.array([np.cos(1.0), -np.sin(1.0)])
    dts = [0.1, 0.05, 0.025, 0.0125]
    errs = [np.abs(_pc_solve(dt) - exact).max() for dt in dts]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 1.9) and np.all(orders < 2.1), orders


def test_fused_advance_and_finish_match_the_generic_update():
    rng = np.random.default_rng(0)
    n = 500
    lvl = [rng.normal(size=n) for _ in range(4)] + [1000 + rng.normal(size=n)]
    rate = [rng.normal(size=n) for _ in range(5)]
    kind = (rng.uniform(size=n) < 0.2).astype(np.int8)
    out = [np.empty(n) for _ in range(8)]
    rho0, B, gamma, c0 = 1000.0, 2e4, 7.0, 10.0
    advance(*lvl, *rate, 0.01, kind, True, rho0, B, gamma, c0, *out)
    for q0, r, q in zip(lvl, rate, out[:5]):
        ref = np.empty(n)
        half_step(q0, r, 0.01, ref)
        if q is out[4]:
            ref = np.where((kind != 0) & (ref < rho0), rho0, ref)
        assert np.array_equal(q, ref)
    assert np.allclose(out[5], B * ((out[4] / rho0) ** gamma - 1), rtol=1e-12)
    fin = [a.copy() for a in out]
    finish(*lvl, kind, False, rho0, B, gamma, c0, *fin)
    for q0, qh, q in zip(lvl, out[:5], fin[:5]):
        assert np.array_equal(q, 2 * qh - q0)


def _verlet_solve(dt, every, t_end=1.0):
    """x'' = -x for particles at x = 1 .. 1.3, through the Verlet kernel as the solver calls it (rates at n, the
    corrective step at step 0 and every ``every``); densities ride along with a constant rate."""
    n = 4
    x = np.linspace(1.0, 1.3, n)
    y, u, v = np.zeros(n), np.zeros(n), np.zeros(n)
    rho = np.full(n, 1000.0)
    u1, v1, rho1 = u.copy(), v.copy(), rho.copy()
    kind = np.zeros(n, np.int8)
    p, c, pr2 = np.empty(n), np.empty(n), np.empty(n)
    for k in range(int(round(t_end / dt))):
        ax, ay, drho = -x.copy(), np.zeros(n), np.full(n, 2.0)
        verlet(
            x,
            y,
            u,
            v,
            rho,
            u1,
            v1,
            rho1,
            u.copy(),
            v.copy(),
            ax,
            ay,
            drho,
            dt,
            k % every == 0,
            kind,
            True,
            1000.0,
            2e4,
            7.0,
            10.0,
            p,
            c,
            pr2,
        )
    return x, u, rho


@pytest.mark.parametrize("every", [1, 40])
def test_verlet_converges_and_tracks_a_linear_density(every):
    """Every step corrective (every = 1) is first order, as it must be; with the leapfrog in between (every = 40,
    DualSPHysics' default) the error falls faster; the density's constant rate is integrated exactly."""
    x0 = np.linspace(1.0, 1.3, 4)
    dts = [0.02, 0.01, 0.005, 0.0025]
    errs = []
    for dt in dts:
        x, u, rho = _verlet_solve(dt, every)
        errs.append(max(np.abs(x - x0 * np.cos(1.0)).max(), np.abs(u + x0 * np.sin(1.0)).max()))
        assert np.allclose(rho, 1000.0 + 2.0, rtol=1e-12)
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    if every == 1:
        assert np.all(orders > 0.9) and np.all(orders < 1.2), orders
    else:
        assert np.all(orders > 1.3), orders
        assert errs[-1] < 0.1 * _first_order_error(dts[-1])


def _first_order_error(dt):
    x, u, _ = _verlet_solve(dt, 1)
    x0 = np.linspace(1.0, 1.3, 4)
    return max(np.abs(x - x0 * np.cos(1.0)).max(), np.abs(u + x0 * np.sin(1.0)).max())
