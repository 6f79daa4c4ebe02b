"""The Pareto chart's arithmetic: the front, the cheapest point within a requirement, equal-error ratios."""

import math
import random

import pytest

from wcsph.tools.pareto.__main__ import cheapest_meeting, error_of, front, summarise


def _rows():
    return [
        {"point": "a_1", "status": "done", "step_wall_s": 1.0, "m_rms": 0.09, "m_c": 0.99},
        {"point": "a_2", "status": "done", "step_wall_s": 2.0, "m_rms": 0.05, "m_c": 0.98},
        {"point": "b_1", "status": "done", "step_wall_s": 1.5, "m_rms": 0.10, "m_c": 1.01},  # dominated by a_1
        {"point": "b_2", "status": "done", "step_wall_s": 4.0, "m_rms": 0.02, "m_c": 1.04},
        {"point": "c_1", "status": "unstable", "step_wall_s": 0.1, "m_rms": 0.001},  # not finished
        {"point": "pysph_x", "code": "pysph", "status": "done", "step_wall_s": 10.0, "m_rms": 0.05},
    ]


def test_front_keeps_only_undominated_points():
    rows = _rows()
    pts = [(r["step_wall_s"], r["m_rms"], r) for r in rows if r["status"] == "done" and "code" not in r]
    assert [r["point"] for _, _, r in front(pts)] == ["a_1", "a_2", "b_2"]


def test_front_matches_brute_force_on_random_points():
    rng = random.Random(3)
    pts = [(rng.uniform(0.1, 10), rng.uniform(0.01, 1), {"point": str(i)}) for i in range(60)]
    brute = {
        p[2]["point"]
        for p in pts
        if not any((q[0] <= p[0] and q[1] < p[1]) or (q[0] < p[0] and q[1] <= p[1]) for q in pts)
    }
    assert {p[2]["point"] for p in front(pts)} == brute


def test_deviation_from_one_and_requirement():
    spec = {"column": "m_c", "transform": "deviation_from_1", "goal": 0.03}
    assert math.isclose(error_of({"m_c": 0.96}, spec), 0.04)
    best = cheapest_meeting(_rows(), [{"column": "m_rms", "goal": 0.06}, spec])
    assert best["point"] == "a_2"  # a_1 fails m_rms, b_2 is dearer
    assert cheapest_meeting(_rows(), [{"column": "m_rms", "goal": 0.001}]) is None


def test_pysph_ratio_is_taken_at_equal_or_lower_error():
    res = summarise(_rows(), {"column": "m_rms", "label": "rms", "goal": 0.03})
    (q,) = res["pysph_over_wcsph_at_equal_error"]
    assert q["wcsph_point"] == "a_2" and math.isclose(q["speedup"], 5.0)
    assert res["cheapest_within_goal"]["point"] == "b_2"


def test_wave_height_scores_have_scalars_for_sweep_tables(monkeypatch):
    import wcsph.tools.validation.flap as flap
    from wcsph.tools.compare import _wave_height

    monkeypatch.setattr(
        flap, "score", lambda run_dir, deck, gauge: ({"H_ratio": [0.9, 1.02], "T_ratio": [1.0, 0.995]}, None)
    )
    res = _wave_height("run", None, type("Ref", (), {"gauge": "g"})())
    assert res["H_ratio_2"] == 0.9 and res["H_ratio_3"] == 1.02 and res["T_ratio_3"] == 0.995
    assert math.isclose(res["H_error_max"], 0.1) and math.isclose(res["T_error_max"], 0.005)


def test_pysph_point_runs_an_interpreter_given_by_a_relative_path(tmp_path, monkeypatch):
    """The Makefile passes PySPH's interpreter as .pysph-venv/bin/python and the point runs in its own
    folder: the path is the caller's. A stand-in interpreter writes the surge front of Martin & Moyce's
    own table, which the point must then score as 0 error."""
    import json
    import os
    import stat
    import sys

    import numpy as np

    from wcsph.tools.pareto.tasks import HEIGHT, A, pysph_point
    from wcsph.tools.reference import read_csv
    from wcsph.tools.validation.surge import MM_TABLE2

    _, ref = read_csv(MM_TABLE2)
    scale = math.sqrt(HEIGHT / A * 9.81 / A)  # T = t sqrt(n^2 g / a), Z = x / a
    rows = "".join(f"{T / scale:.9g},{Z * A:.9g}\n" for T, Z in zip(ref["T"], ref["Z"]))
    fake = tmp_path / "venv" / "bin" / "python"
    fake.parent.mkdir(parents=True)
    fake.write_text(
        f"#!{sys.executable}\nimport json, sys\nout = sys.argv[sys.argv.index('--out') + 1]\n"
        f"open(out + '/surge_front.csv', 'w').write('# stand-in\\nt,x_front\\n' + {rows!r})\n"
        "json.dump(dict(finite=True, steps=10, n_particles=100, step_wall_s=0.1, setup_s=0.0,\n"
        "               particle_steps_per_s=1e4), open(out + '/pysph.json', 'w'))\n"
    )
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    monkeypatch.chdir(tmp_path)
    row = pysph_point(os.path.join("venv", "bin", "python"), 0.00475, "points/p")
    assert row["status"] == "done", row
    assert row["m_rms"] < 1e-6 and abs(row["m_shift"]) < 1e-9
    assert json.loads((tmp_path / "points" / "p" / "point.json").read_text())["status"] == "done"
    assert np.isfinite(row["m_max"])


@pytest.mark.slow
def test_head_to_head_stops_with_a_message_when_pysph_fails(tmp_path, capsys):
    """A PySPH run that does not finish ends the head-to-head with exit 1, a message naming the
    interpreter, and the previous JSON left as it was (it used to raise KeyError: 'step_wall_s')."""
    from wcsph.tools.pareto.headtohead import main

    out = tmp_path / "h2h.json"
    out.write_text("{}")
    rc = main(
        ["--pysph-python", str(tmp_path / "no-such-python"), "--dx", "0.00475", "--repeats", "1", "--out", str(out)]
    )
    assert rc == 1
    assert "no-such-python" in capsys.readouterr().err
    assert out.read_text() == "{}"
