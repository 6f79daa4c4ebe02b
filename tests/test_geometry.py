"""Wall particles: where they go, and that still water next to them starts in balance."""

import numpy as np
import pytest

from wcsph.deck.load import validate
from wcsph.engine.solver import Solver
from wcsph.scene import geometry
from wcsph.scene.build import build

DX = 0.02


def _on(v, phase):
    """v / DX - phase is a whole number (to rounding)."""
    r = np.asarray(v) / DX - phase
    return np.allclose(r, np.round(r), atol=1e-9)


@pytest.mark.parametrize("height", [0.4, 0.41])  # a whole number of dx, and not
def test_lattice_tank_walls_continue_the_fluid_lattice(height):
    x, y, area = geometry.wall_points(geometry.tank_polyline([0.0, 0.6], [0.0, height]), DX, 2, "lattice")
    assert _on(x, 0.5)  # on the fluid's columns
    assert _on(y[y < height - DX], 0.5)  # and rows
    pts = np.round(np.c_[x, y] / DX * 2).astype(int)
    assert len(np.unique(pts, axis=0)) == len(x)  # no duplicates
    n_side = int(np.floor(height / DX - 0.5 + 1e-9)) + 1
    assert len(x) == 2 * (30 + 4) + 2 * 2 * n_side  # no gaps, corners full
    assert np.allclose(area, DX * DX)


def test_staggered_walls_have_no_duplicates_and_dx_spacing():
    x, y, _ = geometry.wall_points([[-0.3, 0.5], [-0.3, 0.0], [2.0, 0.0], [3.5, 0.1]], DX, 2, "staggered")
    pts = np.round(np.c_[x, y] / DX * 1000).astype(int)
    assert len(np.unique(pts, axis=0)) == len(x)
    bed = np.sort(x[(np.abs(y + 0.25 * DX) < 1e-9) & (x > 0) & (x < 1.9)])
    assert np.allclose(np.diff(bed), DX)
    assert _on(bed, 0.5)  # under the fluid's columns


def _still_tank(layout, height):
    return validate(
        {
            "name": "still",
            "particles": {"dx": DX, "h_over_dx": 1.3},
            "fluid": [{"kind": "still_water", "x": [0.0, 0.6], "level": 0.3}],
            "boundaries": {
                "layers": 2,
                "layout": layout,
                "walls": [{"kind": "tank", "x": [0.0, 0.6], "y": [0.0, height]}],
            },
            "physics": {"viscosity": {"kind": "laminar_sps", "nu0": 1e-6}, "xsph": {"epsilon": 0.0}},
            "time": {"t_end": 1.0},
            "output": {"every": 1.0, "enabled": False},
        }
    )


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


@pytest.mark.parametrize("layout, phase", [("lattice", 0.5), ("staggered", 0.5)])
def test_walls_off_the_lattice_are_put_on_it(layout, phase):
    """A bed that starts 15.5 dx left of the fluid (the solitary deck's, at h0/15) and a wall whose height
    is no whole number of dx: with the fluid's origin, the bed's first layer sits under the fluid's
    columns and the wall's beside its rows; without, the bed is half a dx off."""
    line = [[-0.31, 0.47], [-0.31, 0.0], [0.6, 0.0]]
    x, y, _ = geometry.wall_points(line, DX, 2, layout, origin=(0.0, 0.0))
    first = -0.5 * DX if layout == "lattice" else -0.25 * DX
    bed = (np.abs(y - first) < 1e-9) & (x > 0) & (x < 0.55)
    side = (np.abs(x + 0.31 + (0.5 if layout == "lattice" else 0.25) * DX) < 1e-9) & (y > 0) & (y < 0.45)
    assert bed.sum() >= 27 and side.sum() >= 22
    assert _on(x[bed], phase) and _on(y[side], phase)
    x0, y0, _ = geometry.wall_points(line, DX, 2, layout)
    bed0 = (np.abs(y0 - first) < 1e-9) & (x0 > 0) & (x0 < 0.55)
    assert _on(x0[bed0], phase + 0.5)  # half a dx off


@pytest.mark.slow
@pytest.mark.parametrize("layout, layers", [("staggered", 2), ("lattice", 3)])
def test_periodic_bed_tiles_the_period_and_still_water_stays_in_balance(layout, layers):
    """A bed across a periodic domain: each layer holds period/dx particles, dx apart across the seam too
    (a staggered odd layer reaches both ends of the polyline: x0 and x1 are one position, kept once), and
    still water over it feels the same force in every column, at the seam included."""
    lx = 40 * DX
    scene = build(
        validate(
            {
                "name": "periodic_bed",
                "particles": {"dx": DX, "h_over_dx": 1.3},
                "fluid": [{"kind": "still_water", "x": [0.0, lx], "level": 0.2}],
                "boundaries": {
                    "layers": layers,
                    "layout": layout,
                    "walls": [{"kind": "polyline", "points": [[0.0, 0.0], [lx, 0.0]]}],
                },
                "domain": {"x": [0.0, lx], "y": [-0.1, 0.4], "periodic_x": True},
                "physics": {"viscosity": {"kind": "laminar_sps", "nu0": 1e-6}, "xsph": {"epsilon": 0.0}},
                "time": {"t_end": 1.0},
                "output": {"every": 1.0, "enabled": False},
            }
        )
    )
    s = scene.state
    wall = s.kind == 1
    assert np.all((s.x[wall] >= 0.0) & (s.x[wall] < lx))
    for row in np.unique(np.round(s.y[wall] / DX, 6)):
        xs = np.sort(s.x[wall & (np.abs(s.y / DX - row) < 1e-6)])
        assert xs.size == 40
        gaps = np.diff(np.r_[xs, xs[0] + lx])
        assert np.allclose(gaps, DX, atol=1e-9 * DX)
    solver = Solver(scene)
    solver.prepare()
    solver._rates()
    s = solver.state
    fluid = s.kind == 0
    assert np.abs(s.ax[fluid]).max() < 1e-9 * 9.81
    for row in np.unique(np.round(s.y[fluid] / DX, 6)):
        ay = s.ay[fluid & (np.abs(s.y / DX - row) < 1e-6)]
        assert np.ptp(ay) < 1e-9 * 9.81  # every column alike


def _still(level, dx=DX):
    return validate(
        {
            "name": "fill",
            "particles": {"dx": dx, "h_over_dx": 1.3},
            "fluid": [{"kind": "still_water", "x": [0.0, 30 * dx], "level": level}],
            "boundaries": {
                "layers": 2,
                "layout": "lattice",
                "walls": [{"kind": "tank", "x": [0.0, 30 * dx], "y": [0.0, 30 * dx]}],
            },
            "gauges": [{"kind": "elevation", "name": "eta", "x": 15 * dx, "every": 0.1}],
            "time": {"t_end": 1.0},
            "output": {"every": 1.0, "enabled": False},
        }
    )


@pytest.mark.parametrize(
    "level, dx, rows", [(4.0, 4.0 / 15, 15), (4.0, 0.266667, 15), (0.3, DX, 15), (0.305, DX, 15), (0.315, DX, 16)]
)
def test_still_water_fills_the_whole_rows_nearest_its_level(level, dx, rows):
    """Still water fills the whole number of lattice rows nearest to its depth: dx given rounded (4 m at
    dx = 0.266667 m is 14.99998 rows) used to lose a row, 7 % of the flap deck's water at d/15. Where the
    rows miss the level by more than 1 % of dx the deck gets a warning naming fluid[0].level, and the
    hydrostatic pressure and the gauges' still-water level are those of the rows' surface."""
    from wcsph.driver.gauges import still_level

    scene = build(_still(level, dx))
    s = scene.state
    fluid = s.kind == 0
    ys = np.unique(np.round(s.y[fluid] / dx, 6))
    assert ys.size == rows and np.isclose(ys.max() + 0.5, rows)
    top = rows * dx
    off = abs(top - level) > 0.01 * dx
    assert [w for w in scene.warnings if w.startswith("fluid[0].level")] == ([] if not off else scene.warnings[:1])
    assert still_level(scene.deck) == pytest.approx(top, abs=1e-6 * dx)
    # the surface row's pressure is that of dx/2 of water above it, whatever the level said: the same
    # initial state as a deck whose level is the rows' surface
    exact = build(_still(top, dx)).state
    assert np.allclose(s.rho[fluid], exact.rho[exact.kind == 0], rtol=1e-12, atol=0.0)
    assert np.array_equal(s.rho, exact.rho) or not off
