"""Run a sweep's points as tasks on Dask distributed and collect the table.

Each point is one task.  The task runs ``wcsph run`` in a child process (so a
point that crashes, hangs or blows up cannot take its worker with it, and its
numba threads are its own), then scores it with ``wcsph compare``.  A local
cluster has ``workers`` single-threaded worker processes; each point's solver
gets ``numba_threads`` threads, so workers x threads stays within the cores
and the two thread pools never compete.  ``--scheduler ADDRESS`` uses an
existing cluster instead (its workers must see the same file system).

A finished point leaves ``point.json`` in its folder; a second run of the
sweep reuses it and only runs the points without one (or, with
``rerun_failed``, those that did not finish ``done``).  A point whose deck,
overrides applied, has changed since (a hash of it) is run again; a comment,
the name or the variants of the base deck do not count.  A point run by other
solver code (``run.json``'s ``code_sha``, a hash of the modules that make a
run's results) is reused but marked ``stale`` in the table, with a warning;
``rerun_stale`` runs such points again.  ``table.csv`` is rewritten
(atomically) as each point arrives.
"""

import csv
import io
import json
import os
import subprocess
import sys
import time
from pathlib import Path

from wcsph.errors import DeckError
from wcsph.io import atomic
from wcsph.io.runinfo import code_sha

#: statuses after which a point is not run again (unless rerun_failed)
FINAL = ("done", "unstable", "bad_deck", "step_limit")  # a rerun would end the same way
EXIT_STATUS = {0: "done", 2: "bad_deck", 3: "unstable", 4: "interrupted", 5: "write_error", 6: "step_limit"}
FIXED_COLUMNS = [
    "point",
    "status",
    "exit_code",
    "class",
    "wall_s",
    "step_wall_s",
    "compile_s",
    "steps",
    "n_particles",
    "particle_steps_per_s",
    "pressure_noise",
    "leaked_max",
    "code_sha",
    "stale",
]


def run_point(point, deck, run_opts):
    """Run one point (on a Dask worker); returns its table row.  Never raises for a failed run."""
    folder = Path(point["folder"])
    folder.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "wcsph.cli", "run", str(deck), "--out", str(folder), "--force", "--quiet"]
    for s in point["sets"]:
        cmd += ["--set", s]
    env = dict(os.environ, NUMBA_NUM_THREADS=str(run_opts["numba_threads"]))
    row = dict(point=point["label"], **{k: v for k, v in point["overrides"].items()})
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=run_opts.get("timeout_s"))
        rc, err = proc.returncode, proc.stderr.strip()
        status = EXIT_STATUS.get(rc, "error")
    except subprocess.TimeoutExpired:
        rc, err, status = -1, f"stopped after timeout_s = {run_opts['timeout_s']:g} s", "timeout"
    row.update(
        status=status,
        exit_code=rc,
        wall_s=round(time.perf_counter() - t0, 3),
        message=err.splitlines()[-1] if err else "",
    )
    info_path = folder / "run.json"
    if info_path.exists():
        info = json.loads(info_path.read_text())
        health = info.get("health", {})
        row.update(
            {
                "class": health.get("class"),
                "step_wall_s": info.get("step_wall_s"),
                "compile_s": info.get("compile_s"),
                "steps": info.get("steps"),
                "n_particles": info.get("n_particles"),
                "particle_steps_per_s": info.get("particle_steps_per_s"),
                "pressure_noise": health.get("pressure_noise_mean"),
                "leaked_max": health.get("leaked_max"),
                "code_sha": info.get("code_sha"),
            }
        )
    if status == "done" and run_opts.get("compare", True):
        row.update(_score(folder))
    atomic.write_json(folder / "point.json", dict(row, sets=point["sets"], deck_sha=point.get("deck_sha", "")))
    return row


def _score(folder):
    from wcsph.errors import DeckError
    from wcsph.tools.compare import compare

    try:
        metrics = compare(folder)["metrics"]
    except DeckError as e:  # no [reference]: nothing to score
        return {"compare": e.render()}
    except Exception as e:  # noqa: BLE001 - a scoring failure is recorded with the point
        return {"compare": f"{type(e).__name__}: {e}"}
    return {f"m_{k}": v for k, v in metrics.items() if isinstance(v, (int, float, str)) and not isinstance(v, bool)}


def _rescore(point, row):
    row = {k: v for k, v in row.items() if k != "compare" and not k.startswith("m_")}
    row.update(_score(Path(point.folder)))
    kept = {k: v for k, v in row.items() if k != "stale"}  # stale is this sweep's verdict, not the point's
    atomic.write_json(Path(point.folder) / "point.json", dict(kept, sets=point.sets, deck_sha=point.deck_sha))
    return row


def previous(point, rerun_failed=False, rerun_stale=False):
    """The row a point left in an earlier sweep, if it need not run again; ``stale`` is set in it when
    other solver code than this ran it (a point from before run.json had a code_sha counts as such)."""
    path = Path(point.folder) / "point.json"
    if not path.exists():
        return None
    try:
        row = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if row.get("sets") != point.sets or row.get("deck_sha") != point.deck_sha:
        return None  # another point, or the same overrides on a changed deck
    if row.get("status") not in (("done",) if rerun_failed else FINAL):
        return None
    ran = row.get("code_sha")
    stale = row.get("status") != "bad_deck" and ran != code_sha()  # a bad deck never ran
    if stale and rerun_stale:
        return None
    row["stale"] = 1 if stale else ""
    row.pop("sets", None)
    row.pop("deck_sha", None)
    return row


def write_table(path, rows, keys):
    metric_cols = sorted({k for r in rows for k in r if k.startswith("m_") or k == "compare"})
    columns = FIXED_COLUMNS[:1] + keys + FIXED_COLUMNS[1:] + metric_cols + ["message"]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in sorted(rows, key=lambda r: r["point"]):
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in columns})
    atomic.write_text(path, buf.getvalue())


#: seconds to wait for a --scheduler to answer
CONNECT_S = 10


def _connect(Client, scheduler):
    """A client of the scheduler at ``scheduler``; a DeckError naming --scheduler where it is malformed or
    does not answer (not "cannot write", not a ValueError)."""
    from dask.distributed.comm import parse_address

    try:
        parse_address(scheduler, strict=True)
    except (ValueError, TypeError) as e:
        raise DeckError(("--scheduler", scheduler, f"not a scheduler address ({e}); e.g. tcp://host:8786")) from None
    try:
        return Client(scheduler, timeout=f"{CONNECT_S}s")
    except Exception as e:  # noqa: BLE001 - whatever answers (or not) at that address, it is no scheduler
        raise DeckError(
            (
                "--scheduler",
                scheduler,
                f"cannot connect to a Dask scheduler there (waited up to {CONNECT_S} s: {type(e).__name__}: {e})",
            )
        ) from None


def make_client(scheduler=None, workers=1):
    """A Dask client: on ``scheduler`` if given, else on a new local cluster of single-threaded workers."""
    import logging

    from dask.distributed import Client, LocalCluster

    if scheduler:
        return _connect(Client, scheduler), None
    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0", silence_logs=logging.ERROR
    )
    return Client(cluster), cluster


def execute(plan, scheduler=None, rerun_failed=False, log=print, tasks=None, rerun_stale=False):
    """Run every point of ``plan`` not already done; returns the rows of the whole table.

    ``tasks`` (optional) lists extra (label, function, args) tasks to run on the same cluster
    (the Pareto chart's PySPH points); each returns a row.
    """
    from dask.distributed import as_completed

    from wcsph.driver import runlock
    from wcsph.tools.sweep.plan import default_workers

    plan.out.mkdir(parents=True, exist_ok=True)
    runlock.acquire(plan.out, "--out")  # one sweep per folder (each point's run locks its own folder too)
    rows, todo = [], []
    for p in plan.points:
        old = previous(p, rerun_failed, rerun_stale)
        if old and old["status"] == "done" and "compare" in old and plan.run.compare:
            old = _rescore(p, old)  # the run is good; only its scoring failed before
        (rows.append(old) if old else todo.append(p))
    extra = list(tasks or [])
    table = plan.out / "table.csv"
    write_table(table, rows, plan.keys)
    total = len(plan.points) + len(extra)
    log(
        f"{plan.name}: {len(plan.points)} points, {len(rows)} done before, {len(todo)} to run"
        + (f", {len(extra)} other tasks" if extra else "")
        + f" -> {plan.out}"
    )
    stale = sum(1 for r in rows if r.get("stale"))
    if stale:
        log(
            f"warning: {stale} of the {len(rows)} points done before were run by other solver code than this "
            f"(code_sha {code_sha()}; the table marks them stale): pass --rerun-stale to run them again"
        )
    if not todo and not extra:
        return rows
    workers = plan.cluster.workers or default_workers(plan.run.numba_threads)
    client, cluster = make_client(scheduler, workers)
    try:
        opts = plan.run.model_dump()
        futures = [
            client.submit(
                run_point,
                dict(
                    label=p.label,
                    overrides=p.overrides,
                    sets=p.sets,
                    folder=str(p.folder.resolve()),
                    deck_sha=p.deck_sha,
                ),
                str(plan.deck),
                opts,
                key=f"point-{plan.name}-{p.label}",
                pure=False,
            )
            for p in todo
        ]
        futures += [client.submit(fn, *args, key=f"task-{plan.name}-{label}", pure=False) for label, fn, args in extra]
        done = len(rows)
        for fut in as_completed(futures):
            try:
                row = fut.result()
            except Exception as e:  # noqa: BLE001 - a task that raised is a failed point, not a failed sweep
                row = dict(point=str(fut.key).split("-", 2)[-1], status="error", message=f"{type(e).__name__}: {e}")
            rows.append(row)
            done += 1
            write_table(table, rows, plan.keys)
            log(_line(done, total, row))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return rows


def _line(done, total, row):
    bits = [f"[{done}/{total}] {row['point']}: {row.get('status')}"]
    if row.get("class"):
        bits.append(row["class"])
    if row.get("wall_s") is not None:
        bits.append(f"{row['wall_s']:.1f} s")
    if row.get("particle_steps_per_s"):
        bits.append(f"{row['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s")
    scores = [f"{k[2:]} {v:.4g}" for k, v in row.items() if k.startswith("m_") and isinstance(v, float)][:3]
    bits += scores
    if row.get("status") != "done" and row.get("message"):
        bits.append(row["message"][:160])
    return ", ".join(bits)
