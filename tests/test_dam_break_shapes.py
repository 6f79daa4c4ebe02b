"""Robust defaults (issue 23): dam breaks of other column shapes in other tanks, the shipped dam-break deck with
only its geometry and dx changed (coarse), run to their end: stable, nothing through a wall, no fluid packed
into the bed-wall corners, and the surge front reaching the far wall's line."""

import numpy as np
import pytest

from tests.conftest import DECKS
from wcsph.deck.load import load_deck
from wcsph.driver.progress import Reporter
from wcsph.driver.simulation import run
from wcsph.scene.build import build
from wcsph.tools.reference import read_csv


@pytest.mark.slow
@pytest.mark.parametrize(
    "column,tank,dx,t_end",
    [
        ((0.6, 0.3), 1.61, 0.015, 1.2),  # the SPHERIC / Lobovsky laboratory dam break
        ((0.1, 0.4), 0.8, 0.01, 1.0),  # a tall column
        ((0.5, 0.1), 1.5, 0.01, 1.5),  # a wide, shallow one
    ],
)
def test_a_dam_break_of_another_shape_runs_to_its_end(tmp_path, column, tank, dx, t_end):
    (a, H) = column
    sets = [
        f"particles.dx={dx}",
        f"fluid[0].x=[0.0, {a}]",
        f"fluid[0].y=[0.0, {H}]",
        f"boundaries.walls[0].x=[0.0, {tank}]",
        f"boundaries.walls[0].y=[0.0, {1.5 * H}]",
        f"time.t_end={t_end}",
        f"output.every={t_end / 4}",
    ]
    deck = load_deck(DECKS / "dam_break_martin_moyce.toml", sets)
    info = run(build(deck), tmp_path, Reporter("quiet"))
    assert info["status"] == "done", info.get("status")
    assert info["health"]["leaked_max"] == 0
    _, front = read_csv(tmp_path / "surge_front.csv")
    x_front = [v for k, v in front.items() if k != "t"][0]
    assert np.nanmax(x_front) == pytest.approx(tank, abs=1e-9)  # the front reaches the far wall's line
    import meshio

    last = sorted(tmp_path.glob("particles_*.vtu"))[-1]
    m = meshio.read(last)
    fl = m.point_data["kind"] == 0
    x, y = m.points[fl, 0], m.points[fl, 1]
    for cx in (0.0, tank):  # the bed-wall corners
        assert np.hypot(x - cx, y).min() >= 0.45 * dx
