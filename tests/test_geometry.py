"""Wall particles: where they go, and that still water next to them starts in balance."""
import numpy as np
import pytest

from wcsph import geometry
from wcsph.deck_load import validate
from wcsph.scene import build
from wcsph.solver import Solver

DX = 0.02


@pytest.mark.parametrize("height", [0.4, 0.41])      # a whole number of dx, and not
def test_lattice_tank_walls_continue_the_fluid_lattice(height):
    x, y, area = geometry.wall_points(geometry.tank_polyline([0.0, 0.6], [0.0, height]), DX, 2, "lattice")
    assert np.allclose((x / DX - 0.5) % 1.0 * (1 - (x / DX - 0.5) % 1.0), 0, atol=1e-9)   # on the columns
    below = y < height - DX
    assert np.allclose((y[below] / DX - 0.5) % 1.0 * (1 - (y[below] / DX - 0.5) % 1.0), 0, atol=1e-9)  # rows
    pts = np.round(np.c_[x, y] / DX * 2).astype(int)
    assert len(np.unique(pts, axis=0)) == len(x)                                            # no duplicates
    n_side = int(np.floor(height / DX - 0.5 + 1e-9)) + 1
    assert len(x) == 2 * (30 + 4) + 2 * 2 * n_side                                          # no gaps, corners full
    assert np.allclose(area, DX * DX)


def test_staggered_walls_have_no_duplicates_and_dx_spacing():
    x, y, _ = geometry.wall_points([[-0.3, 0.5], [-0.3, 0.0], [2.0, 0.0], [3.5, 0.1]], DX, 2, "staggered")
    pts = np.round(np.c_[x, y] / DX * 1000).astype(int)
    assert len(np.unique(pts, axis=0)) == len(x)
    bed = np.sort(x[(np.abs(y + 0.25 * DX) < 1e-9) & (x > 0) & (x < 1.9)])
    assert np.allclose(np.diff(bed), DX)
    assert np.allclose(bed % DX, 0.5 * DX)                       # under the fluid's columns


def _still_tank(layout, height):
    return validate({
        "name": "still", "particles": {"dx": DX, "h_over_dx": 1.3},
        "fluid": [{"kind": "still_water", "x": [0.0, 0.6], "level": 0.3}],
        "boundaries": {"layers": 2, "layout": layout,
                       "walls": [{"kind": "tank", "x": [0.0, 0.6], "y": [0.0, height]}]},
        "physics": {"viscosity": {"kind": "laminar_sps", "nu0": 1e-6}, "xsph": {"epsilon": 0.0}},
        "time": {"t_end": 1.0}, "output": {"every": 1.0, "enabled": False}})


@pytest.mark.parametrize("height", [0.4, 0.41])
def test_still_water_on_lattice_walls_starts_in_balance(height):
    """Hydrostatic water in a lattice-walled tank: below the two surface rows, the net acceleration of
    every fluid particle, at the bed and the side walls included, is under 1 % of g (1 g with walls
    half a dx off the fluid's columns)."""
    solver = Solver(build(_still_tank("lattice", height)))
    solver.prepare()
    solver._rates()
    s = solver.state
    inner = (s.kind == 0) & (s.y < 0.3 - 3 * DX)
    assert np.abs(s.ax[inner]).max() < 1e-9 * 9.81
    assert np.abs(s.ay[inner]).max() < 0.01 * 9.81
