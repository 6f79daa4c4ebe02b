"""checks.out_of_domain = "remove": fluid that leaves the domain is taken out, listed and accounted for,
the run goes on (and resumes bit for bit); the default still stops on the first such particle."""

import json
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest
import tomli_w

from tests.cli_call import wcsph
from wcsph.deck.load import load_deck, read_toml
from wcsph.io import checkpoint
from wcsph.tools.reference import read_csv

# a 20 x 10 cm block on a 40 cm plate with a back wall and a free end: the fluid runs off the end
SPILL = {
    "name": "spill",
    "particles": {"dx": 0.01},
    "fluid": [{"kind": "block", "x": [0.0, 0.2], "y": [0.0, 0.1]}],
    "boundaries": {"walls": [{"kind": "polyline", "points": [[0.0, 0.3], [0.0, 0.0], [0.4, 0.0]]}]},
    "physics": {"viscosity": {"kind": "artificial", "alpha": 0.1}},
    "time": {"t_end": 0.5},
    "output": {"every": 0.05},
    "checkpoint": {"every_frames": 1},
    "checks": {"out_of_domain": "remove"},
    # a mass gauge measures from the start's state, which a resumed run must rebuild, not take from the checkpoint
    "gauges": [{"kind": "elevation", "name": "mass", "every": 0.05, "x": 0.1, "level": 0.1, "surface": "mass"}],
}


def _deck(tmp_path, **checks):
    data = json.loads(json.dumps(SPILL))
    data["checks"].update(checks)
    path = tmp_path / "spill.toml"
    path.write_text(tomli_w.dumps(data))
    return path


def _frames(out):
    return [d.get("file") for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]


@pytest.mark.slow
def test_fluid_leaving_the_domain_is_removed_listed_and_accounted_for(tmp_path):
    out = tmp_path / "run"
    r = wcsph("run", str(_deck(tmp_path)), "--out", str(out), "--progress", "plain")  # (--quiet: no warnings)
    assert r.returncode == 0, r.stderr
    health = json.loads((out / "run.json").read_text())["health"]
    notes, rows = read_csv(out / "removed.csv")
    n = health["removed"]
    assert n == rows["id"].size > 20 and f"{n} fluid particles left the domain" in r.stderr
    assert health["removed_through_walls"] == 0 == rows["through_wall"].sum()  # over the free end, not through
    assert health["class"] == "stable"
    resolved = read_toml(out / "resolved.toml")
    xmin, xmax, ymin, ymax = resolved["derived"]["domain"]
    x, y = rows["x"], rows["y"]
    assert np.all((x < xmin) | (x > xmax) | (y < ymin) | (y > ymax))  # each was outside when removed
    assert np.all(np.diff(rows["t"]) >= 0) and np.all(np.isfinite(rows["rho"]))
    # mass: what is left plus what was removed is what there was
    first, last = (meshio.read(out / f) for f in (_frames(out)[0], _frames(out)[-1]))
    fluid0 = first.point_data["id"][first.point_data["kind"] == 0]
    fluid1 = last.point_data["id"][last.point_data["kind"] == 0]
    gone = rows["id"].astype(np.int64)
    assert np.intersect1d(fluid1, gone).size == 0 and np.unique(gone).size == gone.size
    assert np.array_equal(np.sort(np.concatenate([fluid1, gone])), np.sort(fluid0))
    from wcsph.scene.build import build

    init = build(load_deck(out / "resolved.toml"), tmp_path).state  # masses by id (hydrostatic: not all equal)
    m0 = np.zeros(init.id.max() + 1)
    m0[init.id] = init.m
    assert abs(health["removed_mass"] - m0[gone].sum()) <= 1e-12 * m0[gone].sum()
    end, _ = checkpoint.read(out / "checkpoint.npz")
    kept = end["kind"] == 0
    assert abs(end["m"][kept].sum() + health["removed_mass"] - init.m[init.kind == 0].sum()) <= 1e-12 * init.m.sum()
    assert last.points.shape[0] == first.points.shape[0] - n  # walls all kept


def test_the_default_stops_at_the_first_fluid_particle_outside(tmp_path):
    out = tmp_path / "run"
    r = wcsph("run", str(_deck(tmp_path, out_of_domain="stop")), "--out", str(out), "--quiet")
    assert r.returncode == 3 and "position outside the domain" in r.stderr and "Traceback" not in r.stderr
    assert not (out / "removed.csv").exists()


@pytest.mark.slow
def test_a_run_resumed_after_removals_is_bit_identical_to_a_straight_run(tmp_path):
    deck = str(_deck(tmp_path))
    straight, split = tmp_path / "straight", tmp_path / "split"
    assert wcsph("run", deck, "--out", str(straight), "--quiet").returncode == 0
    r = wcsph("run", deck, "--set", "time.t_end=0.3", "--out", str(split), "--quiet")
    assert r.returncode == 0, r.stderr
    _, early = read_csv(split / "removed.csv")
    ck, _ = checkpoint.read(split / "checkpoint.npz")
    n0 = json.loads((split / "run.json").read_text())["n_particles"]
    assert early["id"].size > 0 and ck["x"].size == n0 - early["id"].size  # removed before the checkpoint
    r = wcsph("run", deck, "--resume", str(split), "--quiet")
    assert r.returncode == 0, r.stderr
    assert (straight / "removed.csv").read_text() == (split / "removed.csv").read_text()
    assert (straight / "mass.csv").read_text() == (split / "mass.csv").read_text()
    _, g = read_csv(straight / "mass.csv")
    assert abs(g["eta"][0]) < 1e-3 and g["eta"][-1] < -0.03  # the block slumps and runs off the plate
    a, b = (meshio.read(d / _frames(d)[-1]) for d in (straight, split))
    assert np.array_equal(a.points, b.points)
    for key in ("velocity", "density", "id"):
        assert np.array_equal(a.point_data[key], b.point_data[key]), key
    ha, hb = (json.loads((d / "run.json").read_text())["health"] for d in (straight, split))
    assert ha["removed"] == hb["removed"] and ha["removed_mass"] == hb["removed_mass"]


def test_after_a_removal_the_neighbour_list_is_every_pair_within_the_radius(tmp_path):
    """Solver.remove against brute force: the list holds exactly the pairs of kept particles closer than the
    search radius at the last build, in the kept particles' new numbering."""
    from wcsph.engine.solver import Solver
    from wcsph.scene.build import build

    deck = load_deck(_deck(tmp_path))
    solver = Solver(build(deck, tmp_path))
    solver.prepare()
    for _ in range(30):
        solver.step()
    s = solver.state
    gone = (s.kind == 0) & (np.arange(s.n) % 7 == 3)
    ids = s.id[~gone].copy()
    solver.remove(gone)
    s, ns = solver.state, solver.search
    assert np.array_equal(s.id, ids) and s.n == ids.size
    d2 = (solver.xb[:, None] - solver.xb[None, :]) ** 2 + (solver.yb[:, None] - solver.yb[None, :]) ** 2
    near = (d2 < ns.radius**2) & ~np.eye(s.n, dtype=bool)
    for a in range(s.n):
        assert set(ns.nbr[a, : ns.nn[a]].tolist()) == set(np.flatnonzero(near[a]).tolist()), a
    assert np.all(s.p[s.kind == 0] != 0.0) or np.any(s.rho != solver.prm.rho0)  # the EOS was evaluated
    solver.step()  # and it steps on
    assert np.all(np.isfinite(s.x))


@pytest.mark.slow
def test_removed_particles_that_went_through_a_wall_still_count_against_leak_stop(tmp_path):
    """The soft dam break of test_health leaks through the bed; removing what falls out of the domain does not
    hide the leak: the removed count as through a wall, and over checks.leak_stop the run stops (exit 3)."""
    from tests.conftest import DECKS

    sets = [
        "--set",
        "particles.dx=0.00285",
        "--set",
        "physics.eos.coef=3.0",
        "--set",
        "time.cfl=0.1",
        "--set",
        "checks.rho_band=[0.5, 2.0]",
        "--set",
        'checks.out_of_domain="remove"',
    ]
    r = wcsph("run", str(DECKS / "dam_break_martin_moyce.toml"), *sets, "--out", str(tmp_path), "--quiet")
    health = json.loads((tmp_path / "run.json").read_text())["health"]
    _, rows = read_csv(tmp_path / "removed.csv")
    assert health["class"] == "leaking" and health["removed"] == rows["id"].size >= 1
    assert health["removed_through_walls"] == rows["through_wall"].sum() == rows["id"].size  # all sank through the bed
    assert r.returncode == 3 and "particles through a wall" in r.stderr and "of them removed" in r.stderr
    assert health["leaked_max"] > 0.01 * json.loads((tmp_path / "run.json").read_text())["n_fluid"]


@pytest.mark.slow
def test_fluid_leaving_the_density_band_is_removed_with_its_mass_accounted_for(tmp_path):
    """c0 = 3 v_max: the dam break's foot sinks into the bed below 0.8 rho0 at t ~ 0.1 s.  By default that stops
    the run, naming the cause (the fluid outruns c0 / 3.3: raise physics.eos.coef), not removal, which would hide
    it; with checks.out_of_band = "remove" those particles go to removed.csv
    (out_of_band = 1, their density outside the band), the run reaches t_end, and the fluid mass left plus the
    mass removed is the mass at the start."""
    from tests.conftest import DECKS

    deck = str(DECKS / "dam_break_martin_moyce.toml")
    sets = ("--set", "physics.eos.coef=3.0", "--set", "time.cfl=0.2", "--set", "output.every=0.05")
    stop = tmp_path / "stop"
    r = wcsph("run", deck, *sets, "--out", str(stop), "--quiet")
    assert r.returncode == 3 and "density outside checks.rho_band" in r.stderr, r.stderr
    assert "raise physics.eos.coef (now 3)" in r.stderr and '"remove"' not in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    out = tmp_path / "remove"
    r = wcsph("run", deck, *sets, "--set", "checks.out_of_band=remove", "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    info = json.loads((out / "run.json").read_text())
    _, rows = read_csv(out / "removed.csv")
    n = rows["id"].size
    health = info["health"]
    assert n > 0 and health["removed"] == health["removed_out_of_band"] == n
    rho0 = load_deck(deck).particles.rho0
    assert np.all(rows["out_of_band"] == 1) and np.all((rows["rho"] < 0.8 * rho0) | (rows["rho"] > 1.25 * rho0))
    ck, _ = checkpoint.read(out / "checkpoint.npz")
    from wcsph.scene.build import build

    start = build(load_deck(out / "resolved.toml")).state  # c0 sets the hydrostatic density, hence the masses
    m0 = start.m[start.kind == 0].sum()
    assert ck["x"].size == start.x.size - n
    assert ck["m"][ck["kind"] == 0].sum() + health["removed_mass"] == pytest.approx(m0, rel=1e-12)


@pytest.mark.slow
def test_resuming_a_removed_csv_from_before_out_of_band_gets_the_column_filled(tmp_path):
    """A removed.csv written before the out_of_band column (nine columns): on resume its header and units
    become this version's and its rows get out_of_band = 0 (they left the domain), so every row has ten."""
    deck = str(_deck(tmp_path))
    out = tmp_path / "run"
    assert wcsph("run", deck, "--set", "time.t_end=0.3", "--out", str(out), "--quiet").returncode == 0
    path = out / "removed.csv"
    old = []
    for line in path.read_text().splitlines():
        if line.startswith("# units:"):
            line = line.rsplit(", out_of_band", 1)[0]
        elif not line.startswith("#"):
            line = line.rsplit(",", 1)[0]
        old.append(line + "\n")
    path.write_text("".join(old))
    r = wcsph("run", deck, "--resume", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    notes, rows = read_csv(path)
    assert "out_of_band" in notes[1] and rows["out_of_band"].size == rows["id"].size > 0
    assert np.all(rows["out_of_band"] == 0)
    body = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    assert body[0].endswith(",out_of_band") and all(line.count(",") == 9 for line in body)
    path.write_text("".join(line.replace(",through_wall", ",wall") for line in old))  # not a prefix: refused
    r = wcsph("run", deck, "--set", "time.t_end=0.6", "--resume", str(out), "--quiet")
    assert r.returncode == 2 and "--resume" in r.stderr and "Traceback" not in r.stderr
