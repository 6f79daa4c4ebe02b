"""The run's own health measures: pressure noise (against a NumPy twin), particles through walls,
and known-bad settings ending with exit code 3 and a message instead of silent garbage."""

import json

import numpy as np
import pytest

from tests import twins
from tests.cli_call import wcsph
from tests.conftest import DECKS, perturbed_lattice, sorted_search
from wcsph.driver.health import noise_terms
from wcsph.engine.kernels import KERNELS
from wcsph.scene import geometry

DAM = str(DECKS / "dam_break_martin_moyce.toml")
COARSE = ["--set", "particles.dx=0.00475"]  # a/12


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_noise_terms_match_twin(kernel):
    dx = 0.01
    h = 1.3 * dx
    f, ns = sorted_search(perturbed_lattice(n=14, dx=dx, seed=5), h, hi=0.2)
    p = np.random.default_rng(1).normal(1000.0, 300.0, len(f["x"]))
    got = np.empty_like(p)
    noise_terms(f["x"], f["y"], p, f["m"], f["rho"], f["kind"], ns.nbr, ns.nn, h, KERNELS[kernel], 0.0, got)
    want = twins.pressure_deviation(f["x"], f["y"], p, f["m"], f["rho"], f["kind"], h, kernel)
    assert np.abs(got - want).max() <= 1e-9 * np.abs(want).max()
    assert np.abs(want[f["kind"] == 0]).max() > 10.0  # the field is rough: the test can fail


def test_noise_is_zero_for_a_linear_field_in_the_interior():
    # a uniform lattice is symmetric, so the kernel mean of a linear field is its value at the centre
    dx = 0.01
    g = (np.arange(20) + 0.5) * dx
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    n = x.size
    kind = np.zeros(n, np.int8)
    rho = np.full(n, 1000.0)
    m = rho * dx * dx
    h = 1.3 * dx
    f, ns = sorted_search(dict(x=x, y=y), h)
    x, y = f["x"], f["y"]
    p = 1000.0 + 5e4 * x - 2e4 * y
    out = np.empty(n)
    noise_terms(x, y, p, m, rho, kind, ns.nbr, ns.nn, h, KERNELS["cubic_spline"], 0.0, out)
    interior = (x > 3 * dx) & (x < 0.2 - 3 * dx) & (y > 3 * dx) & (y < 0.2 - 3 * dx)
    assert np.abs(out[interior]).max() < 1e-8 * np.abs(p).max()
    assert np.abs(out[~interior]).max() > 1.0  # one-sided at the edges: the measure is not blind


def test_through_walls_of_a_tank():
    tank = geometry.tank_polyline([0.0, 1.0], [0.0, 0.5])
    pts = {
        (0.5, 0.2): False,  # inside
        (0.5, -0.001): False,  # in the wall, within the depth
        (0.5, -0.05): True,  # under the floor
        (-0.05, 0.3): True,  # behind the left wall
        (1.05, 0.3): True,  # behind the right wall
        (-0.05, -0.05): True,  # outside the corner
        (-0.05, 0.7): False,  # thrown over the top of the left wall: not through it
        (0.5, 0.7): False,  # above the tank
    }
    x = np.array([k[0] for k in pts])
    y = np.array([k[1] for k in pts])
    got = geometry.through_walls(x, y, [tank], depth=0.01)
    assert got.tolist() == list(pts.values())


def test_the_default_deck_is_classed_stable(tmp_path):
    r = wcsph("run", DAM, *COARSE, "--out", str(tmp_path), "--quiet")
    assert r.returncode == 0, r.stderr
    health = json.loads((tmp_path / "run.json").read_text())["health"]
    assert health["class"] == "stable"
    assert 0 < health["pressure_noise_mean"] < health["noisy_threshold"]
    assert health["samples"] >= 15


def test_cfl_far_above_one_ends_with_exit_3(tmp_path):
    r = wcsph("run", DAM, *COARSE, "--set", "time.cfl=5.0", "--out", str(tmp_path), "--quiet")
    assert r.returncode == 3
    assert "unstable at step" in r.stderr and "Traceback" not in r.stderr
    info = json.loads((tmp_path / "run.json").read_text())
    assert info["status"] == "failed" and info["health"]["class"] == "blown_up"


@pytest.mark.slow
def test_no_viscosity_no_filter_ends_with_exit_3_on_pressure_noise(tmp_path):
    r = wcsph(
        "run",
        DAM,
        *COARSE,
        "--set",
        "physics.viscosity.alpha=0.0",
        "--set",
        'physics.density_filter.kind="none"',
        "--set",
        "physics.xsph.epsilon=0.0",
        "--out",
        str(tmp_path),
        "--quiet",
    )
    assert r.returncode == 3, r.stderr
    assert "pressure noise" in r.stderr and "checks.noise_stop" in r.stderr
    info = json.loads((tmp_path / "run.json").read_text())
    assert info["health"]["class"] == "blown_up"
    assert info["health"]["pressure_noise_max"] > 0.5
    assert (tmp_path / "particles.pvd").exists()  # what it had written is kept, the judged state added


def test_a_lower_noise_limit_classes_the_default_deck_noisy(tmp_path):
    r = wcsph("run", DAM, *COARSE, "--set", "checks.noisy=0.01", "--out", str(tmp_path), "--progress", "plain")
    assert r.returncode == 0
    assert "noisy" in r.stderr  # a warning (--quiet prints none)
    assert json.loads((tmp_path / "run.json").read_text())["health"]["class"] == "noisy"


@pytest.mark.slow
def test_too_low_a_sound_speed_leaks_and_a_zero_leak_limit_stops_it_at_once(tmp_path):
    # c0 = 3 v_max: the fluid is soft enough for particles to be pushed through the wall at impact;
    # a leaked particle then leaves the domain (exit 3), and the run is classed by its cause (the density
    # band is widened so that a particle thinned at the impact, 0.79 rho0, does not stop the run first)
    sets = [
        "--set",
        "particles.dx=0.00285",
        "--set",
        "physics.eos.coef=3.0",
        "--set",
        "time.cfl=0.1",
        "--set",
        "checks.rho_band=[0.5, 2.0]",
    ]
    r = wcsph("run", DAM, *sets, "--out", str(tmp_path / "a"), "--quiet")
    health = json.loads((tmp_path / "a" / "run.json").read_text())["health"]
    assert r.returncode == 3 and "Traceback" not in r.stderr
    assert health["class"] == "leaking" and health["leaked_max"] >= 1
    assert "position outside the domain" in r.stderr and "went through a wall first" in r.stderr
    assert "boundaries.layers = 2" in r.stderr
    r = wcsph("run", DAM, *sets, "--set", "checks.leak_stop=0.0", "--out", str(tmp_path / "b"), "--quiet")
    assert r.returncode == 3
    assert "particles through a wall" in r.stderr and "checks.leak_stop" in r.stderr
    assert json.loads((tmp_path / "b" / "run.json").read_text())["health"]["class"] == "leaking"
