"""plan(): solutions that end exactly at the goal, re-checked independently; clear errors."""

import json
import time
from pathlib import Path

import numpy as np
import pytest

import rs_ompl
from rs_ompl.planning import plan
from rs_ompl.world import World, load_scene
from rs_ompl.world.scene import scene_from_dict

ROOT = Path(__file__).resolve().parent.parent
VEHICLE = {"wheelbase": 2.8, "front_overhang": 0.96, "rear_overhang": 0.929, "width": 1.942,
           "turning_radius": 3.0}


def _independent_recheck(scene, result, step=0.02):
    """Every pose along the returned path, in the scene's local frame, is valid."""
    world = World(scene)
    local = scene.to_local_frame(result.poses(step))
    assert world.poses_valid(local).all()
    steps = np.hypot(*np.diff(result.poses(step)[:, :2], axis=0).T)
    assert steps.max() <= step + 1e-9


@pytest.mark.parametrize("space", ["geometric", "ompl"])
def test_three_point_turn_solved_exactly(space):
    scene = load_scene(ROOT / "scenes" / "three-point-turn.json")
    result = plan(scene, "rrtconnect", 60.0, space, seed=3)  # stops when solved
    assert result.solved and result.exact, result.reason
    assert tuple(result.states[-1]) == scene.goal
    assert result.poses(0.1)[-1].tolist() == list(scene.goal)
    assert result.cusps >= 1
    total = sum(s.length for edge in result.segments for s in edge)
    assert total == pytest.approx(result.length)
    assert result.length >= rs_ompl.distance(scene.start, scene.goal, 3.0) - 1e-9
    _independent_recheck(scene, result)
    data = json.loads(result.to_json(0.5))
    assert data["solved"] and data["poses"][-1] == list(scene.goal)


@pytest.mark.parametrize("grow_from", ["start", "goal"])
def test_either_end_gives_a_path_from_start_to_goal(grow_from):
    scene = load_scene(ROOT / "scenes" / "reverse-bay-parking.json")
    result = plan(scene, "rrtconnect", 60.0, seed=4, grow_from=grow_from)
    assert result.solved, result.reason
    assert result.stats["grown_from"] == grow_from
    assert tuple(result.states[0]) == scene.start and tuple(result.states[-1]) == scene.goal
    poses = result.poses(0.05)
    assert tuple(poses[0]) == scene.start and tuple(poses[-1]) == scene.goal
    _independent_recheck(scene, result)


def test_auto_grows_from_the_tighter_end():
    from rs_ompl.planning import tree_root

    # the bay is tighter than the aisle; the garage (start, backing out) than the street
    bay = load_scene(ROOT / "scenes" / "reverse-bay-parking.json")
    garage = load_scene(ROOT / "scenes" / "garage-entrance.json")
    assert tree_root(World(bay), bay) == "goal"
    assert tree_root(World(garage), garage) == "start"


def test_far_from_origin_scene_reports_in_file_frame():
    far = {"name": "far", "bounds": {"xmin": 1e9 - 20, "xmax": 1e9 + 20, "ymin": -5e8 - 10,
                                     "ymax": -5e8 + 10},
           "vehicle": VEHICLE, "start": [1e9 - 10, -5e8, 0.0], "goal": [1e9 + 8, -5e8 + 1, 0.3],
           "obstacles": [{"box": {"center": [1e9, -5e8 - 6], "size": [4, 4], "yaw": 0.2}}]}
    scene = scene_from_dict(far)
    assert scene.origin == (1e9 - 10, -5e8)
    result = plan(scene, "rrtconnect", 60.0, seed=2)
    assert result.solved
    assert result.states[-1].tolist() == [1e9 + 8, -5e8 + 1, 0.3]
    assert result.states[0].tolist() == [1e9 - 10, -5e8, 0.0]
    _independent_recheck(scene, result)


def test_unsolvable_problem_returns_after_the_time_limit():
    walls = [{"polygon": [[4, -6], [4.5, -6], [4.5, 6], [4, 6]]}]  # a wall across the world
    scene = scene_from_dict({"bounds": {"xmin": -6, "xmax": 14, "ymin": -6, "ymax": 6},
                             "vehicle": VEHICLE, "start": [-2, 0, 0], "goal": [9, 0, 0],
                             "obstacles": walls})
    result = plan(scene, "rrtstar", 1.0, seed=1)
    assert result.planning_time >= 1.0  # it used its whole budget, then returned
    assert not result.solved and "1.0 s" in result.reason
    assert result.poses(0.1).shape == (0, 3)


@pytest.mark.parametrize(("change", "message"), [
    ({"start": [4.2, 0, 0]}, "start"),
    ({"goal": [13.5, 0, 0]}, "goal .* bounds"),
    ({"vehicle": {**VEHICLE, "turning_radius": 30.0}}, "turning_radius"),
])
def test_bad_problems_fail_before_planning(change, message):
    data = {"bounds": {"xmin": -6, "xmax": 14, "ymin": -6, "ymax": 6}, "vehicle": VEHICLE,
            "start": [-2, 0, 0], "goal": [9, 0, 0],
            "obstacles": [{"box": {"center": [4.2, 0], "size": [1, 1]}}]}
    data.update(change)
    t = time.perf_counter()
    with pytest.raises(ValueError, match=message):
        plan(scene_from_dict(data), time_limit=600.0)
    assert time.perf_counter() - t < 60.0  # a tenth of the budget: it did not plan first


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"planner": "astar"}, "planner"), ({"space": "se2"}, "space"),
    ({"time_limit": -1}, "time_limit"), ({"seed": 0}, "seed"), ({"resolution": 0}, "resolution"),
    ({"grow_from": "middle"}, "grow_from"),
])
def test_bad_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        plan(ROOT / "scenes" / "three-point-turn.json", **kwargs)


def test_facade_names_at_top_level():
    from rs_ompl.planning import PlanResult
    from rs_ompl.world import load_tpcap

    assert rs_ompl.plan is plan and rs_ompl.PlanResult is PlanResult
    assert rs_ompl.load_scene is load_scene and rs_ompl.load_tpcap is load_tpcap
    assert rs_ompl.World is World
    with pytest.raises(AttributeError, match="no_such_name"):
        rs_ompl.no_such_name  # noqa: B018


# TPCAP Case 10, OMPL's space, RRT* seed 6 (10 s): the planner's states (local frame). Between
# the second and third, OMPL's curve is free but ours, a word of the same length, is not.
CASE10_STATES = [
    (0.0, 0.0, 2.3100788895565363), (-0.39568020120991687, 0.5463163890429459, 2.085171943531889),
    (3.137626004696265, 1.6408158527911119, -1.9741873519273188),
    (2.805317887615956, -2.5259635260406776, -1.2177386102392276),
    (11.258257960209729, -21.7615647119714, -0.48548479422311314),
    (11.15095463550627, -22.06437876662132, 0.16619873548055608)]


@pytest.mark.parametrize("reverse", [False, True])
def test_result_is_ompls_own_curve_where_ours_ties_into_a_wall(reverse):
    from rs_ompl.ompl_plugin.compat import og
    from rs_ompl.planning.problem import Worlds, build_problem, make_state
    from rs_ompl.planning.result import recheck_solution, recover_edges
    from rs_ompl.rs.solver import shortest_path
    from rs_ompl.world.scene import load_any

    case10 = ROOT.parent / "shared" / "tpcap" / "Case10.csv"
    if not case10.exists():
        pytest.skip("TPCAP cases not present")
    scene = load_any(case10)
    worlds = Worlds.of(scene, 0.1)
    problem = build_problem("ompl", scene, worlds, 0.1, "start", (scene.start, scene.goal))
    path = og.PathGeometric(problem.si)
    held = [make_state(problem.space, pose) for pose in CASE10_STATES]  # alive while appended
    for state in held:
        path.append(state())
    r = scene.vehicle.turning_radius
    # (``reverse``: the chain runs from the planner's goal end, as plan() builds it when the
    # planner grew from the scene's goal; a curve driven backwards is the same curve)
    local = CASE10_STATES[::-1] if reverse else list(CASE10_STATES)
    ours = [(shortest_path(a, b, r), None) for a, b in zip(local, local[1:], strict=False)]
    step = problem.step / 4.0
    assert recheck_solution(worlds.true, ours, step) is not None  # the tie: ours in the wall
    edges = recover_edges(problem, path, local, r)
    assert recheck_solution(worlds.true, edges, step) is None  # OMPL's own curve is free
    assert all(poses is not None for _, poses in edges)  # every edge is OMPL's curve
    for (edge, poses), a, b in zip(edges, local, local[1:], strict=False):  # in chain order
        assert np.allclose(edge.start[:2], a[:2]) and np.allclose(edge.goal[:2], b[:2])
        assert np.allclose(poses[0][:2], a[:2]) and np.allclose(poses[-1][:2], b[:2])
    tied = 3 if reverse else 1  # the edge between the second and third states
    assert edges[tied][0].word != ours[tied][0].word
    assert edges[tied][0].length == pytest.approx(ours[tied][0].length, rel=1e-9)
    assert sum(e.length for e, _ in edges) == pytest.approx(path.length(), rel=1e-9)


def test_default_planner_is_the_compiled_rrtstar_on_our_space_and_ompls_elsewhere():
    """planner=None: rs-rrtstar on our space, OMPL's RRT* on OMPL's (where the compiled
    planners do not plan), as the command line's --planner default."""
    from rs_ompl.ompl_plugin.planners import default_planner

    assert default_planner("geometric") == "rs-rrtstar"
    assert default_planner("ompl") == default_planner("ompl-batched") == "rrtstar"
    result = plan(ROOT / "scenes" / "parallel-parking.json", time_limit=120.0, space="ompl",
                  seed=1, max_iterations=300)
    assert result.planner == "rrtstar" and result.solved
