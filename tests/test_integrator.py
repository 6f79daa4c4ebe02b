"""The predictor-corrector kernels: second order on an ODE, and the fused pass equals its parts."""
import numpy as np
import pytest

from wcsph.engine.integrators import advance, extrapolate, finish, half_step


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
