"""Morris et al. (1997) laminar viscosity, the worked example of adding a term (docs/guide/extending.md):
against its NumPy twin, equal to Lo & Shao's where the density is uniform, and reachable from a deck."""

import numpy as np
import pytest

from tests import twins
from tests.engine_call import Terms, call_rates, params
from tests.test_sps import H, _flow
from wcsph.deck.load import load_deck
from wcsph.scene.build import build

NU0 = 1e-3


def _viscous(x, y, u, v, rho, m, kind, ns, model):
    """The acceleration the viscous term alone adds (the run with nu0 less the run with 0)."""
    f = dict(x=x, y=y, u=u, v=v, rho=rho, m=m, kind=kind)
    on = call_rates(f, ns, Terms(viscosity=model, xsph=False), params(H, nu0=NU0))
    off = call_rates(f, ns, Terms(viscosity=model, xsph=False), params(H, nu0=0.0))
    return on["ax"] - off["ax"], on["ay"] - off["ay"]


def test_morris_matches_its_twin():
    x, y, ns, u, v, rho, m, kind = _flow(7)
    ax, ay = _viscous(x, y, u, v, rho, m, kind, ns, "morris")
    dx, dy, r, mask = twins.pairs(x, y, 2 * H)
    rs = np.where(mask, r, 1.0)
    dW = np.where(mask, twins.kernel_dWdr("cubic_spline", rs, H), 0.0)
    rdotg = dW * r  # r_ab . grad_a W_ab = dW/dr r
    ra, rb = rho[:, None], rho[None, :]
    coef = m[None, :] * NU0 * (ra + rb) / (ra * rb) * rdotg / (r**2 + 0.01 * H * H)
    want_x = np.sum(coef * (u[:, None] - u[None, :]), 1)
    want_y = np.sum(coef * (v[:, None] - v[None, :]), 1)
    fl = kind == 0
    scale = np.abs(want_x[fl]).max()
    assert scale > 0
    assert np.abs(ax[fl] - want_x[fl]).max() < 1e-10 * scale and np.abs(ay[fl] - want_y[fl]).max() < 1e-10 * scale


@pytest.mark.slow
def test_morris_is_lo_and_shao_at_uniform_density_and_differs_otherwise():
    x, y, ns, u, v, rho, m, kind = _flow(8)
    fl = kind == 0
    flat = np.full_like(rho, 1000.0)
    mo, lo = (_viscous(x, y, u, v, flat, m, kind, ns, k)[0] for k in ("morris", "laminar"))
    assert np.allclose(mo[fl], lo[fl], rtol=1e-12, atol=1e-14 * np.abs(lo).max())
    bumpy = 1000.0 * (1.0 + 0.3 * np.sin(40 * x))
    mo, lo = (_viscous(x, y, u, v, bumpy, m, kind, ns, k)[0] for k in ("morris", "laminar"))
    assert np.abs(mo - lo)[fl].max() > 1e-3 * np.abs(lo[fl]).max()


def test_a_deck_picks_it():
    deck = load_deck(
        "decks/dam_break_martin_moyce.toml", ["particles.dx=0.0057", 'physics.viscosity={kind="morris", nu0=1e-4}']
    )
    scene = build(deck)
    assert scene.terms.viscosity == "morris" and scene.params.nu0 == 1e-4 and scene.params.alpha == 0.0
