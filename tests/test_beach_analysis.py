"""The breaking analysis of cases 5-7 on synthetic particle sets (a full run is `make validate-beach`)."""

import numpy as np
import pytest

from wcsph.tools.validation.beach import _overturned, _surface

DX = 0.01
LEVEL = 0.2


def _layer(x0, x1, top, bottom=0.0):
    xs = np.arange(x0 + DX / 2, x1, DX)
    ys = np.arange(bottom + DX / 2, top, DX)
    x, y = np.meshgrid(xs, ys)
    return x.ravel(), y.ravel()


def test_flat_water_is_not_overturned_and_its_surface_is_found():
    x, y = _layer(0.0, 1.0, LEVEL)
    assert not _overturned(x, y, DX, 0.5, lambda x: 0.0, LEVEL)
    eta = _surface(x, y, DX, np.array([0.3, 0.6]))
    assert np.allclose(eta, LEVEL - DX / 2)


def test_a_jet_over_an_air_gap_is_a_plunging_breaker():
    x, y = _layer(0.0, 1.0, LEVEL)
    jx, jy = _layer(0.55, 0.7, LEVEL + 0.06, bottom=LEVEL + 0.01)  # a tongue of water above the surface...
    gap = (x > 0.55) & (x < 0.7) & (y > 0.1)  # ...over air down to y = 0.1
    x, y = np.concatenate([x[~gap], jx]), np.concatenate([y[~gap], jy])
    assert _overturned(x, y, DX, 0.5, lambda x: 0.0, LEVEL)
    # the same tongue resting on water (no gap) is not
    x2, y2 = _layer(0.0, 1.0, LEVEL)
    x2, y2 = np.concatenate([x2, jx]), np.concatenate([y2, jy])
    assert not _overturned(x2, y2, DX, 0.5, lambda x: 0.0, LEVEL)


def _jet_frames(tmp_path, u_jet, x_crest, times, falls_after, gap_from=0.0):
    """Frames of a crest at x_crest with a jet ahead of it at 0.8 H0 above still water, advancing at u_jet;
    it falls to 0.1 H0 after ``falls_after``; before ``gap_from`` the water under the jet is filled
    (a vertical face, not yet overturned)."""
    from tests.conftest import DECKS
    from wcsph.deck.load import load_deck
    from wcsph.io.vtu import PVDWriter, frame_name, write_frame

    deck = load_deck(DECKS / "solitary_beach.toml")
    H0 = deck.wavemaker.height
    pvd = PVDWriter(tmp_path / "particles.pvd")
    for k, t in enumerate(times):
        x, y = _layer(1.0, 6.0, LEVEL)
        cx, cy = _layer(x_crest - 0.05, x_crest, LEVEL + 1.2 * H0, bottom=LEVEL)
        y_jet = LEVEL + (0.8 * H0 if t <= falls_after + 1e-9 else 0.1 * H0)
        x1 = x_crest + 0.1 + u_jet * t
        jx, jy = _layer(x_crest, x1, y_jet, bottom=y_jet - 2 * DX)
        if t < gap_from - 1e-9:
            fx, fy = _layer(x_crest, x1, y_jet - 2 * DX, bottom=LEVEL)
            jx, jy = np.concatenate([jx, fx]), np.concatenate([jy, fy])
        xs, ys = np.concatenate([x, cx, jx]), np.concatenate([y, cy, jy])
        u = np.concatenate([np.zeros(x.size + cx.size), np.full(jx.size, u_jet)])
        n = xs.size
        fields = dict(
            x=xs,
            y=ys,
            u=u,
            v=np.zeros(n),
            rho=np.full(n, 1000.0),
            m=np.full(n, 1000.0 * DX * DX),
            kind=np.zeros(n, np.int8),
            id=np.arange(n),
        )
        write_frame(tmp_path / frame_name(k), fields, np.zeros(n))
        pvd.add(float(t), frame_name(k))
    return deck


def test_jet_tip_follows_a_synthetic_jet_and_stops_when_it_falls(tmp_path):
    from wcsph.tools.validation.beach import jet_tip

    u_jet = 1.7
    deck = _jet_frames(tmp_path, u_jet, 5.5, np.arange(0.0, 0.2001, 0.02), falls_after=0.12)
    track = jet_tip(tmp_path, deck, {"t_b": 0.0})
    assert len(track) == 7  # t = 0 .. 0.12; at 0.14 the jet is below H0/4
    assert np.allclose([j["u_tip"] for j in track], u_jet)
    speed = (track[-1]["x_tip"] - track[0]["x_tip"]) / (track[-1]["t"] - track[0]["t"])
    assert abs(speed / u_jet - 1) < 0.1  # the tip moves as its particles do (lattice steps)


def test_jet_tip_waits_for_an_air_gap_that_opens_late(tmp_path):
    """The vertical face (t_b) comes first and the jet overturns 8 frames later: the track runs from t_b
    to the last frame with a gap (it stopped after 5 gapless frames before it)."""
    from wcsph.tools.validation.beach import jet_tip

    deck = _jet_frames(tmp_path, 1.7, 5.5, np.arange(0.0, 0.3001, 0.02), falls_after=0.24, gap_from=0.16)
    track = jet_tip(tmp_path, deck, {"t_b": 0.0})
    assert len(track) == 13  # t = 0 .. 0.24
    assert track[-1]["t"] == pytest.approx(0.24)


def test_compare_scores_a_breaking_run_as_the_beach_analysis_does(tmp_path):
    import tomli_w

    from tests.conftest import DECKS
    from wcsph.deck.load import load_deck, read_toml
    from wcsph.io.vtu import PVDWriter, frame_name, write_frame
    from wcsph.tools.compare import compare
    from wcsph.tools.validation.beach import score

    data = read_toml(DECKS / "solitary_beach.toml")
    (tmp_path / "resolved.toml").write_text(tomli_w.dumps(data))
    deck = load_deck(tmp_path / "resolved.toml")
    pvd = PVDWriter(tmp_path / "particles.pvd")
    rows = ["# synthetic", "t,x_crest,eta_crest"]
    for k, t in enumerate(np.arange(0.6, 1.01, 0.1)):
        x, y = _layer(4.0, 6.5, LEVEL)
        xc = 4.5 + 1.5 * (t - 0.6)  # a crest moving up the slope, growing
        cx, cy = _layer(xc - 0.03, xc, LEVEL + 0.05 + 0.05 * t, bottom=LEVEL)
        xs, ys = np.concatenate([x, cx]), np.concatenate([y, cy])
        n = xs.size
        write_frame(
            tmp_path / frame_name(k),
            dict(
                x=xs,
                y=ys,
                u=np.zeros(n),
                v=np.zeros(n),
                rho=np.full(n, 1e3),
                m=np.full(n, 1e3 * DX * DX),
                kind=np.zeros(n, np.int8),
                id=np.arange(n),
            ),
            np.zeros(n),
        )
        pvd.add(float(t), frame_name(k))
        rows.append(f"{t},{xc},{0.05 + 0.05 * t}")
    (tmp_path / "crest.csv").write_text("\n".join(rows) + "\n")
    (tmp_path / "run.json").write_text('{"status": "done", "t": 1.0}')  # compare scores finished runs only
    want = score(tmp_path, deck)
    got = compare(tmp_path)["metrics"]
    assert got["x_b"] == pytest.approx(want["x_b"]) and got["breaker"] == want["breaker"]
    assert got["plunging"] == int(want["breaker"] == "plunging")
    assert got["Hb_over_hb_vs_grilli"] == pytest.approx(want["Hb_over_hb"] / want["grilli_Hb_over_hb"])
    assert (tmp_path / "metrics.json").exists()
