"""The scripts in examples/, each run on a small case, and what they report checked against the run."""

import csv
import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import DECKS, ROOT
from wcsph.tools.reference import read_csv

EXAMPLES = ROOT / "examples"
FLAP = str(DECKS / "flap_waves.toml")


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_plot_gauges_reads_what_the_gauges_wrote_and_scores_the_theory_column(flap_run):
    pg = _load("plot_gauges")
    files = pg.gauges(flap_run)
    assert [p.stem for p in files] == ["eta_1L", "eta_2d"]
    for path in files:
        what, units, cols = pg.read_gauge(path)
        _, ref = read_csv(path)  # the project's own reader agrees
        assert set(cols) == set(ref) == {"t", "eta", "eta_theory"}
        for name in cols:
            assert np.array_equal(cols[name], ref[name], equal_nan=True)
        assert "t [s]" in units and "elevation" in what
        ok = (cols["t"] >= 2.0) & np.isfinite(cols["eta"])
        diff = cols["eta"][ok] - cols["eta_theory"][ok]
        rms, worst, n = pg.differences(cols, t0=2.0)["eta"]
        assert n == ok.sum() > 100
        assert rms == pytest.approx(np.sqrt(np.mean(diff**2))) and worst == pytest.approx(np.abs(diff).max())
    png = flap_run / "plot.png"
    pg.main([str(flap_run), "--out", str(png), "--t0", "2"])
    assert png.stat().st_size > 10_000


@pytest.mark.slow
def test_probe_pyvista_reads_the_hydrostatic_start_and_every_frame(flap_run):
    pv = _load("probe_pyvista")
    pv.main([str(flap_run), "--point", "8.0", "1.0", "--point", "30.0", "9.0"])
    with open(flap_run / "probes_pyvista.csv") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    assert rows[0] == ["t", "p(8,1)", "p(30,9)"]
    assert len(rows) == 1 + 16  # frames at t = 0, 1, ..., 15 s
    t0, p0, dry = rows[1]
    assert float(t0) == 0.0
    assert float(p0) == pytest.approx(1000.0 * 9.81 * (4.0 - 1.0), rel=0.01)  # still water at the start
    assert all(np.isnan(float(r[2])) for r in rows[1:])  # 5 m above the water: no fluid near
    pg = _load("plot_gauges")
    assert "probes_pyvista" not in [p.stem for p in pg.gauges(flap_run)]  # not a gauge of the run


@pytest.mark.slow
def test_resolution_study_runs_scores_and_summarises(tmp_path):
    env = dict(os.environ, WCSPH=str(Path(sys.executable).parent / "wcsph"), JOBS="2")
    out = tmp_path / "study"
    r = subprocess.run(
        ["bash", str(EXAMPLES / "resolution_study.sh"), str(out), "8", "10"],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    with open(out / "summary.csv") as f:
        rows = list(csv.DictReader(f))
    assert [row["a_over_dx"] for row in rows] == ["8", "10"]
    for row in rows:
        run = out / f"a_over_dx_{row['a_over_dx']}"
        info = json.loads((run / "run.json").read_text())
        metrics = json.loads((run / "metrics.json").read_text())["metrics"]
        assert row["status"] == info["status"] == "done" and row["exit_code"] == "0"
        assert int(row["n_particles"]) == info["n_particles"]
        assert float(row["rms"]) == pytest.approx(metrics["rms"], abs=6e-5)
    assert int(rows[1]["n_particles"]) > int(rows[0]["n_particles"])
    # a bad override fails every run: each is listed as failed, and the script exits 1
    env["SETS"] = "--set time.cfl=-1"
    r = subprocess.run(
        ["bash", str(EXAMPLES / "resolution_study.sh"), str(tmp_path / "bad"), "8"],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert r.returncode == 1
    assert (tmp_path / "bad" / "summary.csv").read_text().splitlines()[1] == "8,2,failed,,,,"
    assert "time.cfl" in r.stderr


@pytest.mark.slow
def test_progressive_wave_travels_at_the_linear_phase_speed():
    """d/10, two periods: the Airy start has the amplitude asked for, the wave travels within 3 % of linear
    theory's phase speed, and it loses amplitude (it cannot gain any: nothing drives it)."""
    pw = _load("progressive_wave")
    res = pw.run(depth=4.0, wavelength=25.6, amplitude=0.25, dx=0.4, periods=2.0)
    assert res["kd"] == pytest.approx(2 * np.pi / 25.6 * 4.0)
    assert res["amplitude_start"] == pytest.approx(0.25, rel=0.02)
    assert abs(res["celerity_error"]) < 0.03
    per = res["amplitude_per_period"]
    assert len(per) == 2 and res["amplitude_start"] > per[0] > per[1] > 0.0


@pytest.mark.slow
def test_gradient_correction_keeps_a_progressive_wave_and_its_phase_speed():
    """d/10, three periods, linear theory: no loss (nu = 1e-6 m^2/s) and c = sqrt(g/k tanh kd).  With the kernel
    gradient correction the wave keeps over 3/4 of its amplitude and travels within 1 % of c; the plain
    pressure term keeps under 2/3 and travels 2-3 % fast (measured: 0.81 and +0.5 %, against 0.58 and +2.6 %)."""
    pw = _load("progressive_wave")
    kw = dict(depth=4.0, wavelength=25.6, amplitude=0.25, dx=0.4, periods=3.0)
    kgc = pw.run(**kw, sets=['physics.gradient_correction.kind="kgc"'])
    assert kgc["amplitude_per_period"][-1] > 0.75 * kgc["amplitude_start"]
    assert abs(kgc["celerity_error"]) < 0.01
    plain = pw.run(**kw)
    assert plain["amplitude_per_period"][-1] < 2.0 / 3.0 * plain["amplitude_start"]
    assert plain["celerity_error"] > 0.015


@pytest.mark.validation  # make test keeps the progressive wave's check of the same correction, above
def test_gradient_correction_keeps_a_standing_wave_and_its_period():
    """The same surface started at rest, d/10, three periods: a standing wave whose period linear theory gives,
    2 pi / sqrt(g k tanh kd), with no loss.  Corrected, the period is within 1 % and the crest after two periods
    over 3/4 of the start; plain, the period is over 1.5 % short and the crest under 2/3 (measured: +0.23 % and
    0.85, against -2.4 % and 0.57)."""
    pw = _load("progressive_wave")
    kw = dict(depth=4.0, wavelength=25.6, amplitude=0.25, dx=0.4, periods=3.0, standing=True)
    kgc = pw.run(**kw, sets=['physics.gradient_correction.kind="kgc"'])
    assert len(kgc["extremes"]) == 6 and kgc["extremes"][0] == pytest.approx(0.25, rel=0.02)
    assert abs(kgc["period_error"]) < 0.01
    assert kgc["amplitude_per_period"][-1] > 0.75 * kgc["extremes"][0]
    plain = pw.run(**kw)
    assert plain["period_error"] < -0.015
    assert plain["amplitude_per_period"][-1] < 2.0 / 3.0 * plain["extremes"][0]
