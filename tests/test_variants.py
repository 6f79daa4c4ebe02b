"""Deck variants: ``[variants.NAME]`` overrides chosen with ``--variant NAME``, before any ``--set``."""

import pytest

from tests.cli_call import wcsph
from tests.conftest import DECKS
from wcsph.deck.load import load_deck, read_toml
from wcsph.errors import DeckError

SHIPPED = sorted(p for p in DECKS.glob("*.toml"))


def _deck(tmp_path):
    text = (DECKS / "dam_break_martin_moyce.toml").read_text()
    text = text.replace(
        "[particles]",
        '[variants.coarse]\n"particles.dx" = 0.0057\n"physics.viscosity.alpha" = 0.5\n'
        '[variants.fine]\n"particles.dx" = 0.00057\n\n[particles]',
        1,
    )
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


def _leaves(value, prefix):
    """{key.path: value} of every leaf under ``prefix`` (an inline table sets the keys it names)."""
    if isinstance(value, dict):
        return {k: v for key, sub in value.items() for k, v in _leaves(sub, f"{prefix}.{key}").items()}
    return {prefix: value}


def _at(data, path):
    for part in path.split("."):
        data = data[part]
    return data


VARIANTS = [(deck, name) for deck in SHIPPED for name in read_toml(deck).get("variants", {})]


@pytest.mark.parametrize("deck,name", VARIANTS, ids=[f"{d.stem}-{n}" for d, n in VARIANTS])
def test_every_shipped_variant_sets_its_keys_and_nothing_else(deck, name):
    """The resolved deck of ``--variant NAME`` holds each value the variant sets, each of them a change from the
    shipped deck, and every other key as shipped; h follows the variant's dx."""
    from wcsph.scene.build import derive, resolved

    table = read_toml(deck)["variants"][name]
    base, var = load_deck(deck), load_deck(deck, variant=name)
    got = resolved(var, derive(var, deck.parent))
    was = resolved(base, derive(base, deck.parent))
    sets = {k: v for key, value in table.items() for k, v in _leaves(value, key).items()}
    assert sets
    for key, value in sets.items():
        assert _at(got, key) == value, (key, _at(got, key), value)
    assert any(_at(was, key) != value for key, value in sets.items()), "the variant changes nothing"
    new, old = _leaves(got, "deck"), _leaves(was, "deck")
    changed = {k for k in set(new) | set(old) if not k.startswith("deck.derived.") and new.get(k) != old.get(k)}
    assert all(k.startswith(tuple(f"deck.{key}" for key in table)) for k in changed), sorted(changed)
    assert got["derived"]["h"] == pytest.approx(got["particles"]["h_over_dx"] * got["particles"]["dx"])
