"""``wcsph sweep``: the plan a sweep file makes, and real sweeps on the test run's one Dask cluster (conftest's
``dask_cluster``, 2 workers; each point still runs ``wcsph run`` in its own process, as a sweep does)."""

import csv
import json

import pytest

from tests.cli_call import wcsph
from tests.conftest import DECKS
from wcsph.deck.load import parse_value
from wcsph.errors import DeckError
from wcsph.tools.sweep.plan import label_of, literal, load_plan

SWEEP = f"""
name = "tiny"
deck = "{DECKS / "dam_break_martin_moyce.toml"}"
[set]
"output.enabled" = false
"time.t_end" = 0.05
[grid]
"particles.dx" = [0.0057, 0.00475]
[[cases]]
label = "ok"
[[cases]]
label = "cfl5"
"time.cfl" = 5.0
"""


def _on(cluster):
    """The command-line options that run a sweep on ``cluster``."""
    return ["--scheduler", cluster.scheduler_address]


def _write(tmp_path, text=SWEEP):
    path = tmp_path / "sweep.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "value",
    [0.00114, 3, True, "mls", [0.0, 1.5], 'a "quoted" name', {"kind": "laminar_sps", "nu0": 1e-6, "odd key": [1, 2]}],
)
def test_literal_round_trips_through_set(value):
    assert parse_value(literal(value)) == value


def test_plan_is_the_grid_times_the_cases(tmp_path):
    plan = load_plan(_write(tmp_path), out=tmp_path / "out")
    assert len(plan.points) == 4
    assert len({p.label for p in plan.points}) == 4
    assert plan.keys == ["particles.dx", "time.cfl"]
    bad = [p for p in plan.points if p.label.startswith("cfl5")]
    assert all("time.cfl=5.0" in p.sets and "output.enabled=false" in p.sets for p in bad)
    assert label_of({"a.b": 1}) != label_of({"a.b": 2})


def test_a_bad_point_is_refused_before_anything_runs(tmp_path):
    path = _write(tmp_path, SWEEP.replace('"time.cfl" = 5.0', '"time.cfll" = 5.0'))
    with pytest.raises(DeckError) as e:
        load_plan(path, out=tmp_path / "out")
    assert "time.cfll" in e.value.render() and "did you mean 'cfl'" in e.value.render()
    r = wcsph("sweep", str(path), "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and "Traceback" not in r.stderr and "time.cfll" in r.stderr
    assert not (tmp_path / "out").exists()


def test_unknown_sweep_keys_are_named(tmp_path):
    r = wcsph("sweep", str(_write(tmp_path, SWEEP + "\n[runn]\nx = 1\n")))
    assert r.returncode == 2 and "runn" in r.stderr


@pytest.mark.slow
def test_sweep_on_two_workers_records_failures_and_skips_done_points(tmp_path, dask_cluster):
    out = tmp_path / "out"
    path = _write(tmp_path)
    r = wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader((out / "table.csv").open()))
    assert len(rows) == 4
    by = {row["point"].split("_")[0]: [] for row in rows}
    for row in rows:
        by[row["point"].split("_")[0]].append(row)
    for row in by["ok"]:
        assert row["status"] == "done" and row["exit_code"] == "0" and row["class"] == "stable"
        assert float(row["particle_steps_per_s"]) > 0 and int(row["steps"]) > 0
        assert 0.0 < float(row["m_rms"]) < 0.2  # scored against Martin & Moyce by wcsph compare
    for row in by["cfl5"]:
        assert row["status"] == "unstable" and row["exit_code"] == "3" and row["class"] == "blown_up"
        assert "unstable at step" in row["message"]
    assert len({(row["particles.dx"], row["time.cfl"]) for row in rows}) == 4
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("points/*/point.json")}
    assert len(stamps) == 4

    r2 = wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster))
    assert r2.returncode == 0, r2.stderr
    assert "4 done before, 0 to run" in r2.stdout
    assert {p: p.stat().st_mtime_ns for p in out.glob("points/*/point.json")} == stamps
    assert list(csv.DictReader((out / "table.csv").open())) == rows

    # one more grid value: only the new points run
    path.write_text(SWEEP.replace("[0.0057, 0.00475]", "[0.0057, 0.00475, 0.0095]"))
    r3 = wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster))
    assert r3.returncode == 0, r3.stderr
    assert "4 done before, 2 to run" in r3.stdout
    assert len(list(csv.DictReader((out / "table.csv").open()))) == 6
    assert json.loads(next(out.glob("points/ok_*/point.json")).read_text())["status"] == "done"


def test_several_grids_make_the_union_of_their_points(tmp_path):
    text = SWEEP.replace(
        '[grid]\n"particles.dx" = [0.0057, 0.00475]',
        '[[grids]]\n"particles.dx" = [0.0057, 0.00475]\n"time.cfl" = [0.1, 0.2]\n'
        '[[grids]]\n"physics.eos.coef" = [5.0, 10.0, 20.0]',
    )
    text = text.split("[[cases]]")[0]
    plan = load_plan(_write(tmp_path, text), out=tmp_path / "out")
    assert len(plan.points) == 4 + 3
    assert plan.keys == ["particles.dx", "time.cfl", "physics.eos.coef"]
    assert sum(1 for p in plan.points if set(p.overrides) == {"physics.eos.coef"}) == 3


@pytest.mark.slow
def test_a_changed_base_deck_runs_its_points_again(tmp_path, dask_cluster):
    deck = tmp_path / "deck.toml"
    deck.write_text((DECKS / "dam_break_martin_moyce.toml").read_text())
    text = SWEEP.replace(str(DECKS / "dam_break_martin_moyce.toml"), str(deck)).split("[[cases]]")[0]
    text = text.replace("[0.0057, 0.00475]", "[0.0057]")
    path = _write(tmp_path, text)
    out = tmp_path / "out"
    assert wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster)).returncode == 0
    again = wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster))
    assert "1 done before, 0 to run" in again.stdout
    deck.write_text("# a comment does not change what runs\n" + deck.read_text())
    assert "1 done before, 0 to run" in wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster)).stdout
    deck.write_text(deck.read_text().replace("alpha = 0.3", "alpha = 0.5"))
    changed = wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster))
    assert changed.returncode == 0 and "0 done before, 1 to run" in changed.stdout


@pytest.mark.slow
def test_sweep_on_an_existing_scheduler(tmp_path, dask_cluster):
    text = SWEEP.split("[[cases]]")[0].replace("[0.0057, 0.00475]", "[0.0057]").replace('"tiny"', '"elsewhere"')
    path = _write(tmp_path, text)
    assert "point-elsewhere" not in dask_cluster.scheduler.task_prefixes
    r = wcsph("sweep", str(path), "--out", str(tmp_path / "out"), *_on(dask_cluster))
    assert r.returncode == 0, r.stderr
    assert "point-elsewhere" in dask_cluster.scheduler.task_prefixes  # the point ran as a task of that cluster
    rows = list(csv.DictReader((tmp_path / "out" / "table.csv").open()))
    assert [row["status"] for row in rows] == ["done"]


@pytest.mark.slow
def test_points_run_by_other_solver_code_are_marked_stale_and_rerun_on_request(tmp_path, dask_cluster):
    text = SWEEP.split("[[cases]]")[0]
    path = _write(tmp_path, text)
    out = tmp_path / "out"
    assert wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster)).returncode == 0
    points = sorted(out.glob("points/*/point.json"))
    assert len(points) == 2
    first = json.loads(points[0].read_text())
    ran = json.loads((points[0].parent / "run.json").read_text())["code_sha"]
    assert first["code_sha"] == ran and len(ran) == 16
    first["code_sha"] = "0" * 16  # as if an older solver had run it
    points[0].write_text(json.dumps(first))
    stamp = points[0].stat().st_mtime_ns
    again = wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster))
    assert again.returncode == 0, again.stderr
    assert "2 done before, 0 to run" in again.stdout
    assert "warning: 1 of the 2 points done before were run by other solver code" in again.stdout
    assert "--rerun-stale" in again.stdout
    rows = {r["point"]: r for r in csv.DictReader((out / "table.csv").open())}
    assert rows[first["point"]]["stale"] == "1" and rows[first["point"]]["code_sha"] == "0" * 16
    assert [r["stale"] for p, r in rows.items() if p != first["point"]] == [""]
    assert points[0].stat().st_mtime_ns == stamp  # reused, not rerun
    fresh = wcsph("sweep", str(path), "--out", str(out), *_on(dask_cluster), "--rerun-stale")
    assert fresh.returncode == 0, fresh.stderr
    assert "1 done before, 1 to run" in fresh.stdout and "warning" not in fresh.stdout
    assert json.loads(points[0].read_text())["code_sha"] == ran
    assert all(r["stale"] == "" for r in csv.DictReader((out / "table.csv").open()))
