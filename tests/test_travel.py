"""The waves-that-travel measurements: the solitary wave imposed at t = 0 (wcsph/tools/validation/travel.py), the
volume profile it is measured by, and the SGN reference of the shoaling deck (wcsph/tools/validation/shoaling.py)."""

import math

import numpy as np
import pytest

from tests.conftest import DECKS
from wcsph.deck.load import load_deck
from wcsph.scene.build import build, derive, still_water_level
from wcsph.tools.validation.travel import DECK, Profile, _w1, flume_deck, impose, rayleigh_k


def _imposed(height=0.2, dx=0.04):
    deck, h0, H, x0 = flume_deck(DECK, height, "initial", [f"particles.dx={dx}"])
    scene = build(deck, DECK.parent)
    bed = still_water_level(deck) - h0
    k = rayleigh_k(H, h0)
    impose(scene, H, h0, bed, x0 + 4.0 / k)
    return scene, deck, h0, H, k, x0 + 4.0 / k


def test_profile_is_the_brute_force_kernel_sum():
    """Profile.of spreads each volume with the 1D cubic spline: against the plain double sum over particles."""
    rng = np.random.default_rng(3)
    x = rng.uniform(0.2, 1.8, 400)
    vol = rng.uniform(0.5, 1.5, 400) * 1e-4
    prof = Profile(0.0, 2.0, 0.03)
    brute = np.array([np.sum(vol * _w1(np.abs(xg - x) / 0.03) / 0.03) for xg in prof.x])
    assert prof.of(x, vol) == pytest.approx(brute, rel=1e-12, abs=1e-15)
    q = np.linspace(0.0, 2.0, 20001)
    assert 2.0 * np.trapezoid(_w1(q), q) == pytest.approx(1.0, rel=1e-6)  # unit integral


def test_imposed_solitary_wave_has_the_theorys_volume_crest_and_velocity():
    """The still water's columns stretched to h0 + eta: the fluid's volume sum m/rho is h0 L plus the wave's
    2 H0/k (to the midpoint rule's 0.1 %), the measured crest is the smoothed theory's within 1 %, and the
    depth-mean velocity under the crest is c H0 / (h0 + H0)."""
    scene, deck, h0, H, k, xc = _imposed()
    s = scene.state
    fl = s.kind == 0
    length = deck.fluid[0].x[1] - deck.fluid[0].x[0]
    assert np.sum(s.m[fl] / s.rho[fl]) == pytest.approx(h0 * length + 2.0 * H / k * math.tanh(k * xc), rel=1e-3)
    prof = Profile(0.0, length, max(0.1 * h0, 2.0 * deck.particles.dx))
    eta = prof.of(s.x[fl], s.m[fl] / s.rho[fl]) - h0
    theory = prof.smooth(lambda xs: H / np.cosh(k * (xs - xc)) ** 2)
    inside = (prof.x > 2 * prof.hs) & (prof.x < length - 2 * prof.hs)
    assert eta[inside].max() == pytest.approx(theory[inside].max(), rel=0.01)
    assert abs(prof.x[inside][np.argmax(eta[inside])] - xc) < deck.particles.dx
    c = math.sqrt(9.81 * (h0 + H))
    under = fl & (np.abs(s.x - xc) < 0.5 * deck.particles.dx)
    assert s.u[under] == pytest.approx(c * H / (h0 + H), rel=0.01)
    far = fl & (s.x > xc + 8.0 / k)
    assert np.abs(s.u[far]).max() < 1e-3 * c  # still water ahead of it


def test_shoaling_reference_starts_as_the_goring_wave_on_the_flat():
    """The SGN reference is started from the wavemaker's theoretical wave: at the flat-bed gauge (10 h0) its
    crest is H0 (to 0.5 %) and it arrives when the Goring law's crest x0 + c t - lam gets there (to 0.5 %);
    on the slope it grows (shoaling)."""
    from wcsph.tools.validation.shoaling import DECK as SHOAL
    from wcsph.tools.validation.shoaling import sgn_reference

    deck = load_deck(SHOAL)
    d = derive(deck, SHOAL.parent)
    xs = [g.x for g in deck.gauges if g.name in ("g0", "g1", "g5")]
    crest, arrival, _, _ = sgn_reference(deck, d, xs, dx_sgn=0.02)
    w, law = deck.wavemaker, d.wavemaker
    assert crest[0] == pytest.approx(w.height, rel=5e-3)
    assert arrival[0] == pytest.approx((xs[0] - w.x0 + law["lam"]) / law["celerity"], rel=5e-3)
    assert crest[0] < crest[1] < crest[2]
    assert DECKS / "solitary_shoaling_1to34.7.toml" == SHOAL


def test_elevation_gauges_state_the_goring_time_origin_beside_the_theory_column():
    """The eta_theory column's unit line says where the Goring wave's crest is (x0 + c (t - start) - lam, with
    the run's lam and c), and the column's wave has its crest H0 there."""
    from wcsph.driver.gauges import Elevation

    deck = load_deck(DECKS / "solitary_piston.toml")
    scene = build(deck, DECKS)
    w = scene.derived.wavemaker
    gauge = Elevation(deck.gauges[0], scene.derived, deck, level=0.2, initial=scene.state)
    assert gauge.columns[-1] == "eta_theory"
    assert f"lam = {w['lam']:.6g} m" in gauge.units[-1] and f"c = {w['celerity']:.6g} m/s" in gauge.units[-1]
    t = 1.3
    x_crest = deck.wavemaker.x0 + w["celerity"] * t - w["lam"]
    assert gauge.theory(x_crest, t) == pytest.approx(deck.wavemaker.height, rel=1e-12)
    assert gauge.theory(x_crest + 1.0, t) < 0.5 * deck.wavemaker.height


def test_connected_gauge_reads_the_water_on_the_bed_not_the_spray_above_it():
    """A still tank with a blob of spray 3h above its surface: the kernel surface is the spray's top, the
    connected one the water's (within dx/4 of the level), and both agree with no spray."""
    from tests.conftest import tank_deck
    from wcsph.engine.kernels import KERNELS
    from wcsph.engine.surface import bed_under, column_surface, connected_surface

    deck = tank_deck(dx=0.01, width=0.2, depth=0.1)
    s = build(deck).state
    d = build(deck).derived
    x, y, vol, kind = s.x, s.y, s.m / s.rho, s.kind
    xp, k = 0.1, KERNELS[deck.physics.kernel.kind]
    bed = bed_under(s, xp, d.dx)
    assert bed < 0.0
    for args in ((x, y, vol, kind),):
        assert connected_surface(*args, xp, d.h, k, bed) == pytest.approx(0.1, abs=0.25 * d.dx)
        assert column_surface(*args, xp, d.h, k) == pytest.approx(0.1, abs=0.25 * d.dx)
    gx, gy = np.meshgrid(xp + (np.arange(4) - 1.5) * d.dx, 0.1 + 3 * d.h + np.arange(3) * d.dx)
    xs, ys = np.r_[x, gx.ravel()], np.r_[y, gy.ravel()]
    vs, ks = np.r_[vol, np.full(gx.size, d.dx**2)], np.r_[kind, np.zeros(gx.size, np.int8)]
    assert column_surface(xs, ys, vs, ks, xp, d.h, k) > 0.1 + 3 * d.h
    assert connected_surface(xs, ys, vs, ks, xp, d.h, k, bed) == pytest.approx(0.1, abs=0.25 * d.dx)


def test_connected_gauge_runs_in_a_deck_and_reads_still_water_as_level(tmp_path):
    from wcsph.deck.load import validate
    from wcsph.driver.progress import Reporter
    from wcsph.driver.simulation import run
    from wcsph.tools.reference import read_csv

    data = {
        "name": "tank",
        "particles": {"dx": 0.01},
        "fluid": [{"kind": "block", "x": [0.0, 0.2], "y": [0.0, 0.1]}],
        "boundaries": {"walls": [{"kind": "tank", "x": [0.0, 0.2], "y": [0.0, 0.15]}]},
        "time": {"t_end": 0.03},
        "output": {"every": 0.03, "enabled": False},
        "gauges": [{"kind": "elevation", "name": "c", "x": 0.1, "every": 0.01, "surface": "connected", "level": 0.1}],
    }
    info = run(build(validate(data)), tmp_path, Reporter("quiet"))
    assert info["status"] == "done"
    notes, rows = read_csv(tmp_path / "c.csv")
    assert "surface = connected" in notes[0]
    assert np.all(np.abs(rows["eta"]) < 0.0025)


def test_profile_gauge_writes_the_surface_along_a_range_without_frames(tmp_path):
    """A profile row per sample, a column per position (named by its x); still water reads its level at every
    position, and the rows come every `every` s."""
    from wcsph.deck.load import validate
    from wcsph.driver.progress import Reporter
    from wcsph.driver.simulation import run
    from wcsph.tools.reference import read_csv

    data = {
        "name": "tank",
        "particles": {"dx": 0.01},
        "fluid": [{"kind": "block", "x": [0.0, 0.2], "y": [0.0, 0.1]}],
        "boundaries": {"walls": [{"kind": "tank", "x": [0.0, 0.2], "y": [0.0, 0.15]}]},
        "time": {"t_end": 0.03},
        "output": {"every": 0.03, "enabled": False},
        "gauges": [
            {"kind": "profile", "name": "p", "x": [0.04, 0.16], "spacing": 0.02, "every": 0.01, "level": 0.1},
            {"kind": "profile", "name": "pc", "x": [0.04, 0.16], "every": 0.01, "level": 0.1, "surface": "connected"},
        ],
    }
    info = run(build(validate(data)), tmp_path, Reporter("quiet"))
    assert info["status"] == "done"
    _, rows = read_csv(tmp_path / "p.csv")
    xs = [float(c) for c in rows if c != "t"]
    assert xs == pytest.approx([0.04, 0.06, 0.08, 0.1, 0.12, 0.14, 0.16])
    assert rows["t"] == pytest.approx([0.0, 0.01, 0.02, 0.03], abs=2e-3)
    for name in ("p", "pc"):
        _, rows = read_csv(tmp_path / f"{name}.csv")
        eta = np.array([rows[c] for c in rows if c != "t"])
        assert np.all(np.abs(eta) < 0.0025)
    assert not list(tmp_path.glob("*.vtu"))


@pytest.mark.validation
def test_coarse_shoaling_follows_sgn_with_the_shipped_gradient_correction(tmp_path):
    """The 1:34.7 shoaling deck at h0/10 (its d10 variant), as shipped (gradient correction, XSPH off, bed
    fill), to just past the last gauge: no fluid through the bed, every gauge's crest on time within 0.3 in
    t sqrt(g/h0) of SGN's (measured: 0.05-0.23), and the kernel crest within 8 % of SGN's at the three deeper
    slope gauges (measured: -0.1, -1.6, -4.9 %), where the plain gradient is 25-36 % low."""
    from wcsph.driver.progress import Reporter
    from wcsph.driver.simulation import run
    from wcsph.tools.validation.shoaling import DECK as SHOAL
    from wcsph.tools.validation.shoaling import score

    deck = load_deck(SHOAL, ["particles.dx=0.044", "time.t_end=11.0", "output.enabled=false"])
    scene = build(deck, SHOAL.parent)
    info = run(scene, tmp_path, Reporter("quiet"))
    assert info["status"] == "done" and info["health"]["leaked_max"] == 0
    res = score(tmp_path, deck, scene.derived)
    by = {g["gauge"]: g for g in res["gauges"]}
    assert all(abs(g["kernel"]["arrival_lag"]) < 0.3 for g in res["gauges"]), [g["kernel"] for g in res["gauges"]]
    for name in ("g1", "g2", "g3"):
        assert abs(by[name]["kernel"]["crest_vs_sgn"]) < 0.08, (name, by[name]["kernel"])
    assert by["g1"]["crest_sgn_over_h0"] > 1.25 * deck.wavemaker.height / deck.wavemaker.depth  # it shoals


@pytest.mark.parametrize("start", ["initial", "paddle"])
def test_a_longer_flume_moves_the_water_bed_and_far_wall_and_keeps_the_start(start):
    """--length 70: the water and the bed end 70 h0 from the paddle, under the far wall; the initial start's wall
    at the paddle's place stays (replacing the walls by --set instead would drop it)."""
    deck, h0, H, x0 = flume_deck(DECK, 0.2, start, ["particles.dx=0.04"], length=70.0)
    far = x0 + 70.0 * h0
    assert max(f.x[1] for f in deck.fluid) == pytest.approx(far)
    pts = np.array(deck.boundaries.walls[0].points)
    assert pts[:, 0].max() == pytest.approx(far) and np.sum(np.isclose(pts[:, 0], far)) == 2  # bed end, far wall
    if start == "initial":
        assert pts[0].tolist() == [x0, pts[0][1]] and pts[1].tolist() == [x0, 0.0]  # the wall at the paddle
        scene = build(deck, DECK.parent)
        fl = scene.state.kind == 0
        assert scene.state.x[fl].min() > x0 and scene.state.x[fl].max() < far


@pytest.mark.slow
def test_the_shipped_cure_keeps_the_wave_that_the_beach_physics_loses():
    """The flat deck's physics (Wendland C2 at h = 1.7 dx, gradient correction, XSPH off, four layers) against its
    beach_physics variant, the wave put in from theory at h0/5, 19 h0 of travel: the cure keeps the volume under
    the wave within 2 % and its crest above 0.9 H0 (measured: 0.985, 0.915), the beach physics loses 7 % of the
    volume and 15 % of the crest (measured: 0.900, 0.813)."""
    from wcsph.deck.load import read_toml, variant_overrides
    from wcsph.tools.validation.travel import run

    beach = variant_overrides(read_toml(DECK), "beach_physics")
    got = {}
    for name, sets in (("cure", []), ("beach", beach)):
        r = run(DECK, 0.2, 0.04, "initial", sets, 0.02, stations=(15.0, 20.0, 25.0, 30.0), length=45)
        assert r["stopped"] is None and len(r["stations"]) == 4, r["stopped"]
        got[name] = r["stations"][-1]
    assert got["cure"]["volume"] > 0.98 and got["cure"]["crest"] > 0.9, got["cure"]
    assert got["beach"]["volume"] < 0.93 and got["beach"]["crest"] < got["cure"]["crest"] - 0.05, got["beach"]
