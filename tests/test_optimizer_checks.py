"""The gear-aware optimizer's edge checks and search heuristic (rs_ompl.planning.optimize):
the compiled curve check against the padded world on the curve's samples, and the goal
heuristic against the weighted costs it bounds."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from rs_ompl.compiled.curve_check import CurveCheck
from rs_ompl.planning.optimize import Steering
from rs_ompl.rs.cost import Cost
from rs_ompl.world.bundled import resolve_scene
from rs_ompl.world.collision import World
from rs_ompl.world.scene import MeshObstacle, load_any


@pytest.mark.parametrize("name", ["three-point-turn", "garage-entrance"])
def test_compiled_curve_check_equals_the_world_on_the_samples(name):
    """The optimizer's compiled check (FCL answering what the separating-axis test leaves
    open) gives the padded world's answer on the weighted curve's samples, for several
    costs and arrival gears, short and long curves between valid poses."""
    scene = load_any(resolve_scene(name))
    world = World(scene, padding=0.05)
    check = CurveCheck(world, 0.05)
    rng = np.random.default_rng(11)
    xmin, xmax, ymin, ymax = scene.bounds
    poses = np.column_stack([rng.uniform(xmin, xmax, 3000), rng.uniform(ymin, ymax, 3000),
                             rng.uniform(-math.pi, math.pi, 3000)])
    poses = poses[world.poses_valid(poses)][:200]
    r = scene.vehicle.turning_radius
    answers = []
    for k, (a, b) in enumerate(zip(poses[::2], poses[1::2], strict=True)):
        b = a + 0.3 * (b - a) if k % 2 else b
        b[2] = math.remainder(b[2], 2 * math.pi)
        steering = Steering(r, (Cost(1.0, 3.0), Cost(2.0, 0.0), Cost(1.0, 0.0))[k % 3])
        gear = (1, -1, 0)[k % 3 - 1]
        want = not world.any_invalid(steering.samples(a, b, gear, 0.05))
        assert check.free(steering, a, b, gear) == want
        answers.append(want)
    assert 5 < sum(answers) < len(answers) - 5
    if name == "garage-entrance":  # its mesh pillars: poses near them go to FCL
        assert check.fcl_calls > 0


@pytest.mark.parametrize(("name", "padding"), [("parallel-gap-1.2", 0.005),
                                               ("garage-entrance", 0.005),
                                               ("angled-bay-kerbs", 0.05)])
def test_pose_check_gives_the_worlds_first_invalid_row(name, padding):
    """The tight-end stage's compiled check: on rows of poses along short full-lock and
    straight moves (from valid poses, poses near the ends, and poses half outside the
    bounds, with rounding noise), the same first invalid index as the world's own."""
    from rs_ompl.compiled.curve_check import PoseCheck  # noqa: PLC0415
    from rs_ompl.rs.path import Path, Segment, advance  # noqa: PLC0415

    scene = load_any(resolve_scene(name))
    world = World(scene, padding=padding)
    rows = PoseCheck(world)
    rng = np.random.default_rng(5)
    xmin, xmax, ymin, ymax = scene.bounds
    r = scene.vehicle.turning_radius
    starts = np.column_stack([rng.uniform(xmin - 1, xmax + 1, 300),
                              rng.uniform(ymin - 1, ymax + 1, 300),
                              rng.uniform(-math.pi, math.pi, 300)])
    ends = np.array([scene.start, scene.goal])[rng.integers(0, 2, 300)]
    starts[::3] = ends[::3] + rng.normal(0, [0.2, 0.2, 0.05], ends[::3].shape)
    starts[1::7] += rng.normal(0, 1e-9, starts[1::7].shape)
    found = []
    for k, pose in enumerate(starts):
        seg = Segment("LSR"[k % 3], (1, -1)[k % 2], 0.6)
        poses = Path(tuple(pose), advance(tuple(pose), seg, 0.6, r), r, (seg,)).sample(0.01)
        want = world.first_invalid(poses)
        assert rows.first_invalid(poses) == want, k
        assert rows.any_invalid(poses) == world.any_invalid(poses)
        found.append(want)
    found = np.array(found)
    assert np.count_nonzero(found == -1) > 10 and np.count_nonzero(found == 0) > 10
    assert np.count_nonzero(found > 0) > 10  # valid at first, then blocked
    if name == "garage-entrance":
        assert rows.fcl_calls > 0


@pytest.mark.parametrize("cost", [Cost(1.0, 3.0), Cost(2.0, 5.0)])
def test_goal_heuristic_is_consistent_and_knows_cusps(cost):
    """``h[i, g] <= cost of edge i -> j after gear g + h[j, arrival gear]`` on every edge of a
    graph over noisy poses (so A* with it finds the cheapest chain), 0 at the target; and
    above the length bound it replaced where a gear change is forced."""
    from rs_ompl.planning.optimize import GEARS, build_graph  # noqa: PLC0415
    from rs_ompl.rs.solver import distances  # noqa: PLC0415

    rng = np.random.default_rng(4)
    nodes = np.column_stack([rng.uniform(-6, 6, (60, 2)) + 1e4, rng.uniform(-3.2, 3.2, 60)])
    nodes[30:40] = nodes[20:30] + rng.normal(0, 1e-7, (10, 3))  # near-duplicates
    steering = Steering(1.5, cost)
    graph = build_graph(nodes, steering, 6.0, len(nodes) - 1)
    h, c = graph.heuristic, graph.cost
    from rs_ompl.planning.optimize import goal_heuristic  # noqa: PLC0415

    assert np.array_equal(h, goal_heuristic(nodes, len(nodes) - 1, steering))  # own solves
    assert np.all(h[-1] == 0.0)
    for g in range(len(GEARS)):
        i, j = np.nonzero(np.isfinite(c[g]))
        arrive = np.where(graph.last[g, i, j] < 0, g, graph.last[g, i, j])
        assert np.all(h[i, g] <= c[g, i, j] + h[j, arrive])
    length = distances(nodes, nodes[-1], 1.5)
    assert np.all(h <= np.maximum(c[:, :, -1].T, 0.0) + 1e-9)
    assert np.count_nonzero(h[:-1] > length[:-1, None] + 1.0) > 10


def test_compiled_curve_check_asks_fcl_where_the_footprint_test_cannot_decide():
    """A pose touching only the STL pillar of garage-entrance: the separating-axis test
    leaves it open (a mesh), FCL finds the collision, and the curve through it is not free;
    a curve beyond the solver's reach is not free either (no curve to drive)."""
    from rs_ompl.compiled.footprint import UNSURE, fast_flag  # noqa: PLC0415

    scene = load_any(resolve_scene("garage-entrance"))
    world = World(scene, padding=0.05)
    check = CurveCheck(world, 0.05)
    pillar = next(o for o in scene.obstacles if isinstance(o, MeshObstacle)).vertices
    xmin, ymin = pillar[:, :2].min(axis=0)
    xmax, ymax = pillar[:, :2].max(axis=0)
    rng = np.random.default_rng(2)
    poses = np.column_stack([rng.uniform(xmin - 2, xmax + 2, 4000),
                             rng.uniform(ymin - 2, ymax + 2, 4000),
                             rng.uniform(-math.pi, math.pi, 4000)])
    open_hits = [p for p in poses if fast_flag(check.obstacles, *p) == UNSURE
                 and not world.poses_valid(p[None])[0] and world.in_bounds(p[None])[0]]
    assert open_hits
    steering = Steering(scene.vehicle.turning_radius, Cost(1.0, 3.0))
    for p in open_hits[:5]:
        assert not check.free(steering, p, p, 1)
    assert check.fcl_calls > 0
    far = np.array([1e11, 0.0, 0.0])
    assert not check.free(steering, np.zeros(3), far, 1)


def test_escape_rounds_run_while_time_is_left_until_enough_gain_nothing():
    """An optimal input (a straight drive in an empty world): the local rounds stop after one
    round that gains nothing; then ESCAPES escape rounds, each gaining nothing, and no more."""
    from rs_ompl.planning.edges import EdgeCheck, SampledCheck  # noqa: PLC0415
    from rs_ompl.planning.optimize import ESCAPES, OptimizeSettings, optimize  # noqa: PLC0415
    from rs_ompl.rs.solver import shortest_path  # noqa: PLC0415

    paths = [shortest_path((0.0, 0.0, 0.0), (6.0, 0.0, 0.0), 1.0)]
    out = optimize(paths, Steering(1.0, Cost(1.0, 3.0)),
                   EdgeCheck((SampledCheck(lambda p: False, 0.05),)),
                   lambda p: np.ones(len(p), bool), time.perf_counter() + 120.0,
                   OptimizeSettings())
    assert out.cost_after == out.cost_before
    assert ESCAPES > 0 and out.rounds == 1 + ESCAPES


def test_no_round_is_begun_that_the_time_left_cannot_hold(monkeypatch):
    """With each round's graph taking 1 s (a clock that the per-round validity call of its
    nodes advances) and 3.5 s to the deadline: the local round and two escape rounds, not a
    third whose graph would be built past the deadline."""
    import rs_ompl.planning.optimize as opt  # noqa: PLC0415
    from rs_ompl.planning.edges import EdgeCheck, SampledCheck  # noqa: PLC0415
    from rs_ompl.rs.solver import shortest_path  # noqa: PLC0415

    clock = [0.0]

    class Clock:
        @staticmethod
        def perf_counter():
            return clock[0]

    def valid(poses):  # called once a round, for its perturbed nodes
        clock[0] += 1.0
        return np.ones(len(poses), bool)

    monkeypatch.setattr(opt, "time", Clock)
    paths = [shortest_path((0.0, 0.0, 0.0), (6.0, 0.0, 0.0), 1.0)]
    out = opt.optimize(paths, Steering(1.0, Cost(1.0, 3.0)),
                       EdgeCheck((SampledCheck(lambda p: False, 0.05),)), valid, 3.5,
                       opt.OptimizeSettings())
    assert opt.ESCAPES >= 3 and out.rounds == 3
    assert clock[0] <= 3.5


def test_the_optimizer_gets_the_finer_check_when_the_stage_did_not_run(monkeypatch):
    """plan() hands the optimizer the tight-end stage's finer world (5 mm padding) also where
    the stage did not run (a 3-cusp three-point turn passes nearer the kerbs than the
    planner's 5 cm padding)."""
    import rs_ompl.planning.facade as facade  # noqa: PLC0415
    from rs_ompl.planning import plan  # noqa: PLC0415
    from rs_ompl.planning.stage_settings import STAGE_RESOLUTION  # noqa: PLC0415

    seen = []
    real = facade.optimize_solution

    def spy(curves, cost, planning_world, step, fine, *args, **kwargs):
        seen.append(fine)
        return real(curves, cost, planning_world, step, fine, *args, **kwargs)

    monkeypatch.setattr(facade, "optimize_solution", spy)
    r = plan(resolve_scene("parallel-parking"), "rrtstar", 120.0, seed=1, max_iterations=300,
             tight_end=False)
    assert r.solved and "tight_end_poses" not in r.stats  # the stage did not run
    assert seen and seen[0] is not None and seen[0].world is not None
    assert seen[0].world.padding == pytest.approx(0.5 * STAGE_RESOLUTION)
