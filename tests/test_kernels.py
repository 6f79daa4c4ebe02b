"""Kernels: normalisation, gradient consistency, and the fused (W, F) against the twins."""

import numpy as np
import pytest

from tests import twins
from wcsph.engine.kernels import KERNELS, kernel_f, kernel_w, kernel_wf

H = 0.013


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_normalised_to_one(name):
    # integral of W over the plane = 1 (2D), midpoint rule on a fine polar grid
    r = (np.arange(20000) + 0.5) * (2 * H / 20000)
    w = np.array([kernel_w(KERNELS[name], ri / H, H) for ri in r])
    total = np.sum(w * 2 * np.pi * r) * (2 * H / 20000)
    assert total == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_lattice_sum_close_to_one(name):
    dx = H / 1.3
    g = np.arange(-5, 6) * dx
    x, y = np.meshgrid(g, g)
    r = np.hypot(x, y).ravel()
    s = sum(kernel_w(KERNELS[name], ri / H, H) for ri in r) * dx * dx
    assert s == pytest.approx(1.0, abs=0.02)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_gradient_matches_finite_difference_and_twin(name):
    k = KERNELS[name]
    for q in np.linspace(0.05, 1.98, 60):
        r = q * H
        e = 1e-7 * H
        fd = (kernel_w(k, (r + e) / H, H) - kernel_w(k, (r - e) / H, H)) / (2 * e)
        assert kernel_f(k, q, H) * r == pytest.approx(fd, rel=1e-5, abs=1e-3)
        assert kernel_f(k, q, H) * r == pytest.approx(float(twins.kernel_dWdr(name, r, H)), rel=1e-12)
        assert kernel_w(k, q, H) == pytest.approx(float(twins.kernel_W(name, r, H)), rel=1e-12)
        w, f = kernel_wf(k, q, H)
        assert (w, f) == (pytest.approx(kernel_w(k, q, H), rel=1e-14), pytest.approx(kernel_f(k, q, H), rel=1e-14))


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_compact_support(name):
    k = KERNELS[name]
    assert kernel_w(k, 2.0, H) == 0.0 and kernel_f(k, 2.0, H) == 0.0 and kernel_w(k, 3.0, H) == 0.0
    assert kernel_wf(k, 2.5, H) == (0.0, 0.0)
