"""Damping zones (physics/damping.py): the kernel against its NumPy twin, the deck's checks, and a
surge that runs into a zone losing its run-up on the far wall."""

import numpy as np
import pytest

from tests.conftest import DECKS
from wcsph.deck.load import load_deck
from wcsph.engine.physics.damping import damp
from wcsph.errors import DeckError


def _twin(x, u, v, kind, start, end, rate, dt):
    s = np.clip((x - start) / (end - start), 0.0, 1.0)
    f = np.where(kind == 0, np.exp(-rate * s * s * dt), 1.0)
    return u * f, v * f


@pytest.mark.parametrize("start, end", [(0.2, 0.8), (0.8, 0.2)])
def test_damp_matches_its_twin_in_both_directions(start, end):
    rng = np.random.default_rng(3)
    n = 2000
    x = rng.uniform(-0.2, 1.2, n)
    u, v = rng.normal(size=n), rng.normal(size=n)
    kind = rng.choice(np.array([0, 0, 0, 1, 2], np.int8), n)
    u0 = u.copy()
    want_u, want_v = _twin(x, u, v, kind, start, end, 7.0, 0.01)
    damp(x, u, v, kind, start, end, 7.0, 0.01)
    assert np.allclose(u, want_u, rtol=1e-14, atol=0) and np.allclose(v, want_v, rtol=1e-14, atol=0)
    before = (x - start) * (end - start) <= 0  # before the start, and walls: untouched, bit for bit
    assert np.array_equal(u[before | (kind != 0)], u0[before | (kind != 0)])
    beyond = ((x - start) / (end - start) >= 1.0) & (kind == 0)  # beyond the end: the full rate
    assert beyond.sum() > 100 and np.allclose(u[beyond] / u0[beyond], np.exp(-7.0 * 0.01), rtol=1e-14)


def test_a_zone_of_no_width_is_refused_with_its_key():
    with pytest.raises(DeckError) as e:
        load_deck(DECKS / "dam_break_martin_moyce.toml", ["damping=[{x = [0.1, 0.1], rate = 5.0}]"])
    assert "damping" in str(e.value) and "start != end" in str(e.value)


@pytest.mark.slow
def test_a_surge_running_into_a_zone_loses_its_run_up_on_the_far_wall(tmp_path):
    """The dam break of case 1 at a/12: the front reaches the far wall at x = 4a and climbs it. A zone
    over the far half of the tank (rate 50/s at the wall) takes the surge's momentum: the run-up is
    lower, and the fluid in the zone's far end moves slower than without it."""
    from wcsph.engine.solver import Solver
    from wcsph.scene.build import build

    def run(sets):
        deck = load_deck(
            DECKS / "dam_break_martin_moyce.toml",
            ["particles.dx=0.00475", "output.enabled=false", "time.t_end=0.4", *sets],
        )
        solver = Solver(build(deck, tmp_path))
        solver.prepare()
        top, speed = 0.0, 0.0
        while solver.t < 0.4:
            solver.step()
            s = solver.state
            wall = (s.kind == 0) & (s.x > 0.228 - 0.02)
            if wall.any():
                top = max(top, float(s.y[wall].max()))
                speed = max(speed, float(np.hypot(s.u[wall], s.v[wall]).max()))
        return top, speed

    top0, speed0 = run([])
    top1, speed1 = run(["damping=[{x = [0.114, 0.228], rate = 50.0}]"])
    assert top0 > 0.08  # without: the surge climbs the wall (to 0.109 m)
    assert top1 < 0.5 * top0 and speed1 < 0.5 * speed0
