"""The SGN reference (wcsph/tools/validation/sgn.py): its exact solitary wave, mass, and the shoaling limits."""

import numpy as np
import pytest

from wcsph.tools.validation.sgn import SGN, beach, crest_along_slope, rayleigh

H0, h0 = 0.08, 0.2


def _flat(dx, t_end):
    x = np.arange(-3.0, 7.0, dx)
    z = np.zeros_like(x)
    eta, u, c = rayleigh(x, H0, h0, 0.0)
    h, model, dt, t = h0 + eta, SGN(x, z, z, z), 0.4 * dx / c, 0.0
    mass0 = h.sum()
    while t < t_end - 1e-12:
        h, u = model.step(h, u, min(dt, t_end - t))
        t += min(dt, t_end - t)
    return x, h, c, t, mass0


def test_rayleigh_wave_is_an_exact_sgn_solitary_wave_and_mass_is_kept():
    """Over a flat bed the Rayleigh wave (H0/h0 = 0.4) travels 3.2 m unchanged: crest within 0.2 %,
    profile within 0.1 % of H0 (RMS) of the exact translate; the error falls with dx (second order)."""
    errs = []
    for dx in (0.01, 0.005):
        x, h, c, t, mass0 = _flat(dx, 2.0)
        exact, _, _ = rayleigh(x, H0, h0, c * t)
        errs.append(np.sqrt(np.mean((h - h0 - exact) ** 2)) / H0)
        assert (h - h0).max() == pytest.approx(H0, rel=2e-3)
        assert h.sum() == pytest.approx(mass0, rel=1e-12)
    assert errs[1] < 1e-3 and errs[1] < 0.35 * errs[0]


def test_beach_crest_is_grid_converged_and_small_waves_follow_greens_law():
    """On the 1:15 beach: dx = 1 cm and 0.5 cm give the same crest to 0.3 %; a small wave
    (H0/h0 = 0.02, nearly linear) keeps within 1 % of Green's law down to h = h0/2 (0.2 % measured), while
    the paper's H0/h0 = 0.4 falls 5-10 % below it (steep slope, large amplitude)."""
    s, toe = 1 / 15, 4.0
    x1, H1 = crest_along_slope(H0, h0, s, toe, dx=0.01)
    x2, H2 = crest_along_slope(H0, h0, s, toe, dx=0.005)
    probe = np.linspace(toe, toe + 1.4, 15)
    assert np.interp(probe, x1, H1) == pytest.approx(np.interp(probe, x2, H2), rel=3e-3)

    def green_ratio(A, depth_frac):
        x, H = crest_along_slope(A * h0, h0, s, toe, dx=0.01)
        xp = toe + (1 - depth_frac) * h0 / s
        return np.interp(xp, x, H) / (np.interp(toe, x, H) * depth_frac**-0.25)

    assert green_ratio(0.02, 0.5) == pytest.approx(1.0, abs=0.01)
    assert 0.88 < green_ratio(0.4, 0.5) < 0.95


def test_beach_track_stops_past_x_stop():
    tr = beach(H0, dx=0.01, x_start=3.0, x_stop=4.5)
    assert tr[-1, 1] > 4.5 and tr[:, 1].max() < 4.6
