"""The command line as a user drives it: files, ParaView/pyvista readability, exit codes, messages.

In this process (``tests/cli_call.py``); the one-thread run of the bit-identity test is a real ``wcsph`` process."""

import json
import subprocess
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from tests.cli_call import wcsph
from tests.conftest import DECKS, WCSPH, env_threads

DAM = str(DECKS / "dam_break_martin_moyce.toml")
SMALL = ["--set", "particles.dx=0.0057", "--set", "time.t_end=0.03", "--set", "output.every=0.01"]


def wcsph_process(*args, env=None, cwd=None):
    """``wcsph ARGS`` as its own process (where the process is what is tested: its thread count)."""
    return subprocess.run([*WCSPH, *args], capture_output=True, text=True, env=env, cwd=cwd, timeout=600)


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "dam"
    r = wcsph("run", DAM, *SMALL, "--out", str(out))
    assert r.returncode == 0, r.stderr
    return out, r


def test_run_writes_the_promised_files(small_run):
    out, r = small_run
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "checkpoint.npz",
        "particles.pvd",
        "particles_000000.vtu",
        "particles_000001.vtu",
        "particles_000002.vtu",
        "particles_000003.vtu",
        "resolved.toml",
        "run.json",
        "surge_front.csv",
    ]
    info = json.loads((out / "run.json").read_text())
    for key in (
        "wcsph_version",
        "git_commit",
        "deck_hash",
        "numba_version",
        "threads",
        "n_particles",
        "n_fluid",
        "steps",
        "t_end",
        "wall_s",
        "compile_s",
        "particle_steps_per_s",
        "status",
    ):
        assert key in info, key
    assert info["status"] == "done" and info["steps"] > 10 and info["t"] >= 0.03
    assert info["particle_steps_per_s"] > 0 and info["n_fluid"] == 10 * 20
    assert "kernels" in r.stderr and "done:" in r.stderr  # batch mode: plain lines on stderr
    assert r.stderr.count("frame ") == 3


def test_pvd_lists_frames_with_physical_time_and_pyvista_reads_them(small_run):
    pv = pytest.importorskip("pyvista")
    out, _ = small_run
    root = ET.parse(out / "particles.pvd").getroot()
    times = [float(d.get("timestep")) for d in root.iter("DataSet")]
    assert times[0] == 0.0 and np.all(np.diff(times) > 0) and times[-1] >= 0.03
    assert [round(t, 2) for t in times] == [0.0, 0.01, 0.02, 0.03]
    reader = pv.get_reader(str(out / "particles.pvd"))
    assert np.allclose(reader.time_values, times)
    reader.set_active_time_value(times[-1])
    mesh = reader.read()[0]
    info = json.loads((out / "run.json").read_text())
    assert mesh.n_points == info["n_particles"]
    assert mesh["velocity"].shape == (info["n_particles"], 3)
    for name in ("pressure", "density", "kind", "id"):
        assert name in mesh.point_data
    assert np.array_equal(mesh["id"], np.arange(info["n_particles"]))  # frames are in id order
    assert set(np.unique(mesh["kind"])) == {0, 1}
    assert np.count_nonzero(mesh["kind"] == 0) == info["n_fluid"]


def test_resolved_deck_runs_again_to_the_same_result(small_run, tmp_path):
    out, _ = small_run
    r = wcsph("run", str(out / "resolved.toml"), "--out", str(tmp_path / "again"), "--quiet")
    assert r.returncode == 0, r.stderr
    a = meshio.read(out / "particles_000003.vtu")
    b = meshio.read(tmp_path / "again" / "particles_000003.vtu")
    assert np.array_equal(a.points, b.points)
    assert np.array_equal(a.point_data["density"], b.point_data["density"])


@pytest.mark.slow
def test_bit_identical_with_one_and_two_threads(small_run, tmp_path):
    out, _ = small_run
    r = wcsph_process("run", DAM, *SMALL, "--out", str(tmp_path / "t1"), "--quiet", env=env_threads(1))
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "t1" / "run.json").read_text())["threads"] == 1
    assert json.loads((out / "run.json").read_text())["threads"] == 2
    for frame in ("particles_000001.vtu", "particles_000003.vtu"):
        a, b = meshio.read(out / frame), meshio.read(tmp_path / "t1" / frame)
        assert np.array_equal(a.points, b.points)
        for key in ("velocity", "pressure", "density"):
            assert np.array_equal(a.point_data[key], b.point_data[key]), key


def test_check_prints_the_numbers_a_user_needs():
    r = wcsph("check", DAM, "--variant", "paper")  # the paper's table 1: a/dx = 50
    assert r.returncode == 0, r.stderr
    for word in (
        "particles: 6,",
        "5,000 fluid",
        "h: 0.001482 m",
        "c0: 10.5752",
        "B: 15976",
        "mass:",
        "first dt:",
        "steps: ~",
    ):
        assert word in r.stdout, word


@pytest.mark.parametrize(
    "args,fragment",
    [
        (["--set", "particles.dxx=0.01"], "did you mean 'dx'"),
        (["--set", "time.t_end=-1"], "time.t_end = -1"),
        (["--set", "nonsense"], "--set takes key.path=value"),
    ],
)
def test_bad_deck_exits_2_with_a_message_and_writes_nothing(tmp_path, args, fragment):
    out = tmp_path / "never"
    r = wcsph("run", DAM, *args, "--out", str(out))
    assert r.returncode == 2
    assert fragment in r.stderr and "Traceback" not in r.stderr
    assert not out.exists()


def test_missing_and_broken_deck_files(tmp_path):
    r = wcsph("check", str(tmp_path / "nope.toml"))
    assert r.returncode == 2 and "deck file not found" in r.stderr and "Traceback" not in r.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x'\n[particles\n")
    r = wcsph("check", str(bad))
    assert r.returncode == 2 and "not valid TOML" in r.stderr and "Traceback" not in r.stderr


def test_refuses_to_overwrite_an_earlier_run(small_run):
    out, _ = small_run
    before = (out / "run.json").read_bytes()
    r = wcsph("run", DAM, *SMALL, "--out", str(out))
    assert r.returncode == 2 and "--force" in r.stderr and "Traceback" not in r.stderr
    assert (out / "run.json").read_bytes() == before


def test_unstable_run_exits_3_names_the_failure_and_keeps_its_frames(tmp_path):
    out = tmp_path / "boom"
    r = wcsph(
        "run",
        DAM,
        *SMALL,
        "--set",
        "time.cfl=6.0",
        "--set",
        "physics.viscosity.alpha=0.0",
        "--set",
        "physics.density_filter.kind=none",
        "--out",
        str(out),
    )
    assert r.returncode == 3, r.stderr
    assert "unstable at step" in r.stderr and "particle" in r.stderr and "Traceback" not in r.stderr
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "failed" and "unstable at step" in info["reason"]
    assert info["failed_particle"] >= 0
    root = ET.parse(out / "particles.pvd").getroot()
    frames = [d.get("file") for d in root.iter("DataSet")]
    assert len(frames) >= 2  # t = 0 and the last good state
    last = meshio.read(out / frames[-1])
    assert np.all(np.isfinite(last.points)) and np.all(np.isfinite(last.point_data["density"]))


def test_schema_command_prints_json_schema():
    r = wcsph("schema")
    assert r.returncode == 0
    schema = json.loads(r.stdout)
    assert schema["title"] == "Deck" and "particles" in schema["properties"]


def test_force_replaces_only_what_wcsph_wrote(small_run, tmp_path):
    import shutil

    out = tmp_path / "copy"
    shutil.copytree(small_run[0], out)
    (out / "my_notes.txt").write_text("mine")
    (out / "particles_000099.vtu").write_text("stale frame of an earlier run")
    r = wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.01", "--out", str(out), "--force", "--quiet")
    assert r.returncode == 0, r.stderr
    assert (out / "my_notes.txt").read_text() == "mine"
    assert not (out / "particles_000099.vtu").exists()
    assert len(list(out.glob("particles_*.vtu"))) == 2


def test_output_path_that_is_a_file_is_a_clear_error(tmp_path):
    f = tmp_path / "afile"
    f.write_text("x")
    r = wcsph("run", DAM, *SMALL, "--out", str(f / "sub"))
    assert r.returncode == 5 and "cannot create" in r.stderr and "Traceback" not in r.stderr
    assert f.read_text() == "x"


def test_compare_scores_the_run_against_its_deck_reference(small_run):
    from wcsph.tools.reference import read_csv
    from wcsph.tools.validation.surge import nondimensional, score

    out, _ = small_run
    r = wcsph("compare", str(out))
    assert r.returncode == 0, r.stderr
    assert "against surge_front" in r.stdout and "rms" in r.stdout
    metrics = json.loads((out / "metrics.json").read_text())["metrics"]
    _, d = read_csv(out / "surge_front.csv")
    T, Z = nondimensional(d["t"], d["x_front"], 0.057, 0.114)
    want = score(T, Z)
    assert metrics["rms"] == pytest.approx(want.rms) and metrics["shift"] == pytest.approx(want.shift)


def test_compare_without_a_reference_or_a_run_exits_2(small_run, tmp_path):
    r = wcsph("compare", str(tmp_path))
    assert r.returncode == 2 and "not a wcsph run folder" in r.stderr and "Traceback" not in r.stderr
    import shutil

    run = tmp_path / "noref"
    shutil.copytree(small_run[0], run)
    text = (run / "resolved.toml").read_text()
    (run / "resolved.toml").write_text(text.split("[reference]")[0])
    r = wcsph("compare", str(run))
    assert r.returncode == 2 and "names no [reference]" in r.stderr


def test_a_users_file_named_like_a_gauge_is_not_overwritten_without_force(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "surge_front.csv").write_text("my own data\n")
    r = wcsph("run", DAM, *SMALL, "--out", str(out))
    assert r.returncode == 2 and "surge_front.csv" in r.stderr and "--force" in r.stderr
    assert (out / "surge_front.csv").read_text() == "my own data\n" and sorted(p.name for p in out.iterdir()) == [
        "surge_front.csv"
    ]


@pytest.mark.parametrize(
    "args,key,fragment",
    [
        (["--set", "derived.c0=1.0"], "derived.c0", "physics.eos.coef"),
        (
            ["--set", "physics.viscosity.kind=none"],
            "physics.viscosity.alpha",
            "--set 'physics.viscosity={kind = \"none\"}'",
        ),
        (["--set", 'name=""'], "name", "must be a file name"),
        (["--set", 'name="../../elsewhere"'], "name", "must be a file name"),
        (["--set", 'gauges[0].name="a/b"'], "gauges[0].name", "must be a file name"),
        (["--set", 'gauges[0].name="removed"'], "gauges[0].name", "removed.csv"),
    ],
)
def test_overrides_that_would_be_ignored_or_misread_are_refused(tmp_path, args, key, fragment):
    r = wcsph("run", DAM, *SMALL, *args, "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and key in r.stderr and fragment in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


def test_check_validates_every_variant_and_names_it(tmp_path):
    text = open(DAM).read().replace("[variants.paper]", '[variants.paper]\n"time.cfll" = 0.3', 1)
    assert text != open(DAM).read()
    deck = tmp_path / "deck.toml"
    deck.write_text(text)
    r = wcsph("check", str(deck))
    assert r.returncode == 2 and "variants.paper: time.cfll" in r.stderr and "did you mean 'cfl'" in r.stderr
    r = wcsph("run", str(deck), "--variant", "paper", "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and "--variant paper" in r.stderr and not (tmp_path / "out").exists()


def test_compare_on_a_run_too_short_to_score_is_one_clear_line(tmp_path):
    out = tmp_path / "short"
    assert (
        wcsph(
            "run", DAM, *SMALL, "--set", "time.t_end=0.005", "--set", "output.every=0.005", "--out", str(out), "--quiet"
        ).returncode
        == 0
    )
    r = wcsph("compare", str(out))
    assert r.returncode == 1 and "cannot be scored" in r.stderr and "t_end = 0.005" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and "Warning" not in r.stderr and not (out / "metrics.json").exists()


def test_a_missing_sweep_file_is_named_as_the_sweep(tmp_path):
    r = wcsph("sweep", str(tmp_path / "nope.toml"))
    assert r.returncode == 2 and "SWEEP" in r.stderr and "sweep file not found" in r.stderr, r.stderr


def test_compare_names_a_missing_gauge_file(small_run, tmp_path):
    import shutil

    out = tmp_path / "copy"
    shutil.copytree(small_run[0], out)
    (out / "surge_front.csv").unlink()
    r = wcsph("compare", str(out))
    assert r.returncode == 1 and "surge_front.csv is missing" in r.stderr and "Traceback" not in r.stderr, r.stderr
