"""Hostile decks: a named corpus of bad decks, and hypothesis mutating valid ones.

Each must end with DeckError (exit code 2 at the CLI) naming the key, before
any particle is allocated or any file written; nothing is evaluated as code.
"""

import copy
import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.cli_call import wcsph
from tests.conftest import DECKS
from wcsph.deck.load import read_toml, validate
from wcsph.errors import DeckError
from wcsph.scene.build import build

BASE = read_toml(DECKS / "dam_break_martin_moyce.toml")


def _set(path, value):
    def mutate(d):
        node = d
        keys = path.split(".")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
        last = keys[-1]
        if value is _DEL:
            if isinstance(node, list):
                del node[int(last)]
            else:
                del node[last]
        elif isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
        return d

    return mutate


_DEL = object()

# (name, mutation, key path named in the message, fragment of the message)
CORPUS = [
    ("dx negative", _set("particles.dx", -0.001), "particles.dx", "greater than or equal to 0.000001"),
    ("dx zero", _set("particles.dx", 0.0), "particles.dx", "greater than or equal to 0.000001"),
    ("dx subnormal", _set("particles.dx", 2.2e-309), "particles.dx", "greater than or equal to 0.000001"),
    ("dx nan", _set("particles.dx", math.nan), "particles.dx", "finite"),
    ("dx inf", _set("particles.dx", math.inf), "particles.dx", "finite"),
    ("dx string", _set("particles.dx", "0.001"), "particles.dx", "valid number"),
    ("dx list", _set("particles.dx", [0.001]), "particles.dx", "valid number"),
    ("dx bool", _set("particles.dx", True), "particles.dx", "valid number"),
    ("dx huge memory", _set("particles.dx", 2e-6), "particles.dx", "coarsen dx"),
    ("h_over_dx too small", _set("particles.h_over_dx", 0.5), "particles.h_over_dx", "greater than or equal to 1"),
    ("rho0 negative", _set("particles.rho0", -1000.0), "particles.rho0", "greater than 0"),
    ("particles missing", _set("particles", _DEL), "particles", "required key is missing"),
    ("particles not a table", _set("particles", 3), "particles", "valid dictionary"),
    ("fluid empty", _set("fluid", []), "fluid", "at least 1"),
    ("fluid unknown kind", _set("fluid.0.kind", "circle"), "fluid[0].kind", "'block'"),
    ("fluid outside tank", _set("fluid.0.x", [0.2, 0.3]), "fluid[0]", "inside a tank"),
    ("fluid inverted", _set("fluid.0.y", [0.1, 0.0]), "fluid[0].y", "lo < hi"),
    ("fluid thinner than dx", _set("fluid.0.y", [0.0, 0.0001]), "fluid[0].y", "at least one dx"),
    ("fluid x three numbers", _set("fluid.0.x", [0.0, 0.1, 0.2]), "fluid[0].x", "at most 2"),
    ("walls missing", _set("boundaries.walls", _DEL), "boundaries.walls", "required key is missing"),
    ("wall unknown kind", _set("boundaries.walls.0.kind", "box"), "boundaries.walls[0].kind", "'tank', 'polyline'"),
    ("wall misspelt key", _set("boundaries.walls.0.heigth", 1.0), "boundaries.walls[0].heigth", "unknown key"),
    ("layers zero", _set("boundaries.layers", 0), "boundaries.layers", "greater than or equal to 1"),
    ("layers float", _set("boundaries.layers", 2.0), "boundaries.layers", "valid integer"),
    ("layout unknown", _set("boundaries.layout", "zigzag"), "boundaries.layout", "'staggered' or 'lattice'"),
    ("kernel unknown", _set("physics.kernel.kind", "gaussian"), "physics.kernel.kind", "'cubic_spline'"),
    ("viscosity unknown", _set("physics.viscosity.kind", "sph"), "physics.viscosity.kind", "'artificial'"),
    ("alpha negative", _set("physics.viscosity.alpha", -0.3), "physics.viscosity.alpha", "greater than or equal to 0"),
    (
        "alpha on none",
        _set("physics.viscosity", {"kind": "none", "alpha": 0.3}),
        "physics.viscosity.alpha",
        "unknown key",
    ),
    ("gamma huge", _set("physics.eos.gamma", 1e9), "physics.eos.gamma", "less than or equal to 15"),
    ("coef below 1", _set("physics.eos.coef", 0.2), "physics.eos.coef", "c0 must exceed v_max"),
    ("gravity zero without v_max", _set("physics.gravity", [0.0, 0.0]), "physics.eos.v_max", "gravity is zero"),
    ("gravity scalar", _set("physics.gravity", -9.81), "physics.gravity", "valid list"),
    ("filter unknown", _set("physics.density_filter.kind", "mls1"), "physics.density_filter.kind", "'mls'"),
    ("filter every zero", _set("physics.density_filter.every", 0), "physics.density_filter.every", "greater than"),
    (
        "diffusion unknown",
        _set("physics.density_diffusion.kind", "delta_plus"),
        "physics.density_diffusion.kind",
        "'antuono'",
    ),
    (
        "diffusion delta zero",
        _set("physics.density_diffusion.delta", 0.0),
        "physics.density_diffusion.delta",
        "greater than 0",
    ),
    ("shifting unknown", _set("physics.shifting.kind", "lind"), "physics.shifting.kind", "'fickian'"),
    ("shifting A negative", _set("physics.shifting.A", -2.0), "physics.shifting.A", "greater than 0"),
    ("shifting threshold 2", _set("physics.shifting.threshold", 2.0), "physics.shifting.threshold", "less than 2"),
    ("xsph above 1", _set("physics.xsph.epsilon", 2.0), "physics.xsph.epsilon", "less than or equal to 1"),
    (
        "correction unknown",
        _set("physics.gradient_correction.kind", "csph"),
        "physics.gradient_correction.kind",
        "'kgc'",
    ),
    (
        "correction blend reversed",
        _set("physics.gradient_correction.blend", [0.95, 0.8]),
        "physics.gradient_correction.blend",
        "lo < hi",
    ),
    ("t_end zero", _set("time.t_end", 0.0), "time.t_end", "greater than 0"),
    ("cfl huge", _set("time.cfl", 1e6), "time.cfl", "less than or equal to 10"),
    ("criterion unknown", _set("time.dt_criterion", "cfl"), "time.dt_criterion", "'monaghan' or 'courant'"),
    ("output every above t_end", _set("output.every", 5.0), "output.every", "<= time.t_end"),
    ("output every negative", _set("output.every", -0.01), "output.every", "greater than 0"),
    ("rho band inverted", _set("checks.rho_band", [1.2, 0.8]), "checks.rho_band", "lo < hi"),
    ("rho band above 1", _set("checks.rho_band", [1.1, 1.2]), "checks.rho_band", "lo < 1 < hi"),
    ("gauge unknown kind", _set("gauges.0.kind", "wave"), "gauges[0].kind", "'surge_front'"),
    ("gauge every above t_end", _set("gauges.0.every", 10.0), "gauges[0].every", "<= time.t_end"),
    (
        "gauge surface unknown",
        _set("gauges.0", {"kind": "elevation", "name": "e", "every": 0.01, "x": 0.1, "surface": "smooth"}),
        "gauges[0].surface",
        "'kernel', 'top', 'mass' or 'connected'",
    ),
    (
        "gauge width without mass",
        _set("gauges.0", {"kind": "elevation", "name": "e", "every": 0.01, "x": 0.03, "level": 0.05, "width": 0.01}),
        "gauges[0].width",
        'only used with surface = "mass"',
    ),
    (
        "mass gauge dry at the start",
        _set("gauges.0", {"kind": "elevation", "name": "e", "every": 0.01, "x": 0.2, "level": 0.05, "surface": "mass"}),
        "gauges[0].x",
        "needs water under the whole window",
    ),
    (
        "mass gauge window past the water's edge",
        _set("gauges.0", {"kind": "elevation", "name": "e", "every": 0.01, "x": 0.05, "level": 0.1, "surface": "mass"}),
        "gauges[0].x",
        "near a wall or the water's edge",
    ),
    ("unknown top-level table", _set("turbulence", {"kind": "sps"}), "turbulence", "unknown key"),
    ("name missing", _set("name", _DEL), "name", "required key is missing"),
    ("name not a string", _set("name", 7), "name", "valid string"),
    (
        "code in a string value",
        _set("physics.kernel.kind", "__import__('os').system('true')"),
        "physics.kernel.kind",
        "must be one of",
    ),
]


@pytest.mark.parametrize("name,mutate,key,fragment", CORPUS, ids=[c[0] for c in CORPUS])
def test_corpus(name, mutate, key, fragment):
    data = mutate(copy.deepcopy(BASE))
    with pytest.raises(DeckError) as e:
        build(validate(data))
    msg = e.value.render()
    assert any(line.startswith(key) for line in msg.splitlines()), msg
    assert fragment in msg, msg


def test_corpus_is_large_enough():
    assert len(CORPUS) >= 30


def test_corpus_through_the_cli_exits_2_without_traceback_or_files(tmp_path):
    import tomli_w

    for name, mutate, key, _ in CORPUS[:6] + CORPUS[-6:]:
        data = mutate(copy.deepcopy(BASE))
        try:
            text = tomli_w.dumps(data)
        except (TypeError, ValueError):
            continue  # not representable in TOML (nan is, None is not)
        deck = tmp_path / "bad.toml"
        deck.write_text(text)
        out = tmp_path / "out"
        r = wcsph("run", str(deck), "--out", str(out))
        assert r.returncode == 2, (name, r.stderr)
        assert key in r.stderr and "Traceback" not in r.stderr, (name, r.stderr)
        assert not out.exists(), name


# --- property-based: random mutations of a valid deck ----------------------------------------------
_PATHS = [
    "particles.dx",
    "particles.h_over_dx",
    "particles.rho0",
    "fluid.0.x",
    "fluid.0.y",
    "fluid.0.kind",
    "boundaries.layers",
    "boundaries.layout",
    "boundaries.walls.0.x",
    "boundaries.walls.0.kind",
    "physics.gravity",
    "physics.eos.coef",
    "physics.eos.gamma",
    "physics.viscosity.alpha",
    "physics.density_filter.every",
    "physics.density_diffusion.delta",
    "physics.shifting.A",
    "physics.xsph.epsilon",
    "physics.gradient_correction.blend",
    "time.t_end",
    "time.cfl",
    "output.every",
    "checks.rho_band",
    "gauges.0.every",
]
_BAD = st.one_of(
    st.just(math.nan),
    st.just(math.inf),
    st.just(-math.inf),
    st.just(0),
    st.just(0.0),
    st.just(-1.0),
    st.just(1e300),
    st.just(-1e300),
    st.just(1e-300),
    st.just(""),
    st.just("x"),
    st.just([]),
    st.just({}),
    st.just(True),
    st.text(max_size=8),
    st.lists(st.floats(allow_nan=True), max_size=4),
    st.integers(min_value=-(10**12), max_value=10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.just(_DEL),
)


# random in development (new examples every run); a fixed seed under CI so a landing is not a lottery
@settings(
    max_examples=250,
    deadline=2000,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=bool(os.environ.get("CI")),
)
@given(path=st.sampled_from(_PATHS), value=_BAD)
def test_mutated_decks_are_rejected_cleanly_or_accepted(path, value):
    data = copy.deepcopy(BASE)
    try:
        _set(path, value)(data)
    except (KeyError, IndexError, TypeError):
        return
    try:
        scene_deck = validate(data)
        # accepted values must still pass the cross-checks or be named by them
        try:
            from wcsph.scene.build import cross_check, derive

            cross_check(scene_deck, derive(scene_deck))
        except DeckError as e:
            assert e.problems and all(p[0] for p in e.problems)
    except DeckError as e:
        msg = e.render()
        top = path.split(".")[0]
        assert top in msg or "physics.eos.v_max" in msg, msg
        assert "Traceback" not in msg


def test_a_mass_gauge_inside_the_paddles_travel_is_refused():
    """The flap's top travels about 2 m (the derived stroke): a mass gauge whose window reaches it is refused."""
    data = read_toml(DECKS / "flap_waves.toml")
    data["gauges"] = [{"kind": "elevation", "name": "m", "every": 0.1, "x": 2.0, "surface": "mass"}]
    with pytest.raises(DeckError) as e:
        build(validate(data))
    assert "gauges[0].x" in e.value.render() and "paddle's travel" in e.value.render()
    data["gauges"][0]["x"] = 8.0
    build(validate(data))  # two depths out it is clear
