"""Still water that follows its bed (geometry.still_water_columns, ``fill = "bed"``): exact volume over a slope,
the lattice itself over a flat bed, no pair closer than dx/2 and dx/2 off a sloping bed."""

import numpy as np
import pytest

from wcsph.deck.load import validate
from wcsph.scene import geometry
from wcsph.scene.build import build


def _pairs_min(x, y):
    d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    np.fill_diagonal(d, np.inf)
    return d.min()


@pytest.mark.parametrize("slope", [1 / 34.7, 1 / 15, 1 / 3])
def test_bed_fill_holds_the_water_over_a_slope_exactly(slope):
    """A flat bed to x = 1, then a slope: the particles' areas add up to the water's cross-section (to the dry
    strip at the shoreline, under dx deep), where the lattice fill leaves voids over the slope; every particle
    is at least dx/2 from the bed and from every other particle."""
    dx, level = 0.02, 0.2
    shore = 1.0 + level / slope
    bed = [[-0.2, 0.0], [1.0, 0.0], [shore + 0.5, 0.5 * slope + level]]
    x, y, area = geometry.still_water_columns([0.0, shore], level, dx, 0.0, [np.array(bed)])
    exact = level * 1.0 + 0.5 * level * (shore - 1.0)
    dry = 0.5 * (1.5 * dx) * (1.5 * dx / slope)  # the shoreline strip shallower than ~dx
    assert exact - dry - 1e-9 <= area.sum() <= exact + 1e-9
    lattice_x, _ = geometry.still_water_points([0.0, shore], level, dx, 0.0, [np.array(bed)])
    assert lattice_x.size * dx * dx < area.sum() - 0.25 * dx * (shore - 1.0)  # the lattice misses a layer
    assert geometry.signed_distance(x, y, [np.array(bed)]).min() >= 0.5 * dx * (1 - 1e-6)
    assert _pairs_min(x, y) >= 0.5 * dx
    on_slope = x > 1.0 + dx
    top = np.array([y[x == xi].max() for xi in np.unique(x[on_slope])])
    spacing = np.array(
        [np.diff(np.sort(y[x == xi])).mean() if (x == xi).sum() > 1 else np.nan for xi in np.unique(x[on_slope])]
    )
    ok = np.isfinite(spacing)
    assert top[ok] + 0.5 * spacing[ok] == pytest.approx(level, abs=1e-12)  # the surface at the level


def test_bed_fill_is_the_lattice_over_a_flat_bed_to_the_last_bit():
    dx = 0.01
    walls = [geometry.tank_polyline([0.0, 1.0], [0.0, 0.5])]
    xa, ya = geometry.still_water_points([0.0, 1.0], 0.2, dx, 0.0, walls)
    xb, yb, ab = geometry.still_water_columns([0.0, 1.0], 0.2, dx, 0.0, walls)
    oa, ob = np.lexsort((ya, xa)), np.lexsort((yb, xb))
    assert np.array_equal(xa[oa], xb[ob]) and np.array_equal(ya[oa], yb[ob])
    assert np.all(ab == dx * dx)


def test_still_water_over_a_slope_starts_with_its_exact_mass():
    """Through the scene: the fluid's mass is rho0 times the wetted cross-section (hydrostatic densities
    included: sum m/rho is the area), for the default fill; the lattice fill's is short by the voids."""

    def deck(fill):
        return validate(
            {
                "name": "slope",
                "particles": {"dx": 0.02},
                "fluid": [{"kind": "still_water", "x": [0.0, 4.0], "level": 0.2, "fill": fill}],
                "boundaries": {
                    "layers": 3,
                    "walls": [{"kind": "polyline", "points": [[0.0, 0.4], [0.0, 0.0], [1.0, 0.0], [4.5, 0.35]]}],
                },
                "time": {"t_end": 0.1},
                "output": {"every": 0.1},
            }
        )

    exact = 0.2 * 1.0 + 0.5 * 0.2 * 2.0
    for fill, lo, hi in (("bed", 0.997, 1.0 + 1e-9), ("lattice", 0.9, 0.985)):
        s = build(deck(fill)).state
        fl = s.kind == 0
        assert lo * exact <= np.sum(s.m[fl] / s.rho[fl]) <= hi * exact
