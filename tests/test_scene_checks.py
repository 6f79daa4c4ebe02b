"""Scenes that cannot lie (issue 23): the particle set `run` builds is what the deck says, or it is refused.

Geometry (overlaps, fluid in or against walls), the wet-bed deck, the stacked hydrostatic start, gauges
where the user put them, bounded schedules, physical ranges, gauges by name, inline-table overrides.
"""

import copy
import glob
import math

import numpy as np
import pytest

from tests.conftest import DECKS
from wcsph.deck.load import load_deck, read_toml, validate
from wcsph.errors import DeckError
from wcsph.scene.build import build
from wcsph.scene.geometry_checks import close_pairs, solid_side

WET = DECKS / "dam_break_wet_bed.toml"
MM = DECKS / "dam_break_martin_moyce.toml"


def _closest(x, y, r, bx=None, by=None):
    """Smallest distance below r between two points of (x, y), or between them and (bx, by); inf if none.
    The test's own sweep over x-sorted points (not the checker's cell search)."""
    if bx is None:
        px, py, tag = x, y, np.zeros(x.size, bool)
    else:
        px, py, tag = np.r_[x, bx], np.r_[y, by], np.r_[np.zeros(x.size, bool), np.ones(bx.size, bool)]
    o = np.argsort(px, kind="stable")
    px, py, tag = px[o], py[o], tag[o]
    best, k = np.inf, 1
    while k < px.size:
        gap = px[k:] - px[:-k]
        near = gap < r
        if not near.any():
            break
        pair = near if bx is None else near & (tag[k:] != tag[:-k])
        if pair.any():
            d = np.hypot(gap[pair], py[k:][pair] - py[:-k][pair])
            best = min(best, float(d.min()))
        k += 1
    return best if best < r else np.inf


def _clean(s, dx):
    """No fluid pair and no fluid-wall pair closer than dx/2."""
    f = s.kind == 0
    return (
        _closest(s.x[f], s.y[f], 0.5 * dx) == np.inf and _closest(s.x[f], s.y[f], 0.5 * dx, s.x[~f], s.y[~f]) == np.inf
    )


# --- the wet-bed deck ------------------------------------------------------------------------------------
def test_wet_bed_deck_has_no_coincident_particles_and_the_wetted_mass():
    deck = load_deck(WET)
    s = build(deck, DECKS).state
    dx, f = deck.particles.dx, s.kind == 0
    assert _clean(s, dx)  # no pair closer than dx/2
    assert _closest(s.x[f], s.y[f], 1.01 * dx) == pytest.approx(dx)  # a lattice of dx
    still, column = deck.fluid
    area = (still.x[1] - still.x[0]) * still.level + (column.x[1] - column.x[0]) * (column.y[1] - column.y[0])
    assert abs(s.m[f].sum() / (deck.particles.rho0 * area) - 1) < 0.005
    assert f.sum() == round(area / dx**2)  # every lattice cell once


def test_wet_bed_still_water_under_the_column_carries_its_weight():
    deck = load_deck(WET)
    sc = build(deck, DECKS)
    s, d = sc.state, sc.derived
    f = s.kind == 0
    bottom = f & (s.y < deck.particles.dx)
    under, away = bottom & (s.x < 0.4), bottom & (s.x > 1.0)
    p = lambda rho: d.B * ((rho / d.rho0) ** d.gamma - 1)  # noqa: E731
    y = 0.5 * deck.particles.dx
    assert p(s.rho[under]) == pytest.approx(d.rho0 * d.g * (0.3 - y), rel=1e-9)
    assert p(s.rho[away]) == pytest.approx(d.rho0 * d.g * (0.03 - y), rel=1e-9)


def test_a_block_in_still_water_is_refused_with_both_regions_and_the_area():
    data = read_toml(WET)
    data["fluid"][1]["y"] = [0.0, 0.3]
    with pytest.raises(DeckError) as e:
        build(validate(data), DECKS)
    msg = e.value.render()
    assert msg.startswith("fluid[0]") and "overlaps fluid[1] over 0.0135 m^2" in msg, msg


def test_two_identical_blocks_are_refused():
    data = read_toml(MM)
    data["fluid"].append(copy.deepcopy(data["fluid"][0]))
    with pytest.raises(DeckError) as e:
        build(validate(data))
    assert "fluid[0]" in e.value.render() and "overlaps fluid[1] over 0.006498 m^2" in e.value.render()


def test_blocks_that_touch_are_accepted_and_stacked():
    data = read_toml(MM)
    data["fluid"] = [
        {"kind": "block", "x": [0.0, 0.057], "y": [0.0, 0.057]},
        {"kind": "block", "x": [0.0, 0.057], "y": [0.057, 0.114]},
    ]
    one = build(load_deck(MM)).state
    two = build(validate(data)).state
    f1, f2 = one.kind == 0, two.kind == 0
    order1 = np.lexsort((one.x[f1], one.y[f1]))
    order2 = np.lexsort((two.x[f2], two.y[f2]))
    assert np.allclose(one.x[f1][order1], two.x[f2][order2]) and np.allclose(one.y[f1][order1], two.y[f2][order2])
    assert np.allclose(one.rho[f1][order1], two.rho[f2][order2], rtol=1e-12)  # one column, two blocks


def test_a_polyline_through_the_water_is_refused_naming_the_wall_and_the_point():
    data = read_toml(MM)
    data["boundaries"]["walls"].append({"kind": "polyline", "points": [[0.03, 0.0], [0.03, 0.171]]})
    with pytest.raises(DeckError) as e:
        build(validate(data))
    msg = e.value.render()
    assert msg.startswith("fluid[0] = [") and "solid side of boundaries.walls[1]" in msg, msg


def test_water_inside_a_solid_obstacle_is_refused():
    data = read_toml(MM)  # a box obstacle walked clockwise: the fluid is outside it, the block covers it
    box = [[0.01, 0.0], [0.01, 0.03], [0.03, 0.03], [0.03, 0.0], [0.01, 0.0]]
    data["boundaries"]["walls"].append({"kind": "polyline", "points": box})
    with pytest.raises(DeckError) as e:
        build(validate(data))
    assert "solid side of boundaries.walls[1]" in e.value.render()


def test_fluid_within_half_dx_of_a_wall_particle_is_refused():
    data = read_toml(MM)
    x = 0.057 - 0.3 * 0.00285  # on the fluid side of the line, 0.2 dx from it: 0.45 dx from its first layer
    data["boundaries"]["walls"].append({"kind": "polyline", "points": [[x, 0.02], [x, 0.1]]})
    with pytest.raises(DeckError) as e:
        build(validate(data))
    msg = e.value.render()
    assert "from a particle of boundaries.walls[1]" in msg and "at least dx/2" in msg, msg


def test_solid_side_is_not_fooled_by_a_convex_corner():
    box = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]])  # clockwise: fluid outside
    x = np.array([0.5, 1.1, -0.1, 1.1, 0.99])
    y = np.array([0.5, 1.1, -0.1, 0.5, 0.99])
    inside, _ = solid_side(x, y, [box], 0.0)
    assert inside.tolist() == [True, False, False, False, True]


def test_the_tests_own_sweep_sees_a_coincident_pair():
    x, y = np.array([0.0, 1.0, 1.0 + 1e-4, 3.0]), np.array([0.0, 1.0, 1.0, 0.0])
    assert _closest(x, y, 0.5) == pytest.approx(1e-4) and _closest(x[[0, 1, 3]], y[[0, 1, 3]], 0.5) == np.inf
    assert _closest(x[:1], y[:1], 0.5, x[1:], y[1:]) == np.inf and _closest(x[:2], y[:2], 0.5, x[2:], y[2:]) < 1e-3


def test_close_pairs_finds_what_brute_force_finds():
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0, 1, 400), rng.uniform(0, 1, 400)
    r = 0.01
    d = np.hypot(x[:, None] - x, y[:, None] - y)
    want = sorted((i, j) for i, j in zip(*np.nonzero(d < r)) if i < j)
    assert close_pairs(x, y, x, y, r, same=True, limit=10**6) == want and want


@pytest.mark.parametrize("path", sorted(glob.glob(str(DECKS / "*.toml"))), ids=lambda p: p.split("/")[-1])
def test_every_shipped_deck_and_variant_has_no_coincident_or_wall_embedded_fluid(path):
    from wcsph.deck.load import variant_decks

    for deck in [load_deck(path), *variant_decks(path).values()]:
        assert _clean(build(deck, DECKS).state, deck.particles.dx * (1 - 1e-6)), deck.name


# --- gauges where the user put them ----------------------------------------------------------------------
def _gauge(data, **g):
    data["gauges"].append(dict({"every": 0.01}, **g))
    return data


@pytest.mark.parametrize(
    "gauge,key,fragment",
    [
        ({"kind": "probe", "name": "p", "x": 5.0, "y": 5.0}, "gauges[1]", "a probe must lie inside the domain"),
        ({"kind": "elevation", "name": "e", "x": -3.0, "level": 0.05}, "gauges[1].x", "inside the domain"),
        ({"kind": "probe", "name": "p", "x": -0.01, "y": 0.05}, "gauges[1]", "behind boundaries.walls[0]"),
        ({"kind": "runup", "x_from": 9.0, "level": 0.05}, "gauges[1].x_from", "inside the domain"),
        ({"kind": "crest", "x": [2.0, 3.0], "level": 0.05}, "gauges[1].x", "overlap the domain"),
    ],
)
def test_gauges_outside_the_domain_or_in_a_wall_are_refused(gauge, key, fragment):
    with pytest.raises(DeckError) as e:
        build(validate(_gauge(read_toml(MM), **gauge)))
    assert e.value.render().startswith(key) and fragment in e.value.render(), e.value.render()


def test_a_probe_is_sampled_where_it_is_put_with_its_support(tmp_path):
    from wcsph.driver.gauges import make_gauges

    data = _gauge(read_toml(MM), kind="probe", name="wall", x=0.0, y=0.01)  # on the left wall's face
    _gauge(data, kind="probe", name="inside", x=0.02, y=0.03)
    _gauge(data, kind="probe", name="dry", x=0.2, y=0.15)
    deck = validate(data)
    sc = build(deck)
    assert not any("moved" in w for w in sc.warnings)
    s = sc.state
    s.p = sc.derived.B * ((s.rho / sc.derived.rho0) ** 7 - 1)
    gauges = {g.gauge.name: g for g in make_gauges(deck, sc.derived, tmp_path)}
    rows = {}
    for name in ("wall", "inside", "dry"):
        gauges[name].write(0.0, s)
        gauges[name].close()
        lines = (tmp_path / f"{name}.csv").read_text().splitlines()
        assert lines[2] == "t,p,u,v,support" and "support = kernel sum" in lines[0]
        assert f"within the kernel's support 2h = {2 * sc.derived.h:.6g} m" in lines[0]
        rows[name] = [float(v) for v in lines[-1].split(",")]
    assert gauges["wall"].gauge.x == 0.0 and gauges["wall"].gauge.y == 0.01  # not moved
    assert 0.3 < rows["wall"][4] < 0.7 and rows["wall"][1] > 0  # half a kernel of fluid, pressure
    assert 0.9 < rows["inside"][4] < 1.1
    assert math.isnan(rows["dry"][1]) and rows["dry"][4] == 0.0


# --- bounded work and physical ranges ---------------------------------------------------------------------
@pytest.mark.parametrize(
    "sets,key,fragment",
    [
        (["gauges[0].every=1e-300"], "gauges[0].every", "a tenth of the first time step"),
        (["output.every=1e-12"], "output.every", "a tenth of the first time step"),
        (["time.t_end=100.0", "output.every=5e-4"], "output.every", "at most 100,000"),
        (["time.t_end=1000.0", "output.every=1.0", "gauges[0].every=5e-5"], "gauges[0].every", "at most 10,000,000"),
        (["physics.eos.v_max=0.01"], "physics.eos.v_max", "below the fall speed"),
        (["physics.eos.v_max=1e-300"], "physics.eos.v_max", "must be finite and positive"),
        (["physics.eos.v_max=1e300"], "physics.eos.v_max", "B = inf"),
        (["particles.rho0=1e300"], "particles.rho0", "must lie in [1, 100000]"),
        (["physics.gravity=[0.0, -1e6]"], "physics.gravity", "must be at most 10000"),
    ],
)
def test_unbounded_or_unphysical_set_ups_are_refused_before_allocation(sets, key, fragment, monkeypatch):
    import wcsph.scene.build as scene

    monkeypatch.setattr(scene.geometry, "block_points", lambda *a: pytest.fail("particles were made"))
    with pytest.raises(DeckError) as e:
        build(load_deck(MM, sets))
    assert any(line.startswith(key) for line in e.value.render().splitlines()) and fragment in e.value.render(), (
        e.value.render()
    )


@pytest.mark.parametrize(
    "sets,fragment",
    [
        (["physics.eos.v_max=0.5"], "physics.eos.v_max = 0.5: c0 = 5 m/s is below 10 sqrt(g H)"),
        (["particles.rho0=13.0"], "particles.rho0 = 13 kg/m^3 is not a liquid's density"),
        (["gauges[0].every=2e-5"], "is below the first time step"),
    ],
)
def test_doubtful_set_ups_warn_naming_the_key(sets, fragment):
    assert any(fragment in w for w in build(load_deck(MM, sets)).warnings)


@pytest.mark.parametrize(
    "deck,sets,key",
    [
        ("flap_waves.toml", ["wavemaker.period=1e300"], "wavemaker.period"),
        ("flap_waves.toml", ["wavemaker.depth=1e300"], "wavemaker.depth"),
        ("flap_waves.toml", ["wavemaker.height=1e300"], "wavemaker.height"),
        ("solitary_piston.toml", ["wavemaker.height=1e300"], "wavemaker.height"),
        ("solitary_piston.toml", ["wavemaker.depth=1e300"], "wavemaker.depth"),
    ],
)
def test_wavemaker_extremes_end_with_a_deck_error_naming_the_key(deck, sets, key):
    with pytest.raises(DeckError) as e:
        build(load_deck(DECKS / deck, sets), DECKS)
    assert e.value.render().startswith(key), e.value.render()


# --- overrides -----------------------------------------------------------------------------------------------
def test_gauges_are_addressable_by_name():
    data = _gauge(read_toml(MM), kind="probe", name="P1_z3", x=0.02, y=0.02)
    deck = validate(data, ["gauges.P1_z3.x=0.03", "gauges.surge_front.every=0.002"])
    assert deck.gauges[1].x == 0.03 and deck.gauges[0].every == 0.002
    with pytest.raises(DeckError) as e:
        validate(copy.deepcopy(data), ["gauges.P9.x=1.5"])
    assert "gauges.P9.x" in e.value.render() and "its names: surge_front, P1_z3" in e.value.render()


def test_an_inline_table_sets_its_keys_and_keeps_the_others():
    base = load_deck(MM)
    deck = load_deck(MM, ["physics={viscosity={alpha=0.1}}"])
    assert deck.physics.viscosity.alpha == 0.1 and deck.physics.viscosity.eta2 == base.physics.viscosity.eta2
    assert deck.physics.xsph == base.physics.xsph and deck.physics.density_filter == base.physics.density_filter
    assert deck.physics.eos == base.physics.eos
    switched = load_deck(MM, ['physics.viscosity={kind = "none"}'])  # a new kind: the table is replaced
    assert switched.physics.viscosity.kind == "none"


def test_a_missing_kind_lists_the_kinds():
    data = read_toml(MM)
    data["fluid"][0] = {}
    with pytest.raises(DeckError) as e:
        validate(data)
    assert "fluid[0].kind = (missing): kind must be one of 'block', 'still_water'" in e.value.render()


def test_a_utf8_bom_is_read_as_the_deck(tmp_path):
    p = tmp_path / "bom.toml"
    p.write_bytes(b"\xef\xbb\xbf" + MM.read_bytes())
    assert load_deck(p) == load_deck(MM)
