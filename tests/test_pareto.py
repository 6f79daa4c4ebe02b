"""The Pareto chart's arithmetic: the front, the cheapest point within a requirement, equal-error ratios."""
import math
import random

from wcsph.pareto.__main__ import cheapest_meeting, error_of, front, summarise


def _rows():
    return [
        {"point": "a_1", "status": "done", "step_wall_s": 1.0, "m_rms": 0.09, "m_c": 0.99},
        {"point": "a_2", "status": "done", "step_wall_s": 2.0, "m_rms": 0.05, "m_c": 0.98},
        {"point": "b_1", "status": "done", "step_wall_s": 1.5, "m_rms": 0.10, "m_c": 1.01},   # dominated by a_1
        {"point": "b_2", "status": "done", "step_wall_s": 4.0, "m_rms": 0.02, "m_c": 1.04},
        {"point": "c_1", "status": "unstable", "step_wall_s": 0.1, "m_rms": 0.001},             # not finished
        {"point": "pysph_x", "code": "pysph", "status": "done", "step_wall_s": 10.0, "m_rms": 0.05},
    ]


def test_front_keeps_only_undominated_points():
    rows = _rows()
    pts = [(r["step_wall_s"], r["m_rms"], r) for r in rows if r["status"] == "done" and "code" not in r]
    assert [r["point"] for _, _, r in front(pts)] == ["a_1", "a_2", "b_2"]


def test_front_matches_brute_force_on_random_points():
    rng = random.Random(3)
    pts = [(rng.uniform(0.1, 10), rng.uniform(0.01, 1), {"point": str(i)}) for i in range(60)]
    brute = {p[2]["point"] for p in pts
             if not any((q[0] <= p[0] and q[1] < p[1]) or (q[0] < p[0] and q[1] <= p[1]) for q in pts)}
    assert {p[2]["point"] for p in front(pts)} == brute


def test_deviation_from_one_and_requirement():
    spec = {"column": "m_c", "transform": "deviation_from_1", "goal": 0.03}
    assert math.isclose(error_of({"m_c": 0.96}, spec), 0.04)
    best = cheapest_meeting(_rows(), [{"column": "m_rms", "goal": 0.06}, spec])
    assert best["point"] == "a_2"           # a_1 fails m_rms, b_2 is dearer
    assert cheapest_meeting(_rows(), [{"column": "m_rms", "goal": 0.001}]) is None


def test_pysph_ratio_is_taken_at_equal_or_lower_error():
    res = summarise(_rows(), {"column": "m_rms", "label": "rms", "goal": 0.03})
    (q,) = res["pysph_over_wcsph_at_equal_error"]
    assert q["wcsph_point"] == "a_2" and math.isclose(q["speedup"], 5.0)
    assert res["cheapest_within_goal"]["point"] == "b_2"


def test_wave_height_scores_have_scalars_for_sweep_tables(monkeypatch):
    import wcsph.validation.flap as flap
    from wcsph.compare import _wave_height

    monkeypatch.setattr(flap, "score", lambda run_dir, deck, gauge: ({"H_ratio": [0.9, 1.02], "T_ratio": [1.0, 0.995]},
                                                                     None))
    res = _wave_height("run", None, type("Ref", (), {"gauge": "g"})())
    assert res["H_ratio_2"] == 0.9 and res["H_ratio_3"] == 1.02 and res["T_ratio_3"] == 0.995
    assert math.isclose(res["H_error_max"], 0.1) and math.isclose(res["T_error_max"], 0.005)
