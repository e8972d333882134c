"""Summary tables of a sweep, on hand-made records with hand-computed answers."""

import json
import math

import pytest

from rs_ompl.bench.tables import (
    cost_at,
    family_rows,
    median_ratio_interval,
    missed_targets,
    summary_rows,
    target_rows,
)
from rs_ompl.jsonsafe import json_safe


def record(scene, space, seed, length, vertices, progress, planner="rrtstar", time=5.0):
    return {"scene": scene, "scene_name": scene.rsplit("/", 1)[-1].split(".")[0],
            "key": f"x__{planner}__{space}__s{seed}", "planner": planner, "space": space,
            "seed": seed, "time_limit": 5.0, "solved": length is not None, "length": length,
            "vertices": vertices, "time": time, "first_solution_time":
            progress[0][0] if progress else None, "progress": progress}


RECORDS = [
    # bundled scene: ours 2x the vertices per second, lengths 10.5 against 10.0 (5 % longer)
    record("/s/bay.json", "geometric", 1, 10.5, 2000, [(0.5, 12.0, 1), (2.0, 10.5, 9)]),
    record("/s/bay.json", "geometric", 2, 10.5, 2000, [(0.8, 11.0, 1), (2.5, 10.5, 4)]),
    record("/s/bay.json", "ompl", 1, 10.0, 1000, [(1.5, 10.0, 1)]),
    record("/s/bay.json", "ompl", 2, 10.0, 1000, [(3.0, 10.0, 1)]),
    # TPCAP case: OMPL solves one run, ours none
    record("/t/Case1.csv", "geometric", 1, None, 500, []),
    record("/t/Case1.csv", "ompl", 1, 20.0, 400, [(4.0, 20.0, 3)]),
]


def test_cost_at_is_the_best_cost_so_far():
    r = RECORDS[0]
    assert cost_at(r, 0.4) == math.inf
    assert cost_at(r, 1.0) == 12.0
    assert cost_at(r, 5.0) == 10.5


def test_summary_rows_count_solutions_by_time():
    rows = {(r["scene"], r["space"]): r for r in summary_rows(RECORDS)}
    ours = rows[("bay", "geometric")]
    assert ours["solved"] == 2 and ours["solved_at_1s"] == 2
    assert ours["median_cost_at_1s"] == 11.5  # median of 12.0 and 11.0
    theirs = rows[("bay", "ompl")]
    assert theirs["solved_at_1s"] == 0 and theirs["solved_at_5s"] == 2
    assert theirs["median_first_solution_s"] == 2.25


def test_family_rows_pool_success_and_ratio_lengths():
    rows = {r["family"]: r for r in family_rows(RECORDS)}
    bundled, tpcap = rows["bundled"], rows["tpcap"]
    assert bundled["ours_solved_1s_%"] == 100.0 and bundled["ompl_solved_1s_%"] == 0.0
    assert math.isnan(bundled["length_ratio_1s"]) and bundled["compared_1s"] == 0
    assert bundled["length_ratio_5s"] == pytest.approx(1.05)
    assert tpcap["ours_solved_5s_%"] == 0.0 and tpcap["ompl_solved_5s_%"] == 100.0
    assert tpcap["compared_5s"] == 0


def test_targets_and_what_is_missed():
    rows = {r["scene"]: r for r in target_rows(RECORDS)}
    bay, case = rows["bay"], rows["Case1"]
    assert bay["vertices_per_s_ratio"] == 2.0 and bay["throughput_met"] == "yes"
    assert bay["quality_met"] == "no" and bay["success_met"] == "yes"
    assert case["throughput_met"] == "-"  # throughput is judged on bundled scenes only
    assert case["success_met"] == "no"
    missed = missed_targets(list(rows.values()))
    assert sorted(missed) == ["Case1 / rrtstar: solved 0 against OMPL's 1",
                              "bay / rrtstar: median length 5.0 % above OMPL's "
                              "(95 % interval of the ratio 1.050-1.050)"]


def test_json_safe_has_no_nan():
    text = json.dumps(json_safe({"a": [math.nan, 1.0, math.inf], "b": (2, -math.inf)}))
    assert json.loads(text) == {"a": [None, 1.0, None], "b": [2, None]}


def test_median_ratio_interval():
    same = [10.0, 11.0, 12.0, 13.0, 30.0]
    low, high = median_ratio_interval(same, same)
    assert low < 1.0 < high
    assert median_ratio_interval([4.0, 4.0], [2.0, 2.0, 2.0]) == (2.0, 2.0)
    assert all(math.isnan(v) for v in median_ratio_interval([], [1.0]))
    assert median_ratio_interval(same, same) == (low, high)  # seeded


def test_cost_at_the_time_limit_is_the_handed_over_cost_and_unknown_is_nan():
    prm = record("/s/bay.json", "geometric", 3, 9.0, 100, [(0.5, None, 1), (5.2, 9.0, 9)],
                 planner="prmstar")
    prm["first_solution_time"] = None
    assert cost_at(prm, 5.0) == 9.0  # the end of a 5 s budget, though sampled at 5.2 s
    assert math.isnan(cost_at(prm, 1.0))  # found at some unknown time
    rows = {r["space"]: r for r in summary_rows([prm])}
    assert math.isnan(rows["geometric"]["solved_at_1s"]) and rows["geometric"]["solved_at_5s"] == 1
