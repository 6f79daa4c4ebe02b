"""delta-SPH density diffusion in a run: still water under gravity, with no periodic filter.

The kernel itself is checked against its NumPy twin in ``test_physics_twins.py``.  Here the whole
solver holds a tank of still water for 3 s: with Fourtakas et al.'s (2019) hydrostatic correction the
pressure at mid-depth stays hydrostatic; with Molteni & Colagrossi's (2009) plain term, whose
one-sided sums at the free surface and the walls pull the hydrostatic density gradient down, it
falls (measured 0.93 of rho g z at dx = 2 cm; Fourtakas 1.006, MLS every 60 steps 1.006).
"""

import numpy as np
import pytest

from wcsph.deck.load import validate
from wcsph.driver.progress import Reporter
from wcsph.driver.simulation import run
from wcsph.scene.build import build
from wcsph.tools.reference import read_csv

DEPTH, PROBE_Y, T_END = 0.2, 0.08, 3.0


def _still_tank(tmp_path, diffusion, gradient="lagged"):
    data = {
        "name": "still",
        "particles": {"dx": 0.02, "h_over_dx": 1.3},
        "fluid": [{"kind": "still_water", "x": [0.0, 0.6], "level": DEPTH}],
        "boundaries": {
            "layers": 2,
            "layout": "staggered",
            "walls": [{"kind": "polyline", "points": [[0.0, 0.4], [0.0, 0.0], [0.6, 0.0], [0.6, 0.4]]}],
        },
        "physics": {
            "viscosity": {"kind": "laminar_sps", "nu0": 1e-6},
            "density_filter": {"kind": "none"},
            "density_diffusion": {"kind": diffusion, "gradient": gradient},
        },
        "time": {"t_end": T_END, "cfl": 0.2},
        "output": {"every": 1.0, "enabled": False},
        "gauges": [{"kind": "probe", "name": "mid", "x": 0.3, "y": PROBE_Y, "every": 0.01}],
    }
    deck = validate(data)
    info = run(build(deck, tmp_path), tmp_path, Reporter("quiet"))
    assert info["status"] == "done" and info["health"]["class"] == "stable"
    _, g = read_csv(tmp_path / "mid.csv")
    late = g["t"] > T_END - 0.5
    return np.mean(g["p"][late]) / (1000.0 * 9.81 * (DEPTH - PROBE_Y))


@pytest.mark.slow
@pytest.mark.parametrize(
    "diffusion,gradient,lo,hi",
    [
        ("fourtakas", "lagged", 0.98, 1.02),
        ("antuono", "lagged", 0.98, 1.02),
        ("antuono", "exact", 0.98, 1.02),
        ("molteni", "lagged", 0.0, 0.97),
    ],
)
def test_still_water_pressure_with_density_diffusion(tmp_path, diffusion, gradient, lo, hi):
    assert lo < _still_tank(tmp_path, diffusion, gradient) < hi
