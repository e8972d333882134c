"""The tight-end stage (rs_ompl.tight_end) and the independent footprint check of paths."""

import math
from pathlib import Path

import numpy as np
import pytest
from footprint import first_violation, json_obstacles, tpcap_obstacles

from rs_ompl.cli import main
from rs_ompl.planning import _choose_chain, _nearest, path_step, plan
from rs_ompl.rs.solver import shortest_path
from rs_ompl.tight_end import (
    Checks,
    ManoeuvreTree,
    MotionCheck,
    Shot,
    Stage,
    StageSettings,
    _key,
    best_shot,
    grow,
    grow_refining,
)
from rs_ompl.world import World, load_scene
from rs_ompl.world.scene import scene_from_dict

ROOT = Path(__file__).resolve().parent.parent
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
                              path_step(scene.vehicle, resolution), r),
                  planning_world.is_valid), planning_world


def _wall_scene(gap: float):
    """The car at the origin facing +x, a wall ``gap`` metres ahead of its front bumper."""
    front = 0.96 + 2.8
    return scene_from_dict({
        "name": "wall", "bounds": {"xmin": -10, "xmax": 20, "ymin": -10, "ymax": 10},
        "vehicle": VEHICLE, "start": [0, 0, 0], "goal": [-5, 0, 0],
        "obstacles": [{"polygon": [[front + gap, -5], [front + gap + 1, -5],
                                   [front + gap + 1, 5], [front + gap, 5]]}]})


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
    assert _key((1.0, 2.0, math.pi), s) == _key((1.0, 2.0, -math.pi), s)
    assert _key((1.0, 2.0, 0.0), s) != _key((1.0, 2.0, 2 * s.yaw_cell), s)
    assert _key((1.0, 2.0, 0.0), s) != _key((1.0 + 2 * s.cell, 2.0, 0.0), s)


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
    tree = grow_refining(scene.goal, checks, settings, math.inf, scene.start)
    assert tree.tight and tree.room
    obstacles, vehicle, bounds = json_obstacles(GAP)
    for i in tree.room:
        pose = tuple(tree.poses[i])
        assert planning_world.is_valid(pose)
        assert tree.cost[i] > 0
        chain = tree.chain(i)
        assert chain[0] == tuple(scene.goal) and chain[-1] == pose
        assert first_violation(_sample_chain(chain, 3.0), obstacles, vehicle, bounds) is None
    # with one grid only (the fine one) and a small node budget nothing is found
    small = StageSettings(reach=4.5, time_limit=1e9, max_nodes=50)
    assert not grow(scene.goal, checks, small, math.inf, scene.start).room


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


def test_nearest_and_chain_choice():
    assert _nearest([(0, 0, 0), (1, 0, 3.1), (1, 0, -3.1)], (1, 0, math.pi)) in (1, 2)
    assert _nearest([(0, 0, 0), (5, 5, 0)], (4.9, 5, 0)) == 1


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
    chain, source = _choose_chain(stage, planner_path, starts, goals, 3.0)
    assert source == "planner"
    assert chain == [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (5.0, 0.0, 0.0), (9.5, 0.0, 0.0),
                     (10.0, 0.0, 0.0)]
    detour = _Path([(0.5, 0.0, 0.0), (5.0, 4.0, 0.0), (9.5, 0.0, 0.0)])
    shot = Stage(start_tree, goal_tree, Shot(1, 1, 10.0), 0.0)
    chain, source = _choose_chain(shot, detour, starts, goals, 3.0)
    assert source == "shot" and chain == [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (9.5, 0.0, 0.0),
                                          (10.0, 0.0, 0.0)]
    assert _choose_chain(shot, planner_path, starts, goals, 3.0)[1] in ("planner", "shot")
    assert _choose_chain(shot, None, starts, goals, 3.0)[1] == "shot"


def _independent_check(result, scene_file):
    if str(scene_file).endswith(".csv"):
        obstacles, vehicle, bounds = tpcap_obstacles(scene_file)
    else:
        obstacles, vehicle, bounds = json_obstacles(scene_file)
    return first_violation(result.poses(0.01), obstacles, vehicle, bounds)


def test_plan_needs_the_stage_in_the_tight_gap():
    with_stage = plan(GAP, "rrtstar", 8.0, "geometric", seed=1)
    assert with_stage.solved, with_stage.reason
    assert with_stage.stats["tight_end_poses"] > 0
    assert with_stage.trees and len(with_stage.trees[0][0]) > 1
    assert _independent_check(with_stage, GAP) is None
    assert np.allclose(with_stage.states[-1], load_scene(GAP).goal)
    without = plan(GAP, "rrtstar", 2.0, "geometric", seed=1, tight_end=False)
    assert not without.solved and without.stats["vertices"] == 1
    assert "tight_end_poses" not in without.stats


def test_easy_scene_skips_the_stage_and_keeps_planning():
    result = plan(_wall_scene(5.0), "rrtstar", 1.0, seed=2)  # the goal 5 m straight behind
    assert result.solved and "tight_end_poses" not in result.stats
    assert result.planning_time >= 1.0  # the second solve ran to the limit after the probe


@pytest.mark.parametrize("planner", ["rrtconnect", "prmstar", "bitstar", "informedrrtstar"])
def test_other_planners_use_the_stage(planner):
    result = plan(GAP, planner, 6.0, "geometric", seed=1)
    assert "tight_end_poses" in result.stats
    if result.solved:
        assert _independent_check(result, GAP) is None


@pytest.mark.skipif(not TPCAP7.is_file(), reason="../shared/tpcap not present")
def test_tpcap_case7_both_spaces():
    for space in ("geometric", "ompl"):
        result = plan(TPCAP7, "rrtstar", 8.0, space, seed=1)
        assert result.solved, (space, result.reason)
        assert _independent_check(result, TPCAP7) is None


def test_cli_prints_the_stage_and_exit_codes(tmp_path, capsys):
    png = tmp_path / "gap.png"
    assert main(["plan", str(GAP), "--time", "8", "--seed", "1", "--plot", str(png),
                 "--show-tree"]) == 0
    out = capsys.readouterr().out
    assert "tight-end poses" in out and png.stat().st_size > 5000
    assert main(["plan", str(GAP), "--time", "1", "--seed", "1", "--no-tight-end"]) == 1
    assert "stage:    off" in capsys.readouterr().out
    assert main(["plan", str(GAP), "--time", "-1"]) == 2
