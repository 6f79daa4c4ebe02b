"""Every physics kernel against its brute-force NumPy twin; conservation of the pair terms."""

import numpy as np
import pytest

from tests import twins
from tests.conftest import perturbed_lattice, sorted_search
from tests.engine_call import RHS_KERNELS, Terms, arrays, call_rates, params
from wcsph.engine.kernels import KERNELS
from wcsph.engine.neighbors import Grid, NeighborSearch
from wcsph.engine.physics import filters
from wcsph.engine.physics.diffusion import density_gradient
from wcsph.engine.physics.eos import density_from_pressure, tait, tait_B
from wcsph.engine.timestep import step_limit

DX = 0.01
RHO0, GAMMA, C0 = 1000.0, 7.0, 12.0
B = tait_B(C0, RHO0, GAMMA)


def _setup(h, walls=True, seed=0):
    return sorted_search(perturbed_lattice(n=14, dx=DX, seed=seed, walls=walls), h, hi=0.2)


def _numba_rates(f, ns, h, kernel, alpha, eps, g, ddt=0.0, ddt_hydro=0.0, grad=None, lagged=None, kgc=None):
    """The compiled RHS with artificial viscosity ``alpha``, XSPH ``eps`` and, when ``ddt > 0``, the density
    diffusion the arguments name: fourtakas (``ddt_hydro``), antuono (``grad``: the carried gradient; with
    ``lagged``, a dict that receives the one the pass sums for the next evaluation) or molteni; ``kgc``: the
    correction matrix (lxx, lxy, lyy) for the pressure term.  Returns (outputs, p, c)."""
    how = "none" if ddt <= 0 else "fourtakas" if ddt_hydro > 0 else "antuono" if grad is not None else "molteni"
    terms = Terms(
        kernel=kernel,
        viscosity="artificial",
        xsph=eps > 0,
        diffusion=how,
        gradient="lagged" if lagged is not None else "exact",
        kgc=kgc is not None,
    )
    prm = params(h, kernel, c0=C0, alpha=alpha, eps=eps, gx=g[0], gy=g[1], ddt=ddt, ddt_hydro=ddt_hydro)
    grx, gry = grad if grad is not None else (None, None)
    out = call_rates(f, ns, terms, prm, grx=grx, gry=gry, kgc=kgc)
    if lagged is not None:
        lagged.update(grx=out["grx_new"], gry=out["gry_new"])
    return out, out["p"], out["c"]


@pytest.mark.parametrize("kernel", RHS_KERNELS)
@pytest.mark.parametrize("alpha,eps", [(0.3, 0.5), (0.0, 0.0), (1.0, 0.2)])
def test_rates_match_twin(kernel, alpha, eps):
    h = 1.3 * DX
    f, ns = _setup(h)
    got, _, _ = _numba_rates(f, ns, h, kernel, alpha, eps, (0.0, -9.81))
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
        alpha,
        0.01 * h * h,
        eps,
        (0.0, -9.81),
        RHO0,
        B,
        GAMMA,
        C0,
    )
    for key in want:
        scale = np.abs(want[key]).max() + 1e-30
        assert np.abs(got[key] - want[key]).max() <= 1e-10 * scale, key


def _gradient(f, ns, h, kernel):
    n = len(f["x"])
    grx, gry = np.full(n, np.nan), np.full(n, np.nan)
    prm = params(h, kernel, c0=C0)
    density_gradient(arrays(f, prm)[0], (ns.nbr, ns.nn), prm, (grx, gry))
    return grx, gry


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_density_gradient_matches_twin_and_is_exact_on_a_linear_field(kernel):
    h = 1.3 * DX
    f, ns = _setup(h, seed=9)
    grx, gry = _gradient(f, ns, h, kernel)
    want = twins.density_gradient(f["x"], f["y"], f["rho"], f["m"], f["kind"], h, kernel)
    scale = np.abs(want).max()
    assert np.abs(grx - want[:, 0]).max() <= 1e-10 * scale and np.abs(gry - want[:, 1]).max() <= 1e-10 * scale
    # a linear density field: the gradient at every fluid particle, free surface and walls' side included
    lin = dict(f, rho=RHO0 + 3.0e3 * f["x"] - 7.0e3 * f["y"])
    grx, gry = _gradient(lin, ns, h, kernel)
    fluid = f["kind"] == 0
    assert np.allclose(grx[fluid], 3.0e3, rtol=1e-10) and np.allclose(gry[fluid], -7.0e3, rtol=1e-10)
    assert np.all(grx[~fluid] == 0.0) and np.all(gry[~fluid] == 0.0)


@pytest.mark.parametrize("kernel", RHS_KERNELS)
def test_lagged_gradient_is_the_gradient_pass(kernel):
    # the RHS pass sums the same renormalised gradient the separate pass computes, for the next evaluation
    h = 1.3 * DX
    f, ns = _setup(h, seed=11)
    lagged = {}
    _numba_rates(f, ns, h, kernel, 0.3, 0.5, (0.0, -9.81), 2 * 0.1 * h * C0, 0.0, _gradient(f, ns, h, kernel), lagged)
    grx, gry = _gradient(f, ns, h, kernel)
    fluid = f["kind"] == 0
    scale = max(np.abs(grx).max(), np.abs(gry).max())
    assert np.abs(lagged["grx"][fluid] - grx[fluid]).max() <= 1e-12 * scale
    assert np.abs(lagged["gry"][fluid] - gry[fluid]).max() <= 1e-12 * scale
    assert np.all(lagged["grx"][~fluid] == 0.0)


@pytest.mark.parametrize("kernel", RHS_KERNELS)
@pytest.mark.parametrize("how", ["fourtakas", "molteni", "antuono"])
def test_density_diffusion_matches_twin(kernel, how):
    h = 1.3 * DX
    f, ns = _setup(h, seed=5)
    delta = 0.1
    grad = _gradient(f, ns, h, kernel) if how == "antuono" else None
    got, _, _ = _numba_rates(
        f, ns, h, kernel, 0.3, 0.5, (0.0, -9.81), 2 * delta * h * C0, RHO0 / C0**2 if how == "fourtakas" else 0.0, grad
    )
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
        ddt=(delta, how),
    )
    plain = twins.rates(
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
    )
    scale = np.abs(want["drho"]).max()
    assert np.abs(want["drho"] - plain["drho"]).max() > 1e-3 * scale  # the term is there to test
    assert np.abs(got["drho"] - want["drho"]).max() <= 1e-10 * scale
    for key in ("ax", "ay", "xu", "xv"):  # and touches nothing else
        assert np.array_equal(got[key], _numba_rates(f, ns, h, kernel, 0.3, 0.5, (0.0, -9.81))[0][key])


@pytest.mark.slow
@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_density_diffusion_conserves_volume_and_spares_hydrostatic_water(kernel):
    h = 1.3 * DX
    f, ns = _setup(h, walls=False, seed=7)
    n = len(f["x"])
    still = dict(f, u=np.zeros(n), v=np.zeros(n))
    ddt = 2 * 0.1 * h * C0
    # pair antisymmetry: sum_a V_a D_a = 0 over an all-fluid cloud with a disordered density
    on, _, _ = _numba_rates(still, ns, h, kernel, 0.0, 0.0, (0.0, 0.0), ddt)
    vol = f["m"] / f["rho"]
    assert abs(np.sum(vol * on["drho"])) < 1e-12 * np.sum(vol * np.abs(on["drho"]))
    # a hydrostatic density rho0 (1 + |g| (H - y) / c0^2), at rest: Fourtakas and Antuono add nothing,
    # Molteni does; a dynamic linear part on top: Antuono still adds nothing
    hydro = dict(still, rho=RHO0 * (1.0 + 9.81 * (0.2 - f["y"]) / C0**2))
    off, _, _ = _numba_rates(hydro, ns, h, kernel, 0.0, 0.0, (0.0, -9.81))
    four, _, _ = _numba_rates(hydro, ns, h, kernel, 0.0, 0.0, (0.0, -9.81), ddt, RHO0 / C0**2)
    molt, _, _ = _numba_rates(hydro, ns, h, kernel, 0.0, 0.0, (0.0, -9.81), ddt)
    assert np.abs(off["drho"]).max() == 0.0
    assert np.abs(four["drho"]).max() < 1e-12 * RHO0 * C0 / h
    dyn = dict(still, rho=hydro["rho"] + 2.0 * f["x"] + 5.0 * f["y"])
    anto, _, _ = _numba_rates(dyn, ns, h, kernel, 0.0, 0.0, (0.0, -9.81), ddt, 0.0, _gradient(dyn, ns, h, kernel))
    four_dyn, _, _ = _numba_rates(dyn, ns, h, kernel, 0.0, 0.0, (0.0, -9.81), ddt, RHO0 / C0**2)
    assert np.abs(anto["drho"]).max() < 1e-10 * RHO0 * C0 / h
    assert np.abs(four_dyn["drho"]).max() > 1e3 * np.abs(anto["drho"]).max()
    # Molteni's term pulls the density gradient down at the cloud's edges (one-sided sums)
    assert np.abs(molt["drho"]).max() > 1e3 * np.abs(four["drho"]).max()


@pytest.mark.parametrize("kernel", RHS_KERNELS)
def test_pair_terms_conserve_momentum_and_mass(kernel):
    # all fluid, no gravity: sum_a m_a du_a/dt = 0; XSPH keeps sum m (xu - u) = 0; continuity: sum of m drho/rho...
    h = 1.3 * DX
    f, ns = _setup(h, walls=False, seed=3)
    got, _, _ = _numba_rates(f, ns, h, kernel, 0.5, 0.5, (0.0, 0.0))
    m = f["m"]
    typical = np.sum(m * np.abs(got["ax"]))
    assert abs(np.sum(m * got["ax"])) < 1e-12 * typical
    assert abs(np.sum(m * got["ay"])) < 1e-12 * np.sum(m * np.abs(got["ay"]))
    assert abs(np.sum(m * (got["xu"] - f["u"]))) < 1e-12 * np.sum(m * np.abs(got["xu"] - f["u"]))


def test_eos_and_inverse():
    rho = np.linspace(990, 1030, 50)
    p, c, pr2 = np.empty(50), np.empty(50), np.empty(50)
    tait(rho, RHO0, B, GAMMA, C0, p, c, pr2)
    assert np.allclose(p, B * ((rho / RHO0) ** GAMMA - 1), rtol=1e-13)
    assert np.allclose(c, C0 * (rho / RHO0) ** 3, rtol=1e-13)
    assert np.allclose(pr2, p / rho**2, rtol=1e-13)
    assert np.allclose(density_from_pressure(p, RHO0, B, GAMMA), rho, rtol=1e-13)


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_filters_match_twins(kernel):
    h = 1.3 * DX
    f, ns = _setup(h, seed=4)
    n = len(f["x"])
    out, fb = np.empty(n), np.zeros(n, np.int8)
    filters.shepard(f["x"], f["y"], f["rho"], f["m"], f["kind"], ns.nbr, ns.nn, h, KERNELS[kernel], 0.0, out)
    assert np.allclose(out, twins.shepard(f["x"], f["y"], f["rho"], f["m"], f["kind"], h, kernel), rtol=1e-12)
    filters.mls(f["x"], f["y"], f["rho"], f["m"], f["kind"], ns.nbr, ns.nn, h, KERNELS[kernel], 0.0, out, fb)
    assert fb.sum() == 0
    assert np.allclose(out, twins.mls(f["x"], f["y"], f["rho"], f["m"], f["kind"], h, kernel), rtol=1e-10)


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_mls_reproduces_a_linear_field(kernel):
    h = 1.3 * DX
    f, ns = _setup(h, walls=False, seed=5)
    rho = 1000.0 + 300.0 * f["x"] - 200.0 * f["y"]  # linear density field, irregular particles
    m = rho * DX * DX * np.random.default_rng(2).uniform(0.8, 1.2, len(rho))  # volumes vary too
    out, fb = np.empty(len(rho)), np.zeros(len(rho), np.int8)
    filters.mls(f["x"], f["y"], rho, m, f["kind"], ns.nbr, ns.nn, h, KERNELS[kernel], 0.0, out, fb)
    ok = fb == 0
    assert ok.sum() > 0.9 * len(rho)
    assert np.abs(out[ok] - rho[ok]).max() < 1e-9 * rho.max()
    # Shepard keeps a constant field exactly, but not a linear one at the edges
    filters.shepard(
        f["x"], f["y"], np.full_like(rho, 1000.0), m, f["kind"], ns.nbr, ns.nn, h, KERNELS[kernel], 0.0, out
    )
    assert np.allclose(out, 1000.0, rtol=1e-13)


def test_mls_falls_back_to_shepard_when_singular():
    # particles on one line: the moment matrix is singular in y
    h = 0.013
    x = np.arange(10) * 0.01
    y = np.zeros(10)
    kind = np.zeros(10, np.int8)
    rho = np.full(10, 1000.0)
    m = rho * 1e-4
    ns = NeighborSearch(Grid.covering(-0.05, 0.15, -0.05, 0.05, 2.2 * h), 10, 2.2 * h, columns=16)
    ns.sort(x, y)
    ns.build(x, y)
    out, fb = np.empty(10), np.zeros(10, np.int8)
    filters.mls(x, y, rho, m, kind, ns.nbr, ns.nn, h, 0, 0.0, out, fb)
    assert fb.all()
    assert np.allclose(out, twins.shepard(x, y, rho, m, kind, h, "cubic_spline"), rtol=1e-12)


@pytest.mark.parametrize("criterion", [0, 1])
def test_step_limit_matches_twin(criterion):
    h = 1.3 * DX
    f, ns = _setup(h, seed=6)
    got, p, c = _numba_rates(f, ns, h, "cubic_spline", 0.3, 0.5, (0.0, -9.81))
    dt, which, who, umax = step_limit(
        got["ax"], got["ay"], f["u"], f["v"], got["xu"], got["xv"], c, got["vsig"], f["kind"], h, 0.2, criterion, 0.0
    )
    fl = f["kind"] == 0
    if criterion == 0:
        t_f = np.sqrt(h / np.hypot(got["ax"], got["ay"])[fl]).min()
        t_c = (h / (c + got["vsig"]))[fl].min()
    else:
        t_f = np.inf
        t_c = (h / (c + np.hypot(f["u"], f["v"])))[fl].min()
    assert dt == pytest.approx(0.2 * min(t_f, t_c), rel=1e-13)
    assert umax == pytest.approx(np.hypot(got["xu"], got["xv"]).max(), rel=1e-13)
    assert f["kind"][who] == 0


def test_health_check_finds_the_first_bad_particle_like_numpy():
    from wcsph.driver.checks import QUANTITY, first_bad

    rng = np.random.default_rng(7)
    n = 400
    x, y = rng.uniform(0, 1, n), rng.uniform(0, 1, n)
    u, v = rng.normal(size=n), rng.normal(size=n)
    rho = rng.uniform(990, 1010, n)
    kind = np.zeros(n, np.int8)
    assert first_bad(x, y, u, v, rho, kind, -1, 2, -1, 2, 900, 1100) == (0, -1, 0.0)
    cases = [
        ("x", 137, np.nan, 1),
        ("v", 50, np.inf, 2),
        ("rho", 300, np.nan, 3),
        ("rho", 20, 1200.0, 4),
        ("y", 10, 5.0, 5),
    ]
    for name, i, value, code in cases:
        arrays = dict(x=x.copy(), y=y.copy(), u=u.copy(), v=v.copy(), rho=rho.copy())
        arrays[name][i] = value
        arrays["rho"][n - 1] = 2000.0  # a later violation must not mask the first
        got = first_bad(
            arrays["x"], arrays["y"], arrays["u"], arrays["v"], arrays["rho"], kind, -1, 2, -1, 2, 900, 1100
        )
        assert got[0] == code and got[1] == i and code in QUANTITY
    # boundary particles are exempt from the density band, not from finiteness
    kind[20] = 1
    rho2 = rho.copy()
    rho2[20] = 1200.0
    assert first_bad(x, y, u, v, rho2, kind, -1, 2, -1, 2, 900, 1100)[0] == 0


def test_surge_front_gauge_is_max_fluid_x_plus_half_dx():
    from types import SimpleNamespace

    from wcsph.driver.gauges import SurgeFront

    rng = np.random.default_rng(8)
    x = rng.uniform(0, 1, 500)
    kind = (rng.uniform(size=500) < 0.3).astype(np.int8)
    g = SurgeFront(SimpleNamespace(name="sf", every=0.1), SimpleNamespace(dx=0.01))
    t, front = g.sample(0.5, SimpleNamespace(x=x, kind=kind))
    assert t == 0.5 and front == x[kind == 0].max() + 0.005
