"""The breaking analysis of cases 5-7 on synthetic particle sets (a full run is `make validate-beach`)."""
import numpy as np

from wcsph.validation.beach import _overturned, _surface

DX = 0.01
LEVEL = 0.2


def _layer(x0, x1, top, bottom=0.0):
    xs = np.arange(x0 + DX / 2, x1, DX)
    ys = np.arange(bottom + DX / 2, top, DX)
    x, y = np.meshgrid(xs, ys)
    return x.ravel(), y.ravel()


def test_flat_water_is_not_overturned_and_its_surface_is_found():
    x, y = _layer(0.0, 1.0, LEVEL)
    assert not _overturned(x, y, DX, 0.5, lambda x: 0.0, LEVEL)
    eta = _surface(x, y, DX, np.array([0.3, 0.6]))
    assert np.allclose(eta, LEVEL - DX / 2)


def test_a_jet_over_an_air_gap_is_a_plunging_breaker():
    x, y = _layer(0.0, 1.0, LEVEL)
    jx, jy = _layer(0.55, 0.7, LEVEL + 0.06, bottom=LEVEL + 0.01)   # a tongue of water above the surface...
    gap = (x > 0.55) & (x < 0.7) & (y > 0.1)                        # ...over air down to y = 0.1
    x, y = np.concatenate([x[~gap], jx]), np.concatenate([y[~gap], jy])
    assert _overturned(x, y, DX, 0.5, lambda x: 0.0, LEVEL)
    # the same tongue resting on water (no gap) is not
    x2, y2 = _layer(0.0, 1.0, LEVEL)
    x2, y2 = np.concatenate([x2, jx]), np.concatenate([y2, jy])
    assert not _overturned(x2, y2, DX, 0.5, lambda x: 0.0, LEVEL)
