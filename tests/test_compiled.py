"""The compiled planner core (rs_ompl.compiled): exact neighbours, the three-way footprint
test against FCL, motion checks against the motion validator's samples, RRT* plans checked by
the independent footprint check, determinism, limits, and OMPL's SimpleSetup."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rs_ompl.compiled import kernel as K
from rs_ompl.compiled.core import RRTstarCore, RRTstarSettings, r_rrt
from rs_ompl.compiled.footprint import (
    FREE,
    HIT,
    INVALID,
    OUTSIDE,
    PENDING,
    VALID,
    fast_flag,
    fcl_table,
    motion_check,
    obstacles,
    pose_flag,
    workspace,
)
from rs_ompl.compiled.index import grid_of, near, nearest
from rs_ompl.compiled.jitkey import COMPILED_SOURCES
from rs_ompl.reference.footprint import first_violation, json_obstacles
from rs_ompl.rs.geometric import distance_one
from rs_ompl.rs.sampling import curve_samples
from rs_ompl.world.bundled import resolve_scene
from rs_ompl.world.collision import CLEAR_MARGIN, World
from rs_ompl.world.scene import load_any

R = 3.0


def tree_of(poses, bounds, cell):
    """A tree of start vertices at ``poses`` on a grid of ``cell`` metres over ``bounds`` (also
    used by tests/test_compiled_fastpaths.py)."""
    tree = K.new_tree(len(poses) + 1, grid_of(bounds, cell), 1)
    for p in poses:
        K.add_start(tree, *p)
    return tree


def brute_neighbours(poses, q, r=None):
    d = np.array([distance_one(*p, *q, R, True) for p in poses])
    if r is None:
        return int(np.argmin(d)), float(d.min())  # argmin: the lowest index among ties
    idx = [i for i in np.lexsort((np.arange(len(d)), d)) if d[i] <= r]
    return idx, d[idx]


@pytest.mark.parametrize("offset", [0.0, 1e4, 1e6])
def test_neighbours_equal_brute_force(offset):
    """Nearest and near (r-disc) over random trees with duplicates, near-duplicates and
    large coordinates: the same vertices, the same distances, ties in index order."""
    rng = np.random.default_rng(7)
    bounds = (offset - 20.0, offset + 20.0, offset - 10.0, offset + 10.0)
    poses = np.column_stack([rng.uniform(bounds[0], bounds[1], 400),
                             rng.uniform(bounds[2], bounds[3], 400),
                             rng.uniform(-math.pi, math.pi, 400)])
    poses[200:220] = poses[0:20]  # exact duplicates: ties
    poses[220:240] = poses[20:40] + rng.normal(0.0, 1e-9, (20, 3))
    for cell in (0.7, 1.5, 50.0):
        tree = tree_of(poses, bounds, cell)
        queries = np.vstack([poses[rng.integers(0, 400, 30)],  # on vertices: distance 0, ties
                             poses[rng.integers(0, 400, 30)] + rng.normal(0, 0.5, (30, 3)),
                             np.column_stack([rng.uniform(bounds[0], bounds[1], 30),
                                              rng.uniform(bounds[2], bounds[3], 30),
                                              rng.uniform(-math.pi, math.pi, 30)])])
        queries[:, 2] = np.remainder(queries[:, 2] + math.pi, 2 * math.pi) - math.pi
        count = np.zeros(1, np.int64)
        out, dist = np.zeros(len(poses), np.int64), np.zeros(len(poses))
        for q in queries:
            v, d = nearest(tree.grid, tree.cell_head, tree.cell_next, tree.poses, q, R,
                           tree.cand, tree.cand_lb, count)
            assert (v, d) == brute_neighbours(poses, q)
            for r in (0.3, 2.0, 6.0):
                n = near(tree.grid, tree.cell_head, tree.cell_next, tree.poses, q, R, r, out,
                         dist, count)
                idx, ds = brute_neighbours(poses, q, r)
                assert list(out[:n]) == idx
                assert np.array_equal(dist[:n], ds)
    # the bound prunes: far fewer exact solves than vertices per query
    assert count[0] < 0.5 * len(queries) * 3 * 4 * len(poses)


def test_neighbours_in_trees_of_one_and_two_vertices():
    """A tree of one vertex (the root alone: a start in a tight slot, every extension failing)
    and of two: vertex 0 is the only entry of its vertex list, and must still be found."""
    rng = np.random.default_rng(11)
    bounds = (-10.0, 25.0, -4.0, 4.5)
    for size in (1, 2):
        poses = np.column_stack([rng.uniform(bounds[0], bounds[1], size),
                                 rng.uniform(bounds[2], bounds[3], size),
                                 rng.uniform(-math.pi, math.pi, size)])
        for cell in (0.7, 1.5):
            tree = tree_of(poses, bounds, cell)
            count = np.zeros(1, np.int64)
            out, dist = np.zeros(size, np.int64), np.zeros(size)
            for _ in range(40):
                q = np.array([rng.uniform(-12.0, 27.0), rng.uniform(-6.0, 6.0),
                              rng.uniform(-math.pi, math.pi)])
                v, d = nearest(tree.grid, tree.cell_head, tree.cell_next, tree.poses, q, R,
                               tree.cand, tree.cand_lb, count)
                assert (v, d) == brute_neighbours(poses, q)
                n = near(tree.grid, tree.cell_head, tree.cell_next, tree.poses, q, R, 40.0,
                         out, dist, count)
                assert list(out[:n]) == brute_neighbours(poses, q, 40.0)[0]


def _scene_world(name, padding=0.05):
    scene = load_any(resolve_scene(name))
    world = World(scene, padding=padding)
    return scene, world, obstacles(*world.prefilter_arrays)


@pytest.mark.parametrize("name", ["parallel-parking", "garage-entrance", "garage-pillars"])
def test_three_way_flags_agree_with_fcl(name):
    """FREE poses are valid and OUTSIDE or HIT poses invalid by the world's own test (FCL);
    through the voxels too. Poses around obstacles, where every answer occurs."""
    scene, world, obs = _scene_world(name)
    rng = np.random.default_rng(3)
    xmin, xmax, ymin, ymax = scene.bounds
    poses = np.column_stack([rng.uniform(xmin, xmax, 3000), rng.uniform(ymin, ymax, 3000),
                             rng.uniform(-math.pi, math.pi, 3000)])
    valid = world.poses_valid(poses)
    seen = set()
    for flags in ([pose_flag(obs, *p, CLEAR_MARGIN, 1e-4) for p in poses],
                  [fast_flag(obs, *p) for p in poses]):
        for flag, ok in zip(flags, valid, strict=True):
            seen.add(flag)
            if flag == FREE:
                assert ok
            elif flag in (HIT, OUTSIDE):
                assert not ok
    assert {FREE, HIT, OUTSIDE} <= seen


def fcl_check(obs, world, a, b, step, start_valid=False):
    """The compiled motion check with FCL answering its pending poses (also used by
    tests/test_compiled_fastpaths.py)."""
    table, work = fcl_table(), workspace()
    counter = np.zeros(1, np.int64)
    while True:
        table.n[1] = 0
        ok = motion_check(obs, a, b, R, step, table, counter, work, start_valid)
        if ok != PENDING:
            return ok
        for pose in table.pending[:table.n[1]].copy():
            k = table.n[0]
            table.known[k] = pose
            table.hit[k] = world.collides(pose)
            table.n[0] = k + 1


@pytest.mark.parametrize("name", ["parallel-parking", "garage-entrance"])
def test_motion_check_equals_the_validators_samples(name):
    """Compiled motion checks (FCL answering what they leave open) give the answer of the
    world on the motion validator's samples, for pairs of valid poses."""
    scene, world, obs = _scene_world(name)
    rng = np.random.default_rng(5)
    xmin, xmax, ymin, ymax = scene.bounds
    poses = np.column_stack([rng.uniform(xmin, xmax, 4000), rng.uniform(ymin, ymax, 4000),
                             rng.uniform(-math.pi, math.pi, 4000)])
    poses = poses[world.poses_valid(poses)][:240]
    step = 0.05
    answers = []
    for a, b in zip(poses[::2], poses[1::2], strict=True):
        b = a + 0.3 * (b - a) if rng.random() < 0.5 else b  # short motions too
        b[2] = math.remainder(b[2], 2 * math.pi)
        want = not world.any_invalid(curve_samples(a, b, R, step))
        got = fcl_check(obs, world, a, b, step)
        assert got == (VALID if want else INVALID)
        answers.append(want)
    assert 5 < sum(answers) < len(answers) - 5


def _core(scene, world, seed=1, step=0.0436):
    r = scene.vehicle.turning_radius
    core = RRTstarCore(obstacles(*world.prefilter_arrays), scene.bounds, r, step,
                       RRTstarSettings(range=1.5 * r, goal_bias=0.2), seed, world.collides)
    core.add_start(scene.start)
    core.set_goals([scene.goal])
    return core


def test_rrtstar_solves_and_its_path_passes_the_independent_check():
    scene = load_any(resolve_scene("parallel-parking"))
    world = World(scene, padding=0.05)
    core = _core(scene, world)
    core.run(lambda: False, max_iterations=6000)
    assert core.iterations == 6000 and core.solved
    chain = core.path()
    assert np.allclose(chain[0], scene.start) and np.allclose(chain[-1], scene.goal)
    length = sum(distance_one(*a, *b, R, True) for a, b in zip(chain, chain[1:], strict=False))
    assert length == pytest.approx(core.best_cost, rel=1e-12)
    poses = np.vstack([curve_samples(a, b, R, 0.01) for a, b in zip(chain, chain[1:],
                                                                     strict=False)])
    obstacles_, vehicle, bounds = json_obstacles(resolve_scene("parallel-parking"))
    assert first_violation(poses, obstacles_, vehicle, bounds) is None
    # the tree is a tree whose costs are the sums of its edges
    t = core.tree
    n = core.vertices
    for v in range(1, n):
        p = t.parent[v]
        assert t.cost[v] == pytest.approx(t.cost[p] + distance_one(*t.poses[p], *t.poses[v],
                                                                   R, True), abs=1e-9)


def test_deterministic_under_a_seed():
    scene = load_any(resolve_scene("perpendicular-bay"))
    world = World(scene, padding=0.05)
    runs = []
    for seed in (4, 4, 5):
        core = _core(scene, world, seed)
        core.run(lambda: False, max_iterations=800)
        runs.append(core.edges())
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])
    assert not (runs[0][0].shape == runs[2][0].shape and np.array_equal(runs[0][0],
                                                                        runs[2][0]))


def test_rewiring_radius_is_ompls():
    """OMPL's r_rrt for SE(2) (d = 3, measure area 2 pi): rewire_factor (4 area)^(1/3)."""
    assert r_rrt(1.1, 800 * 2 * math.pi) == pytest.approx(1.1 * (4 * 800) ** (1 / 3))


def test_every_compiled_file_of_the_planner_is_in_its_cache_key():
    """A file of this package compiling with ``kjit`` missing from ``jitkey.FILES`` would let
    numba's cache serve planner code built from an older version of it."""
    from rs_ompl.compiled import jitkey

    package = Path(jitkey.__file__).parent
    compiled = {f"compiled/{p.name}" for p in package.glob("*.py") if "@kjit" in p.read_text()}
    assert compiled <= set(jitkey.FILES), compiled - set(jitkey.FILES)


def test_cache_key_carries_the_sources_hash():
    from numba.core.registry import cpu_target

    fn = K.run_chunk
    assert fn._cache._index_key(fn.signatures[0] if fn.signatures else (),
                                cpu_target.target_context.codegen())[-1] == COMPILED_SOURCES


def simple_setup(make_planner, name="parallel-parking", objective=True):
    """SimpleSetup on our space for a bundled scene, its validity checker the world's, and the
    planner ``make_planner(si, world)`` set up; ``(ss, planner, ob)`` (also used by
    tests/test_compiled_prm.py and tests/test_compiled_connect.py)."""
    from rs_ompl.ompl_plugin.compat import ob, og, set_pose
    from rs_ompl.planning.problem import make_space

    scene = load_any(resolve_scene(name))
    world = World(scene, padding=0.05)
    space = make_space("geometric", scene)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(ob.StateValidityCheckerFn(
        lambda s: world.is_valid((s.getX(), s.getY(), s.getYaw()))))
    ends = []
    for pose in (scene.start, scene.goal):
        state = ob.State(space)
        set_pose(state(), pose)
        ends.append(state)
    ss.setStartAndGoalStates(*ends)
    if objective:
        ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(
            ss.getSpaceInformation()))
    planner = make_planner(ss.getSpaceInformation(), world)
    ss.setPlanner(planner)
    ss.setup()
    return ss, planner, ob


def _simple_setup(name="parallel-parking", step=0.0436):
    from rs_ompl.compiled.planner import ReedsSheppRRTstar

    def make(si, world):
        planner = ReedsSheppRRTstar(si, world, step)
        planner.set_params({"range": 4.5, "goal_bias": 0.2, "seed": 3})
        return planner

    return simple_setup(make, name)


def test_planner_in_simple_setup_solves_and_stops_on_its_condition():
    """An ob.Planner subclass: SimpleSetup solves with it, its progress properties and
    planner data are OMPL's; it reads its termination condition between compiled chunks and
    returns as soon as it holds (however fast the machine: the condition counts its calls,
    not seconds)."""
    ss, planner, ob = _simple_setup()
    calls, flipped = [], []

    def stop() -> bool:
        calls.append(planner.iterations)
        if not flipped and len(calls) > 20 and planner.core.solved:
            flipped.append(len(calls))
        return bool(flipped) or len(calls) > 200000

    status = ss.solve(ob.PlannerTerminationCondition(ob.PlannerTerminationConditionFn(stop)))
    assert ss.haveExactSolutionPath(), status
    assert flipped and len(calls) - flipped[0] <= 2  # no chunk after the condition held
    assert len(set(calls)) > 10  # read between chunks, not only before and after
    props = planner.getPlannerProgressProperties()
    assert int(props["iterations INTEGER"]()) == planner.iterations > 0
    assert float(props["best cost REAL"]()) == pytest.approx(ss.getSolutionPath().length())
    data = ob.PlannerData(ss.getSpaceInformation())
    planner.getPlannerData(data)
    assert data.numVertices() == planner.core.vertices
    assert data.numEdges() == planner.core.vertices - 1
    assert data.numStartVertices() == 1 and data.numGoalVertices() == 1


def test_planner_refuses_options_it_does_not_have():
    ss, planner, _ = _simple_setup()
    with pytest.raises(ValueError, match="use_k_nearest"):
        planner.set_params({"use_k_nearest": 1})
    planner.set_params({"bogus": 1, "range": "2.5"})  # as plan(): names it lacks are ignored
    assert planner.range == 2.5


def test_plan_with_the_compiled_planner_and_the_tight_end_stage():
    """plan(planner="rs-rrtstar") like OMPL's planners: an iteration budget, the stage's extra
    start and goal states (wedged-start needs them), the re-check, the independent check."""
    from rs_ompl.planning import plan

    for name in ("parallel-parking", "wedged-start"):
        result = plan(resolve_scene(name), "rs-rrtstar", 60.0, seed=2, max_iterations=3000,
                      simplify=False)
        assert result.solved, (name, result.reason)
        assert result.stats["iterations"] <= 3000 and result.stats["vertices"] > 10
        obstacles_, vehicle, bounds = json_obstacles(resolve_scene(name))
        assert first_violation(result.poses(0.01), obstacles_, vehicle, bounds) is None


def test_compiled_planners_plan_on_our_space_only():
    from rs_ompl.bench.sweep import make_specs
    from rs_ompl.planning import plan

    with pytest.raises(ValueError, match="space 'geometric' only"):
        plan(resolve_scene("parallel-parking"), "rs-rrtstar", 1.0, space="ompl")
    specs = make_specs([resolve_scene("parallel-parking")], ["rs-rrtstar", "rrtstar"],
                       ["geometric", "ompl"], 1, 1.0)
    assert sorted((s.planner, s.space) for s in specs) == [
        ("rrtstar", "geometric"), ("rrtstar", "ompl"), ("rs-rrtstar", "geometric")]


def test_planner_builds_its_tables_in_setup_outside_the_solve_time():
    """OMPL's planners prepare in setup(): the compiled tree and obstacle tables exist after
    SimpleSetup.setup(), and solve() keeps them (its time limit is spent planning)."""
    ss, planner, _ = _simple_setup()
    built = planner.core
    assert built is not None and built.vertices == 0
    ss.solve(0.2)
    assert planner.core is built and planner.core.vertices > 0


def test_the_optimizer_reads_the_compiled_trees_vertices_from_their_arrays(monkeypatch):
    """planner_poses of a compiled planner: the same poses as its OMPL planner data, in the
    same order, without building an OMPL state per vertex."""
    import rs_ompl.planning.facade as facade
    from rs_ompl.planning import plan
    from rs_ompl.planning.problem import PARKING_COST, state_pose
    from rs_ompl.planning.result import planner_data

    seen = []
    real = facade.planner_poses

    def spy(problem, planner):
        fast = real(problem, planner)
        data = planner_data(problem)
        slow = [state_pose(data.getVertex(k).getState()) for k in range(data.numVertices())]
        seen.append((fast, np.array(slow, dtype=float).reshape(-1, 3)))
        return fast

    monkeypatch.setattr(facade, "planner_poses", spy)
    for planner in ("rs-rrtstar", "rs-prmstar"):
        result = plan(resolve_scene("parallel-parking"), planner, 60.0, seed=1,
                      max_iterations=400, cost=None if planner == "rs-prmstar" else PARKING_COST)
        assert result.solved
    assert len(seen) == 2
    for fast, slow in seen:
        assert len(fast) > 10 and fast.shape == slow.shape
        assert np.allclose(fast[:, :2], slow[:, :2], rtol=0, atol=1e-12)
        turn = fast[:, 2] - slow[:, 2]  # the same heading (OMPL's yaw range is [-pi, pi))
        assert np.allclose(np.cos(turn), 1.0, rtol=0, atol=1e-12)


BENCHMARK_CHILD = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
from ompl import tools as ot
from test_compiled import simple_setup
from rs_ompl.compiled.connect_planner import ReedsSheppRRTConnect
from rs_ompl.compiled.planner import ReedsSheppRRTstar
from rs_ompl.compiled.prm_planner import ReedsSheppPRMstar

kept = []

def make(si, world):
    kept.extend(cls(si, world, 0.0436, progress=False)
                for cls in (ReedsSheppPRMstar, ReedsSheppRRTConnect))
    return ReedsSheppRRTstar(si, world, 0.0436, progress=False)

def bounded(planner):
    # seeded and stopped by iterations, not by the benchmark's time: the outcome does not
    # depend on the machine's speed (a cold numba cache made 0.15 s runs unsolved in CI)
    planner.set_params({"seed": 3})
    planner.iteration_limit = 3000
    return planner

ss, planner, _ = simple_setup(make)
bench = ot.Benchmark(ss, "compiled planners")
for p in (planner, *kept):
    bench.addPlanner(bounded(p))
# 12 runs a planner, sampled every 5 ms: with progress properties this deadlocked on every
# try (the sampler thread holds OMPL's lock waiting for the GIL; docs/compiled.md); the
# time limit is a cap the iteration limit comes well before
request = ot.Benchmark.Request(120.0, 4096.0, 12, 0.005)
request.displayProgress = False
bench.benchmark(request)
out = {}
for p in bench.getRecordedExperimentData().planners:
    out[p.name] = {"runs": [{e.key(): e.data() for e in r} for r in p.runs],
                   "names": list(p.progressPropertyNames)}
print(json.dumps(out))
"""


def test_ompls_benchmark_runs_the_compiled_planners_without_progress_properties(tmp_path):
    """``ompl.tools.Benchmark`` runs the three compiled planners made with ``progress=False``
    as it runs OMPL's (a child process, so that a deadlock fails the test instead of hanging
    the suite): every run solved exactly; no progress properties, so no sampler thread."""
    import json
    import subprocess
    import sys

    try:  # a hang guard, not a timing assertion (36 runs of 3000 iterations at most)
        proc = subprocess.run([sys.executable, "-c", BENCHMARK_CHILD, str(Path(__file__).parent)],
                              cwd=tmp_path, capture_output=True, text=True, timeout=900)
    except subprocess.TimeoutExpired:
        pytest.fail("ompl.tools.Benchmark did not return: a deadlock with its sampler thread")
    assert proc.returncode == 0, proc.stderr[-2000:]
    planners = json.loads(proc.stdout.strip().splitlines()[-1])
    assert list(planners) == ["geometric_RSRRTstar", "geometric_RSPRMstar",
                              "geometric_RSRRTConnect"]
    for name, p in planners.items():
        assert len(p["runs"]) == 12 and p["names"] == ["time REAL"], name  # OMPL's own only
        for run in p["runs"]:
            assert run["solved BOOLEAN"] == "1", name
            assert run["approximate solution BOOLEAN"] == "0", name
            assert float(run["solution length REAL"]) > 0, name


def test_progress_properties_unless_turned_off():
    """Each compiled planner has OMPL's progress properties ``iterations INTEGER`` and ``best
    cost REAL`` by default (plan()'s monitor reads them) and none with ``progress=False``."""
    from rs_ompl.compiled.connect_planner import ReedsSheppRRTConnect
    from rs_ompl.compiled.planner import ReedsSheppRRTstar
    from rs_ompl.compiled.prm_planner import ReedsSheppPRMstar

    for cls in (ReedsSheppRRTstar, ReedsSheppPRMstar, ReedsSheppRRTConnect):
        _, on, _ = simple_setup(lambda si, w, c=cls: c(si, w, 0.0436))
        _, off, _ = simple_setup(lambda si, w, c=cls: c(si, w, 0.0436, progress=False))
        assert sorted(on.getPlannerProgressProperties().keys()) == \
            ["best cost REAL", "iterations INTEGER"], cls
        assert len(off.getPlannerProgressProperties()) == 0, cls


def test_rrtstar_refuses_weights_changed_since_its_tree_grew():
    """A tree grown with the path length is not priced again: an objective with other weights
    afterwards is a ValueError naming the objective (clear() first)."""
    from rs_ompl import Cost
    from rs_ompl.ompl_plugin.objective import WeightedLengthObjective

    ss, planner, _ = _simple_setup()
    ss.solve(0.1)
    ss.setOptimizationObjective(WeightedLengthObjective(ss.getSpaceInformation(),
                                                        lambda a, b: 1.0, (Cost(1, 3), False)))
    with pytest.raises(ValueError, match="^objective: its weights changed since the tree was "
                                         "grown"):
        ss.solve(0.1)
