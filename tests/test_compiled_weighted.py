"""The compiled RRT* with a cost: its edges are the shortest words priced as the car drives
them, and the gear changes at its vertices are paid too (rs_ompl/compiled/kernel.py).

Every vertex's cost is recomputed here from the tree's poses with the Python path objects
(:func:`rs_ompl.shortest_path`, :meth:`rs_ompl.Cost.of`, their segments' gears), not with the
kernel's word tables."""

from __future__ import annotations

import numpy as np
import pytest

from rs_ompl import Cost, shortest_path
from rs_ompl.compiled import kernel as K
from rs_ompl.compiled.core import RRTstarCore, RRTstarSettings
from rs_ompl.compiled.footprint import obstacles
from rs_ompl.compiled.pricing import rewired_cost
from rs_ompl.rs.metrics import nonempty
from rs_ompl.rs.paper import shortest_path_as_written
from rs_ompl.rs.word_summary import shortest_split
from rs_ompl.world.bundled import resolve_scene
from rs_ompl.world.collision import World
from rs_ompl.world.scene import load_any

R = 3.0


def _pairs(rng, n):
    """Random pairs, near-identical pairs with rounding noise, and pairs far from the origin."""
    a = np.column_stack([rng.uniform(-20, 20, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    b = np.column_stack([rng.uniform(-20, 20, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    b[: n // 4] = a[: n // 4] + rng.normal(0, 1e-7, (n // 4, 3))
    far = rng.uniform(1e4, 1e6, (n // 4, 2))
    a[n // 4: n // 2, :2] += far
    b[n // 4: n // 2, :2] += far
    return a, b


def _gears(path):
    pieces = nonempty(path.segments)
    return (pieces[0].gear, pieces[-1].gear) if pieces else (0, 0)


def test_shortest_split_is_the_paths_forward_and_backward_metres():
    """Against Section IV as written (pure Python) and the path object's segments."""
    a, b = _pairs(np.random.default_rng(11), 400)
    for p, q in zip(a, b, strict=True):
        forward, backward, cusps, g0, gl = shortest_split(*p, *q, R)
        written = shortest_path_as_written(p, q, R)
        assert forward + backward == pytest.approx(written.length, rel=1e-9, abs=1e-9)
        path = shortest_path(p, q, R)
        fwd = sum(s.length for s in path.segments if s.gear > 0)
        assert forward == pytest.approx(fwd, rel=1e-9, abs=1e-9)
        assert cusps == path.cusps and (g0, gl) == _gears(path)
        # the curve q -> p is the time reversal: forward and backward swap, gears flip
        back = shortest_split(*q, *p, R)
        assert back[0] == pytest.approx(backward, rel=1e-9, abs=1e-9)
        assert back[2] == cusps and (back[3], back[4]) == (-gl, -g0)


def _expected_costs(core, cost, backwards):
    """Each vertex's cost from its tree path: edge costs of the curves as driven plus a cusp
    weight at every vertex where the drive changes gear."""
    t = core.tree
    n = core.vertices
    want = np.zeros(n)
    arrive = {}  # vertex -> (edge cost, gears of the tree curve parent -> vertex)
    for v in range(n):
        p = int(t.parent[v])
        if p >= 0:
            curve = shortest_path(t.poses[p], t.poses[v], R)
            driven = shortest_path(t.poses[v], t.poses[p], R) if backwards else curve
            arrive[v] = (cost.of(driven), _gears(curve))
    for v in range(n):
        chain = []
        u = v
        while t.parent[u] >= 0:
            chain.append(u)
            u = int(t.parent[u])
        chain.reverse()
        total = sum(arrive[u][0] for u in chain)
        for into, out in zip(chain, chain[1:], strict=False):
            last, first = arrive[into][1][1], arrive[out][1][0]
            total += cost.cusp if last and first and last != first else 0.0
        want[v] = total
    return want


@pytest.mark.parametrize("backwards", [False, True])
def test_vertex_costs_are_the_weighted_cost_of_their_tree_path(backwards):
    scene = load_any(resolve_scene("parallel-parking"))
    world = World(scene, padding=0.05)
    cost = Cost(reverse=2.0, cusp=4.0)
    r = scene.vehicle.turning_radius
    assert r == R
    core = RRTstarCore(obstacles(*world.prefilter_arrays), scene.bounds, r, 0.0436,
                       RRTstarSettings(range=1.5 * r, goal_bias=0.2, cost=cost,
                                       backwards=backwards), 3, world.collides)
    ends = (scene.goal, scene.start) if backwards else (scene.start, scene.goal)
    core.add_start(ends[0])
    core.set_goals([ends[1]])
    core.run(lambda: False, max_iterations=2500)
    assert core.solved
    want = _expected_costs(core, cost, backwards)
    got = core.tree.cost[:core.vertices]
    assert np.allclose(got, want, rtol=1e-9, atol=1e-7), np.max(np.abs(got - want))
    # the junctions are paid somewhere in the tree (the test sees them), and the best goal
    # vertex's cost is current (costs in the tree only fall)
    plain = _expected_costs(core, Cost(cost.reverse, 0.0), backwards)
    assert np.any(want - plain > 0.5 * cost.cusp)
    best = int(core.tree.ints[K.BEST])
    assert core.best_cost == pytest.approx(want[best], rel=1e-12)


def test_unit_weights_grow_the_length_tree():
    """Cost() (and the default) is the path-length RRT*: the same tree, bit for bit."""
    scene = load_any(resolve_scene("perpendicular-bay"))
    world = World(scene, padding=0.05)
    r = scene.vehicle.turning_radius
    trees = []
    for settings in (RRTstarSettings(range=1.5 * r), RRTstarSettings(range=1.5 * r,
                                                                      cost=Cost(1.0, 0.0))):
        core = RRTstarCore(obstacles(*world.prefilter_arrays), scene.bounds, r, 0.0436,
                           settings, 5, world.collides)
        core.add_start(scene.start)
        core.set_goals([scene.goal])
        core.run(lambda: False, max_iterations=600)
        trees.append((*core.edges(), core.tree.cost[:core.vertices].copy()))
    for x, y in zip(*trees, strict=True):
        assert np.array_equal(x, y)


def test_settings_refuse_a_cost_that_is_not_one():
    with pytest.raises(TypeError, match="cost"):
        RRTstarSettings(range=1.0, cost=(1.0, 2.0))


def _rule_case(new_cost, arrival_flips, has_child, cusp=3.0):
    """rewired_cost for neighbour u (cost 10, reached forward) through a new vertex v (reached
    in no gear) by an edge of cost 2 whose curve v -> u ends forward or, flipped, backward."""
    from rs_ompl.compiled.index import grid_of

    t = K.new_tree(8, grid_of(np.array([0.0, 10.0, 0.0, 10.0]), 1.0), 1)
    p = np.zeros(11)
    p[K.REVERSE], p[K.CUSP] = 1.0, cusp
    u, v = 1, 2
    t.cost[u], t.gear_last[u], t.gear_last[v] = 10.0, 1, 0
    t.child[u] = 3 if has_child else -1
    t.nbh[0], t.nbh_out[0], t.nbh_gl[0] = u, 2.0, 1
    t.nbh_g0[0] = 1 if arrival_flips else -1  # the curve v -> u ends in gear -nbh_g0
    return rewired_cost(t, 0, v, new_cost, p[K.CUSP])


def test_a_rewiring_that_changes_the_arrival_gear_must_gain_a_cusp():
    """Otherwise the children of the rewired vertex could pay a new cusp: costs would rise."""
    assert _rule_case(7.0, arrival_flips=False, has_child=True) == 9.0  # same gear: any gain
    assert _rule_case(7.0, arrival_flips=True, has_child=True) == np.inf  # gains 1 < 3
    assert _rule_case(4.0, arrival_flips=True, has_child=True) == 6.0  # gains 4 >= 3
    assert _rule_case(7.0, arrival_flips=True, has_child=False) == 9.0  # no child to pay
    assert _rule_case(8.5, arrival_flips=False, has_child=True) == np.inf  # no gain at all
