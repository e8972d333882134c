"""Issue 15 items 2-3: the gear-aware optimizer, the weighted objective, plan(cost=...)."""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
import pytest

from rs_ompl.planning.lazy_search import cheapest_chain
from rs_ompl.planning.optimize import (
    OPTIMIZE_SHARE,
    EdgeCheck,
    OptimizeSettings,
    SampledCheck,
    Steering,
    chain_cost,
    optimize,
    tree_nodes,
)
from rs_ompl.rs.cost import Cost
from rs_ompl.rs.path import Path, Segment, advance


def _drive(start, segments, r=1.0) -> Path:
    pose = tuple(start)
    for seg in segments:
        pose = advance(pose, seg, seg.length, r)
    return Path(tuple(start), pose, r, tuple(segments))


def test_junction_cusps_count_in_a_hand_built_chain():
    # forward 1 m, then an edge that starts backward: one cusp at the junction, one inside
    a = _drive((0.0, 0.0, 0.0), [Segment("S", 1, 1.0)])
    b = _drive(a.goal, [Segment("S", -1, 0.5), Segment("L", 1, 0.3)])
    c = _drive(b.goal, [Segment("S", 1, 0.2), Segment("S", -1, 0.0)])  # empty: no cusp
    cost = Cost(reverse=2.0, cusp=10.0)
    # 1 + 2 x 0.5 + 0.3 + 0.2 metres, cusps: S+|S- (junction), S-|L+ (inside); none after
    assert chain_cost([a, b, c], cost) == pytest.approx(2.5 + 20.0)
    assert chain_cost([a, b, c], Cost()) == pytest.approx(2.0)
    assert cost.of(b, start_gear=-1) == pytest.approx(1.3 + 10.0)
    assert cost.of(b, start_gear=1) == pytest.approx(1.3 + 20.0)


def _reference_chain(cost, last, source, target):
    """Bellman-Ford over explicit (node, gear) states: an independent cheapest cost."""
    n = cost.shape[1]
    dist = {(source, g): 0.0 for g in range(2)}
    for _ in range(2 * n):
        changed = False
        for (i, g), d in list(dist.items()):
            for j in range(n):
                c = cost[g, i, j]
                if not math.isfinite(c) or i == target:
                    continue
                tg = g if last[g, i, j] < 0 else last[g, i, j]
                if d + c < dist.get((j, tg), math.inf) - 1e-12:
                    dist[(j, tg)] = d + c
                    changed = True
        if not changed:
            break
    return min(dist.get((target, g), math.inf) for g in range(2))


@pytest.mark.parametrize("seed", range(30))
def test_cheapest_chain_matches_an_independent_search(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 9))
    base = rng.uniform(0.1, 5.0, (n, n))
    base[rng.uniform(size=(n, n)) < 0.4] = np.inf
    first = rng.choice([-1, 1], (n, n))
    last_gear = rng.choice([-1, 0, 1], (n, n), p=[0.45, 0.1, 0.45])
    cusp = float(rng.uniform(0, 3))
    cost = np.stack([base + cusp * (first != g) for g in (1, -1)])
    last = np.stack([np.where(last_gear > 0, 0, np.where(last_gear < 0, 1, -1))] * 2)
    for k in range(n):
        cost[:, k, k] = np.inf
    chain, total = cheapest_chain(cost, last, 0, n - 1)
    want = _reference_chain(cost, last, 0, n - 1)
    assert total == pytest.approx(want) if math.isfinite(want) else not chain
    if chain:  # the chain walked with its gears costs the reported total
        walked = 0.0
        for (i, g), (j, h) in itertools.pairwise(chain):
            walked += cost[g, i, j]
            assert h == (g if last[g, i, j] < 0 else last[g, i, j])
        assert chain[0][0] == 0 and chain[-1][0] == n - 1
        assert walked == pytest.approx(total)


@pytest.mark.parametrize("seed", range(12))
def test_lazy_search_finds_the_cheapest_free_chain_checking_as_it_settles(seed):
    """Edges collide at random; the search asks for each edge it needs (CHECK), is told its
    verdict in the tables, and ends on the cheapest chain of the graph without the colliding
    edges (the independent reference on that graph); it never asks for an edge twice."""
    for k in range(40):
        _lazy_case(np.random.default_rng(1000 * seed + k))


def _lazy_case(rng):
    from rs_ompl.planning.lazy_search import CHECK, DONE, SearchState, chain_of, search

    n = int(rng.integers(3, 16))
    cost = np.stack([rng.uniform(0.1, 5.0, (n, n))] * 2) + rng.uniform(0, 3, (2, n, n))
    last = rng.choice([-1, 0, 1], (2, n, n), p=[0.1, 0.45, 0.45])
    for k in range(n):
        cost[:, k, k] = np.inf
    collides = rng.uniform(size=cost.shape) < 0.5
    true_cost = np.where(collides, np.inf, cost)
    h = np.zeros((n, 2))
    state, checked, asked = SearchState.start(n, 0, h), np.zeros(cost.shape, bool), set()
    tables = cost.copy()
    while True:
        status, at = search(tables, last, checked, h, n - 1, state.dist, state.done,
                            state.prev, state.keys, state.vals, state.ints)
        if status != CHECK:
            break
        j, gj = divmod(int(at), 2)
        i, g = (int(v) for v in state.prev[j, gj])
        assert (g, i, j) not in asked
        asked.add((g, i, j))
        checked[g, i, j] = True
        tables[g, i, j] = true_cost[g, i, j]
    want = _reference_chain(true_cost, last, 0, n - 1)
    if not math.isfinite(want):
        assert status != DONE
        return
    assert status == DONE
    chain = chain_of(state.prev, 0, n - 1, at)
    walked = sum(true_cost[g, i, j] for (i, g), (j, _) in itertools.pairwise(chain))
    assert walked == pytest.approx(want) and state.dist[n - 1, at] == pytest.approx(want)


def _wavy_chain(rng, r=1.0, count=8):
    """A chain of exact shortest curves through random nearby poses (cusps galore)."""
    from rs_ompl.rs.solver import shortest_path

    poses = [(0.0, 0.0, 0.0)]
    for _ in range(count):
        x, y, h = poses[-1]
        poses.append((x + rng.uniform(0.3, 1.2), rng.uniform(-0.3, 0.3),
                      h + rng.uniform(-0.6, 0.6)))
    return [shortest_path(a, b, r) for a, b in itertools.pairwise(poses)]


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("weights", [(1.0, 0.0), (2.0, 3.0), (1.0, 8.0)])
def test_optimizer_never_costs_more_than_its_input(seed, weights):
    rng = np.random.default_rng(seed)
    paths = _wavy_chain(rng)
    cost = Cost(*weights)
    # a corridor just wide enough for the input: most shots leave it and are refused
    wide = max(float(np.abs(p.sample(0.05)[:, 1]).max()) for p in paths) + 1e-9

    def any_invalid(poses):
        return bool(np.any(np.abs(poses[:, 1]) > wide))

    def valid(poses):
        return np.abs(poses[:, 1]) <= wide

    before = chain_cost(paths, cost)
    out = optimize(paths, Steering(1.0, cost), EdgeCheck((SampledCheck(any_invalid, 0.05),)), valid,
                   time.perf_counter() + 60.0, OptimizeSettings(max_rounds=3))
    assert out.cost_before == pytest.approx(before)
    assert chain_cost(out.paths, cost) <= before + 1e-9
    assert out.cost_after == pytest.approx(chain_cost(out.paths, cost))
    assert np.allclose(out.paths[0].start, paths[0].start)
    assert np.allclose(out.paths[-1].goal, paths[-1].goal)
    for a, b in itertools.pairwise(out.paths):
        assert np.allclose(a.goal, b.start)
        assert not any_invalid(b.sample(0.05))


def _random_pairs(seed, n=300, scale=6.0):
    rng = np.random.default_rng(seed)
    a = np.column_stack([rng.uniform(-scale, scale, (n, 2)), rng.uniform(-4, 4, n)])
    b = np.column_stack([rng.uniform(-scale, scale, (n, 2)), rng.uniform(-4, 4, n)])
    b[:20] = a[:20] + rng.normal(scale=1e-7, size=(20, 3))  # near-identical poses
    return a, b


@pytest.mark.parametrize("weights", [(1.0, 0.0), (2.0, 0.0), (1.0, 5.0), (2.1, 3.0)])
def test_shortest_word_cost_is_the_weighted_cost_of_the_shortest_path(weights):
    from rs_ompl.rs.solver import shortest_path
    from rs_ompl.rs.word_summary import shortest_word_cost

    cost = Cost(*weights)
    a, b = _random_pairs(1)
    for p, q in zip(a, b, strict=True):
        want = cost.of(shortest_path(tuple(p), tuple(q), 2.5))
        assert shortest_word_cost(p, q, 2.5, *weights) == pytest.approx(want, abs=1e-9)


@pytest.mark.parametrize("start_gear", [0, 1, -1])
@pytest.mark.parametrize("weights", [(1.0, 4.0), (2.1, 1.5)])
def test_weighted_summaries_are_the_steering_functions_paths(weights, start_gear):
    from rs_ompl.rs.metrics import nonempty
    from rs_ompl.rs.solver import shortest_path
    from rs_ompl.rs.word_summary import weighted_summaries

    cost = Cost(*weights)
    a, b = _random_pairs(2)
    c, first, last = weighted_summaries(a, b, 2.5, *weights, start_gear)
    for k, (p, q) in enumerate(zip(a, b, strict=True)):
        path = shortest_path(tuple(p), tuple(q), 2.5, cost=cost, start_gear=start_gear)
        gears = [s.gear for s in nonempty(path.segments)] or [0]
        assert c[k] == pytest.approx(cost.of(path, start_gear), abs=1e-9)
        assert (first[k], last[k]) == (gears[0], gears[-1])


def test_plan_with_a_cusp_cost_gives_fewer_cusps_than_length_alone():
    """Deterministic: RRT* bounded by iterations, a generous time limit, seeded, one run of
    each in this process would share OMPL's generator, so each runs in its own process."""
    import json
    import subprocess
    import sys

    code = ("import json, sys; from rs_ompl import plan; from rs_ompl.rs.cost import Cost; "
            "from rs_ompl.world.bundled import resolve_scene; "
            "w = json.loads(sys.argv[1]); "
            "r = plan(resolve_scene('three-point-turn'), 'rrtstar', 600.0, "
            "seed=1, max_iterations=1500, cost=Cost(*w)); "
            "print(json.dumps([r.solved, r.cusps, r.length, r.stats.get('optimizer_rounds')]))")
    out = {}
    for weights in ((1.0, 0.0), (1.0, 3.0)):
        proc = subprocess.run([sys.executable, "-c", code, json.dumps(weights)],
                              capture_output=True, text=True, timeout=1800, check=True)
        out[weights] = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out[(1.0, 0.0)][0] and out[(1.0, 3.0)][0]
    assert out[(1.0, 3.0)][1] < out[(1.0, 0.0)][1], out
    assert out[(1.0, 3.0)][3] >= 1  # the optimizer ran


@pytest.mark.parametrize("argv, message", [
    (["--reverse-penalty", "0.5"], "--reverse-penalty: must be a finite number >= 1"),
    (["--reverse-penalty", "nan"], "--reverse-penalty: must be a finite number >= 1"),
    (["--cusp-penalty", "-1"], "--cusp-penalty: must be a finite number >= 0"),
    (["--cusp-penalty", "x"], "--cusp-penalty: not a number"),
    (["--cusp-penalty", "1e400"], "--cusp-penalty: must be a finite number >= 0"),
])
def test_cli_cost_flags_refused_in_one_line(argv, message, capsys):
    from rs_ompl.cli import main

    assert main(["plan", "three-point-turn", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert message in err[-1]
    assert "Traceback" not in "".join(err)


def test_bench_cost_flags_refused_in_one_line(capsys):
    from rs_ompl.cli import main

    assert main(["bench", "planners", "--cusp-penalty", "inf"]) == 2
    assert "--cusp-penalty: must be a finite number >= 0" in capsys.readouterr().err


@pytest.mark.parametrize("kwargs, error", [
    ({"cost": (1.0, 2.0)}, TypeError), ({"optimize": 1}, TypeError),
])
def test_plan_refuses_bad_cost_arguments(kwargs, error):
    from rs_ompl import plan
    from rs_ompl.world.bundled import resolve_scene

    with pytest.raises(error, match=next(iter(kwargs))):
        plan(resolve_scene("three-point-turn"), time_limit=1.0, **kwargs)


@pytest.mark.parametrize("kind", ["geometric", "ompl"])
@pytest.mark.parametrize("root", ["start", "goal"])
def test_objective_prices_each_edge_as_it_is_driven(kind, root):
    """A tree grown from the goal is driven backwards: its edge a -> b costs what the drive
    b -> a costs (reversing is dearer than driving forward)."""
    from rs_ompl.planning.problem import Worlds, build_problem, make_state
    from rs_ompl.rs.solver import shortest_path
    from rs_ompl.world.bundled import resolve_scene
    from rs_ompl.world.scene import load_any

    scene = load_any(resolve_scene("three-point-turn"))
    cost = Cost(reverse=2.5, cusp=4.0)
    ends = (scene.start, scene.goal) if root == "start" else (scene.goal, scene.start)
    problem = build_problem(kind, scene, Worlds.of(scene, 0.1), 0.1, root, ends, cost)
    r = scene.vehicle.turning_radius
    rng = np.random.default_rng(3)
    for _ in range(20):
        a = (rng.uniform(0, 15), rng.uniform(-2, 2), rng.uniform(-3, 3))
        b = (rng.uniform(0, 15), rng.uniform(-2, 2), rng.uniform(-3, 3))
        s1, s2 = make_state(problem.space, a), make_state(problem.space, b)
        driven = shortest_path(a, b, r) if root == "start" else shortest_path(b, a, r)
        got = problem.objective.motionCost(s1(), s2()).value()
        assert got == pytest.approx(cost.of(driven), rel=1e-9)
        # the heuristic stays the length: a lower bound
        assert problem.objective.motionCostHeuristic(s1(), s2()).value() <= got + 1e-9


@pytest.mark.parametrize("backwards", [False, True])
def test_weighted_space_interpolates_and_prices_the_weighted_curve(backwards):
    from rs_ompl.ompl_plugin.compat import ob
    from rs_ompl.ompl_plugin.state_space import GeometricReedsSheppStateSpace
    from rs_ompl.planning.problem import make_state
    from rs_ompl.rs.solver import distance, shortest_path

    cost = Cost(reverse=2.0, cusp=3.0)
    space = GeometricReedsSheppStateSpace(1.5, cost=cost, driven_backwards=backwards)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(-10)
    bounds.setHigh(10)
    space.setBounds(bounds)
    rng = np.random.default_rng(4)
    for _ in range(20):
        a = tuple(rng.uniform(-3, 3, 3))
        b = tuple(rng.uniform(-3, 3, 3))
        s1, s2 = make_state(space, a), make_state(space, b)
        want = (shortest_path(b, a, 1.5, cost=cost).reversed() if backwards
                else shortest_path(a, b, 1.5, cost=cost))
        path = space.path(s1(), s2())
        assert path.word == want.word
        assert space.edge_cost(s1(), s2()) == pytest.approx(cost.of(want.reversed()
                                                                    if backwards else want))
        assert space.distance(s1(), s2()) == pytest.approx(distance(a, b, 1.5))  # a metric
        mid = make_state(space, (0.0, 0.0, 0.0))
        space.interpolate(s1(), s2(), 0.5, mid())
        x, y, h = path.pose_at(0.5 * path.length)
        assert (mid().getX(), mid().getY()) == pytest.approx((x, y))


def test_cli_cost_flags_accept_the_bounds():
    from rs_ompl.cli import build_parser

    args = build_parser().parse_args(["plan", "three-point-turn", "--reverse-penalty", "1",
                                      "--cusp-penalty", "0"])
    assert (args.reverse_penalty, args.cusp_penalty) == (1.0, 0.0)
    from rs_ompl.argtypes import plan_cost

    assert plan_cost(args.reverse_penalty, args.cusp_penalty) == Cost()
    assert plan_cost(None, 7.0) == Cost(1.0, 7.0)


@pytest.mark.parametrize(("space", "optimize", "share"), [
    ("geometric", True, OPTIMIZE_SHARE), ("geometric", False, 0.0), ("ompl", True, 0.0)])
def test_optimizer_time_comes_out_of_the_time_limit(monkeypatch, space, optimize, share):
    """With the optimizer on, the planner that has a solution stops the optimizer's share
    before the time limit (a plan with it takes as long in all as one without: the sweeps
    compare equal budgets)."""
    import rs_ompl.planning.facade as facade

    seen = []

    class Stop(Exception):
        pass

    def fake_solve(problem, scene, worlds, planner, time_limit, *args):
        seen.append((time_limit, args[-1]))
        raise Stop

    monkeypatch.setattr(facade, "solve", fake_solve)
    with pytest.raises(Stop):
        facade.plan("parallel-parking", "rrtstar", 5.0, space=space, optimize=optimize)
    assert seen == [(5.0, pytest.approx(5.0 * share))]


def test_monitor_stops_early_only_once_solved():
    """The monitor stops at the limit less the reserve once a solution exists, at the limit
    before."""
    from rs_ompl.planning.run import Monitor

    class Algo:
        def getPlannerProgressProperties(self):  # noqa: N802 - OMPL's name
            return {}

    class Pdef:
        def hasExactSolution(self):  # noqa: N802 - OMPL's name
            return False

    monitor = Monitor(Algo(), Pdef(), time.perf_counter() - 0.9, 1.0, None)
    monitor.solved_limit = 0.8
    assert not monitor()  # 0.9 s: unsolved, plans on to 1.0 s
    monitor.solved_elsewhere = True
    assert monitor()  # solved: past 0.8 s, stop


def _block_world(poses):
    """Invalid poses of a point robot: a block |x| < 2, -2 < y < 6 in the world |x| <= 12,
    -6 <= y <= 7."""
    x, y = poses[:, 0], poses[:, 1]
    return ((np.abs(x) < 2) & (y > -2) & (y < 6)) | (y > 7) | (y < -6) | (np.abs(x) > 12)


def test_wide_round_takes_a_way_the_path_does_not_pass_near():
    """The input goes over the block; the cheaper way is under it, 8 m from the input (out of
    the local rounds' reach): only the wide round, with nodes under the block, finds it."""
    from rs_ompl.rs.solver import shortest_path

    cost = Cost(1.0, 3.0)
    over = [(-6.0, 0.0, 0.0), (-4.0, 6.5, 0.0), (4.0, 6.5, 0.0), (6.0, 0.0, -math.pi / 2),
            (8.0, -1.0, 0.0)]
    paths = [shortest_path(a, b, 1.0) for a, b in itertools.pairwise(over)]
    assert not any(_block_world(p.sample(0.05)).any() for p in paths)
    under = np.array([(-5.0, -2.0, -0.5), (-4.0, -3.5, 0.0), (-2.0, -4.0, 0.0), (0.0, -4.0, 0.0),
                      (2.0, -4.0, 0.0), (4.0, -3.5, 0.0), (6.0, -2.0, 0.3)])
    check = EdgeCheck((SampledCheck(lambda p: bool(_block_world(p).any()), 0.05),))
    runs = {}
    for name, extra in (("local", None), ("wide", under)):
        out = optimize(paths, Steering(1.0, cost), check, lambda p: ~_block_world(p),
                       time.perf_counter() + 120.0, OptimizeSettings(), extra=extra)
        assert not any(_block_world(p.sample(0.01)).any() for p in out.paths)
        runs[name] = out.cost_after
    way = [over[0], (-3.0, -4.0, 0.0), (3.0, -4.0, 0.0), over[-1]]  # a free way under it
    under_cost = chain_cost([shortest_path(a, b, 1.0) for a, b in itertools.pairwise(way)], cost)
    assert runs["wide"] <= under_cost + 1e-9 < runs["local"]


def test_plan_hands_the_planners_vertices_to_the_wide_round(monkeypatch):
    """plan() gives the optimizer the planner's tree vertices, and the optimizer takes a
    choice of at most TREE_NODES of them (tree_nodes)."""
    import rs_ompl.planning.optimize as opt
    from rs_ompl.planning import plan

    seen = []
    real = opt.optimize

    def spy(paths, steering, check, valid, deadline, settings=None, extra=None):
        seen.append(None if extra is None else np.asarray(extra).copy())
        return real(paths, steering, check, valid, deadline, settings, extra=extra)

    monkeypatch.setattr(opt, "optimize", spy)
    monkeypatch.setattr(opt, "TREE_NODES", 20)
    result = plan("parallel-parking", "rrtstar", 60.0, seed=1, max_iterations=400)
    assert result.solved and len(seen) == 1
    assert seen[0] is not None and 0 < len(seen[0]) <= opt.TREE_NODES
    assert result.stats["vertices"] > opt.TREE_NODES  # so the sample was cut to TREE_NODES
    assert len(seen[0]) == opt.TREE_NODES
    assert len({tuple(p) for p in seen[0]}) == len(seen[0])  # distinct vertices


def test_tree_nodes_keeps_the_vertices_a_cheaper_path_can_pass():
    """Only vertices with d(start, v) + d(v, goal) below the bound; the least such half of
    the count, the rest sampled from the others; none twice; fewer eligible: all of them."""
    from rs_ompl.rs.solver import distances

    rng = np.random.default_rng(5)
    start, goal, r = (0.0, 0.0, 0.0), (10.0, 0.0, 0.0), 2.0
    extra = np.column_stack([rng.uniform(-15, 25, (3000, 2)), rng.uniform(-np.pi, np.pi, 3000)])
    extra[:2, :] = [(5.0, 0.0, 0.0), (5.0, 0.1, 0.0)]  # on the straight way: least bounds
    through = distances(start, extra, r) + distances(extra, goal, r)
    bound = float(np.quantile(through, 0.3))
    got = tree_nodes(extra, start, goal, r, bound, count=40)
    assert len(got) == 40 and len({tuple(p) for p in got}) == 40
    index = [int(np.flatnonzero((extra == p).all(axis=1))[0]) for p in got]
    assert all(through[i] < bound for i in index)
    least = set(np.argsort(through, kind="stable")[:20].tolist())
    assert least <= set(index) and {0, 1} <= set(index)
    assert index == sorted(index)  # in the planner's order
    assert max(through[i] for i in index) > sorted(through)[60]  # not only the least ones
    few = tree_nodes(extra, start, goal, r, float(np.sort(through)[9]) + 1e-12, count=40)
    assert len(few) == 10


def test_every_node_is_joined_to_the_goal_at_any_distance():
    """The analytic expansion: the input detours 10 m off the line from start to goal, beyond
    the local rounds' reach (4 turning radii) and the perturbations; the straight shot from
    the start to the goal (30 m, free in an empty world) is found only through the edge from a
    node to the goal that is longer than the reach."""
    from rs_ompl.rs.solver import shortest_path

    cost = Cost(1.0, 3.0)
    way = [(0.0, 0.0, 0.0), (8.0, 10.0, 0.0), (22.0, 10.0, 0.0), (30.0, 0.0, 0.0)]
    paths = [shortest_path(a, b, 1.0) for a, b in itertools.pairwise(way)]
    out = optimize(paths, Steering(1.0, cost), EdgeCheck((SampledCheck(lambda p: False, 0.05),)),
                   lambda p: np.ones(len(p), bool), time.perf_counter() + 120.0,
                   OptimizeSettings())
    assert chain_cost(paths, cost) > 35.0
    assert out.cost_after == pytest.approx(30.0, abs=1e-9)
    assert out.paths[-1].goal == pytest.approx(way[-1], abs=1e-9)


@pytest.mark.parametrize("start_gear", [-1, 0, 1])
def test_weighted_samples_are_the_weighted_paths_samples(start_gear):
    """The optimizer checks curves with one compiled call; its rows are those of the path
    object's samples (random pairs, near-identical ones with rounding noise, far frames)."""
    from rs_ompl.rs.sampling import weighted_samples_kernel
    from rs_ompl.rs.solver import shortest_path

    rng = np.random.default_rng(7 + start_gear)
    cost = Cost(2.0, 3.0)
    for k in range(200):
        a = np.array([*rng.uniform(-6, 6, 2), rng.uniform(-np.pi, np.pi)])
        b = np.array([*rng.uniform(-6, 6, 2), rng.uniform(-np.pi, np.pi)])
        if k % 4 == 1:
            b = a + rng.normal(0, 1e-7, 3)
        if k % 4 == 2:
            shift = rng.uniform(1e4, 1e6, 2)
            a[:2] += shift
            b[:2] += shift
        got = weighted_samples_kernel(*a, *b, 1.5, cost.reverse, cost.cusp, start_gear, 0.05)
        want = shortest_path(a, b, 1.5, cost=cost, start_gear=start_gear).sample(0.05)
        assert got.shape == want.shape and np.array_equal(got, want), k

