"""A second hostile corpus (issue 23): geometry overlaps, gauges outside, tiny intervals, extreme physics,
overrides; each named, with its exit code and message.  Beside the first corpus (test_hostile_decks.py).

Hypothesis then moves blocks, walls and gauges at random: every deck either builds with no two fluid
particles closer than dx/2 and none within dx/2 of a wall particle, and runs its first steps, or raises a
DeckError naming a key.
"""

import copy
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.cli_call import wcsph
from tests.conftest import DECKS
from tests.test_scene_checks import _clean
from wcsph.deck.load import load_deck, read_toml, validate
from wcsph.errors import DeckError
from wcsph.scene.build import build

BASES = {
    k: read_toml(DECKS / f)
    for k, f in (
        ("mm", "dam_break_martin_moyce.toml"),
        ("wet", "dam_break_wet_bed.toml"),
        ("flap", "flap_waves.toml"),
        ("piston", "solitary_piston.toml"),
    )
}
BOX = [[0.01, 0.0], [0.01, 0.03], [0.03, 0.03], [0.03, 0.0], [0.01, 0.0]]  # walked clockwise: solid inside
DRY_BOX = [[0.15, 0.0], [0.15, 0.03], [0.2, 0.03], [0.2, 0.0], [0.15, 0.0]]


def at(path, value):
    def f(d):
        node, keys = d, path.split(".")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        last = keys[-1]
        if isinstance(node, list):
            if int(last) == len(node):
                node.append(value)
            else:
                node[int(last)] = value
        else:
            node[last] = value

    return f


def gauge(**g):
    return at("gauges.1", dict({"every": 0.01}, **g))


def wall(points):
    return at("boundaries.walls.1", {"kind": "polyline", "points": points})


def sets(*items):
    return list(items)


def _block(x, y):
    return {"kind": "block", "x": x, "y": y}


# (name, base, mutation or --set list, exit code, key the message starts a line with, fragment)
CORPUS = [
    (
        "two identical blocks",
        "mm",
        at("fluid.1", _block([0.0, 0.057], [0.0, 0.114])),
        2,
        "fluid[0]",
        "overlaps fluid[1] over 0.006498 m^2",
    ),
    ("block sunk into still water", "wet", at("fluid.1.y", [0.0, 0.3]), 2, "fluid[0]", "overlaps fluid[1]"),
    ("block half a row into still water", "wet", at("fluid.1.y", [0.015, 0.3]), 2, "fluid[0]", "overlaps fluid[1]"),
    (
        "two still waters overlapping",
        "wet",
        at("fluid.2", {"kind": "still_water", "x": [1.0, 1.5], "level": 0.03}),
        2,
        "fluid[0]",
        "overlaps fluid[2]",
    ),
    (
        "blocks overlapping in a corner",
        "mm",
        at("fluid.1", _block([0.03, 0.1], [0.05, 0.15])),
        2,
        "fluid[0]",
        "overlaps fluid[1] over 0.001728 m^2",
    ),
    (
        "polyline wall through the water",
        "mm",
        wall([[0.03, 0.0], [0.03, 0.171]]),
        2,
        "fluid[0]",
        "solid side of boundaries.walls[1]",
    ),
    ("water inside a solid obstacle", "mm", wall(BOX), 2, "fluid[0]", "solid side of boundaries.walls[1]"),
    (
        "wall within dx/2 of the water",
        "mm",
        wall([[0.057 - 0.3 * 0.00285, 0.02], [0.057 - 0.3 * 0.00285, 0.1]]),
        2,
        "fluid[0]",
        "from a particle of boundaries.walls[1]",
    ),
    (
        "wall that turns back on itself",
        "mm",
        wall([[0.15, 0.0], [0.15, 0.05], [0.15, 0.01]]),
        2,
        "boundaries.walls[1].points",
        "turns back by 180.0 deg at point 1",
    ),
    ("block below the tank floor", "mm", at("fluid.0.y", [-0.05, 0.05]), 2, "fluid[0]", "must lie inside a tank"),
    (
        "water behind the paddle",
        "piston",
        at("fluid.1", _block([-0.2, -0.1], [0.05, 0.15])),
        2,
        "fluid[1].x",
        "starts behind the paddle",
    ),
    (
        "block through the flume's far wall",
        "piston",
        at("fluid.1", _block([4.9, 5.05], [0.3, 0.4])),
        2,
        "fluid[1]",
        "solid side of boundaries.walls[0]",
    ),
    (
        "probe far outside the tank",
        "mm",
        gauge(kind="probe", name="p", x=5.0, y=5.0),
        2,
        "gauges[1]",
        "a probe must lie inside the domain",
    ),
    (
        "elevation gauge at x = -3",
        "mm",
        gauge(kind="elevation", name="e", x=-3.0, level=0.05),
        2,
        "gauges[1].x",
        "must lie inside the domain",
    ),
    (
        "probe behind the left wall",
        "mm",
        gauge(kind="probe", name="p", x=-0.01, y=0.05),
        2,
        "gauges[1]",
        "behind boundaries.walls[0]",
    ),
    (
        "probe below the floor",
        "mm",
        gauge(kind="probe", name="p", x=0.1, y=-0.01),
        2,
        "gauges[1]",
        "behind boundaries.walls[0]",
    ),
    (
        "probe inside a dry obstacle",
        "mm",
        lambda d: (wall(DRY_BOX)(d), gauge(kind="probe", name="p", x=0.17, y=0.02)(d)),
        2,
        "gauges[1]",
        "behind boundaries.walls[1]",
    ),
    (
        "runup from outside the domain",
        "mm",
        gauge(kind="runup", x_from=9.0, level=0.05),
        2,
        "gauges[1].x_from",
        "inside the domain",
    ),
    (
        "crest window beside the domain",
        "mm",
        gauge(kind="crest", x=[2.0, 3.0], level=0.05),
        2,
        "gauges[1].x",
        "overlap the domain",
    ),
    ("gauge name that is not there", "mm", sets("gauges.P1_z3.x=1.5"), 2, "gauges.P1_z3.x", "no entry named 'P1_z3'"),
    ("a name in a list without names", "mm", sets("fluid.main.x=[0.0, 0.05]"), 2, "fluid.main.x", "no entry named"),
    ("gauge every 1e-300", "mm", sets("gauges[0].every=1e-300"), 2, "gauges[0].every", "a tenth of the first"),
    ("gauge every by name 1e-300", "mm", sets("gauges.surge_front.every=1e-300"), 2, "gauges[0].every", "a tenth"),
    ("output every 1e-12", "mm", sets("output.every=1e-12"), 2, "output.every", "a tenth of the first time step"),
    ("200 000 frames", "mm", sets("time.t_end=100.0", "output.every=5e-4"), 2, "output.every", "at most 100,000"),
    (
        "20 million gauge rows",
        "mm",
        sets("time.t_end=1000.0", "output.every=1.0", "gauges[0].every=5e-5"),
        2,
        "gauges[0].every",
        "at most 10,000,000",
    ),
    ("t_end 1e300", "mm", sets("time.t_end=1e300"), 2, "output.every", "would write 1e+302 frames"),
    ("c0 = 0.1 m/s", "mm", sets("physics.eos.v_max=0.01"), 2, "physics.eos.v_max", "below the fall speed"),
    ("v_max 1e-300", "mm", sets("physics.eos.v_max=1e-300"), 2, "physics.eos.v_max", "gives B = 0.0"),
    ("v_max 1e300", "mm", sets("physics.eos.v_max=1e300"), 2, "physics.eos.v_max", "gives B = inf"),
    ("rho0 1e300", "mm", sets("particles.rho0=1e300"), 2, "particles.rho0", "must lie in [1, 100000]"),
    ("rho0 a gas's", "mm", sets("particles.rho0=0.001"), 2, "particles.rho0", "must lie in [1, 100000]"),
    ("gravity a million g", "mm", sets("physics.gravity=[0.0, -1e7]"), 2, "physics.gravity", "at most 10000"),
    (
        "gravity 1e-300",
        "mm",
        sets("physics.gravity=[0.0, -1e-300]"),
        2,
        "physics.gravity",
        "at least 0.001, or set physics.eos.v_max",
    ),
    ("gravity 1e300 both ways", "mm", sets("physics.gravity=[1e300, -1e300]"), 2, "physics.gravity", "at most"),
    ("flap period 1e300", "flap", sets("wavemaker.period=1e300"), 2, "wavemaker.period", "must lie in"),
    ("flap period 1e-300", "flap", sets("wavemaker.period=1e-300"), 2, "wavemaker.period", "must lie in"),
    ("flap depth 1e300", "flap", sets("wavemaker.depth=1e300"), 2, "wavemaker.depth", "the walls' height"),
    ("flap height 1e300", "flap", sets("wavemaker.height=1e300"), 2, "wavemaker.height", "at most the depth"),
    ("solitary height 1e300", "piston", sets("wavemaker.height=1e300"), 2, "wavemaker.height", "at most the depth"),
    ("solitary depth 1e300", "piston", sets("wavemaker.depth=1e300"), 2, "wavemaker.depth", "the walls' height"),
    ("fluid entry without a kind", "mm", at("fluid.0", {}), 2, "fluid[0].kind", "one of 'block', 'still_water'"),
    (
        "wall entry without a kind",
        "mm",
        at("boundaries.walls.0", {}),
        2,
        "boundaries.walls[0].kind",
        "one of 'tank', 'polyline'",
    ),
    (
        "misspelt key in an inline table",
        "mm",
        sets("physics={eos={vmax=1.0}}"),
        2,
        "physics.eos.vmax",
        "did you mean 'v_max'",
    ),
    (
        "old kind's key with a new kind",
        "mm",
        sets('physics.viscosity={kind = "laminar_sps", alpha = 0.3}'),
        2,
        "physics.viscosity.alpha",
        "unknown key",
    ),
]


def _deck(base, mutate):
    data = copy.deepcopy(BASES[base])
    if callable(mutate):
        mutate(data)
        return validate(data)
    return validate(data, mutate)


@pytest.mark.parametrize("name,base,mutate,code,key,fragment", CORPUS, ids=[c[0] for c in CORPUS])
def test_corpus(name, base, mutate, code, key, fragment):
    assert code == 2  # every entry here is a deck error: exit 2 (the CLI's are in CLI_CORPUS)
    with pytest.raises(DeckError) as e:
        build(_deck(base, mutate), DECKS)
    msg = e.value.render()
    assert any(line.startswith(key) for line in msg.splitlines()), msg
    assert fragment in msg, msg


def test_the_second_corpus_has_30_new_cases():
    from tests.test_hostile_decks import CORPUS as FIRST

    assert len(CORPUS) >= 30 and not {c[0] for c in CORPUS} & {c[0] for c in FIRST}


def test_corpus_through_the_cli_exits_2_naming_the_key_and_writes_nothing(tmp_path):
    import tomli_w

    for name, base, mutate, code, key, _ in CORPUS[::4]:
        data = copy.deepcopy(BASES[base])
        args = []
        if callable(mutate):
            mutate(data)
        else:
            args = [a for s in mutate for a in ("--set", s)]
        deck = tmp_path / "hostile.toml"  # (no base deck names a file relative to itself)
        deck.write_text(tomli_w.dumps(data))
        out = tmp_path / "out"
        r = wcsph("run", str(deck), *args, "--out", str(out))
        assert r.returncode == code, (name, r.stderr)
        assert key in r.stderr and "Traceback" not in r.stderr, (name, r.stderr)
        assert not out.exists(), name


def _cli(tmp_path, *args, cwd=None):
    return wcsph(*args, cwd=cwd or tmp_path)


MM = str(DECKS / "dam_break_martin_moyce.toml")
# (name, arguments, exit code, fragment of stderr or stdout); the concurrent-run, lock and compare cases
# are tests/test_runs_honest.py
CLI_CORPUS = [
    ("out empty", ["run", MM, "--out", ""], 2, "an empty folder name"),
    ("resume a missing folder", ["run", MM, "--resume", "nope"], 2, "no such folder"),
    ("compare a folder that is no run", ["compare", "."], 2, "not a wcsph run folder"),
    (
        "probe outside set on the command line",
        ["run", MM, "--set", 'gauges[0]={kind = "probe", name = "p", x = 5.0, y = 5.0, every = 0.01}', "--out", "o"],
        2,
        "a probe must lie inside the domain",
    ),
    ("gauge interval by name", ["check", MM, "--set", "gauges.surge_front.every=1e-300"], 2, "a tenth"),
    (
        "scheduler malformed",
        ["sweep", str(DECKS / "sweeps" / "pareto_dam_break.toml"), "--out", "s", "--scheduler", "::"],
        2,
        "not a scheduler address",
    ),
]


@pytest.mark.parametrize("name,args,code,fragment", CLI_CORPUS, ids=[c[0] for c in CLI_CORPUS])
def test_cli_corpus(tmp_path, name, args, code, fragment):
    r = _cli(tmp_path, *args)
    assert r.returncode == code and fragment in r.stderr + r.stdout and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "o").exists() and not (tmp_path / "nope").exists()


def test_a_bom_deck_checks_like_the_deck(tmp_path):
    p = tmp_path / "bom.toml"
    p.write_bytes(b"\xef\xbb\xbf" + open(MM, "rb").read())
    assert _cli(tmp_path, "check", str(p)).stdout == _cli(tmp_path, "check", MM).stdout != ""


# --- hypothesis: geometry moved at random -----------------------------------------------------------------
COARSE = copy.deepcopy(BASES["mm"])
COARSE["particles"]["dx"] = 0.0057
SPAN = st.floats(min_value=-0.06, max_value=0.3, allow_nan=False)
POINT = st.tuples(SPAN, SPAN).map(list)


@st.composite
def interval(draw, wide=0.006):
    """[lo, hi]: mostly at least a dx wide (so most decks get as far as the geometry), sometimes anything."""
    if draw(st.integers(0, 4)) == 4:
        return sorted([draw(SPAN), draw(SPAN)])
    lo = draw(st.floats(min_value=-0.06, max_value=0.25))
    return [lo, lo + draw(st.floats(min_value=wide, max_value=0.25))]


@st.composite
def polyline(draw):
    """2 to 4 points, mostly with segments of at least dx, at any angle (spikes and crossings included)."""
    if draw(st.integers(0, 4)) == 4:
        return draw(st.lists(POINT, min_size=2, max_size=4))
    pts = [draw(POINT)]
    for _ in range(draw(st.integers(1, 3))):
        a = draw(st.floats(min_value=0.0, max_value=2 * np.pi))
        r = draw(st.floats(min_value=0.006, max_value=0.2))
        pts.append([pts[-1][0] + r * np.cos(a), pts[-1][1] + r * np.sin(a)])
    return pts


@st.composite
def geometry_mutation(draw):
    data = copy.deepcopy(COARSE)
    what = draw(st.sets(st.sampled_from(["block", "second", "wall", "tank", "probe", "elevation"]), min_size=1))
    if "block" in what:
        data["fluid"][0]["x"] = draw(interval())
        data["fluid"][0]["y"] = draw(interval())
    if "second" in what:
        data["fluid"].append(_block(draw(interval()), draw(interval())))
    if "wall" in what:
        data["boundaries"]["walls"].append({"kind": "polyline", "points": draw(polyline())})
    if "tank" in what:
        data["boundaries"]["walls"][0]["x"] = draw(interval(0.012))
        data["boundaries"]["walls"][0]["y"] = draw(interval(0.012))
    if "probe" in what:
        data["gauges"].append({"kind": "probe", "name": "p", "every": 0.01, "x": draw(SPAN), "y": draw(SPAN)})
    if "elevation" in what:
        data["gauges"].append({"kind": "elevation", "name": "e", "every": 0.01, "x": draw(SPAN), "level": 0.05})
    return data


@settings(
    max_examples=150,
    deadline=5000,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=bool(os.environ.get("CI")),
)
@given(data=geometry_mutation())
def test_moved_geometry_builds_clean_or_names_a_key(data):
    try:
        scene = build(validate(data))
    except DeckError as e:
        tops = {"fluid", "boundaries", "gauges", "domain", "particles", "output", "time", "physics"}
        assert e.problems and all(str(p[0]).split("[")[0].split(".")[0] in tops for p in e.problems), e.render()
        return
    dx = scene.derived.dx
    assert _clean(scene.state, dx * (1 - 1e-6))
    x0, x1, y0, y1 = scene.derived.domain
    for g in scene.deck.gauges:
        if g.kind == "probe":
            assert x0 <= g.x <= x1 and y0 <= g.y <= y1
        if g.kind == "elevation":
            assert x0 <= g.x <= x1
    s = scene.state
    f = s.kind == 0
    tank = scene.deck.boundaries.walls[0]
    assert np.all((s.x[f] > tank.x[0]) & (s.x[f] < tank.x[1]) & (s.y[f] > tank.y[0]))  # inside the tank
    from wcsph.driver.checks import first_bad
    from wcsph.engine.solver import Solver

    solver = Solver(scene)  # and its first steps run: nothing out of the domain or the density band
    for _ in range(2):
        solver.step()
    s, d = solver.state, scene.derived
    lo, hi = (r * d.rho0 for r in scene.deck.checks.rho_band)
    assert first_bad(s.x, s.y, s.u, s.v, s.rho, s.kind, *d.domain, lo, hi)[0] == 0


ACUTE = (
    'boundaries.walls=[{kind="tank", x=[0.0, 0.228], y=[0.0, 0.171]}, {kind="polyline", points=[[0.25, 0.0], '
    "[0.37402470840366614, 0.015584341673153462], [0.24904191526845532, 0.01765832820182195]]}]"
)


def test_a_sharp_corners_wall_layers_stay_inside_the_default_domain():
    """Found by the geometry mutations above: a polyline folding back at an acute angle pushes its wall layers
    past the default domain's pad around the wall lines; the default domain grows to hold them, and the first
    steps then find nothing out of the domain, while a deck's own domain that cuts a wall particle off is refused."""
    from wcsph.driver.checks import first_bad
    from wcsph.engine.solver import Solver

    sets = ["particles.dx=0.0057", "output.enabled=false", ACUTE]
    scene = build(load_deck(DECKS / "dam_break_martin_moyce.toml", sets))
    s, d = scene.state, scene.derived
    x0, x1, y0, y1 = d.domain
    assert s.x.min() >= x0 and s.x.max() <= x1 and s.y.min() >= y0 and s.y.max() <= y1
    solver = Solver(scene)
    for _ in range(2):
        solver.step()
    s = solver.state
    assert first_bad(s.x, s.y, s.u, s.v, s.rho, s.kind, *d.domain, 0.8 * d.rho0, 1.25 * d.rho0)[0] == 0
    cut = [*sets, "domain={x = [-0.05, 0.416], y = [-0.05, 0.26]}"]
    with pytest.raises(DeckError, match="must contain every particle: a wall particle"):
        build(load_deck(DECKS / "dam_break_martin_moyce.toml", cut))
