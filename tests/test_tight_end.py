"""The tight-end stage (rs_ompl.planning.tight_end) and the independent footprint check of paths."""

import math
from dataclasses import replace
from pathlib import Path as FilePath

import numpy as np
import pytest

from rs_ompl.cli import main
from rs_ompl.planning import path_step, plan
from rs_ompl.planning.chain import choose_chain, nearest_pose
from rs_ompl.planning.manoeuvres import (
    Checks,
    ManoeuvreTree,
    MotionCheck,
    grid_key,
    grow,
    grow_refining,
)
from rs_ompl.planning.stage_settings import StageSettings
from rs_ompl.planning.tight_end import Shot, Stage, best_shot, end_poses, run_scene_stage
from rs_ompl.reference.footprint import first_violation, json_obstacles, tpcap_obstacles
from rs_ompl.rs.path import Path, Segment, advance
from rs_ompl.rs.solver import shortest_path
from rs_ompl.world import World, load_scene
from rs_ompl.world.scene import scene_from_dict

ROOT = FilePath(__file__).resolve().parent.parent
GAP = ROOT / "scenes" / "parallel-gap-1.2.json"
TPCAP7 = ROOT.parent / "shared" / "tpcap" / "Case7.csv"
VEHICLE = {"wheelbase": 2.8, "front_overhang": 0.96, "rear_overhang": 0.929, "width": 1.942,
           "turning_radius": 3.0}


def _checks(scene, fine=0.02, resolution=0.1):
    stage_world, planning_world = World(scene, padding=fine / 2), World(scene, padding=0.05)
    r = scene.vehicle.turning_radius
    return Checks(MotionCheck(stage_world.first_invalid, stage_world.any_invalid,
                              path_step(scene.vehicle, fine), r),
                  MotionCheck(planning_world.first_invalid, planning_world.any_invalid,
                              path_step(scene.vehicle, resolution), r)), planning_world


def _wall_scene(gap: float):
    """The car at the origin facing +x, a wall ``gap`` metres ahead of its front bumper."""
    front = 0.96 + 2.8
    return scene_from_dict({
        "name": "wall", "bounds": {"xmin": -10, "xmax": 20, "ymin": -10, "ymax": 10},
        "vehicle": VEHICLE, "start": [0, 0, 0], "goal": [-5, 0, 0],
        "obstacles": [{"polygon": [[front + gap, -5], [front + gap + 1, -5],
                                   [front + gap + 1, 5], [front + gap, 5]]}]})


def _primitive(pose, steer, gear, length, r=3.0, step=0.01):
    seg = Segment(steer, gear, length)
    return Path(tuple(pose), advance(pose, seg, length, r), r, (seg,)).sample(step)


def _sample_chain(chain, r, step=0.01):
    pairs = zip(chain, chain[1:], strict=False)
    return np.concatenate([shortest_path(a, b, r).sample(step) for a, b in pairs])


def test_free_extent_stops_at_the_padded_wall():
    scene = _wall_scene(1.0)
    checks, _ = _checks(scene)
    move = checks.move
    extent = move.free_extent(scene.start, "S", 1, 3.0)
    # the padded body (0.01 m) meets the wall after 0.99 m; samples every step
    assert 0.99 - move.step <= extent <= 0.99
    assert move.free_extent(scene.start, "S", -1, 3.0) == 3.0  # nothing behind


def test_key_wraps_the_heading():
    s = StageSettings(reach=4.5)
    assert grid_key((1.0, 2.0, math.pi), s) == grid_key((1.0, 2.0, -math.pi), s)
    assert grid_key((1.0, 2.0, 0.0), s) != grid_key((1.0, 2.0, 2 * s.yaw_cell), s)
    assert grid_key((1.0, 2.0, 0.0), s) != grid_key((1.0 + 2 * s.cell, 2.0, 0.0), s)


def test_an_end_with_room_grows_no_tree():
    scene = _wall_scene(1.0)
    checks, _ = _checks(scene)
    tree = grow(scene.goal, checks, StageSettings(reach=4.5))  # backwards: room everywhere
    assert not tree.tight and len(tree.poses) == 1


def test_stage_leaves_the_tight_gap():
    """The 1.2-car-length gap: no primitive is free over the planner's range at the goal; the
    manoeuvre tree reaches poses that have room, every move is free (checked here with
    shapely, not with the world)."""
    scene = load_scene(GAP)
    checks, planning_world = _checks(scene)
    settings = StageSettings(reach=4.5, time_limit=1e9)  # node-limited: deterministic
    tree = grow_refining(scene.goal, checks, settings, math.inf)
    assert tree.tight and tree.room
    # Dijkstra: the first pose with room is the cheapest; the others within the slack
    costs = [tree.cost[i] for i in tree.room]
    assert costs[0] == min(costs) and max(costs) <= costs[0] + settings.room_slack
    obstacles, vehicle, bounds = json_obstacles(GAP)
    for i in tree.room:
        pose = tuple(tree.poses[i])
        assert planning_world.is_valid(pose)
        assert tree.cost[i] > 0
        chain = tree.chain(i)
        assert chain[0] == tuple(scene.goal) and chain[-1] == pose
        assert first_violation(_sample_chain(chain, 3.0), obstacles, vehicle, bounds) is None
        # room: some primitive is free over the planner's range (checked with shapely)
        free = [first_violation(_primitive(pose, st, g, 4.5), obstacles, vehicle, bounds)
                is None for st in "LSR" for g in (1, -1)]
        assert any(free)
    # the end itself has no room: every primitive over the range collides
    assert not any(first_violation(_primitive(scene.goal, st, g, 4.5), obstacles, vehicle,
                                   bounds) is None for st in "LSR" for g in (1, -1))
    # the coarsest grid that finds room is the one returned
    first = grow(scene.goal, checks, replace(settings, cell=settings.cells[0][0],
                                             yaw_cell=settings.cells[0][1]))
    if first.room:
        assert len(first.poses) == len(tree.poses)
    # with one grid only (the fine one) and a small node budget nothing is found
    small = StageSettings(reach=4.5, time_limit=1e9, max_nodes=50)
    assert not grow(scene.goal, checks, small, math.inf).room


def test_best_shot_is_the_exact_curve_when_free():
    scene = _wall_scene(5.0)
    checks, _ = _checks(scene)
    s = StageSettings(reach=4.5)
    near = (-3.0, 0.5, 0.2)
    a = ManoeuvreTree(scene.start, np.array([scene.start]), np.array([-1]), np.zeros(1),
                      (), 0.0, 0)
    b = ManoeuvreTree(near, np.array([near]), np.array([-1]), np.zeros(1), (), 0.0, 0)
    shot = best_shot(a, b, checks, s, math.inf)
    assert shot is not None
    assert shot.length == pytest.approx(shortest_path(scene.start, near, 3.0).length)
    far = ManoeuvreTree((-15.0, 0, 0), np.array([(-15.0, 0, 0)]), np.array([-1]), np.zeros(1),
                        (), 0.0, 0)
    assert best_shot(a, far, checks, StageSettings(reach=4.5, shot_reach=10.0),
                     math.inf) is None  # too far for a shot
    assert best_shot(a, b, checks, StageSettings(reach=4.5, max_shots=0), math.inf) is None
    # facing the other way: the curve is much longer than the distance in the plane
    turned = (-3.0, 3.0, math.pi)
    length = shortest_path(scene.start, turned, 3.0).length
    between = 0.5 * (length + math.hypot(3.0, 3.0))
    assert length > between + 1.0
    c = ManoeuvreTree(turned, np.array([turned]), np.array([-1]), np.zeros(1), (), 0.0, 0)
    assert best_shot(a, c, checks, StageSettings(reach=4.5, shot_reach=between),
                     math.inf) is None
    assert best_shot(a, c, checks, StageSettings(reach=4.5, shot_reach=length + 1.0),
                     math.inf) is not None


def test_open_ends_need_no_stage():
    scene = _wall_scene(5.0)
    checks, planning_world = _checks(scene)
    stage = run_scene_stage(scene, planning_world, (scene.start, scene.goal), 0.1, 5.0)
    assert not stage.start_tree.tight and not stage.goal_tree.tight
    assert stage.shot is None and stage.tight_poses == 0
    assert end_poses(stage, (scene.start, scene.goal)) == ([scene.start], [scene.goal])


def test_nearest_wraps_the_heading():
    assert nearest_pose([(0, 0, -3.1), (0.3, 0, 3.1)], (0, 0, math.pi)) == 0
    assert nearest_pose([(0, 0, 0), (5, 5, 0)], (4.9, 5, 0)) == 1


def _corridor_scene(gap: float):
    """The car at the origin facing +x between two walls ``gap`` metres off its sides."""
    half = 0.971 + gap
    return scene_from_dict({
        "name": "corridor", "bounds": {"xmin": -10, "xmax": 20, "ymin": -10, "ymax": 10},
        "vehicle": VEHICLE, "start": [0, 0, 0], "goal": [6, 0, 0],
        "obstacles": [{"polygon": [[-2, half], [12, half], [12, half + 1], [-2, half + 1]]},
                      {"polygon": [[-2, -half - 1], [12, -half - 1], [12, -half],
                                   [-2, -half]]}]})


def test_shot_through_a_passage_narrower_than_the_planners_padding():
    scene = _corridor_scene(0.03)  # the planner pads 0.05 m, the fine check 0.01 m
    checks, planning_world = _checks(scene)
    assert not planning_world.is_valid(scene.start)
    a = ManoeuvreTree(scene.start, np.array([scene.start]), np.array([-1]), np.zeros(1),
                      (), 0.0, 0)
    b = ManoeuvreTree(scene.goal, np.array([scene.goal]), np.array([-1]), np.zeros(1),
                      (), 0.0, 0)
    shot = best_shot(a, b, checks, StageSettings(reach=4.5), math.inf)
    assert shot is not None and shot.length == pytest.approx(6.0)
    obstacles = [p for p in json_like_obstacles(scene)]
    poses = shortest_path(scene.start, scene.goal, 3.0).sample(0.01)
    assert first_violation(poses, obstacles, VEHICLE) is None


def json_like_obstacles(scene):
    from shapely.geometry import Polygon as ShapelyPolygon

    return [ShapelyPolygon(o.vertices) for o in scene.obstacles]


@pytest.mark.skipif(not TPCAP7.is_file(), reason="../shared/tpcap not present")
def test_stage_leaves_case7():
    """TPCAP Case 7's slot: the way out needs the fine check and the finest grid."""
    from rs_ompl.world import load_tpcap

    scene = load_tpcap(TPCAP7)
    checks, _ = _checks(scene)
    tree = grow_refining(scene.goal, checks, StageSettings(reach=4.5, time_limit=1e9),
                         math.inf)
    assert tree.room
    obstacles, vehicle, _ = tpcap_obstacles(TPCAP7)
    chain = scene.to_file_frame(_sample_chain(tree.chain(tree.room[0]), 3.0055932159382563))
    assert first_violation(chain, obstacles, vehicle) is None


class _State:
    def __init__(self, pose):
        self.pose = pose

    def getX(self):  # noqa: N802 - OMPL's names
        return self.pose[0]

    def getY(self):  # noqa: N802
        return self.pose[1]

    def getYaw(self):  # noqa: N802
        return self.pose[2]


class _Path:
    def __init__(self, poses):
        self.poses = poses

    def getStateCount(self):  # noqa: N802
        return len(self.poses)

    def getState(self, i):  # noqa: N802
        return _State(self.poses[i])


def _tree(poses, parent):
    return ManoeuvreTree(poses[0], np.array(poses, dtype=float), np.array(parent),
                         np.zeros(len(poses)), tuple(range(1, len(poses))), 0.0, 0)


def test_chain_stitches_the_manoeuvres_and_keeps_the_shorter():
    start_tree = _tree([(0.0, 0.0, 0.0), (0.5, 0.0, 0.0)], [-1, 0])
    goal_tree = _tree([(10.0, 0.0, 0.0), (9.5, 0.0, 0.0)], [-1, 0])
    starts, goals = [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0)], [(10.0, 0.0, 0.0), (9.5, 0.0, 0.0)]
    planner_path = _Path([(0.5, 0.0, 0.0), (5.0, 0.0, 0.0), (9.5, 0.0, 0.0)])
    stage = Stage(start_tree, goal_tree, None, 0.0)
    chain, source = choose_chain(stage, planner_path, starts, goals, 3.0)
    assert source == "planner"
    assert chain == [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (5.0, 0.0, 0.0), (9.5, 0.0, 0.0),
                     (10.0, 0.0, 0.0)]
    detour = _Path([(0.5, 0.0, 0.0), (5.0, 4.0, 0.0), (9.5, 0.0, 0.0)])
    shot = Stage(start_tree, goal_tree, Shot(1, 1, 10.0), 0.0)
    chain, source = choose_chain(shot, detour, starts, goals, 3.0)
    assert source == "shot" and chain == [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (9.5, 0.0, 0.0),
                                          (10.0, 0.0, 0.0)]
    assert choose_chain(shot, planner_path, starts, goals, 3.0)[1] in ("planner", "shot")
    assert choose_chain(shot, None, starts, goals, 3.0)[1] == "shot"


def _independent_check(result, scene_file):
    if str(scene_file).endswith(".csv"):
        obstacles, vehicle, bounds = tpcap_obstacles(scene_file)
    else:
        obstacles, vehicle, bounds = json_obstacles(scene_file)
    return first_violation(result.poses(0.01), obstacles, vehicle, bounds)


def test_plan_needs_the_stage_in_the_tight_gap():
    # iteration-capped with a generous time limit: the same run on any machine (seed 1 finds
    # its first solution near iteration 1200)
    with_stage = plan(GAP, "rrtstar", 120.0, "geometric", seed=1, max_iterations=3000)
    assert with_stage.solved, with_stage.reason
    assert with_stage.stats["tight_end_poses"] > 0
    assert with_stage.trees and len(with_stage.trees[0][0]) > 1
    assert _independent_check(with_stage, GAP) is None
    assert np.allclose(with_stage.states[-1], load_scene(GAP).goal)
    without = plan(GAP, "rrtstar", 60.0, "geometric", seed=1, tight_end=False,
                   max_iterations=500)
    assert not without.solved and without.stats["vertices"] == 1
    assert "tight_end_poses" not in without.stats


def test_easy_scene_skips_the_stage_and_keeps_planning():
    result = plan(_wall_scene(5.0), "rrtstar", 60.0, seed=2, max_iterations=1000)  # 5 m behind
    assert result.solved and "tight_end_poses" not in result.stats
    assert result.stats["iterations"] == 1000  # the second solve ran on after the probe


@pytest.mark.parametrize("planner", ["rrtconnect", "prmstar", "bitstar", "informedrrtstar"])
def test_other_planners_use_the_stage(planner):
    result = plan(GAP, planner, 6.0, "geometric", seed=1)
    assert "tight_end_poses" in result.stats
    if result.solved:
        assert _independent_check(result, GAP) is None


@pytest.mark.skipif(not TPCAP7.is_file(), reason="../shared/tpcap not present")
def test_tpcap_case7_both_spaces():
    # Ends by iteration count: the time limit is generous (the stage, bounded by its node and
    # room limits, took 1.5-3 s of CPU; one run under load 8 got 6.4 s of CPU in 75 s and
    # another stopped at 1233 of 1500 iterations with a 120 s limit), so the outcome does not
    # depend on the machine's speed.
    for space in ("geometric", "ompl"):
        result = plan(TPCAP7, "rrtstar", 900.0, space, seed=1, max_iterations=1500)
        assert result.solved, (space, result.reason)
        assert result.stats["iterations"] == 1500
        assert _independent_check(result, TPCAP7) is None
        if space == "geometric":  # the lattice reference at 5 mm: 17 cusps (cusp_reference.json)
            assert result.cusps <= 18, result.cusps


def test_cli_prints_the_stage_and_exit_codes(tmp_path, capsys):
    png = tmp_path / "gap.png"
    assert main(["plan", str(GAP), "--time", "120", "--max-iterations", "3000", "--seed", "1",
                 "--plot", str(png),
                 "--show-tree"]) == 0
    out = capsys.readouterr().out
    assert "tight-end poses" in out and png.stat().st_size > 5000
    assert main(["plan", str(GAP), "--time", "120", "--max-iterations", "2000", "--seed", "1",
                 "--no-tight-end"]) == 1  # (an iteration budget: not the machine's speed)
    assert "stage:    off" in capsys.readouterr().out
    assert main(["plan", str(GAP), "--time", "-1"]) == 2


def test_shortcut_cuts_free_detours_only():
    scene = _corridor_scene(0.03)  # free for the fine check, not for the planner's
    checks, _ = _checks(scene)
    tree = ManoeuvreTree(scene.start, np.array([scene.start]), np.array([-1]), np.zeros(1),
                         (0,), 0.0, 0)
    stage = Stage(tree, tree, None, 0.0, checks)
    chain = [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (4.0, 0.0, 0.0), (6.0, 0.0, 0.0)]
    assert stage.shortcut(chain, math.inf) == [chain[0], chain[-1]]
    assert stage.shortcut(chain, -math.inf) == chain  # no time: kept as it is
    wall = _wall_scene(1.0)  # a wall 1 m ahead: the straight shot to (6, 0) collides
    wall_checks, _ = _checks(wall)
    around = Stage(tree, tree, None, 0.0, wall_checks)
    detour = [(0.0, 0.0, 0.0), (0.0, 0.0, 0.0 + 1e-3), (-3.0, 0.0, 0.0)]
    assert around.shortcut(detour, math.inf) == [detour[0], detour[-1]]
    # the shortest curve to (0, 0, pi) turns forwards into the wall: the chain stays
    blocked = [(0.0, 0.0, 0.0), (-4.0, 0.0, 0.0), (0.0, 0.0, math.pi)]
    assert around.shortcut(blocked, math.inf) == blocked


def _setup(valid):
    from rs_ompl.ompl_plugin.compat import ob, og

    space = ob.SE2StateSpace()
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(-10)
    bounds.setHigh(10)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(ob.StateValidityCheckerFn(valid))
    start, goal = ob.State(space), ob.State(space)
    start().setX(0.0)
    goal().setX(5.0)
    goal().setY(5.0)
    ss.setStartAndGoalStates(start, goal)
    algo = og.RRTstar(ss.getSpaceInformation())
    ss.setPlanner(algo)
    ss.setup()
    iterations = algo.getPlannerProgressProperties()["iterations INTEGER"]
    ss.solve(ob.PlannerTerminationCondition(  # 200 iterations, however fast the machine
        ob.PlannerTerminationConditionFn(lambda: int(iterations()) >= 200)))
    return algo, ss.getSpaceInformation()


def test_left_root_tells_a_trapped_start():
    from rs_ompl.planning.run import left_root

    assert left_root(*_setup(lambda s: True), "rrtstar")
    # only states within 1 mm of the start are valid: the tree cannot leave its root
    trapped = _setup(lambda s: abs(s.getX()) < 1e-3 and abs(s.getY()) < 1e-3)
    assert not left_root(*trapped, "rrtstar")
    assert not left_root(*_setup(lambda s: True), "bitstar")  # its data is not read
    # a tree that left its root but grew in few of its iterations is stuck all the same
    algo, si = _setup(lambda s: True)
    iterations = float(algo.getPlannerProgressProperties()["iterations INTEGER"]())
    assert left_root(algo, si, "rrtstar", iterations)  # nearly every iteration adds a vertex
    assert not left_root(algo, si, "rrtstar", 1000.0 * iterations)


def test_stage_skips_a_start_end_the_planner_left():
    scene = load_scene(GAP)
    checks, _ = _checks(scene)
    settings = StageSettings(reach=4.5, time_limit=1e9)
    from rs_ompl.planning.tight_end import run_stage

    stage = run_stage(scene.goal, scene.start, checks, settings, grow_start=False)
    assert not stage.start_tree.tight and len(stage.start_tree.poses) == 1
    assert run_stage(scene.goal, scene.start, checks, settings).start_tree.tight


def test_bench_runs_keep_the_stage_setting_apart():
    from rs_ompl.bench.runs import RunSpec

    on = RunSpec("scenes/x.json", "rrtstar", "geometric", 1, 10.0)
    off = RunSpec("scenes/x.json", "rrtstar", "geometric", 1, 10.0, tight_end=False)
    assert on.key == "x__rrtstar__geometric__t10__s1" and off.key == on.key + "__nostage"


ANGLED = ROOT / "scenes" / "angled-bay-kerbs.json"


def test_a_roomy_end_the_planners_extensions_cannot_leave():
    from rs_ompl.planning.manoeuvres import free_extensions
    from rs_ompl.planning.stage_settings import LONG_MOVE_NODES
    from rs_ompl.planning.tight_end import extension_targets

    scene = load_scene(ANGLED)
    checks, _ = _checks(scene)
    settings = StageSettings(reach=4.5, time_limit=1e9, max_nodes=400)
    # nose-in in the bay, the car can reverse straight out: room by the primitives alone
    assert not grow_refining(scene.goal, checks, settings, math.inf).tight
    # but no extension of the planner's (an exact curve, which begins with an arc) is free
    aimed = Checks(checks.move, checks.room, extension_targets(scene))
    assert free_extensions(scene.goal, aimed, 4.5, 64) < settings.min_free_extensions
    tree = grow_refining(scene.goal, aimed, settings, math.inf)
    assert tree.tight and tree.room
    assert len(tree.poses) <= 6 * LONG_MOVE_NODES  # found by the long moves
    obstacles, vehicle, bounds = json_obstacles(ANGLED)
    for i in tree.room:
        assert free_extensions(tree.poses[i], aimed, 4.5, 64) >= settings.min_free_extensions
        chain = scene.to_file_frame(_sample_chain(tree.chain(i), 3.0))
        assert first_violation(chain, obstacles, vehicle, bounds) is None


def test_plans_stage_aims_its_room_test_like_the_planner():
    scene = load_scene(ANGLED)
    _, planning_world = _checks(scene)
    stage = run_scene_stage(scene, planning_world, (scene.goal, scene.start), 0.1, 1e4)
    assert stage.start_tree.tight and stage.shot is not None
    obstacles, vehicle, bounds = json_obstacles(ANGLED)
    poses = scene.to_file_frame(_sample_chain(stage.shot_chain(), 3.0))
    assert first_violation(poses, obstacles, vehicle, bounds) is None


def test_head_is_the_first_metres_of_the_curve():
    from rs_ompl.planning.manoeuvres import path_head

    path = shortest_path((0.0, 0.0, 0.0), (4.0, 6.0, 2.0), 3.0)
    head = path_head(path, 4.0)  # L 2.83 m, S 2.16 m, L 3.17 m: cut in the straight
    assert head.length == pytest.approx(4.0)
    assert np.allclose(head.goal, path.pose_at(4.0))
    assert len(head.segments) >= 2  # cut inside a later segment
    for s in np.linspace(0.0, 4.0, 11):
        assert np.allclose(head.pose_at(s), path.pose_at(s), atol=1e-9)
    assert path_head(path, 1e3) is path
