"""Particle shifting (wcsph/engine/physics/shifting.py): the kernel against its NumPy twin, and what it must do."""

import numpy as np
import pytest

from tests import twins
from tests.conftest import perturbed_lattice, sorted_search
from wcsph.engine.kernels import KERNELS
from wcsph.engine.physics.shifting import shift_vectors

DX = 0.01
H = 1.3 * DX


def _search(f):
    return sorted_search(f, H)


def _shift(f, ns, kernel="cubic_spline", coef=2.0, dt=1e-3, threshold=1.5, cap=0.1):
    n = len(f["x"])
    sx, sy = np.full(n, np.nan), np.full(n, np.nan)
    biggest = shift_vectors(
        f["x"],
        f["y"],
        f["u"],
        f["v"],
        f["rho"],
        f["m"],
        f["kind"],
        ns.nbr,
        ns.nn,
        H,
        KERNELS[kernel],
        0.0,
        coef,
        dt,
        threshold,
        cap,
        sx,
        sy,
        *(np.full(n, np.nan) for _ in range(6)),
    )
    return np.stack([sx, sy], axis=1), biggest


@pytest.mark.parametrize("kernel", sorted(KERNELS))
@pytest.mark.parametrize("cap", [0.1, 0.002])
def test_shift_matches_twin(kernel, cap):
    """Walls below, a free surface above, a jittered interior: every branch of the kernel."""
    f, ns = _search(perturbed_lattice(n=14, dx=DX, seed=3, jitter=0.25))
    got, biggest = _shift(f, ns, kernel, cap=cap)
    want = twins.shift_vectors(
        f["x"], f["y"], f["u"], f["v"], f["rho"], f["m"], f["kind"], H, kernel, 2.0, 1e-3, 1.5, cap
    )
    assert np.abs(want).max() > 0
    assert np.abs(got - want).max() <= 1e-12 * np.abs(want).max()
    assert biggest == pytest.approx(np.hypot(*want.T).max(), rel=1e-12)
    assert np.all(got[f["kind"] != 0] == 0.0)
    if cap < 0.01:
        assert np.isclose(np.hypot(*got.T).max(), cap * H)  # the cap binds


def _tank(n=16, jitter=0.0, seed=0):
    """A fluid block n x n on a two-layer wall, with a flat free surface on top, moving at 1 m/s."""
    rng = np.random.default_rng(seed)
    g = (np.arange(n) + 0.5) * DX
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    x = x + rng.uniform(-jitter, jitter, x.size) * DX
    y = y + rng.uniform(-jitter, jitter, y.size) * DX
    wx, wy = (a.ravel() for a in np.meshgrid(np.arange(-4, n + 4) * DX + 0.5 * DX, [-0.5 * DX, -1.5 * DX]))
    x, y = np.concatenate([x, wx]), np.concatenate([y, wy])
    kind = np.r_[np.zeros(n * n, np.int8), np.ones(wx.size, np.int8)]
    u = np.where(kind == 0, 1.0, 0.0)
    rho = np.full(x.size, 1000.0)
    return dict(x=x, y=y, u=u, v=np.zeros(x.size), rho=rho, m=rho * DX * DX, kind=kind)


def test_uniform_lattice_shifts_nowhere_normal_to_bed_or_surface():
    """On the lattice the interior has grad C = 0; the rows at the bed (wall neighbours) and the top row (the
    free surface), where grad C points across them, must not move across them."""
    f, ns = _search(_tank())
    s, _ = _shift(f, ns)
    fluid = f["kind"] == 0
    bed = fluid & (f["y"] < 2.5 * DX)
    top = fluid & (f["y"] > 15 * DX)
    assert np.abs(s[bed | top, 1]).max() < 1e-12 * DX  # not into the bed, not out of the surface
    inner = fluid & (f["x"] > 3 * DX) & (f["x"] < 13 * DX) & (f["y"] < 13 * DX)
    assert np.abs(s[inner]).max() < 1e-12 * DX  # nothing at all away from the block's edges
    below = fluid & (f["y"] > 12 * DX) & (f["y"] < 15 * DX) & (f["x"] > 3 * DX) & (f["x"] < 13 * DX)
    assert np.abs(s[below]).max() < 1e-12 * DX  # the rows below the surface (div r above the
    # threshold, within 2h of it) see its deficit but must not drift up into it: see physics/shifting.py


def test_shifting_evens_out_a_disordered_block():
    """Repeated shifts make the particle concentration more uniform inside (its spread falls) and keep every
    particle above the bed and below the surface."""
    f, ns = _search(_tank(jitter=0.3, seed=4))
    fluid = f["kind"] == 0
    inner = fluid & (f["x"] > 4 * DX) & (f["x"] < 12 * DX) & (f["y"] > 3 * DX) & (f["y"] < 12 * DX)
    ids = np.flatnonzero(inner)

    def spread():
        c = twins.kernel_W(
            "cubic_spline", np.hypot(f["x"][ids, None] - f["x"][None, :], f["y"][ids, None] - f["y"][None, :]), H
        ) @ (f["m"] / f["rho"])
        return np.std(c)

    before = spread()
    y_lo, y_hi = f["y"][fluid].min(), f["y"][fluid].max()
    for _ in range(40):
        s, _ = _shift(f, ns, dt=5e-3)  # D = 2 h |u| dt = 0.01 h per step
        f["x"] += s[:, 0]
        f["y"] += s[:, 1]
        ns.build(f["x"], f["y"])
    assert spread() < 0.6 * before
    assert f["y"][fluid].min() >= y_lo - 1e-12 and f["y"][fluid].max() <= y_hi + 0.25 * DX
