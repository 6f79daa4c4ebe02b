"""The kernel free surface (wcsph/engine/surface.py) against a NumPy twin, lattices and the gauges that use it."""

import numpy as np
import pytest

from wcsph.engine.kernels import KERNELS
from wcsph.engine.surface import column_surface, crest_near, surface_along

DX = 0.01
H = 1.3 * DX


def _block(level, width=0.6, stagger=False, dx=DX):
    """Fluid lattice filling 0 < y < level, 0 < x < width (rows offset by dx/2 when staggered)."""
    X, Y = np.meshgrid(np.arange(0.0, width, dx) + 0.5 * dx, np.arange(0.0, level - 1e-12, dx) + 0.5 * dx)
    if stagger:
        X = X + np.where(np.arange(X.shape[0])[:, None] % 2 == 1, 0.5 * dx, 0.0)
    x, y = X.ravel(), Y.ravel()
    return x, y, np.full(x.size, dx * dx), np.zeros(x.size, np.int64)


def _phi_numpy(x, y, vol, kind, xp, yp, h, kernel):
    from tests.twins import kernel_W

    fl = kind == 0
    return float(np.sum(vol[fl] * kernel_W(kernel, np.hypot(x[fl] - xp, y[fl] - yp), h)))


@pytest.mark.parametrize("kernel", sorted(KERNELS))
@pytest.mark.parametrize("stagger", [False, True])
def test_flat_lattice_surface_is_its_nominal_level(kernel, stagger):
    """Still water filled to y = 0.2 m on a lattice: the surface reads 0.2 m to 1 % of dx at every column."""
    x, y, vol, kind = _block(0.2, stagger=stagger)
    eta = surface_along(x, y, vol, kind, np.linspace(0.15, 0.45, 31), H, KERNELS[kernel])
    assert np.abs(eta - 0.2).max() < 0.01 * DX


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_surface_matches_numpy_twin_on_a_disordered_cloud(kernel):
    """Random particles: phi (brute-force NumPy) is 1/2 at the returned height and below 1/2 everywhere above it."""
    rng = np.random.default_rng(3)
    x, y, vol, kind = _block(0.1)
    x = x + rng.normal(0.0, 0.2 * DX, x.size)
    y = y + rng.normal(0.0, 0.2 * DX, y.size)
    vol = vol * rng.uniform(0.9, 1.1, x.size)
    kind[rng.random(x.size) < 0.05] = 1  # boundary particles do not count
    for xp in (0.2, 0.31, 0.4):
        ys = column_surface(x, y, vol, kind, xp, H, KERNELS[kernel])
        assert _phi_numpy(x, y, vol, kind, xp, ys, H, kernel) == pytest.approx(0.5, abs=1e-7)
        above = np.linspace(ys + 1e-6, y.max() + 2 * H, 400)
        assert max(_phi_numpy(x, y, vol, kind, xp, v, H, kernel) for v in above) < 0.5
        assert abs(ys - 0.1) < DX  # 5 % of the particles are walls: the half-full level sits a little lower


def test_dry_columns_are_nan_and_a_one_row_film_is_about_dx_thick():
    x, y, vol, kind = _block(0.2)
    k = KERNELS["cubic_spline"]
    assert np.isnan(column_surface(x, y, vol, kind, 2.0, H, k))  # no fluid within 2h
    xs, ys, vs, ks = _block(4 * DX, width=0.3, dx=4 * DX)  # droplets 4 dx apart
    assert np.isnan(column_surface(xs, ys, vs / 16, ks, 0.15, H, k))  # never half full
    xf, yf, vf, kf = _block(DX, width=0.3)  # one row of particles
    assert 0.5 * DX < column_surface(xf, yf, vf, kf, 0.15, H, k) < 1.5 * DX


def test_kernel_surface_is_smoother_than_the_top_particle():
    """Jitter 0.15 dx: the kernel surface scatters less between columns than top particle + dx/2."""
    rng = np.random.default_rng(7)
    x, y, vol, kind = _block(0.2)
    x = x + rng.normal(0.0, 0.15 * DX, x.size)
    y = y + rng.normal(0.0, 0.15 * DX, y.size)
    xs = np.linspace(0.1, 0.5, 81)
    eta_k = surface_along(x, y, vol, kind, xs, H, KERNELS["cubic_spline"])
    eta_t = np.array([y[np.abs(x - v) < DX].max() + 0.5 * DX for v in xs])
    assert np.abs(np.diff(eta_k)).max() < 0.5 * np.abs(np.diff(eta_t)).max()  # no jumps between columns
    assert abs(eta_k.mean() - 0.2) < 0.1 * DX


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_crest_near_finds_a_cosine_crest_between_particle_columns(kernel):
    """A lattice stretched column by column to a cosine surface, crest at x = 0.503 m (between columns):
    crest found within dx/4 in x and dx/10 in height."""
    x, y, vol, kind = _block(0.15, width=1.0)
    stretch = (0.15 + 0.04 * np.cos(2 * np.pi * (x - 0.503) / 0.6)) / 0.15
    y, vol = y * stretch, vol * stretch
    xc, yc = crest_near(x, y, vol, kind, 0.5, H, KERNELS[kernel], DX)
    assert abs(xc - 0.503) < 0.25 * DX
    assert abs(yc - 0.19) < 0.1 * DX


def test_elevation_and_crest_gauges_read_the_kernel_surface(tmp_path):
    """The gauges on a still lattice: kernel surface at the level; top + dx/2 the same; crest likewise."""
    from types import SimpleNamespace

    from wcsph.driver.gauges import Crest, Elevation

    x, y, vol, kind = _block(0.2, width=0.4)
    rho = np.full(x.size, 1000.0)
    state = SimpleNamespace(x=x, y=y, kind=kind, m=vol * rho, rho=rho)
    derived = SimpleNamespace(dx=DX, h=H, wavemaker=None)
    from wcsph.tools.validation.common import gauge_surface

    for method in ("kernel", "top"):
        spec = SimpleNamespace(name="g", every=0.1, x=0.2, level=0.2, surface=method)
        gauge = Elevation(spec, derived)
        t, eta = gauge.sample(0.0, state)
        assert abs(eta) < 0.01 * DX
        cspec = SimpleNamespace(name="c", every=0.1, x=(0.1, 0.3), level=0.2, surface=method)
        crest = Crest(cspec, derived)
        _, xc, ec = crest.sample(0.0, state)
        assert 0.1 - 2 * H <= xc <= 0.3 + 2 * H and abs(ec) < 0.01 * DX
        # the CSV header names the method, and the validation reads it back
        assert gauge_surface([gauge.describe]) == method == gauge_surface([crest.describe])
    assert gauge_surface(["highest fluid particle above y = 0.2 m"]) == "top"  # a file from before the key


def test_mass_depth_matches_numpy_twin_and_reads_a_lattice_depth():
    """mass_depth against brute-force NumPy on a disordered cloud, and the depth of a still lattice to 1 % of dx
    (the sum over the lattice of the smoothing weight is 1 to ~2e-4 at w = 4h)."""
    from wcsph.engine.surface import mass_depth

    rng = np.random.default_rng(11)
    x, y, vol, kind = _block(0.1)
    x = x + rng.normal(0.0, 0.2 * DX, x.size)
    m = 1000.0 * vol * rng.uniform(0.95, 1.05, x.size)
    kind[rng.random(x.size) < 0.05] = 1
    w = 4 * H
    for xp in (0.17, 0.3, 0.411):
        q = np.abs(x - xp) / w
        fl = (kind == 0) & (q < 1)
        twin = np.sum(m[fl] / 1000.0 * 1.25 * (1 - q[fl]) ** 3 * (1 + 3 * q[fl])) / w
        assert mass_depth(x, kind, m, xp, w, 1000.0) == pytest.approx(twin, rel=1e-12)
    assert np.isnan(mass_depth(x, kind, m, 5.0, w, 1000.0))  # no fluid within w
    x, y, vol, kind = _block(0.2)
    for xp in np.linspace(0.1, 0.5, 9):
        assert abs(mass_depth(x, kind, 1000.0 * vol, xp, w, 1000.0) - 0.2) < 0.01 * DX


def test_mass_gauge_follows_the_column_mass_not_the_surface_layer():
    """Elevation surface = "mass": 0 on still water; +dx with one more row on top; and when the top two rows
    crowd together (as a disordered surface layer does), the kernel surface moves but the mass level does not."""
    from types import SimpleNamespace

    from wcsph.driver.gauges import Elevation

    x, y, vol, kind = _block(0.2, width=0.4)
    rho = np.full(x.size, 1000.0)
    state = SimpleNamespace(x=x, y=y, kind=kind, m=vol * rho, rho=rho)
    derived = SimpleNamespace(dx=DX, h=H, rho0=1000.0, wavemaker=None)
    spec = SimpleNamespace(name="g", every=0.1, x=0.2, level=0.2, surface="mass", width=None)
    mass = Elevation(spec, derived, initial=state)
    kern = Elevation(SimpleNamespace(name="k", every=0.1, x=0.2, level=0.2, surface="kernel"), derived)
    assert abs(mass.sample(0.0, state)[1]) < 0.01 * DX
    assert mass.describe.endswith("surface = mass")
    row = np.abs(y - y.max()) < 1e-12
    more = SimpleNamespace(
        x=np.r_[x, x[row]],
        y=np.r_[y, y[row] + DX],
        kind=np.r_[kind, kind[row]],
        m=np.r_[state.m, state.m[row]],
        rho=np.r_[rho, rho[row]],
    )
    assert mass.sample(0.0, more)[1] == pytest.approx(DX, abs=1e-3 * DX)
    crowd = y.copy()
    crowd[row] -= 0.4 * DX  # the top row sinks towards the next
    crowded = SimpleNamespace(x=x, y=crowd, kind=kind, m=state.m, rho=rho)
    assert abs(kern.sample(0.0, crowded)[1]) > 0.2 * DX  # the kernel surface drops
    assert abs(mass.sample(0.0, crowded)[1]) < 0.01 * DX  # the mass level stays
