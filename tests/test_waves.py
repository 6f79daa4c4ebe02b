"""Wave theory against the reference values computed from ANALYTIC.md (decks/reference)."""

import math

import numpy as np
import pytest

from wcsph.engine.boundaries.waves import Goring, biesel_flap, biesel_piston, solitary_celerity, solitary_k, wavenumber
from wcsph.tools.reference import read_csv


def test_dispersion_relation():
    for T, d in [(4.7, 4.0), (1.0, 0.5), (10.0, 2.0), (0.5, 10.0)]:
        k = wavenumber(T, d)
        assert (2 * math.pi / T) ** 2 == pytest.approx(9.81 * k * math.tanh(k * d), rel=1e-13)
    assert 2 * math.pi / wavenumber(4.7, 4.0) == pytest.approx(25.8541, abs=1e-3)  # ANALYTIC.md sec. 4


def test_biesel_against_the_shipped_table():
    _, tab = read_csv("biesel_wavemaker_transfer_function_computed.csv")
    for kh, hp, hf in zip(tab["kh"], tab["H_over_S_piston"], tab["H_over_S_flap"]):
        assert biesel_piston(kh) == pytest.approx(hp, abs=2e-6)
        assert biesel_flap(kh) == pytest.approx(hf, abs=2e-6)
    assert biesel_flap(0.920613) == pytest.approx(0.483663, abs=1e-6)


def test_solitary_constants_of_the_paper_case():
    H, d = 0.285, 1.0
    assert solitary_k(H, d) * d == pytest.approx(0.462331, abs=1e-6)
    assert solitary_k(H, d, "rayleigh") * d == pytest.approx(0.407851, abs=1e-6)
    assert solitary_celerity(H, d, 1.0) == pytest.approx(1.13358, abs=1e-5)
    g = Goring(H, d, g=1.0)
    assert g.stroke / d == pytest.approx(1.23288, abs=1e-5)
    assert g.duration * 1.0 == pytest.approx(15.589, abs=1e-3)


@pytest.mark.parametrize("form", ["boussinesq", "rayleigh"])
def test_goring_law_satisfies_its_ode(form):
    g = Goring(0.06, 0.2, form=form)
    ts = np.linspace(0.0, g.duration, 4001)
    X = np.array([g.displacement(t) for t in ts])
    U = np.array([g.velocity(t) for t in ts])
    # dX/dt = c eta / (d + eta) along the path, and X goes from 0 to the full stroke
    dXdt = np.gradient(X, ts)
    assert np.abs(dXdt[5:-5] - U[5:-5]).max() < 1e-4 * U.max()
    assert X[0] == pytest.approx(g.A * (math.tanh(-3.8) + math.tanh(3.8)), abs=1e-12)
    assert X[-1] == pytest.approx(g.stroke, rel=2e-3)
    assert U.max() == pytest.approx(g.c * 0.06 / 0.26, rel=1e-6)  # at the crest passage


def test_flap_scoring_separates_the_first_harmonic_from_crest_to_trough():
    from wcsph.tools.validation.flap import first_harmonic, waves_at

    T, a1, a2 = 4.7, 0.45, 0.09
    t = np.arange(0.0, 30.0, 0.02)
    th = 2 * np.pi * t / T
    ramp = np.clip(t / T, 0.0, 1.0)
    eta = ramp * (a1 * np.sin(th) + a2 * np.sin(2 * th + 0.7)) - 0.03  # a bound-like 2nd harmonic, a set-down
    waves = waves_at(t, eta, 0.2 * 2 * a1)
    start = waves[1][0]
    assert first_harmonic(t, eta, start, T) == pytest.approx(2 * a1, rel=1e-6)
    assert waves[1][1] > 2 * a1 + 0.01  # crest-to-trough holds the 2nd harmonic too
    assert waves[1][2] == pytest.approx(T, rel=2e-3)


def test_solitary_profile_crest_is_the_centroid_not_a_bump_on_the_front():
    """The profile is aligned on the eta-weighted mean x above 0.7 of the peak: a sech^2 crest at x = 2.93 m with a
    noisy, flat top and a 2 % bump 13 cm ahead on its front face (as in one CFL 0.201 run) is found within 1 cm;
    the highest point alone is the bump."""
    from wcsph.tools.validation.solitary import peak_time

    H, k, xc = 0.057, 2.04, 2.93
    xs = np.arange(1.5, 4.5, 0.0133)
    eta = H / np.cosh(k * (xs - xc)) ** 2 + np.random.default_rng(2).normal(0, 0.004 * H, xs.size)
    bump = np.argmin(np.abs(xs - (xc + 0.13)))
    eta[bump] = 1.02 * H
    assert abs(xs[np.argmax(eta)] - (xc + 0.13)) < 0.01
    assert abs(peak_time(xs, eta) - xc) < 0.01


def test_the_array_dispersion_and_transfer_functions_are_the_scalar_ones():
    from wcsph.engine.boundaries.waves import BIESEL, _biesel_array, wavenumbers

    T = np.array([0.5, 1.0, 2.0, 4.7, 10.0, 30.0])
    for d in (0.2, 1.0, 4.0):
        k = wavenumbers(2 * np.pi / T, d)
        assert np.allclose(k, [wavenumber(t, d) for t in T], rtol=1e-13, atol=0)
        for motion, f in BIESEL.items():
            assert np.allclose(_biesel_array(motion, k * d), [f(v) for v in k * d], rtol=1e-12, atol=0)
    assert wavenumbers(np.array([0.0]), 1.0)[0] == 0.0 and _biesel_array("flap", np.array([0.0]))[0] == 0.0


@pytest.mark.parametrize("motion", ["piston", "flap"])
def test_a_paddles_linear_wave_settles_to_biesels_and_its_front_moves_at_the_group_velocity(motion):
    """Long after a ramped start the wave is (H/2) cos(omega t - k x) for X = (S/2) sin(omega t): the Biesel
    height, in phase with the paddle's velocity, at the phase speed; the front arrives at x / c_g."""
    from types import SimpleNamespace

    from wcsph.engine.boundaries.wavemakers import Regular

    T, d, H = 2.0, 1.0, 0.1
    spec = SimpleNamespace(period=T, depth=d, height=H, ramp_periods=1.0, start=0.0)
    law = Regular(spec, 9.81, motion)
    k, omega = law.k, 2 * np.pi / T
    cg = 0.5 * omega / k * (1 + 2 * k * d / np.sinh(2 * k * d))
    x = 10.0
    t, eta = law.linear_wave(x, 150.0)
    late = t > 100.0
    assert np.max(np.abs(eta[late] - 0.5 * H * np.cos(omega * t[late] - k * x))) < 0.005 * H
    x = 60.0  # the front: the envelope at half height after x / c_g
    t, eta = law.linear_wave(x, 80.0)
    env = np.array([np.max(np.abs(eta[(t > s - T / 2) & (t < s + T / 2)])) for s in t[::50]])
    t_half = t[::50][np.argmax(env > 0.25 * H)]
    assert abs(t_half - (x / cg + 0.5 * T)) < 1.5 * T  # at the phase speed it would be 18 s earlier
    assert abs(x / (omega / k) + 0.5 * T - t_half) > 4 * T
