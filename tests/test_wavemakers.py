"""Wavemakers and wave geometry: laws, strict motion files, paddle placement, sweep checks, a solitary wave."""

import math

import numpy as np
import pytest

from tests.cli_call import wcsph
from tests.conftest import DECKS
from wcsph.deck.load import load_deck, read_toml, validate
from wcsph.engine.boundaries import waves
from wcsph.engine.boundaries.wavemakers import FromFile, make_law, place
from wcsph.errors import DeckError
from wcsph.scene import geometry
from wcsph.scene.build import build, resolved

SOL = DECKS / "solitary_piston.toml"


def _motion_deck(tmp_path, text, motion="piston"):
    (tmp_path / "motion.csv").write_text(text)
    data = read_toml(SOL)
    data["wavemaker"] = {"kind": "file", "x0": 0.0, "y": [0.0, 0.45], "path": "motion.csv", "motion": motion}
    return validate(data, ["particles.dx=0.02"])


@pytest.mark.parametrize(
    "text,fragment",
    [
        ("x,t\n0,0\n1,0.1\n", "header 't,x'"),
        ("t,x\n0,0\n", "at least two data rows"),
        ("t,x\n0,0\n1,abc\n", "line 3 '1,abc': two numbers expected"),
        ("t,x\n0,0\n1,nan\n", "values must be finite"),
        ("t,x\n0,0\n1,0.1\n1,0.2\n", "time must increase strictly"),
        ("t,x\n0,0\n1,0.1,7\n", "two numbers expected"),
    ],
)
def test_motion_file_is_parsed_strictly(tmp_path, text, fragment):
    deck = _motion_deck(tmp_path, text)
    with pytest.raises(DeckError) as e:
        build(deck, tmp_path)
    msg = e.value.render()
    assert msg.startswith("wavemaker.path") and fragment in msg, msg


def test_missing_motion_file_exits_2_naming_the_key(tmp_path):
    data = read_toml(SOL)
    data["wavemaker"] = {"kind": "file", "x0": 0.0, "y": [0.0, 0.45], "path": "nowhere.csv"}
    import tomli_w

    (tmp_path / "deck.toml").write_text(tomli_w.dumps(data))
    r = wcsph("run", str(tmp_path / "deck.toml"), "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and "wavemaker.path" in r.stderr and "motion file not found" in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "out").exists()


def test_motion_file_interpolates_and_resolved_path_is_absolute(tmp_path):
    deck = _motion_deck(tmp_path, "# a comment\nt,x\n0,0\n1,0.1\n3,0.1\n")
    law = make_law(deck.wavemaker, 9.81, tmp_path)
    assert isinstance(law, FromFile)
    assert law.at(0.5) == pytest.approx((0.05, 0.1)) and law.at(2.0) == pytest.approx((0.1, 0.0))
    assert law.at(10.0) == (0.1, 0.0)
    scene = build(deck, tmp_path)
    assert resolved(deck, scene.derived)["wavemaker"]["path"] == str(tmp_path / "motion.csv")


@pytest.mark.parametrize("motion,first,moved", [("piston", 0.3, 0.3), ("flap", 0.2, 0.45 * math.sin(0.2))])
def test_motion_that_does_not_start_at_zero_is_refused(tmp_path, motion, first, moved):
    """The paddle is built upright at x0: a motion starting elsewhere would jump it into the water at t = 0."""
    col = "x" if motion == "piston" else "theta"
    deck = _motion_deck(tmp_path, f"t,{col}\n0,{first}\n1,{first}\n", motion)
    with pytest.raises(DeckError) as e:
        build(deck, tmp_path)
    msg = e.value.render()
    assert msg.startswith("wavemaker.path") and "must start at 0" in msg and f"{moved:.4g} m" in msg, msg
    build(_motion_deck(tmp_path, f"t,{col}\n0,0\n1,{first}\n", motion), tmp_path)  # from 0: accepted
    build(_motion_deck(tmp_path, f"t,{col}\n0,1e-3\n1,{first}\n", motion), tmp_path)  # an offset of 0.05 dx too


def test_motion_file_line_numbers_count_comments_and_a_byte_order_mark_is_read(tmp_path):
    deck = _motion_deck(tmp_path, "\ufeff# from the lab\nt,x\n0,0\n# a note\n1,abc\n")
    with pytest.raises(DeckError) as e:
        build(deck, tmp_path)
    assert "line 5 '1,abc'" in e.value.render()
    law = make_law(_motion_deck(tmp_path, "\ufefft,x\n0,0\n1,0.1\n").wavemaker, 9.81, tmp_path)
    assert law.at(0.5) == pytest.approx((0.05, 0.1))


def test_resolved_motion_path_is_absolute_from_a_relative_deck_folder(tmp_path, monkeypatch):
    deck = _motion_deck(tmp_path, "t,x\n0,0\n1,0.1\n")
    monkeypatch.chdir(tmp_path.parent)
    scene = build(deck, tmp_path.name)  # as `wcsph run name/deck.toml` passes the deck's folder
    path = resolved(deck, scene.derived)["wavemaker"]["path"]
    assert path == str(tmp_path / "motion.csv") and (tmp_path / "motion.csv").samefile(path)


def test_paddle_whose_foot_leaves_the_bed_is_refused():
    data = read_toml(SOL)
    data["wavemaker"]["x0"] = -0.5  # the bed starts at x = -0.3: water would drain under the paddle
    data["fluid"][0]["x"][0] = -0.5
    with pytest.raises(DeckError) as e:
        build(validate(data, ["particles.dx=0.05"]))
    assert e.value.render().startswith("wavemaker.x0 = -0.5") and "past the end of the wall" in e.value.render()
    with pytest.raises(DeckError) as e:  # hovering above the bed: its height is the key to change
        build(validate(read_toml(SOL), ["particles.dx=0.05", "wavemaker.y=[0.2, 0.45]"]))
    assert e.value.render().startswith("wavemaker.y = [0.2, 0.45]") and "drain under it" in e.value.render()
    build(validate(read_toml(SOL), ["particles.dx=0.04", "wavemaker.y=[-0.1, 0.45]"]))  # through the bed: sealed


def test_a_checkpoint_with_the_motion_files_relative_path_still_resumes():
    from wcsph.driver.resume_check import differences as _differences

    old = {"wavemaker": {"path": "motion.csv"}, "derived": {"wavemaker": {"file": "decks/motion.csv"}}}
    now = {
        "wavemaker": {"path": "/home/u/decks/motion.csv"},
        "derived": {"wavemaker": {"file": "/home/u/decks/motion.csv"}},
    }
    assert list(_differences(old, now)) == []
    other = {
        "wavemaker": {"path": "/home/u/decks/other.csv"},
        "derived": {"wavemaker": {"file": "/home/u/decks/motion.csv"}},
    }
    assert [k for k, _, _ in _differences(old, other)] == ["wavemaker.path"]


def test_wave_beyond_what_exists_is_refused_and_inconsistent_depth_warns():
    with pytest.raises(DeckError) as e:
        build(validate(read_toml(SOL), ["particles.dx=0.05", "wavemaker.height=0.2"]))  # H0/h0 = 1
    assert "wavemaker.height" in e.value.render() and "0.83" in e.value.render()
    scene = build(validate(read_toml(SOL), ["particles.dx=0.05", "wavemaker.depth=0.3"]))
    assert any(w.startswith("wavemaker.depth = 0.3") and "0.2 m deep" in w for w in scene.warnings), scene.warnings
    data = read_toml(DECKS / "flap_waves.toml")
    del data["gauges"][1]  # its mass window would reach the larger stroke
    flap = validate(data, ["particles.dx=0.4", "wavemaker.height=2.9"])  # Miche: 2.75 m for T = 4.7 s in 4 m
    assert any("Miche" in w for w in build(flap).warnings)
    assert not any(
        "Miche" in w for w in build(validate(read_toml(DECKS / "flap_waves.toml"), ["particles.dx=0.4"])).warnings
    )


@pytest.mark.parametrize("motion", ["piston", "flap"])
def test_regular_laws_follow_biesel_and_dispersion(motion):
    data = read_toml(DECKS / "flap_waves.toml")
    data["wavemaker"]["kind"] = f"{motion}_regular"
    deck = validate(data)
    law = make_law(deck.wavemaker, 9.81)
    k = waves.wavenumber(4.7, 4.0)
    assert law.k == pytest.approx(k) and 2 * math.pi / law.k == pytest.approx(25.8541, abs=1e-3)
    assert law.stroke * waves.BIESEL[motion](k * 4.0) == pytest.approx(1.02)
    # after the ramp: amplitude S/2 (piston) or atan(S/2 / d) (flap), period T
    ts = np.linspace(5 * 4.7, 6 * 4.7, 2001)
    q = np.array([law.at(t)[0] for t in ts])
    amp = 0.5 * law.stroke if motion == "piston" else math.atan(0.5 * law.stroke / 4.0)
    assert q.max() == pytest.approx(amp, rel=1e-5) and q.min() == pytest.approx(-amp, rel=1e-5)
    rate = np.array([law.at(t)[1] for t in ts])
    assert np.allclose(np.gradient(q, ts)[2:-2], rate[2:-2], atol=1e-4 * np.abs(rate).max())


def test_paddle_placement_matches_a_rigid_motion():
    rng = np.random.default_rng(0)
    n = 50
    xr, yr = rng.uniform(-0.1, 0.0, n), rng.uniform(0.0, 0.5, n)
    kind = np.full(n, 2, np.int8)
    kind[:5] = 1
    x, y, u, v = xr.copy(), yr.copy(), np.zeros(n), np.zeros(n)
    place(kind, xr, yr, False, 0.07, 0.3, 0.0, 0.0, x, y, u, v)
    assert np.allclose(x[5:], xr[5:] + 0.07) and np.allclose(u[5:], 0.3) and np.array_equal(x[:5], xr[:5])
    th, om, xh, yh = 0.2, -0.5, 0.0, 0.0
    place(kind, xr, yr, True, th, om, xh, yh, x, y, u, v)
    px, py = xr - xh, yr - yh
    ex = xh + px * np.cos(th) + py * np.sin(th)
    ey = yh - px * np.sin(th) + py * np.cos(th)
    assert np.allclose(x[5:], ex[5:]) and np.allclose(y[5:], ey[5:])
    # velocity is omega x r (clockwise positive), i.e. the time derivative of the placement
    e = 1e-6
    x2, y2 = x.copy(), y.copy()
    place(kind, xr, yr, True, th + om * e, om, xh, yh, x2, y2, u.copy(), v.copy())
    assert np.allclose((x2 - x)[5:] / e, u[5:], atol=1e-5) and np.allclose((y2 - y)[5:] / e, v[5:], atol=1e-5)
    assert np.allclose(np.hypot(x - xh, y - yh)[5:], np.hypot(px, py)[5:])  # rigid


def test_paddle_that_would_hit_the_tank_wall_is_refused():
    data = read_toml(DECKS / "dam_break_martin_moyce.toml")
    data["wavemaker"] = {
        "kind": "piston_regular",
        "x0": 0.01,
        "y": [0.0, 0.15],
        "height": 0.05,
        "period": 1.0,
        "depth": 0.114,
    }
    data["fluid"][0]["x"] = [0.01, 0.06]
    with pytest.raises(DeckError) as e:
        build(validate(data))
    assert "wavemaker.x0" in e.value.render() and "would hit the tank wall" in e.value.render()


def test_still_water_fills_above_a_sloping_bed():
    deck = load_deck(DECKS / "solitary_beach.toml", ["particles.dx=0.02"])
    scene = build(deck, DECKS)
    s, dx = scene.state, 0.02
    fl = s.kind == 0
    bed = [np.asarray(deck.boundaries.walls[0].points, float)]
    dist = geometry.signed_distance(s.x[fl], s.y[fl], bed)
    assert dist.min() >= 0.5 * dx - 1e-9  # clear of the bed, on the water side
    assert s.y[fl].max() < 0.2 and s.x[fl].min() > 0.0 and s.x[fl].max() < 7.0
    area = 4.0 * 0.2 + 0.5 * 3.0 * 0.2  # flat part + the wet triangle of the 1:15 slope
    assert fl.sum() * dx * dx == pytest.approx(area, rel=0.06)
    assert np.count_nonzero(s.kind == 2) > 0


# bounds: what dx = h0/10 gives with laminar + SPS, measured with each target wave (crest / H0 at 10 h0,
# celerity ratio, profile RMS / H0): Rayleigh (the deck's) 0.977, 1.020, 10.1 %; Boussinesq 0.934, 1.006, 7.3 %
# (top-particle gauges, MLS every 30 steps). With kernel gauges: every 30, Rayleigh 1.008, 1.017, 9.8 % and
# Boussinesq 0.938, 1.010, 7.6 %; every 60 (the deck now), 1.036, 1.036, 9.5 % and 0.949, 1.000, 8.0 %.
# With artificial viscosity alpha = 0.1 instead the crest is 0.77: the damping this test guards against.
COARSE_BOUNDS = {"rayleigh": ((0.93, 1.05), (0.98, 1.04), 0.13), "boussinesq": ((0.90, 1.03), (0.97, 1.03), 0.09)}


@pytest.mark.slow
# the Boussinesq form is a validation-grade run of its own (make test-validation); make test keeps the Rayleigh
# form's, the same deck, gauges and scoring
@pytest.mark.parametrize(
    "form", [f if f == "rayleigh" else pytest.param(f, marks=pytest.mark.validation) for f in sorted(COARSE_BOUNDS)]
)
def test_coarse_solitary_wave(tmp_path, form):
    """dx = h0/10 (the shipped deck: h0/15, `make validate`)."""
    from wcsph.driver.progress import Reporter
    from wcsph.driver.simulation import run
    from wcsph.tools.validation.solitary import score

    deck = load_deck(SOL, ["particles.dx=0.02", "output.every=0.1", f'wavemaker.wavenumber="{form}"'])
    scene = build(deck, DECKS)
    info = run(scene, tmp_path, Reporter("quiet"))
    assert info["status"] == "done"
    r = score(tmp_path, deck, scene.derived)
    (c_lo, c_hi), (v_lo, v_hi), prof = COARSE_BOUNDS[form]
    assert c_lo < r["crest_ratio_10h"] < c_hi
    from wcsph.tools.compare import compare

    assert compare(tmp_path)["metrics"]["crest_ratio_10h"] == pytest.approx(r["crest_ratio_10h"])
    assert v_lo < r["celerity_ratio"] < v_hi
    assert r["profile_rms"] < prof


def test_the_depth_at_the_paddle_is_the_bed_under_it_not_the_lowest_wall():
    from wcsph.scene.paddle_checks import _bed_under

    walls = [np.array([[-0.2, 1.0], [-0.2, 0.0], [0.5, 0.0], [0.5, -0.1], [3.0, -0.1], [5.0, 0.5]])]
    assert _bed_under(walls, 0.2, 0.3) == 0.0  # on the shelf
    assert _bed_under(walls, 1.0, 0.3) == -0.1  # beyond the step
    assert _bed_under(walls, 4.0, 0.3) == pytest.approx(0.2)  # on the slope
    assert _bed_under(walls, 9.0, 0.3) is None
