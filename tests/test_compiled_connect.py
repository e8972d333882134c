"""The compiled RRT-Connect (rs_ompl.compiled.connect): its trees equal those of a plain
Python RRT-Connect written from OMPL's ``RRTConnect::solve`` (brute-force nearest vertex, the
world's FCL check on the motion validator's samples), its paths pass the independent
footprint check, and it works as an OMPL planner (SimpleSetup, planner data, plan())."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_compiled import simple_setup

from rs_ompl.compiled import connect as C
from rs_ompl.compiled.connect_core import RRTConnectCore
from rs_ompl.compiled.footprint import obstacles
from rs_ompl.compiled.index import next_uniform
from rs_ompl.reference.footprint import first_violation, json_obstacles
from rs_ompl.rs.angles import wrap_angle
from rs_ompl.rs.geometric import distance_one
from rs_ompl.rs.sampling import curve_pose_kernel, curve_samples
from rs_ompl.world.bundled import resolve_scene
from rs_ompl.world.collision import World
from rs_ompl.world.scene import load_any

STEP = 0.0436


def _problem(name, seed, goals=None, collides=True):
    scene = load_any(resolve_scene(name))
    world = World(scene, padding=0.05)
    r = scene.vehicle.turning_radius
    core = RRTConnectCore(obstacles(*world.prefilter_arrays), scene.bounds, r, STEP, 1.5 * r,
                          seed, world.collides if collides else None)
    core.add_start(scene.start)
    core.set_goals([scene.goal] if goals is None else goals)
    return scene, world, core


def reference_connect(scene, world, seed, goals, iterations):
    """RRT-Connect as OMPL's RRTConnect::solve, in plain Python: ``(start tree, goal tree,
    meeting)``, each tree a list of ``(pose, parent)``."""
    r = scene.vehicle.turning_radius
    rng = np.array([seed % 2**64], dtype=np.uint64)
    trees = ([(tuple(map(float, scene.start)), -1)], [])
    xmin, xmax, ymin, ymax = scene.bounds

    def grow(tree, q, from_start):
        d = [distance_one(*p, *q, r, True) for p, _ in tree]
        nv = int(np.argmin(d))  # ties: the lowest index
        near = tree[nv][0]
        new, reach = tuple(q), d[nv] <= 1.5 * r
        if not reach:
            new = tuple(curve_pose_kernel(*near, *q, r, 1.5 * r))
        a, b = (near, new) if from_start else (new, near)
        if world.any_invalid(curve_samples(a, b, r, STEP)):
            return C.TRAPPED
        tree.append((new, nv))
        return C.REACHED if reach else C.ADVANCED

    start_turn, added = True, 0
    for _ in range(iterations):
        if added < len(goals) and (not trees[1] or added < len(trees[1]) // 2):
            trees[1].append((tuple(map(float, goals[added])), -1))
            added += 1
        q = (xmin + (xmax - xmin) * next_uniform(rng), ymin + (ymax - ymin) * next_uniform(rng),
             wrap_angle(-math.pi + 2 * math.pi * next_uniform(rng)))
        tree, other = (trees[0], trees[1]) if start_turn else (trees[1], trees[0])
        grown = grow(tree, q, start_turn)
        start_turn = not start_turn
        if grown == C.TRAPPED:
            continue
        target, connect = tree[-1][0], C.ADVANCED
        while connect == C.ADVANCED:
            connect = grow(other, target, start_turn)
        if connect == C.REACHED:
            meet = (len(other) - 1, len(tree) - 1) if start_turn else \
                (len(tree) - 1, len(other) - 1)
            return trees[0], trees[1], meet
    return trees[0], trees[1], None


def assert_same_trees(core, ref_a, ref_b, meet):
    """The core's trees are the reference's, vertex for vertex, and meet where it does."""
    for tree, ref in ((core.start_tree, ref_a), (core.goal_tree, ref_b)):
        n = int(tree.ints[0])
        assert n == len(ref)
        assert np.array_equal(tree.poses[:n], np.array([p for p, _ in ref]))
        assert np.array_equal(tree.parent[:n], np.array([v for _, v in ref]))
    assert (int(core.state[C.MEET_START]), int(core.state[C.MEET_GOAL])) == meet


@pytest.mark.parametrize("name, seed", [("three-point-turn", 3), ("garage-entrance", 3),
                                        ("parallel-parking", 5)])
def test_trees_equal_a_python_rrt_connect(name, seed):
    """Vertex for vertex, parent for parent, and where they meet; on garage-entrance some
    poses wait for FCL (a mesh), so the steps that waited ran again from the same state."""
    scene, world, core = _problem(name, seed)
    core.run(lambda: False, max_iterations=5000)
    assert core.solved
    ref_a, ref_b, meet = reference_connect(scene, world, seed, [scene.goal], 5000)
    assert meet is not None
    assert_same_trees(core, ref_a, ref_b, meet)
    if name == "garage-entrance":
        assert core.waits > 0


def test_goal_roots_follow_ompls_rule():
    """Several goal states: the goal tree takes the next one as a root while it has fewer
    than twice as many vertices as roots, in their order (PlannerInputStates::nextGoal)."""
    scene = load_any(resolve_scene("three-point-turn"))
    goals = [scene.goal, (scene.goal[0] - 0.5, scene.goal[1], scene.goal[2]),
             (scene.goal[0] - 1.0, scene.goal[1], scene.goal[2])]
    scene, world, core = _problem("three-point-turn", 12, goals)
    core.run(lambda: False, max_iterations=5000)
    ref_a, ref_b, meet = reference_connect(scene, world, 12, goals, 5000)
    n = int(core.goal_tree.ints[0])
    roots = np.flatnonzero(core.goal_tree.parent[:n] < 0)
    assert len(roots) >= 2 and np.array_equal(core.goal_tree.poses[roots],
                                              np.array(goals)[:len(roots)])
    assert_same_trees(core, ref_a, ref_b, meet)


@pytest.mark.parametrize("name", ["three-point-turn", "garage-entrance", "wedged-start"])
def test_path_runs_start_to_goal_and_passes_the_independent_check(name):
    scene, world, core = _problem(name, 2)
    core.run(lambda: False, max_iterations=20000)
    assert core.solved
    chain = core.path()
    assert np.array_equal(chain[0], scene.start) and np.array_equal(chain[-1], scene.goal)
    assert not any(np.array_equal(a, b) for a, b in zip(chain, chain[1:], strict=False))
    r = scene.vehicle.turning_radius
    poses = np.vstack([curve_samples(a, b, r, 0.01) for a, b in zip(chain, chain[1:],
                                                                     strict=False)])
    assert first_violation(poses, *json_obstacles(resolve_scene(name))) is None
    length = sum(distance_one(*a, *b, r, True) for a, b in zip(chain, chain[1:], strict=False))
    assert core.best_cost == pytest.approx(length, rel=1e-12)


def test_every_extension_is_at_most_range_long():
    scene, _, core = _problem("parallel-parking", 4)
    core.run(lambda: False, max_iterations=300)
    r = scene.vehicle.turning_radius
    poses, parent = core.edges()
    for v in np.flatnonzero(parent >= 0):
        assert distance_one(*poses[parent[v]], *poses[v], r, True) <= 1.5 * r * (1 + 1e-9)


def test_unsure_poses_without_fcl_are_invalid_and_the_path_stays_valid():
    """collides=None: every pose the compiled test cannot settle counts as a collision (more
    conservative than FCL), and the path is still free by the independent check."""
    scene, _, core = _problem("garage-entrance", 3, collides=False)
    core.run(lambda: False, max_iterations=20000)
    assert core.solved and core.fcl_calls > 0
    r = scene.vehicle.turning_radius
    chain = core.path()
    poses = np.vstack([curve_samples(a, b, r, 0.01) for a, b in zip(chain, chain[1:],
                                                                     strict=False)])
    assert first_violation(poses, *json_obstacles(resolve_scene("garage-entrance"))) is None


def test_unsolved_gives_the_start_tree_vertex_nearest_the_goal():
    scene, _, core = _problem("parallel-gap-1.2", 1)
    core.run(lambda: False, max_iterations=200)
    assert not core.solved and math.isinf(core.best_cost)
    chain = core.path()
    poses, parent = core.edges()
    r = scene.vehicle.turning_radius
    na = core.start_vertices
    gaps = [distance_one(*p, *scene.goal, r, True) for p in poses[:na]]
    assert np.array_equal(chain[0], scene.start)
    assert core.approximate_gap == pytest.approx(min(gaps))
    assert distance_one(*chain[-1], *scene.goal, r, True) == pytest.approx(min(gaps))


def test_bad_settings_and_problems_are_refused():
    scene = load_any(resolve_scene("parallel-parking"))
    obs = obstacles(*World(scene).prefilter_arrays)
    with pytest.raises(ValueError, match="^range"):
        RRTConnectCore(obs, scene.bounds, 3.0, STEP, 0.0)
    core = RRTConnectCore(obs, scene.bounds, 3.0, STEP, 4.5)
    with pytest.raises(ValueError, match="^start"):
        core.run(lambda: False, 10)
    core.add_start(scene.start)
    with pytest.raises(ValueError, match="^goals"):
        core.run(lambda: False, 10)


def _simple_setup(name="three-point-turn"):
    from rs_ompl.compiled.connect_planner import ReedsSheppRRTConnect

    def make(si, world):
        planner = ReedsSheppRRTConnect(si, world, STEP)
        planner.set_params({"range": 4.5, "seed": 3, "goal_bias": 0.2})  # goal_bias: not its own
        return planner

    return simple_setup(make, name, objective=False)


def test_planner_in_simple_setup_and_its_planner_data():
    ss, planner, ob = _simple_setup()
    assert planner.core is not None and planner.core.vertices == 0  # built in setup()
    assert ss.solve(5.0) and ss.haveExactSolutionPath()
    props = planner.getPlannerProgressProperties()
    assert int(props["iterations INTEGER"]()) == planner.iterations > 0
    assert float(props["best cost REAL"]()) == pytest.approx(ss.getSolutionPath().length())
    data = ob.PlannerData(ss.getSpaceInformation())
    planner.getPlannerData(data)
    assert data.numVertices() == planner.core.vertices
    assert data.numStartVertices() == 1 and data.numGoalVertices() == 1
    assert data.numEdges() == planner.core.vertices - 2 + 1  # two roots; the meeting edge
    with pytest.raises(ValueError, match="intermediate_states"):
        planner.set_params({"intermediate_states": 1})
    assert not planner.hasParam("goal_bias")


def test_planner_stops_on_its_condition():
    """Between compiled chunks: on a slot nothing leaves, it returns once the condition
    holds (counted in calls, not seconds)."""
    ss, planner, ob = _simple_setup("parallel-gap-1.2")
    calls = []

    def stop() -> bool:
        calls.append(planner.iterations)
        return len(calls) > 30

    ss.solve(ob.PlannerTerminationCondition(ob.PlannerTerminationConditionFn(stop)))
    assert len(calls) == 31 and len(set(calls)) > 10 and not ss.haveExactSolutionPath()


def test_plan_with_the_compiled_rrt_connect():
    """plan(planner="rs-rrtconnect"): an iteration budget, the tight-end stage's extra ends
    (wedged-start), the re-check and the independent check; the command line offers it."""
    from rs_ompl.ompl_plugin.planners import PLANNERS
    from rs_ompl.planning import plan

    assert "rs-rrtconnect" in PLANNERS
    for name in ("three-point-turn", "wedged-start"):
        result = plan(resolve_scene(name), "rs-rrtconnect", 60.0, seed=2, max_iterations=4000)
        assert result.solved, (name, result.reason)
        assert result.stats["iterations"] <= 4000
        assert first_violation(result.poses(0.01), *json_obstacles(resolve_scene(name))) is None
    with pytest.raises(ValueError, match="space 'geometric' only"):
        plan(resolve_scene("three-point-turn"), "rs-rrtconnect", 1.0, space="ompl")
