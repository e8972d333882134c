"""The compiled PRM* (rs_ompl.compiled.prm): exact k-nearest neighbours, the roadmap search,
plans checked by the independent footprint check, determinism, termination, the refusal of a
weighted objective, and OMPL's SimpleSetup."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_compiled import simple_setup

from rs_ompl.compiled import kernel as K
from rs_ompl.compiled.index import grid_of, nearest_k
from rs_ompl.rs.geometric import distance_one

R = 3.0


def _brute_k(poses, q, k):
    d = np.array([distance_one(*p, *q, R, True) for p in poses])
    idx = np.lexsort((np.arange(len(d)), d))[:k]  # by distance, ties by the lower index
    return list(idx), d[idx]


@pytest.mark.parametrize("offset", [0.0, 1e4, 1e6])
def test_k_nearest_equals_brute_force(offset):
    """k-nearest over random trees with duplicates, near-duplicates and large coordinates:
    the same vertices in the same order (ties by index), the same distances, for k from 1
    to more than the tree has."""
    rng = np.random.default_rng(11)
    bounds = (offset - 20.0, offset + 20.0, offset - 10.0, offset + 10.0)
    n = 300
    poses = np.column_stack([rng.uniform(bounds[0], bounds[1], n),
                             rng.uniform(bounds[2], bounds[3], n),
                             rng.uniform(-math.pi, math.pi, n)])
    poses[150:170] = poses[0:20]  # exact duplicates: ties
    poses[170:180] = poses[0:10]  # triplicates
    poses[180:200] = poses[20:40] + rng.normal(0.0, 1e-9, (20, 3))
    poses[:, 2] = np.remainder(poses[:, 2] + math.pi, 2 * math.pi) - math.pi
    count = np.zeros(1, np.int64)
    for cell in (0.7, 1.5, 50.0):
        tree = K.new_tree(n + 1, grid_of(bounds, cell), 1)
        for p in poses:
            K.add_start(tree, *p)
        queries = np.vstack([poses[rng.integers(0, n, 20)],  # on vertices: distance 0, ties
                             poses[rng.integers(0, 20, 10)],  # on duplicated vertices
                             poses[rng.integers(0, n, 20)] + rng.normal(0, 0.5, (20, 3)),
                             np.column_stack([rng.uniform(bounds[0], bounds[1], 20),
                                              rng.uniform(bounds[2], bounds[3], 20),
                                              rng.uniform(-math.pi, math.pi, 20)])])
        queries[:, 2] = np.remainder(queries[:, 2] + math.pi, 2 * math.pi) - math.pi
        out, dist = np.zeros(n + 5, np.int64), np.zeros(n + 5)
        for q in queries:
            for k in (1, 2, 3, 7, 25, n + 5):
                m = nearest_k(tree.grid, tree.cell_head, tree.cell_next, tree.poses, q, R, k,
                              out, dist, tree.cand, tree.cand_lb, count)
                idx, ds = _brute_k(poses, q, k)
                assert list(out[:m]) == idx, (cell, k)
                assert np.array_equal(dist[:m], ds)
    # the bound prunes: far fewer exact solves than vertices per query
    assert count[0] < 0.5 * 3 * len(queries) * 6 * n


def test_k_nearest_ties_go_to_the_lower_index():
    """Five copies of one pose and k = 3: the three lowest indices, whatever the grid."""
    bounds = (0.0, 10.0, 0.0, 10.0)
    tree = K.new_tree(16, grid_of(bounds, 1.0), 1)
    pose = (5.0, 5.0, 0.3)
    for p in [(1.0, 1.0, 0.0), pose, (9.0, 9.0, 2.0), pose, pose, (5.0, 5.2, 0.3), pose, pose]:
        K.add_start(tree, *p)
    out, dist, count = np.zeros(8, np.int64), np.zeros(8), np.zeros(1, np.int64)
    m = nearest_k(tree.grid, tree.cell_head, tree.cell_next, tree.poses, np.array(pose), R, 3,
                  out, dist, tree.cand, tree.cand_lb, count)
    assert m == 3 and list(out[:3]) == [1, 3, 4] and not dist[:3].any()


def _core(name="perpendicular-bay", seed=1, **settings):
    """A core on a bundled scene with its start and goal (``settings``: more of
    :class:`PRMstarCore`'s arguments, such as ``cost``), its kernels compiled first (a
    first compilation inside a search would count as search time)."""
    from rs_ompl.compiled.footprint import obstacles
    from rs_ompl.compiled.prm_core import PRMstarCore, warm_up

    warm_up()
    from rs_ompl.world.bundled import resolve_scene
    from rs_ompl.world.collision import World
    from rs_ompl.world.scene import load_any

    scene = load_any(resolve_scene(name))
    world = World(scene, padding=0.05)
    core = PRMstarCore(obstacles(*world.prefilter_arrays), scene.bounds,
                       scene.vehicle.turning_radius, 0.0436, seed, world.collides, **settings)
    core.add_start(scene.start)
    core.add_goal(scene.goal)
    return scene, core


def _dijkstra(n, ends, weights, sources):
    """Costs to come over the undirected roadmap (each edge ``weights`` both ways)."""
    return _directed_dijkstra(n, ends, weights, weights, sources)


def test_roadmap_connects_k_nearest_and_the_search_is_shortest():
    """Every milestone attempts exactly OMPL's k = ceil((e + e/3) log n) nearest (counted
    motion checks), its edges go to its k nearest earlier vertices (brute force), each
    weighted by its length; the path found is a shortest one over the roadmap (Dijkstra)."""
    from rs_ompl.compiled.prm import neighbours_for

    scene, core = _core()
    core.run(lambda: False, max_iterations=1500)
    poses, ends, weights = core.edges()
    n = core.vertices
    kc = math.e + math.e / 3
    assert neighbours_for(kc, 100) == math.ceil(kc * math.log(100))
    want = sum(min(neighbours_for(kc, i + 1), i) for i in range(n))
    assert core.counters()["connection_attempts"] == want
    r = scene.vehicle.turning_radius
    rng = np.random.default_rng(2)
    for i in rng.integers(2, n, 25):
        d = np.array([distance_one(*p, *poses[i], r, True) for p in poses[:i]])
        k = min(neighbours_for(kc, i + 1), i)
        allowed = set(np.lexsort((np.arange(i), d))[:k].tolist())
        mine = ends[ends[:, 1] == i]
        assert set(mine[:, 0].tolist()) <= allowed
        assert np.array_equal(weights[ends[:, 1] == i], d[mine[:, 0]])
    from rs_ompl.rs.sampling import curve_samples
    from rs_ompl.world.collision import World

    world = World(scene, padding=0.05)
    for a, b in ends[rng.integers(0, len(ends), 40)]:  # edges are valid motions
        assert not world.any_invalid(curve_samples(poses[a], poses[b], r, 0.0436))
    assert core.solved and core.connected()
    from rs_ompl.compiled.prm import find

    reach = [np.isfinite(_dijkstra(n, ends, weights, [v])) for v in (0, 1, n // 2, n - 1)]
    for v, seen in zip((0, 1, n // 2, n - 1), reach, strict=True):  # components: union-find
        assert [find(core.roadmap.comp, u) for u in np.flatnonzero(seen)] == \
            [int(np.flatnonzero(seen)[0])] * int(seen.sum()), v
    assert core.counters()["searches"] > 10  # searched between chunks, not only at the end
    dist = _dijkstra(n, ends, weights, core.starts)
    assert core.best_cost == pytest.approx(dist[core.goals].min(), rel=1e-12)
    chain = core.path()
    assert np.array_equal(chain[0], poses[core.starts[0]])
    assert np.array_equal(chain[-1], poses[core.goals[0]])
    length = sum(distance_one(*a, *b, r, True) for a, b in zip(chain, chain[1:], strict=False))
    assert length == pytest.approx(core.best_cost, rel=1e-12)


def test_unconnected_roadmap_gives_the_reachable_vertex_nearest_the_goal():
    """Few iterations, start and goal apart: the approximate path ends at the vertex of the
    start's component nearest to the goal (brute force), as OMPL's approximate solution."""
    scene, core = _core("perpendicular-bay", seed=3)
    core.run(lambda: False, max_iterations=40)
    assert not core.solved and not core.connected()
    poses, ends, weights = core.edges()
    reach = np.isfinite(_dijkstra(core.vertices, ends, weights, core.starts))
    r = scene.vehicle.turning_radius
    to_goal = np.array([distance_one(*p, *scene.goal, r, True) for p in poses])
    to_goal[~reach] = math.inf
    assert reach.sum() > 1
    chain = core.path()
    assert np.array_equal(chain[0], poses[core.starts[0]])
    assert np.array_equal(chain[-1], poses[int(np.argmin(to_goal))])
    assert core.approximate_gap == to_goal.min()


def _independent_check(name, result):
    from rs_ompl.reference.footprint import first_violation, json_obstacles
    from rs_ompl.world.bundled import resolve_scene

    obstacles_, vehicle, bounds = json_obstacles(resolve_scene(name))
    return first_violation(result.poses(0.01), obstacles_, vehicle, bounds)


def test_plan_solves_and_its_path_passes_the_independent_check():
    """plan(planner="rs-prmstar", cost=None) with an iteration budget: solved, the budget
    kept, the path (every edge re-solved and re-checked by plan) free by the independent
    footprint check; the same seed gives the same path, another seed another one."""
    from rs_ompl.planning import plan

    runs = [plan("parallel-parking", "rs-prmstar", 120.0, cost=None, max_iterations=1500,
                 seed=seed) for seed in (1, 1, 2)]
    first = runs[0]
    assert first.solved, first.reason
    assert first.stats["iterations"] <= 1500 and first.stats["vertices"] > 1000
    assert _independent_check("parallel-parking", first) is None
    assert np.array_equal(runs[1].poses(0.05), first.poses(0.05))
    assert runs[1].length == first.length
    assert runs[2].length != first.length


def test_plan_with_a_time_limit_returns_and_reports():
    """No iteration budget: the time limit ends the run (read between chunks); it reports
    its iterations."""
    from rs_ompl.planning import plan

    result = plan("perpendicular-bay", "rs-prmstar", 0.5, cost=None, seed=3,
                  progress_interval=0.1)
    assert result.stats["iterations"] > 0
    assert result.stats["progress"]


def _driven_cost(a, b, r, cost):
    """What driving the shortest path ``a -> b`` costs, priced segment by segment from
    :func:`rs_ompl.shortest_path` (not the kernels' pricing)."""
    from rs_ompl import shortest_path

    segments = [s for s in shortest_path(tuple(a), tuple(b), r).segments if s.length > 0]
    total = sum(s.length * (1.0 if s.gear > 0 else cost.reverse) for s in segments)
    changes = sum(p.gear != q.gear for p, q in zip(segments, segments[1:], strict=False))
    return total + cost.cusp * changes


def _directed_dijkstra(n, ends, ahead, behind, sources):
    """Costs to come over the roadmap's edges ``a -> b`` at ``ahead``, ``b -> a`` at
    ``behind``."""
    import heapq

    adj = [[] for _ in range(n)]
    for (a, b), f, g in zip(ends.tolist(), ahead, behind, strict=True):
        adj[a].append((b, f))
        adj[b].append((a, g))
    dist = [math.inf] * n
    heap = [(0.0, s) for s in sources]
    for s in sources:
        dist[s] = 0.0
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        for v, w in adj[u]:
            if d + w < dist[v]:
                dist[v] = d + w
                heapq.heappush(heap, (d + w, v))
    return np.array(dist)


@pytest.mark.parametrize(("reverse", "cusp", "backwards"),
                         [(1.0, 3.0, False), (2.5, 1.0, False), (2.5, 1.0, True)])
def test_a_weighted_roadmap_prices_each_direction_and_its_path_is_the_cheapest(
        reverse, cusp, backwards):
    """With a cost the roadmap grows as with the length (the same milestones and edges from
    the same seed: growth does not depend on the cost); each half-edge costs the shortest
    word driven that way, priced segment by segment (``backwards``: the car drives the paths
    from the goal milestones to the starts, so a -> b is driven b -> a), and the path found
    is the cheapest over the roadmap (Dijkstra on those prices)."""
    from rs_ompl import Cost

    cost = Cost(reverse, cusp)
    scene, plain = _core()
    _, core = _core(cost=cost, backwards=backwards)
    for c in (plain, core):
        c.run(lambda: False, max_iterations=600)
    poses, ends, weights = core.edges()
    for mine, theirs in zip((poses, ends, weights), plain.edges(), strict=True):
        assert np.array_equal(mine, theirs)
    e = len(ends)
    half = core.roadmap.half_cost[:2 * e]
    assert np.array_equal(plain.roadmap.half_cost[:2 * e], np.repeat(weights, 2))
    r = scene.vehicle.turning_radius
    drive = (lambda a, b: _driven_cost(b, a, r, cost)) if backwards else \
        (lambda a, b: _driven_cost(a, b, r, cost))
    rng = np.random.default_rng(5)
    for k in rng.integers(0, e, 60):
        a, b = poses[ends[k, 0]], poses[ends[k, 1]]
        assert half[2 * k] == pytest.approx(drive(a, b), rel=1e-9, abs=1e-9)
        assert half[2 * k + 1] == pytest.approx(drive(b, a), rel=1e-9, abs=1e-9)
    if reverse != 1.0:  # the prices of the two directions differ somewhere
        assert np.any(np.abs(half[0::2] - half[1::2]) > 1e-6)
    assert core.solved
    dist = _directed_dijkstra(core.vertices, ends, half[0::2], half[1::2], core.starts)
    assert core.best_cost == pytest.approx(dist[core.goals].min(), rel=1e-12)
    chain = core.path()
    paid = sum(drive(a, b) for a, b in zip(chain, chain[1:], strict=False))
    assert paid == pytest.approx(core.best_cost, rel=1e-9)


def test_plan_with_the_parking_cost_and_objectives_the_planner_refuses():
    """plan()'s default (weighted) cost is taken, the path passes the independent check;
    the planner itself refuses an objective it cannot price (a WeightedLengthObjective of
    another edge cost) with a TypeError, and an objective whose weights changed since the
    roadmap grew with a ValueError."""
    from rs_ompl import Cost
    from rs_ompl.ompl_plugin.objective import WeightedLengthObjective
    from rs_ompl.planning import plan

    result = plan("parallel-parking", "rs-prmstar", 120.0, max_iterations=800, seed=1,
                  tight_end=False)
    assert result.solved, result.reason
    assert _independent_check("parallel-parking", result) is None
    with pytest.raises(ValueError, match="space 'geometric' only"):
        plan("parallel-parking", "rs-prmstar", 1.0, space="ompl", cost=None)
    ss, planner, ob = _simple_setup()
    si = ss.getSpaceInformation()
    ss.setOptimizationObjective(WeightedLengthObjective(si, lambda a, b: 1.0))
    ss.setup()
    with pytest.raises(TypeError, match="^objective: RSPRMstar optimises path length or "
                                        "shortest words priced by a cost, got "
                                        "WeightedLengthObjective$"):
        ss.solve(0.2)
    ss, planner, ob = _simple_setup()
    ss.solve(0.1)
    ss.setOptimizationObjective(WeightedLengthObjective(ss.getSpaceInformation(),
                                                        lambda a, b: 1.0, (Cost(1, 3), False)))
    with pytest.raises(ValueError, match="^objective: its weights changed"):
        ss.solve(0.1)


def _simple_setup(name="parallel-parking", step=0.0436):
    from rs_ompl.compiled.prm_planner import ReedsSheppPRMstar

    def make(si, world):
        planner = ReedsSheppPRMstar(si, world, step)
        planner.set_params({"seed": 3})
        return planner

    return simple_setup(make, name)


def test_planner_in_simple_setup():
    """An ob.Planner subclass: SimpleSetup solves with it (a time limit ends the run), its
    progress properties and planner data are OMPL's PRM's (every edge both ways); a second
    solve grows the same roadmap."""
    ss, planner, ob = _simple_setup()
    ss.solve(1.0)
    assert ss.haveExactSolutionPath()
    props = planner.getPlannerProgressProperties()
    iterations = int(props["iterations INTEGER"]())
    assert iterations == planner.iterations > 0
    assert float(props["best cost REAL"]()) == pytest.approx(ss.getSolutionPath().length(),
                                                             rel=1e-9)
    data = ob.PlannerData(ss.getSpaceInformation())
    planner.getPlannerData(data)
    core = planner.core
    assert data.numVertices() == core.vertices
    assert data.numEdges() == 2 * core.edge_count
    assert data.numStartVertices() == 1 and data.numGoalVertices() == 1
    _, ends, _ = core.edges()
    assert data.edgeExists(int(ends[0, 1]), int(ends[0, 0]))
    assert data.edgeExists(int(ends[-1, 0]), int(ends[-1, 1]))
    ss.solve(0.3)
    assert planner.iterations > iterations and planner.core is core


def test_milestones_are_the_valid_draws_of_the_generator_despite_waits():
    """An iteration that waits for FCL runs again from the same random state: the milestones
    after the start and goal are exactly the valid poses among the generator's draws, in
    order (none skipped or repeated by a wait)."""
    from rs_ompl.compiled.index import next_uniform
    from rs_ompl.world.collision import World

    scene, core = _core("perpendicular-bay", seed=1)
    core.run(lambda: False, max_iterations=1500)
    assert core.waits > 0
    state = np.array([1], dtype=np.uint64)
    (xmin, xmax, ymin, ymax), draws = scene.bounds, core.counters()["draws"]
    u = np.array([next_uniform(state) for _ in range(3 * draws)]).reshape(-1, 3)
    stream = np.column_stack([xmin + (xmax - xmin) * u[:, 0], ymin + (ymax - ymin) * u[:, 1],
                              -math.pi + 2 * math.pi * u[:, 2]])
    stream[:, 2] = np.where(stream[:, 2] <= -math.pi, math.pi, stream[:, 2])
    valid = World(scene, padding=0.05).poses_valid(stream)
    assert np.allclose(core.edges()[0][2:], stream[valid], rtol=0, atol=1e-12)


def test_bad_settings_are_refused():
    from rs_ompl.compiled.prm_core import PRMstarCore

    _, core = _core()
    for name, kwargs in (("turning_radius", {"turning_radius": 0.0}),
                         ("step", {"step": math.nan}), ("dimension", {"dimension": 0})):
        settings = {"turning_radius": 3.0, "step": 0.05, **kwargs}
        with pytest.raises(ValueError, match=f"^{name} must be"):
            PRMstarCore(core.obstacles, core.bounds, **settings)
    with pytest.raises(ValueError, match="^start: add a start state"):
        PRMstarCore(core.obstacles, core.bounds, 3.0, 0.05).run(lambda: False, 10)
