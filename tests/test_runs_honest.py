"""Runs that cannot lie (issue 23): one run per folder, honest scores, and the command line's small promises.

Two runs at once and a lock held by another process are real processes; the rest runs ``wcsph`` in this process
(``tests/cli_call.py``)."""

import json
import subprocess
import sys
import time

import numpy as np
import pytest

from tests.cli_call import wcsph
from tests.conftest import DECKS, WCSPH, env_threads

DAM = str(DECKS / "dam_break_martin_moyce.toml")
SMALL = ["--set", "particles.dx=0.0057", "--set", "time.t_end=0.03", "--set", "output.every=0.01"]


def _together(out, env, extra=()):
    """Two `wcsph run` into ``out`` started at the same moment: [(returncode, stderr, seconds)]."""
    cmd = [*WCSPH, "run", DAM, *SMALL, *extra, "--out", str(out), "--progress", "plain"]
    procs = [
        subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env) for _ in range(2)
    ]
    t0 = time.perf_counter()
    ended = {}
    while len(ended) < 2 and time.perf_counter() - t0 < 600:
        for k, p in enumerate(procs):
            if k not in ended and p.poll() is not None:
                ended[k] = time.perf_counter() - t0
        time.sleep(0.05)
    return [(p.returncode, p.communicate(timeout=60)[1], ended.get(k, np.inf)) for k, p in enumerate(procs)]


def _one_run_in(out):
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "done"
    rows = [line for line in (out / "surge_front.csv").read_text().splitlines() if line[:1].isdigit()]
    t = [float(r.split(",")[0]) for r in rows]
    assert t == sorted(t) and len(set(t)) == len(t)  # one run's rows, not two interleaved
    assert len(list(out.glob("particles_*.vtu"))) == info["frames"] == 4
    assert not (out / ".wcsph.lock").exists()


def _winner_and_loser(res):
    codes = sorted(r[0] for r in res)
    assert codes == [0, 2], res
    loser = next(r for r in res if r[0] == 2)
    assert "another wcsph run (pid " in loser[1] and "Traceback" not in loser[1], loser[1]
    return loser


@pytest.mark.slow
def test_two_runs_started_together_into_one_folder_one_runs_one_exits_2(tmp_path):
    out = tmp_path / "run"
    loser = _winner_and_loser(_together(out, env_threads(1)))
    _one_run_in(out)
    assert "kernels" not in loser[1]  # it stopped before compiling


@pytest.mark.slow
def test_two_runs_started_together_with_a_cold_cache(tmp_path):
    env = dict(env_threads(1), NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    out = tmp_path / "run"
    res = _together(out, env)
    loser = _winner_and_loser(res)
    winner = next(r for r in res if r[0] == 0)
    assert "compiled" in winner[1]  # the window is the whole compile
    assert "kernels" not in loser[1]  # the loser stopped before compiling, not after waiting for the winner
    _one_run_in(out)


def _hold(folder):
    """Another process holding the folder's lock, as a run would: (process, its pid)."""
    code = (
        "import sys, time; from wcsph.driver import runlock; runlock.acquire(sys.argv[1]); print('held', flush=True); "
        "time.sleep(120)"
    )
    p = subprocess.Popen(
        [sys.executable, "-c", code, str(folder)], stdout=subprocess.PIPE, text=True, env=env_threads(1)
    )
    assert p.stdout.readline().strip() == "held"
    return p


@pytest.mark.slow
def test_a_run_resume_or_sweep_point_into_a_held_folder_exits_2_at_once_naming_the_pid(tmp_path):
    from wcsph.tools.sweep.execute import run_point

    out = tmp_path / "run"
    r = wcsph("run", DAM, *SMALL, "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "kernels" in r.stdout + r.stderr  # what a run that goes on says (the refusals below must not)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    holder = _hold(out)
    try:
        for args in (["--out", str(out), "--force"], ["--resume", str(out), "--set", "time.t_end=0.05"]):
            r = wcsph("run", DAM, *SMALL, *args)
            assert r.returncode == 2 and f"pid {holder.pid}" in r.stderr, r.stderr
            assert "kernels" not in r.stdout + r.stderr  # refused before compiling or stepping, not after a wait
        row = run_point(
            {"folder": str(out), "sets": SMALL[1::2], "label": "p", "overrides": {}},
            DAM,
            {"numba_threads": 1, "compare": False},
        )
        assert row["status"] == "bad_deck" and f"pid {holder.pid}" in row["message"], row
    finally:
        holder.kill()
        holder.wait()
    after = {p.name: p.read_bytes() for p in out.iterdir() if p.name not in (".wcsph.lock", "point.json")}
    assert after == before  # --force deleted nothing, nothing written


def test_a_second_sweep_into_a_held_sweep_folder_exits_2(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'name = "s"\ndeck = "{DAM}"\n[grid]\n"particles.dx" = [0.0057]\n')
    (tmp_path / "o").mkdir()
    holder = _hold(tmp_path / "o")
    try:
        r = wcsph("sweep", str(sweep), "--out", str(tmp_path / "o"))
        assert r.returncode == 2 and f"pid {holder.pid}" in r.stderr, r.stderr
    finally:
        holder.kill()
        holder.wait()
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == [".wcsph.lock"]  # no table, no points


def test_a_stale_lock_of_a_dead_process_is_taken_over(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    (out / ".wcsph.lock").write_text(dead.stdout)
    r = wcsph("run", DAM, *SMALL, "--out", str(out))
    assert r.returncode == 0, r.stderr
    _one_run_in(out)


# --- honest scores ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def stopped_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("stopped") / "run"
    r = wcsph("run", DAM, "--set", "time.max_steps=700", "--out", str(out))
    assert r.returncode == 6, r.stderr
    return out


def test_compare_refuses_a_run_that_is_not_done(stopped_run):
    r = wcsph("compare", str(stopped_run))
    assert r.returncode == 1 and "is not a finished run" in r.stderr and "step_limit" in r.stderr, r.stderr
    assert "--partial" in r.stderr and not (stopped_run / "metrics.json").exists()


def test_compare_partial_says_so_in_metrics_json(stopped_run):
    r = wcsph("compare", str(stopped_run), "--partial")
    assert r.returncode == 0, r.stderr
    assert "partial run" in r.stderr
    m = json.loads((stopped_run / "metrics.json").read_text())
    t = json.loads((stopped_run / "run.json").read_text())["t"]
    assert m["complete"] is False and m["status"] == "step_limit" and m["t_reached"] == t < m["t_end"] == 0.19


def test_compare_names_the_line_of_a_malformed_gauge_csv(stopped_run, tmp_path):
    import shutil

    run = tmp_path / "run"
    shutil.copytree(stopped_run, run)
    path = run / "surge_front.csv"
    lines = path.read_text().splitlines()
    lines[7] = "0.01,abc"
    path.write_text("\n".join(lines) + "\n")
    r = wcsph("compare", str(run), "--partial")
    assert r.returncode == 1 and "surge_front.csv line 8: not numbers" in r.stderr, r.stderr
    lines[7] = "0.01,0.1,7"
    path.write_text("\n".join(lines) + "\n")
    r = wcsph("compare", str(run), "--partial")
    assert "line 8: 3 fields where the header (t, x_front) has 2" in r.stderr, r.stderr


def test_a_cut_last_line_is_not_malformed(tmp_path):
    from wcsph.tools.reference import read_csv

    p = tmp_path / "g.csv"
    p.write_text("# x\nt,x\n0.0,1.0\n0.1")
    assert read_csv(p)[1]["t"].tolist() == [0.0]


# --- the command line's small promises -----------------------------------------------------------------------
def test_an_empty_out_is_refused(tmp_path):
    r = wcsph("run", DAM, *SMALL, "--out", "", cwd=tmp_path)
    assert r.returncode == 2 and "--out '': an empty folder name" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_resume_of_a_missing_folder_creates_nothing(tmp_path):
    r = wcsph("run", DAM, "--resume", str(tmp_path / "nope"))
    assert r.returncode == 2 and "no such folder" in r.stderr
    assert not (tmp_path / "nope").exists()


def test_a_truncated_checkpoint_is_named(tmp_path):
    out = tmp_path / "run"
    assert wcsph("run", DAM, *SMALL, "--out", str(out)).returncode == 0
    ck = out / "checkpoint.npz"
    ck.write_bytes(ck.read_bytes()[: ck.stat().st_size // 2])
    r = wcsph("run", DAM, *SMALL, "--resume", str(out), "--set", "time.t_end=0.05")
    assert r.returncode == 2 and "its checkpoint.npz cannot be read, it is damaged or truncated" in r.stderr, r.stderr
    assert str(out) in r.stderr
    assert "Traceback" not in r.stderr


@pytest.mark.slow
@pytest.mark.parametrize(
    "address,fragment",
    [("not a url::", "not a scheduler address"), ("tcp://127.0.0.1:1", "cannot connect to a Dask scheduler")],
)
def test_a_bad_scheduler_exits_2_naming_it(tmp_path, monkeypatch, address, fragment):
    from wcsph.tools.sweep import execute

    monkeypatch.setattr(execute, "CONNECT_S", 1)  # in this process: wait 1 s for the closed port, not 10
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'name = "s"\ndeck = "{DAM}"\n[grid]\n"particles.dx" = [0.0057]\n')
    r = wcsph("sweep", str(sweep), "--out", str(tmp_path / "o"), "--scheduler", address)
    assert r.returncode == 2 and "--scheduler" in r.stderr and fragment in r.stderr, r.stderr


def test_quiet_prints_no_warnings_and_run_json_keeps_them(tmp_path):
    r = wcsph("run", DAM, *SMALL, "--set", "physics.eos.coef=8.0", "--out", str(tmp_path / "q"), "--quiet")
    assert r.returncode == 0 and r.stderr == "", r.stderr
    warnings = json.loads((tmp_path / "q" / "run.json").read_text())["warnings"]
    assert any("physics.eos.coef = 8" in w for w in warnings)


def test_a_run_failing_at_step_1_writes_one_frame_at_t_0(tmp_path):
    import xml.etree.ElementTree as ET

    r = wcsph("run", DAM, *SMALL, "--set", "checks.rho_band=[0.9999, 1.0001]", "--out", str(tmp_path / "f"))
    assert r.returncode == 3 and "at step 1," in r.stderr, r.stderr
    times = [float(e.get("timestep")) for e in ET.parse(tmp_path / "f" / "particles.pvd").iter("DataSet")]
    assert times == [0.0] and len(list((tmp_path / "f").glob("particles_*.vtu"))) == 1
    assert 'checks.out_of_band = "remove"' in r.stderr  # fluid at rest: c0 is not the cause


def test_too_low_a_sound_speed_is_named_as_the_cause(tmp_path):
    r = wcsph("run", DAM, *SMALL, "--set", "physics.eos.v_max=0.2", "--out", str(tmp_path / "c"))
    assert r.returncode == 3, r.stderr
    assert "raise physics.eos.coef" in r.stderr and "physics.eos.v_max" in r.stderr, r.stderr
    assert '"remove"' not in r.stderr
