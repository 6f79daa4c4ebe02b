"""Riemann-solver SPH (``physics/riemann.py``): its two dissipations against a NumPy twin written from the
docstring's formulas, hydrostatic still water left alone, momentum conserved, and the deck's rules."""

import numpy as np
import pytest

from tests import twins
from tests.cli_call import wcsph
from tests.engine_call import Terms, call_rates, params
from tests.test_sps import DX, H, _flow, _lattice
from wcsph.deck.load import load_deck
from wcsph.engine.physics.eos import density_from_pressure, tait_B
from wcsph.errors import DeckError
from wcsph.scene.build import build

C0, RHO0, GAMMA, G = 12.0, 1000.0, 7.0, -9.81
TERMS = dict(viscosity="none", xsph=False)


def _rates(f, ns, riemann, eta=3.0, hydro=RHO0):
    prm = params(H, c0=C0, gy=G, riemann_eta=eta, riemann_hydro=hydro)
    return call_rates(f, ns, Terms(riemann=riemann, **TERMS), prm)


def _twin(f, eta, hydro):
    """The Riemann parts of d rho/dt and of the acceleration, from the module docstring's formulas."""
    x, y, u, v, rho, m, kind = (f[k] for k in ("x", "y", "u", "v", "rho", "m", "kind"))
    B = tait_B(C0, RHO0, GAMMA)
    p = B * ((rho / RHO0) ** GAMMA - 1)
    c = C0 * (rho / RHO0) ** ((GAMMA - 1) / 2)
    dx, dy, r, mask = twins.pairs(x, y, 2 * H)
    rs = np.where(mask, r, 1.0)
    F = np.where(mask, twins.kernel_dWdr("cubic_spline", rs, H) / rs, 0.0)  # grad_a W_ab = F r_ab
    ra, rb = rho[:, None], rho[None, :]
    rc = 0.5 * (ra + rb) * 0.5 * (c[:, None] + c[None, :])
    fluid = kind == 0
    both = fluid[:, None] & fluid[None, :]
    dp = p[:, None] - p[None, :] - hydro * G * dy
    drho = np.sum(np.where(both, ra / rb * m[None, :] * F * rs * dp / rc, 0.0), 1)
    ul_ur = -((u[:, None] - u[None, :]) * dx + (v[:, None] - v[None, :]) * dy) / rs  # U_L - U_R
    cm = 0.5 * (c[:, None] + c[None, :])
    beta = np.minimum(eta * np.maximum(ul_ur, 0.0) / cm, 1.0)
    pi = np.where(mask & fluid[:, None], beta * rc * np.maximum(ul_ur, 0.0) / (ra * rb), 0.0)
    ax = -np.sum(m[None, :] * pi * F * dx, 1)
    ay = -np.sum(m[None, :] * pi * F * dy, 1)
    return drho, np.where(fluid, ax, 0.0), np.where(fluid, ay, 0.0)


def _cloud(seed):
    x, y, ns, u, v, rho, m, kind = _flow(seed)
    return dict(x=x, y=y, u=3 * u, v=3 * v, rho=rho, m=m, kind=kind), ns


@pytest.mark.parametrize("eta, hydro", [(3.0, RHO0), (1e3, 0.0), (0.0, RHO0)])
def test_riemann_matches_its_twin(eta, hydro):
    f, ns = _cloud(11)
    on, off = _rates(f, ns, True, eta, hydro), _rates(f, ns, False)
    want_rho, want_ax, want_ay = _twin(f, eta, hydro)
    assert all(np.isfinite(on[k]).all() for k in ("ax", "ay", "drho", "xu", "xv", "vsig"))  # every output written
    for key, want in (("drho", want_rho), ("ax", want_ax), ("ay", want_ay)):
        got = on[key] - off[key]
        scale = np.abs(want).max()
        if key != "drho" and eta == 0.0:
            assert np.abs(got).max() == 0.0  # no momentum dissipation without the limiter's eta
            continue
        assert scale > 0
        assert np.abs(got - want).max() < 1e-9 * scale, key


def test_hydrostatic_still_water_is_left_alone_and_momentum_is_conserved():
    x, y, ns = _lattice(n=18)
    depth = y.max() + 0.5 * DX
    rho = density_from_pressure(RHO0 * -G * (depth - y), RHO0, tait_B(C0, RHO0, GAMMA), GAMMA)
    f = dict(
        x=x,
        y=y,
        u=np.zeros_like(x),
        v=np.zeros_like(x),
        rho=rho,
        m=RHO0 * DX * DX * np.ones_like(x),
        kind=np.zeros(x.size, np.int8),
    )
    rest = _rates(f, ns, True)["drho"]
    sag = _rates(f, ns, True, hydro=0.0)["drho"]
    assert np.abs(rest).max() < 1e-9 * np.abs(sag).max()  # the hydrostatic pressure difference is taken out
    assert np.abs(sag).max() > 1e-3  # and without that, still water would not rest
    rng = np.random.default_rng(3)
    f["u"], f["v"] = rng.normal(0, 0.3, x.size), rng.normal(0, 0.3, x.size)
    on, off = _rates(f, ns, True), _rates(f, ns, False)
    fx, fy = f["m"] * (on["ax"] - off["ax"]), f["m"] * (on["ay"] - off["ay"])
    assert np.abs(fx).max() > 0
    assert abs(fx.sum()) < 1e-10 * np.abs(fx).sum() and abs(fy.sum()) < 1e-10 * np.abs(fy).sum()
    power = np.sum(f["u"] * fx + f["v"] * fy)  # the momentum part only dissipates kinetic energy
    assert power < 0


RIEMANN = [
    'physics.riemann.kind="acoustic"',
    'physics.viscosity={kind="none"}',
    'time.integrator="predictor_corrector"',
]


def test_a_deck_picks_it():
    scene = build(
        load_deck("decks/dam_break_martin_moyce.toml", ["particles.dx=0.0057", *RIEMANN, "physics.riemann.limiter=5.0"])
    )
    assert scene.terms.riemann and scene.params.riemann_eta == 5.0 and scene.params.riemann_hydro == 1000.0


@pytest.mark.parametrize(
    "bad, key",
    [
        ('physics.viscosity={kind="artificial"}', "physics.viscosity.kind"),
        ('physics.density_diffusion.kind="molteni"', "physics.density_diffusion.kind"),
        ('time.integrator="verlet"', "time.integrator"),
    ],
)
def test_what_it_replaces_or_cannot_run_with_is_refused(bad, key):
    with pytest.raises(DeckError, match=key):
        build(load_deck("decks/dam_break_martin_moyce.toml", ["particles.dx=0.0057", *RIEMANN, bad]))
    res = wcsph("check", "decks/dam_break_martin_moyce.toml", *sum((["--set", s] for s in (*RIEMANN, bad)), []))
    assert res.returncode == 2 and key in res.stderr + res.stdout and "Traceback" not in res.stderr


@pytest.mark.parametrize("kind", ["molteni", "fourtakas", "antuono"])
def test_verlet_with_delta_sph_is_refused_and_the_predictor_corrector_runs_it(kind):
    """Verlet's leapfrog step amplifies a diffusion's shortest modes: with each delta-SPH form the dam break at a/10
    blew up within 120 steps, so the pair is refused; the same deck with the predictor-corrector runs."""
    sets = ["particles.dx=0.0057", f'physics.density_diffusion.kind="{kind}"']
    with pytest.raises(DeckError, match="time.integrator"):
        build(load_deck("decks/dam_break_martin_moyce.toml", [*sets, 'time.integrator="verlet"']))
    from wcsph.engine.solver import Solver

    solver = Solver(
        build(
            load_deck(
                "decks/dam_break_martin_moyce.toml",
                [*sets, 'time.integrator="predictor_corrector"', "output.enabled=false"],
            )
        )
    )
    while solver.step_no < 150:
        solver.step()
    fl = solver.state.kind == 0
    assert 0.98 < solver.state.rho[fl].min() / 1000.0 and solver.state.rho[fl].max() / 1000.0 < 1.05
