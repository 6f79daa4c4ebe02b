"""Deck variants: ``[variants.NAME]`` overrides chosen with ``--variant NAME``, before any ``--set``."""
import pytest

from tests.conftest import DECKS
from tests.test_cli import wcsph
from wcsph.deck.load import load_deck, read_toml
from wcsph.errors import DeckError

SHIPPED = sorted(p for p in DECKS.glob("*.toml"))


def _deck(tmp_path):
    text = (DECKS / "dam_break_martin_moyce.toml").read_text()
    text = text.replace("[particles]", '[variants.coarse]\n"particles.dx" = 0.0057\n"physics.viscosity.alpha" = 0.5\n'
                                       '[variants.fine]\n"particles.dx" = 0.00057\n\n[particles]', 1)
    path = tmp_path / "deck.toml"
    path.write_text(text)
    return path


def test_a_variant_applies_its_overrides_and_set_wins(tmp_path):
    path = _deck(tmp_path)
    base = load_deck(path)
    coarse = load_deck(path, variant="coarse")
    assert coarse.particles.dx == 0.0057 and coarse.physics.viscosity.alpha == 0.5
    assert base.particles.dx == 0.00285
    both = load_deck(path, ["particles.dx=0.00475"], variant="coarse")
    assert both.particles.dx == 0.00475 and both.physics.viscosity.alpha == 0.5


def test_an_unknown_variant_names_the_ones_there(tmp_path):
    with pytest.raises(DeckError) as e:
        load_deck(_deck(tmp_path), variant="paperr")
    assert "coarse, fine, paper" in e.value.render()
    r = wcsph("check", str(_deck(tmp_path)), "--variant", "paperr")
    assert r.returncode == 2 and "coarse, fine, paper" in r.stderr and "Traceback" not in r.stderr


def test_check_shows_the_variant(tmp_path):
    r = wcsph("check", str(_deck(tmp_path)), "--variant", "coarse")
    assert r.returncode == 0, r.stderr
    assert "0.0057 m" in r.stdout


@pytest.mark.parametrize("deck", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_variant_is_a_valid_deck(deck):
    for name in read_toml(deck).get("variants", {}):
        load_deck(deck, variant=name)
