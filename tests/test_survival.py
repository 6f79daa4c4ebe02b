"""Runs that survive: resume is bit-identical, kill -9 leaves valid files, signals checkpoint, full disks fail
cleanly.  Signals and kill -9 go to real ``wcsph`` processes; the rest runs in this process (tests/cli_call.py)."""

import json
import os
import random
import signal
import subprocess
import time
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from tests.cli_call import wcsph
from tests.conftest import DECKS, WCSPH
from wcsph.io import checkpoint
from wcsph.tools.reference import read_csv

DAM = str(DECKS / "dam_break_martin_moyce.toml")
SMALL = ["--set", "particles.dx=0.0057", "--set", "output.every=0.005", "--set", "checkpoint.every_frames=1"]


def _pvd(out):
    root = ET.parse(out / "particles.pvd").getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def _assert_valid_folder(out):
    entries = _pvd(out)  # valid XML
    times = [t for t, _ in entries]
    assert np.all(np.diff(times) > 0), times  # no duplicated times
    for _, f in entries:
        m = meshio.read(out / f)  # every listed frame is whole
        assert np.all(np.isfinite(m.points))
    json.loads((out / "run.json").read_text())  # valid JSON
    if (out / "surge_front.csv").exists():
        _, g = read_csv(out / "surge_front.csv")
        assert np.all(np.diff(g["t"]) > 0)


# laminar + SPS carries its lagged stress from step to step, Antuono's diffusion its lagged density
# gradient, Verlet its level n-1: the checkpoint must hold them; the gradient correction carries nothing (it is
# rebuilt each step)
@pytest.mark.slow
@pytest.mark.parametrize(
    "viscosity",
    [
        [],
        ["--set", 'physics.viscosity={kind="laminar_sps"}'],
        ["--set", 'physics.density_diffusion.kind="antuono"', "--set", 'time.integrator="predictor_corrector"'],
        ["--set", 'physics.shifting.kind="fickian"'],
        ["--set", 'physics.gradient_correction.kind="kgc"'],
        ["--set", 'time.integrator="verlet"', "--set", "time.verlet_every=7"],
    ],
    ids=["artificial", "laminar_sps", "antuono", "shifting", "kgc", "verlet"],
)
def test_resumed_run_is_bit_identical_to_a_straight_run(tmp_path, viscosity):
    straight, split = tmp_path / "straight", tmp_path / "split"
    small = [*SMALL, *viscosity]
    r = wcsph("run", DAM, *small, "--set", "time.t_end=0.04", "--out", str(straight), "--quiet")
    assert r.returncode == 0, r.stderr
    r = wcsph("run", DAM, *small, "--set", "time.t_end=0.02", "--out", str(split), "--quiet")
    assert r.returncode == 0, r.stderr
    steps_half = json.loads((split / "run.json").read_text())["steps"]
    r = wcsph("run", DAM, *small, "--set", "time.t_end=0.04", "--resume", str(split), "--quiet")
    assert r.returncode == 0, r.stderr
    a, b = json.loads((straight / "run.json").read_text()), json.loads((split / "run.json").read_text())
    assert b["resumed_at_step"] == steps_half and a["steps"] == b["steps"] and a["t"] == b["t"]
    assert steps_half > 0.4 * a["steps"]
    for (ta, _fa), (tb, _fb) in zip(_pvd(straight), _pvd(split)):
        assert ta == tb
    last_a, last_b = meshio.read(straight / _pvd(straight)[-1][1]), meshio.read(split / _pvd(split)[-1][1])
    assert np.array_equal(last_a.points, last_b.points)
    for key in ("velocity", "density", "pressure"):
        assert np.array_equal(last_a.point_data[key], last_b.point_data[key]), key
    ca, _ = checkpoint.read(straight / "checkpoint.npz")
    cb, _ = checkpoint.read(split / "checkpoint.npz")
    for key in ca:
        assert np.array_equal(ca[key], cb[key]), key
    ga = (straight / "surge_front.csv").read_text()
    gb = (split / "surge_front.csv").read_text()
    assert ga == gb
    _assert_valid_folder(split)


@pytest.mark.slow
def test_resume_refuses_a_changed_deck(tmp_path):
    out = tmp_path / "run"
    assert wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.01", "--out", str(out), "--quiet").returncode == 0
    r = wcsph(
        "run", DAM, *SMALL, "--set", "time.t_end=0.02", "--set", "physics.viscosity.alpha=0.5", "--resume", str(out)
    )
    assert r.returncode == 2 and "physics.viscosity.alpha" in r.stderr and "Traceback" not in r.stderr
    r = wcsph("run", DAM, "--resume", str(tmp_path / "nothing"))
    assert r.returncode == 2 and "no such folder" in r.stderr and not (tmp_path / "nothing").exists()
    (tmp_path / "empty").mkdir()
    r = wcsph("run", DAM, "--resume", str(tmp_path / "empty"))
    assert r.returncode == 2 and "no checkpoint.npz" in r.stderr


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_finishes_the_step_and_checkpoints(tmp_path, sig):
    out = tmp_path / "run"
    p = subprocess.Popen(
        [
            *WCSPH,
            "run",
            DAM,
            *SMALL,
            "--set",
            "time.t_end=2.0",
            "--set",
            "checkpoint.every_frames=0",
            "--out",
            str(out),
            "--quiet",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 120
    while not (out / "particles_000002.vtu").exists() and time.time() < deadline:
        time.sleep(0.05)
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 4, err
    assert "checkpoint written" in err and "Traceback" not in err
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "interrupted"
    _, meta = checkpoint.read(out / "checkpoint.npz")
    assert meta["solver"]["t"] == info["t"] and _pvd(out)[-1][0] == info["t"]
    _assert_valid_folder(out)


@pytest.mark.slow
def test_kill_9_at_random_moments_leaves_valid_files_and_resumes(tmp_path):
    rng = random.Random(1234)
    for trial in range(3):
        out = tmp_path / f"k{trial}"
        p = subprocess.Popen(
            [*WCSPH, "run", DAM, *SMALL, "--set", "time.t_end=0.3", "--out", str(out), "--quiet"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        deadline = time.time() + 120
        while not (out / "checkpoint.npz").exists() and time.time() < deadline:
            time.sleep(0.02)
        time.sleep(rng.uniform(0.0, 1.0))
        p.kill()
        p.wait()
        _assert_valid_folder(out)
        _, meta = checkpoint.read(out / "checkpoint.npz")
        t_end = 0.3
        if meta["solver"]["t"] >= t_end:  # the run had finished before the kill: a resume to 0.3 has nothing to
            before = (out / "run.json").read_bytes()  # do, and says so without writing
            r = wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.3", "--resume", str(out), "--quiet")
            assert r.returncode == 2 and "time.t_end" in r.stderr and "already at t" in r.stderr, r.stderr
            assert (out / "run.json").read_bytes() == before
            t_end = 0.35  # and a later t_end continues it
        r = wcsph("run", DAM, *SMALL, "--set", f"time.t_end={t_end}", "--resume", str(out), "--quiet")
        assert r.returncode == 0, r.stderr
        assert json.loads((out / "run.json").read_text())["status"] == "done"
        assert not list(out.glob(".*.tmp"))
        _assert_valid_folder(out)
        assert _pvd(out)[-1][0] >= 0.3


def test_unwritable_folder_is_a_clear_error(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root can write anywhere; see the full-disk test")
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    r = wcsph("run", DAM, *SMALL, "--out", str(locked / "x"))
    assert r.returncode == 5 and "cannot" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.slow
def test_full_disk_is_a_clear_error_and_the_checkpoint_survives(tmp_path):
    mnt = tmp_path / "small"
    mnt.mkdir()
    ok = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1200k", "tmpfs", str(mnt)], capture_output=True)
    if ok.returncode != 0:
        pytest.skip("cannot mount a small tmpfs here")
    try:
        out = mnt / "run"
        r = wcsph("run", DAM, *SMALL, "--set", "time.t_end=1.0", "--out", str(out))
        assert r.returncode == 5, r.stderr
        assert "No space left on device" in r.stderr and "Traceback" not in r.stderr
        arrays, meta = checkpoint.read(out / "checkpoint.npz")  # the last complete checkpoint
        assert meta["solver"]["step_no"] > 0 and arrays["x"].size > 0
        ET.parse(out / "particles.pvd")
    finally:
        subprocess.run(["umount", str(mnt)], capture_output=True)


def test_atomic_files_get_the_usual_permissions(tmp_path):
    import os

    from wcsph.io import atomic

    atomic.write_text(tmp_path / "a.txt", "x")
    umask = os.umask(0)
    os.umask(umask)
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == 0o666 & ~umask


@pytest.mark.slow
def test_resume_accepts_a_checkpoint_from_before_a_new_deck_key_at_its_default(tmp_path):
    """A checkpoint written before checks.out_of_domain existed resumes while the key holds its default
    ("stop", what the older version did); set to anything else it is a change and refused."""
    out = tmp_path / "run"
    assert wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.01", "--out", str(out), "--quiet").returncode == 0
    arrays, meta = checkpoint.read(out / "checkpoint.npz")
    del meta["resolved"]["checks"]["out_of_domain"]
    meta.pop("format")
    checkpoint.write(out / "checkpoint.npz", arrays, meta)
    r = wcsph(
        "run", DAM, *SMALL, "--set", "time.t_end=0.02", "--set", 'checks.out_of_domain="remove"', "--resume", str(out)
    )
    assert r.returncode == 2 and "checks.out_of_domain" in r.stderr
    r = wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.02", "--resume", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert json.loads((out / "run.json").read_text())["t"] >= 0.02 - 1e-9


@pytest.mark.slow
def test_max_steps_stops_with_its_own_code_and_resumes(tmp_path):
    """time.max_steps is a stop, not a blow-up: exit 6, a checkpoint, and --resume with more steps goes on."""
    out = tmp_path / "run"
    r = wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.02", "--set", "time.max_steps=5", "--out", str(out))
    info = json.loads((out / "run.json").read_text())
    assert r.returncode == 6 and "stopped: time.max_steps = 5" in r.stderr and "unstable" not in r.stderr, r.stderr
    assert info["status"] == "step_limit" and info["steps"] == 5 and info["health"]["class"] == "stable"
    assert (out / "checkpoint.npz").exists() and "Traceback" not in r.stderr
    r = wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.02", "--resume", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert json.loads((out / "run.json").read_text())["status"] == "done"


@pytest.mark.slow
def test_resume_refuses_a_t_end_already_reached_and_keeps_the_run(tmp_path):
    out = tmp_path / "run"
    assert wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.02", "--out", str(out), "--quiet").returncode == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    for t_end in ("0.02", "0.01"):  # nothing to do; and back in time
        r = wcsph("run", DAM, *SMALL, "--set", f"time.t_end={t_end}", "--resume", str(out))
        assert r.returncode == 2 and "time.t_end" in r.stderr and "already at t" in r.stderr, r.stderr
        assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.slow
def test_resumed_run_keeps_the_health_samples_before_its_checkpoint(tmp_path):
    straight, split = tmp_path / "straight", tmp_path / "split"
    assert wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.03", "--out", str(straight), "--quiet").returncode == 0
    assert wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.015", "--out", str(split), "--quiet").returncode == 0
    assert wcsph("run", DAM, *SMALL, "--set", "time.t_end=0.03", "--resume", str(split), "--quiet").returncode == 0
    a, b = (json.loads((d / "run.json").read_text())["health"] for d in (straight, split))
    assert b["samples"] == a["samples"] > 3
    assert b["pressure_noise_mean"] == pytest.approx(a["pressure_noise_mean"], rel=1e-9)
    assert b["pressure_noise_max"] == pytest.approx(a["pressure_noise_max"], rel=1e-9)


@pytest.mark.slow
def test_frames_at_chosen_times_come_at_the_first_step_after_each_and_survive_a_resume(tmp_path):
    times = [0.0123, 0.031, 0.0311, 0.035]
    small = [
        "--set",
        "particles.dx=0.0057",
        "--set",
        "output.every=0.01",
        "--set",
        "checkpoint.every_frames=1",
        "--set",
        f"output.times={times}",
    ]
    straight, split = tmp_path / "straight", tmp_path / "split"
    assert wcsph("run", DAM, *small, "--set", "time.t_end=0.04", "--out", str(straight), "--quiet").returncode == 0
    assert wcsph("run", DAM, *small, "--set", "time.t_end=0.02", "--out", str(split), "--quiet").returncode == 0
    r = wcsph("run", DAM, *small, "--set", "time.t_end=0.04", "--resume", str(split), "--quiet")
    assert r.returncode == 0, r.stderr
    got = [t for t, _ in _pvd(straight)]
    assert got == [t for t, _ in _pvd(split)]  # the resumed run writes the same frames
    dt = json.loads((straight / "run.json").read_text())
    dt_max = 0.04 / dt["steps"] * 3  # a few mean steps: the first step at or after each
    for t in times[:2] + times[3:]:
        after = [g for g in got if g >= t - 1e-12]
        assert after and after[0] - t < dt_max, (t, got)
    assert len([g for g in got if 0.031 <= g < 0.0311 + dt_max]) == 1  # two times within one step: one frame
    regular = [g for g in got if abs(g / 0.01 - round(g / 0.01)) * 0.01 < dt_max]
    assert len(got) == len(regular) + 3 and len(regular) >= 5
    _assert_valid_folder(split)
    r = wcsph("check", DAM, "--set", "output.times=[0.5]")
    assert r.returncode == 0 and "output.times: 1 of them after time.t_end" in r.stderr + r.stdout
    r = wcsph("check", DAM, "--set", "output.times=[-0.5]")
    assert r.returncode == 2 and "output.times" in r.stderr + r.stdout and "Traceback" not in r.stderr
