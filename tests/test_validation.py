"""Physics against data, coarse versions of the paper's cases: a hydrostatic tank, the dam break and the square
column against Martin & Moyce, the flap wavemaker against linear theory, the beach against the SGN equations
(the solitary piston's is in test_wavemakers.py)."""

import numpy as np
import pytest

from tests.conftest import DECKS, tank_deck
from wcsph.deck.load import load_deck
from wcsph.driver.progress import Reporter
from wcsph.driver.simulation import run
from wcsph.engine.solver import Solver
from wcsph.scene.build import build
from wcsph.tools.reference import read_csv
from wcsph.tools.validation.surge import nondimensional, score


@pytest.mark.slow
@pytest.mark.parametrize("layout", ["staggered", "lattice"])
def test_hydrostatic_tank_settles_to_rho_g_depth(layout):
    H, W, dx = 0.1, 0.2, 0.004
    deck = tank_deck(dx=dx, width=W, depth=H, **{"boundaries.layout": f'"{layout}"', "time.t_end": 1.0})
    scene = build(deck)
    solver = Solver(scene)
    s = solver.state
    samples = []
    while solver.t < 1.0:
        solver.step()
        if solver.t > 0.7 and solver.step_no % 20 == 0:  # average out the remaining acoustic ringing
            fl = s.kind == 0
            order = np.argsort(s.id[fl])
            samples.append((s.x[fl][order].copy(), s.y[fl][order].copy(), s.p[fl][order].copy()))
    x = np.mean([a[0] for a in samples], axis=0)
    y = np.mean([a[1] for a in samples], axis=0)
    p = np.mean([a[2] for a in samples], axis=0)
    fl = s.kind == 0
    # no particle through a wall
    assert np.all(s.x[fl] > 0.0) and np.all(s.x[fl] < W) and np.all(s.y[fl] > 0.0)
    # interior pressure within 2 % of rho g (H - y)
    h = scene.derived.h
    inner = (x > 3 * h) & (x < W - 3 * h) & (y > 3 * h) & (y < H - 3 * h)
    expect = 1000.0 * 9.81 * (H - y[inner])
    err = np.abs(p[inner] - expect) / (1000.0 * 9.81 * H)
    assert inner.sum() > 100
    print(f"hydrostatic {layout}: max error {err.max():.4f} of rho g H, mean {err.mean():.4f}")
    assert err.max() < 0.02, err.max()
    # and it is at rest
    assert np.abs(s.u[fl]).max() < 0.02 * (9.81 * H) ** 0.5


@pytest.mark.slow
@pytest.mark.parametrize("integrator", ["predictor_corrector", "verlet"])
def test_coarse_dam_break_against_martin_moyce(tmp_path, integrator):
    # a/dx = 20 (the paper's resolution is a/dx = 50: `make validate`); Verlet (one RHS per step) meets the goal
    # the predictor-corrector meets
    deck = load_deck(
        DECKS / "dam_break_martin_moyce.toml",
        ["particles.dx=0.00285", "output.enabled=false", f'time.integrator="{integrator}"'],
    )
    info = run(build(deck), tmp_path, Reporter("quiet"))
    assert info["status"] == "done"
    _, d = read_csv(tmp_path / "surge_front.csv")
    a = deck.fluid[0].x[1]
    T, Z = nondimensional(d["t"], d["x_front"], a, deck.fluid[0].y[1])
    # Ritter's dry-bed solution (Z = 1 + 2T) bounds any real front from above
    assert np.all(Z <= 1 + 2 * T + 0.03)
    assert Z.max() > 3.9  # reaches the far wall (Z = 4) within t_end
    s = score(T, Z)
    # measured at this resolution: rms 5.0 %, 2.5 % after a shift of +0.09
    assert s.points >= 13
    assert s.rms < 0.06 and s.rms_shifted < 0.03, s
    assert 0.0 < s.shift < 0.25


@pytest.mark.validation
def test_coarse_flap_waves_against_linear_theory(tmp_path):
    # case 3 at d/10 (the deck: d/20; `make validate`: d/20 and d/40), to 24 s, scored as the validation does:
    # waves 2 and 3 one wavelength from the flap, by the mass gauge. Measured: H = 0.925, 0.961 of the target,
    # T = 1.014, 0.984 (the two together 0.999), first harmonic 2 a1 = 0.896 H; without the gradient correction
    # 0.815, 0.791 and 0.785
    from wcsph.tools.validation.flap import score as flap_score

    deck = load_deck(DECKS / "flap_waves.toml", ["particles.dx=0.4", "time.t_end=24.0", "output.enabled=false"])
    info = run(build(deck), tmp_path, Reporter("quiet"))
    assert info["status"] == "done"
    res, _ = flap_score(tmp_path, deck)
    assert res["gauge_surface"] == "mass"
    assert all(abs(1 - r) < 0.10 for r in res["H_ratio"]), res["H_ratio"]
    assert all(abs(1 - r) < 0.025 for r in res["T_ratio"]), res["T_ratio"]
    assert abs(1 - res["T_train_ratio"]) < 0.01, res["T_train_ratio"]
    assert res["first_harmonic_ratio"] > 0.85


@pytest.mark.slow
def test_flap_waves_near_the_paddle_against_linear_theory(flap_run):
    """The smaller check that stands in `make test` for the flap run to 24 s above (`make test-validation`): the
    shared flap run (d/8 to 15 s, conftest's ``flap_run``) scored as the validation scores its near gauge, two depths
    out: the waves after the one-period ramp have the target height within 10 % and its period within 2.5 %, the
    24-s run's bounds one wavelength out. Measured: the second wave's H 0.975, T 1.005 of the target."""
    from wcsph.tools.validation.flap import score as flap_score

    deck = load_deck(flap_run / "resolved.toml")
    res, _ = flap_score(flap_run, deck)
    near = res["near"]
    assert near["gauge"] == "eta_2d" and len(near["H_ratio"]) >= 1, near
    assert all(abs(1 - r) < 0.10 for r in near["H_ratio"]), near["H_ratio"]
    assert all(abs(1 - r) < 0.025 for r in near["T_ratio"]), near["T_ratio"]


@pytest.mark.slow
@pytest.mark.parametrize(
    "variant, rms, shifted",
    [
        # the shipped default, a/20 with alpha = 0.3: measured 3.2 % as run, 2.8 % after +0.025 (`make pareto`)
        ("default", 0.05, 0.04),
        # the paper's laminar + SPS at the same a/20: the front leads (8.1 % as run) but its shape is the
        # experiment's (1.3 % after +0.12); at the paper's dx = 0.5 cm: 11.8 % and 1.3 % after +0.175
        ("laminar_sps", None, 0.03),
    ],
)
def test_coarse_square_column_against_martin_moyce(tmp_path, variant, rms, shifted):
    # case 2 (Issa's square column a = 30 cm in a 90 cm tank) at the deck's a/20, against Martin & Moyce's
    # n = 1 data up to Z = 3, scored as `make validate` scores the paper's settings
    from wcsph.deck.load import read_toml, variant_overrides

    sets = ["output.enabled=false"]
    if variant == "laminar_sps":  # the paper variant's viscosity, at the deck's a/20 rather than the variant's dx
        paper = variant_overrides(read_toml(DECKS / "dam_break_issa.toml"), "paper")
        sets += [s for s in paper if s.startswith("physics.viscosity=")]
    deck = load_deck(DECKS / "dam_break_issa.toml", sets)
    assert deck.physics.viscosity.kind == ("artificial" if variant == "default" else "laminar_sps")
    info = run(build(deck), tmp_path, Reporter("quiet"))
    assert info["status"] == "done"
    _, d = read_csv(tmp_path / "surge_front.csv")
    a = deck.fluid[0].x[1] - deck.fluid[0].x[0]
    T, Z = nondimensional(d["t"], d["x_front"], a, deck.fluid[0].y[1])
    assert np.all(Z <= 1 + 2 * T + 0.03)  # Ritter's dry-bed front bounds it
    assert Z.max() > 2.9  # past the last scored point (Z = 3) within t_end
    s = score(T, Z, reference=deck.reference.file, z_max=deck.reference.z_max)
    assert s.points >= 10
    print(f"square column {variant}: rms {s.rms:.2%}, {s.rms_shifted:.2%} after {s.shift:+.3f}")
    if rms is not None:
        assert s.rms < rms, s
    assert s.rms_shifted < shifted, s
    assert 0.0 <= s.shift < 0.25, s  # the simulated front leads the gate-released experiment


@pytest.mark.validation
def test_coarse_beach_shoals_as_the_sgn_equations_and_breaks_on_the_slope(tmp_path):
    # cases 5-7 at dx = 2 cm (h0/10; the paper's 0.5 cm is `make validate-beach-paper`), H0/h0 = 0.4, to just
    # after the wave's highest crest (4.70 s at this dx), scored as the validation does. Measured (the same here
    # as in `make pareto`, which runs to 6 s): crest at the toe 0.960 H0, within 5.5 % of the Serre-Green-Naghdi
    # crest where h >= h0/2, highest crest 1.107 H_toe at x = 6.13 m (no vertical face or air gap: the breaker
    # type needs 1 cm or finer), no leak
    from wcsph.tools.validation.beach import score as beach_score

    deck = load_deck(DECKS / "solitary_beach.toml", ["particles.dx=0.02", "time.t_end=5.1"])
    info = run(build(deck), tmp_path, Reporter("quiet"))
    assert info["status"] == "done"
    assert info["health"]["leaked_max"] == 0
    res = beach_score(tmp_path, deck)
    H0, h0 = deck.wavemaker.height, deck.wavemaker.depth
    shoreline = res["x_toe"] + h0 / res["slope"]
    print("beach at 2 cm:", {k: res.get(k) for k in ("H_toe", "sgn_max_rel_dev_gradual", "x_b", "H_b", "breaker")})
    assert 0.92 < res["H_toe"] / H0 < 1.05, res["H_toe"]
    assert res["sgn_max_rel_dev_gradual"] < 0.08, res["sgn_max_rel_dev_gradual"]
    # the crest grows up the slope: the highest crest is past the toe and above the toe's crest
    assert res["x_toe"] + 1.0 < res["x_b"] < shoreline, res["x_b"]
    assert res["H_b"] > 1.05 * res["H_toe"], (res["H_b"], res["H_toe"])


@pytest.mark.slow
def test_a_solitary_wave_shoals_up_the_slope_as_sgn_and_nothing_leaks(tmp_path):
    """The smaller check that stands in `make test` for the beach at 2 cm and the coarse shoaling run above (both
    `make test-validation`): the breaking-beach deck at dx = 2.5 cm (h0/8), H0/h0 = 0.4, to t = 3.6 s, when the
    crest has just climbed onto the slope. No fluid through the sloping bed, the crest within the 2 cm run's 8 % of
    the Serre-Green-Naghdi crest where h >= h0/2, and it grows on the slope (over 1.05 of its height at the toe).
    Measured: 4.4 % and 1.070 (at this dx and time the crest at the toe is 0.87 H0; at 2 cm, 0.96)."""
    from wcsph.tools.validation.beach import score as beach_score

    deck = load_deck(DECKS / "solitary_beach.toml", ["particles.dx=0.025", "time.t_end=3.6"])
    info = run(build(deck), tmp_path, Reporter("quiet"))
    assert info["status"] == "done"
    assert info["health"]["leaked_max"] == 0
    res = beach_score(tmp_path, deck)
    assert res["sgn_max_rel_dev_gradual"] < 0.08, res["sgn_max_rel_dev_gradual"]
    assert res["x_b"] > res["x_toe"], res["x_b"]
    assert res["H_b"] > 1.05 * res["H_toe"], (res["H_b"], res["H_toe"])
