"""Deck schema: shipped decks load, bad input is named precisely, resolved decks round-trip."""

import json

import pytest
import tomli_w

from tests.conftest import DECKS, ROOT
from wcsph.deck.load import load_deck, parse_value, validate
from wcsph.deck.model import Deck
from wcsph.errors import DeckError
from wcsph.scene.build import build, derive, resolved


def _msg(data, sets=()):
    with pytest.raises(DeckError) as e:
        deck = validate(data, sets)
        build(deck)
    return e.value.render()


@pytest.mark.parametrize("path", sorted(DECKS.glob("*.toml")), ids=lambda p: p.name)
def test_shipped_decks_validate_and_build(path):
    deck = load_deck(path)
    coarse = load_deck(path, [f"particles.dx={4 * deck.particles.dx!r}"])
    scene = build(coarse, path.parent)
    assert scene.derived.n_fluid > 0 and scene.derived.n_boundary > 0
    assert scene.warnings == [] or all("coef" not in w for w in scene.warnings)


def test_misspelt_key_suggests_the_right_one(dam_data):
    dam_data["particles"]["h_ovr_dx"] = 1.3
    msg = _msg(dam_data)
    assert "particles.h_ovr_dx" in msg and "did you mean 'h_over_dx'" in msg


def test_misspelt_key_inside_a_list_of_tagged_tables(dam_data):
    dam_data["boundaries"]["walls"][0]["heigth"] = 0.2
    msg = _msg(dam_data)
    assert "boundaries.walls[0].heigth" in msg and "allowed here: kind, x, y" in msg


@pytest.mark.parametrize(
    "override,key,fragment",
    [
        ("particles.dx=-0.01", "particles.dx", "greater than or equal to 0.000001"),
        ("particles.dx=nan", "particles.dx", "finite"),
        ("particles.dx=inf", "particles.dx", "finite"),
        ('particles.dx="small"', "particles.dx", "valid number"),
        ("particles.h_over_dx=3.0", "particles.h_over_dx", "less than or equal to 2.5"),
        ('physics.kernel.kind="gauss"', "physics.kernel.kind", "'cubic_spline' or 'wendland_c2'"),
        ('physics.viscosity.kind="laminar"', "physics.viscosity.kind", "'artificial'"),
        ('physics.density_filter.kind="mls2"', "physics.density_filter.kind", "'mls'"),
        ("physics.density_filter.every=0", "physics.density_filter.every", "greater than or equal to 1"),
        ("physics.density_filter.every=2.5", "physics.density_filter.every", "valid integer"),
        ("boundaries.layers=true", "boundaries.layers", "valid integer"),
        ("output.every=1.0", "output.every", "<= time.t_end"),
        ("time.cfl=0", "time.cfl", "greater than or equal to 0.001"),
        ("fluid[0].x=[0.0, 0.3]", "fluid[0]", "inside a tank"),
        ("fluid[0].y=[0.0]", "fluid[0].y", "at least 2"),
        ("checks.rho_band=[1.1, 1.2]", "checks.rho_band", "lo < 1 < hi"),
        ("physics.eos.coef=0.5", "physics.eos.coef", "c0 must exceed v_max"),
        ("fluid[3].x=[0.0, 1.0]", "fluid[3].x", "index 3 does not exist"),
        ("particles.dx=2e-6", "particles.dx", "GiB"),
    ],
)
def test_bad_values_name_key_value_and_rule(dam_data, override, key, fragment):
    msg = _msg(dam_data, [override])
    assert msg.startswith(key) or f"\n{key}" in msg, msg
    assert fragment in msg, msg


def test_missing_required_table(dam_data):
    del dam_data["time"]
    assert "time = (missing): required key is missing" in _msg(dam_data)


def test_override_parsing():
    assert parse_value("0.5") == 0.5 and parse_value("true") is True and parse_value("[1, 2]") == [1, 2]
    assert parse_value("mls") == "mls" and parse_value('"mls"') == "mls"
    assert parse_value("__import__('os')") == "__import__('os')"  # never evaluated


def test_override_sets_nested_values(dam_data):
    deck = validate(dam_data, ["physics.density_filter.kind=shepard", "fluid[0].x=[0.0, 0.05]", "time.cfl=0.1"])
    assert deck.physics.density_filter.kind == "shepard" and deck.fluid[0].x == [0.0, 0.05] and deck.time.cfl == 0.1


def test_resolved_deck_round_trips(dam_data):
    deck = validate(dam_data)
    text = tomli_w.dumps(resolved(deck, derive(deck)))
    again = validate(__import__("tomllib").loads(text))
    assert again.model_dump(exclude={"derived"}) == deck.model_dump(exclude={"derived"})
    assert again.derived["c0"] == pytest.approx(derive(deck).c0)


def test_derived_constants_follow_the_paper(dam_data):
    from wcsph.deck.load import variant_overrides

    d = derive(validate(dam_data, variant_overrides(dam_data, "paper")))
    assert d.h == pytest.approx(1.3 * 0.00114)
    assert d.v_max == pytest.approx((9.81 * 0.114) ** 0.5)
    assert d.c0 == pytest.approx(10 * d.v_max)
    assert d.B == pytest.approx(d.c0**2 * 1000 / 7)
    assert d.eta2 == pytest.approx(0.01 * d.h**2)


def test_shipped_json_schema_is_current():
    shipped = json.loads((ROOT / "wcsph" / "deck" / "schema" / "deck.schema.json").read_text())
    assert shipped == Deck.model_json_schema(), "run `make schema` and commit the result"
