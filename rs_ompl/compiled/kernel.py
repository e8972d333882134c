"""The compiled RRT* iteration, OMPL's ``RRTstar::solve`` loop (ompl 1.7.0) with delayed
collision checking, the r-disc rewiring radius and the path-length objective, or the
shortest words priced by a cost (``forward + reverse x backward + cusp x gear changes`` of
each edge as the car drives it, as :func:`rs_ompl.planning.problem.objective` prices them for
OMPL's planners). With a cusp weight, a gear change *at* a vertex (the curve into it ends
in one gear, the curve out of it starts in the other) is paid too: each vertex keeps the gears
of its curve from the parent, so the cost of a vertex is the weighted cost of the whole path
to it, cusps between edges included; a rewiring that changes the gear a vertex is reached in
is taken only when it lowers that vertex's cost by at least the cusp weight, so that no cost
in the tree rises.

One iteration: sample (the goal with probability ``goal_bias`` while fewer goal states than
there are goals are in the tree, cycling through them as ``GoalStates::sampleGoal`` does;
else uniform in the bounds), nearest vertex, steer ``range`` metres along the shortest
Reeds-Shepp curve when the sample is farther, check that motion; neighbours within
``r = min(range, r_rrt (log(n + 1) / (n + 1))^(1/3))``; parent: the neighbours sorted by cost
through them (ties by their order), the first whose motion is valid (the nearest vertex needs
no check), else the nearest vertex; rewire every other neighbour whose cost through the new
vertex is lower, when its motion is valid (answers of the parent search reused), updating the
costs below it; then the goal test (distance to a goal state below its threshold) and the
best solution.

Every motion checked starts at a valid pose (a vertex, or the new vertex, the end of a valid
motion), which is not tested again (``word_check(..., start_valid=True)``: the same answers,
a pose test and at times an FCL call fewer).

One difference in order, none in result: every motion check an iteration may need is done
before the tree changes (the rewiring candidates are checked up front, a superset of those
OMPL checks, because costs only fall during rewiring), so an iteration can stop for FCL's
answer (``PENDING``) and run again from the same random state, reaching the same decisions.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..rs.angles import wrap_angle
from ..rs.geometric import distance_one
from ..rs.sampling import curve_pose_kernel
from .footprint import INVALID, PENDING, SOLVE, VALID, Workspace, word_check, workspace
from .index import insert, lists_of, lower_bound, near, nearest_k, next_uniform
from .jitkey import kjit
from .pricing import edge_costs, junction, price_neighbours, rewired_cost

# ints: vertices, iterations, goal vertices, best goal vertex, next goal sample, motion checks,
# poses tested, exact distance solves, approximate vertex, retrying (an iteration waits for FCL)
N, ITER, NGOAL, BEST, GOALPOS, CHECKS, POSES, SOLVES, APPROX, RETRY = range(10)
# reals: best cost, distance of the approximate vertex to the goal
BEST_COST, APPROX_DIST = range(2)
# params: range, goal bias, turning radius, path step, r_rrt, 1 / dimension, goal threshold,
# cost threshold (stop below it), reverse weight, cusp weight (metres per gear change), 1 when
# the tree is driven backwards (grown from the goal: the car drives child -> parent)
RANGE, GOAL_BIAS, RADIUS, STEP, R_RRT, INV_DIM, GOAL_TOL, COST_TOL, REVERSE, CUSP, \
    BACKWARDS = range(11)
# iteration and chunk outcomes
DONE, WAIT, SATISFIED = 0, 1, 2


class Tree(NamedTuple):
    """The tree in arrays of ``capacity`` rows (see :func:`new_tree`)."""

    poses: np.ndarray  # (cap, 3)
    parent: np.ndarray  # (cap,) -1 for a start
    cost: np.ndarray  # cost from its start
    inc: np.ndarray  # cost of the edge from its parent (without the gear change before it)
    gear_first: np.ndarray  # gears (+1, -1; 0: none) of the first and last pieces of the
    gear_last: np.ndarray  # curve parent -> vertex
    child: np.ndarray  # first child, -1 if none
    sib_next: np.ndarray
    sib_prev: np.ndarray
    in_goal: np.ndarray  # (cap,) bool
    cell_next: np.ndarray  # the grid's lists (see index.py)
    cell_head: np.ndarray
    grid: np.ndarray
    goal_list: np.ndarray
    ints: np.ndarray
    reals: np.ndarray
    rng: np.ndarray  # uint64[1]
    # scratch of one iteration
    nbh: np.ndarray
    nbh_d: np.ndarray  # distances to the new vertex
    nbh_in: np.ndarray  # edge costs neighbour -> new vertex
    nbh_out: np.ndarray  # edge costs new vertex -> neighbour
    nbh_g0: np.ndarray  # gears of the first and last pieces of the curve neighbour -> new
    nbh_gl: np.ndarray
    costs: np.ndarray
    order: np.ndarray
    valid: np.ndarray  # int8: 0 unknown, 1 valid, -1 invalid
    stack: np.ndarray
    cand: np.ndarray  # nearest's candidates and their bounds
    cand_lb: np.ndarray
    sample: np.ndarray  # (3,)
    new: np.ndarray  # (3,)
    work: Workspace


def new_tree(capacity: int, grid: np.ndarray, seed: int) -> Tree:
    """An empty tree with room for ``capacity`` vertices on ``grid`` (see
    :func:`rs_ompl.compiled.index.grid_of`); ``seed``: the generator's state (any integer)."""
    ints = np.zeros(10, np.int64)
    ints[BEST] = ints[APPROX] = -1

    def links():
        return np.full(capacity, -1, np.int64)

    return Tree(poses=np.zeros((capacity, 3)), parent=links(), cost=np.zeros(capacity),
                inc=np.zeros(capacity), gear_first=np.zeros(capacity, np.int64),
                gear_last=np.zeros(capacity, np.int64), child=links(), sib_next=links(),
                sib_prev=links(),
                in_goal=np.zeros(capacity, np.bool_), cell_next=links(),
                cell_head=np.full(lists_of(grid), -1, np.int64), grid=grid.copy(),
                goal_list=np.zeros(capacity, np.int64), ints=ints,
                reals=np.array([math.inf, math.inf]),
                rng=np.array([seed % 2**64], dtype=np.uint64),
                nbh=np.zeros(capacity, np.int64), nbh_d=np.zeros(capacity),
                nbh_in=np.zeros(capacity), nbh_out=np.zeros(capacity),
                nbh_g0=np.zeros(capacity, np.int64), nbh_gl=np.zeros(capacity, np.int64),
                costs=np.zeros(capacity), order=np.zeros(capacity, np.int64),
                valid=np.zeros(capacity, np.int8), stack=np.zeros(capacity, np.int64),
                cand=np.zeros(capacity, np.int64), cand_lb=np.zeros(capacity),
                sample=np.zeros(3), new=np.zeros(3), work=workspace())


def grown(tree: Tree, capacity: int) -> Tree:
    """The tree with room for ``capacity`` vertices (rows copied; the grid kept)."""
    old = tree.poses.shape[0]
    if capacity <= old:
        return tree
    fields = {}
    for name, value in tree._asdict().items():
        if name in ("cell_head", "grid", "ints", "reals", "rng", "sample", "new", "work"):
            fields[name] = value
            continue
        fill = -1 if name in ("parent", "child", "sib_next", "sib_prev", "cell_next") else 0
        bigger = np.full((capacity, *value.shape[1:]), fill, dtype=value.dtype)
        bigger[:old] = value
        fields[name] = bigger
    return Tree(**fields)


@kjit
def add_start(t, x, y, yaw):
    """A start vertex (cost 0, no parent); its index."""
    v = t.ints[N]
    t.poses[v, 0], t.poses[v, 1], t.poses[v, 2] = x, y, wrap_angle(yaw)
    t.parent[v] = -1
    t.cost[v] = 0.0
    t.inc[v] = 0.0
    t.gear_first[v] = t.gear_last[v] = 0
    insert(t.grid, t.cell_head, t.cell_next, t.poses, v)
    t.ints[N] = v + 1
    return v


@kjit
def _sample(q, rng, ints, p, bounds, goals):
    """The sample into ``q`` (the tree's ``sample``; its ``rng`` and ``ints``: the arrays it
    needs, not the tree, whose every array a call would count references of)."""
    g = goals.shape[0]
    if g > 0 and ints[NGOAL] < g and next_uniform(rng) < p[GOAL_BIAS]:
        k = ints[GOALPOS]
        q[0], q[1], q[2] = goals[k, 0], goals[k, 1], goals[k, 2]
        ints[GOALPOS] = (k + 1) % g
    else:
        q[0] = bounds[0] + (bounds[1] - bounds[0]) * next_uniform(rng)
        q[1] = bounds[2] + (bounds[3] - bounds[2]) * next_uniform(rng)
        q[2] = wrap_angle(-math.pi + 2.0 * math.pi * next_uniform(rng))


@kjit
def _sort_by_cost(t, k):
    """``order[:k]``: neighbour positions by cost through them, ties by position."""
    for i in range(k):
        j = i
        while j > 0 and t.costs[t.order[j - 1]] > t.costs[i]:
            t.order[j] = t.order[j - 1]
            j -= 1
        t.order[j] = i


@kjit
def _link(t, v, parent):
    t.parent[v] = parent
    t.sib_prev[v] = -1
    t.sib_next[v] = t.child[parent]
    if t.child[parent] >= 0:
        t.sib_prev[t.child[parent]] = v
    t.child[parent] = v


@kjit
def _unlink(t, v):
    p, a, b = t.parent[v], t.sib_prev[v], t.sib_next[v]
    if a >= 0:
        t.sib_next[a] = b
    else:
        t.child[p] = b
    if b >= 0:
        t.sib_prev[b] = a


@kjit
def _update_child_costs(t, p, v):
    """OMPL's updateChildCosts: the costs of everything below ``v`` (gear changes at the
    vertices included)."""
    top = 0
    c = t.child[v]
    while c >= 0:
        t.stack[top] = c
        top += 1
        c = t.sib_next[c]
    while top > 0:
        top -= 1
        u = t.stack[top]
        w = t.parent[u]
        t.cost[u] = t.cost[w] + junction(p[CUSP], t.gear_last[w], t.gear_first[u]) + t.inc[u]
        c = t.child[u]
        while c >= 0:
            t.stack[top] = c
            top += 1
            c = t.sib_next[c]


@kjit
def _choose_parent(t, p, obs, table, k, nv, d_new):
    """Delayed collision checking: the cheapest neighbour with a valid motion (``-2`` when an
    answer of FCL is needed), else ``nv``; its cost, edge cost and the edge's gears."""
    new = t.new
    for i in range(k):
        u = t.nbh[i]
        t.costs[i] = t.cost[u] + junction(p[CUSP], t.gear_last[u], t.nbh_g0[i]) + t.nbh_in[i]
        t.valid[i] = 0
    _sort_by_cost(t, k)
    for j in range(k):
        i = t.order[j]
        v = t.nbh[i]
        ok = VALID
        if v != nv:
            t.ints[CHECKS] += 1
            ok = word_check(obs, t.poses[v], new, p[RADIUS], p[STEP], table,
                            t.ints[POSES:POSES + 1], t.work, SOLVE, True)
            if ok == PENDING:
                return -2, 0.0, 0.0, 0, 0
        if ok == VALID:
            t.valid[i] = 1
            return v, t.costs[i], t.nbh_in[i], t.nbh_g0[i], t.nbh_gl[i]
        t.valid[i] = -1
    inc, _, g0, gl = edge_costs(t.poses[nv], new, d_new, p[RADIUS], p[REVERSE], p[CUSP],
                                 p[BACKWARDS])
    return nv, t.cost[nv] + junction(p[CUSP], t.gear_last[nv], g0) + inc, inc, g0, gl


@kjit
def _check_rewires(t, p, obs, table, k, parent, new_cost, gl):
    """The motions new -> neighbour that rewiring may need (the new vertex reached in gear
    ``gl``); False when FCL must answer."""
    for i in range(k):
        v = t.nbh[i]
        through = new_cost + junction(p[CUSP], gl, -t.nbh_gl[i]) + t.nbh_out[i]
        if v != parent and t.valid[i] == 0 and through < t.cost[v]:
            t.ints[CHECKS] += 1
            ok = word_check(obs, t.new, t.poses[v], p[RADIUS], p[STEP], table,
                            t.ints[POSES:POSES + 1], t.work, SOLVE, True)
            if ok == PENDING:
                return False
            t.valid[i] = -1 if ok == INVALID else 1
    return True


@kjit
def _goal_distance(poses, ints, reals, p, goals, v):
    """The distance from vertex ``v`` (of the tree's ``poses``, ``ints``, ``reals``) to the
    goal states where it can matter (below the threshold, or the approximate distance while
    no goal is reached), else ``inf``."""
    need = p[GOAL_TOL] if ints[NGOAL] > 0 else max(p[GOAL_TOL], reals[APPROX_DIST])
    best = math.inf
    for g in range(goals.shape[0]):
        if lower_bound(poses[v], goals[g], p[RADIUS]) < need:
            ints[SOLVES] += 1
            d = distance_one(poses[v, 0], poses[v, 1], poses[v, 2], goals[g, 0],
                             goals[g, 1], goals[g, 2], p[RADIUS], True)
            best = min(best, d)
    return best


@kjit
def _commit(t, p, goals, k, parent, new_cost, inc, g0, gl):
    """Add the new vertex (its edge's gears ``g0``, ``gl``), rewire, test the goal; SATISFIED
    when the cost threshold is met."""
    v = t.ints[N]
    t.poses[v, 0], t.poses[v, 1], t.poses[v, 2] = t.new[0], t.new[1], t.new[2]
    t.cost[v] = new_cost
    t.inc[v] = inc
    t.gear_first[v], t.gear_last[v] = g0, gl
    t.child[v] = -1
    _link(t, v, parent)
    insert(t.grid, t.cell_head, t.cell_next, t.poses, v)
    t.ints[N] = v + 1
    improved = False
    for i in range(k):
        u = t.nbh[i]
        if u == parent or t.valid[i] != 1:
            continue
        through = rewired_cost(t, i, v, new_cost, p[CUSP])
        if through < math.inf:
            _unlink(t, u)
            _link(t, u, v)
            t.inc[u] = t.nbh_out[i]
            t.gear_first[u], t.gear_last[u] = -t.nbh_gl[i], -t.nbh_g0[i]
            t.cost[u] = through
            _update_child_costs(t, p, u)
            improved = True
    d_goal = _goal_distance(t.poses, t.ints, t.reals, p, goals, v)
    if d_goal < p[GOAL_TOL]:
        t.in_goal[v] = True
        t.goal_list[t.ints[NGOAL]] = v
        t.ints[NGOAL] += 1
        improved = True
    if improved:
        if t.ints[BEST] < 0 and t.ints[NGOAL] > 0:
            t.ints[BEST] = t.goal_list[0]
            t.reals[BEST_COST] = t.cost[t.goal_list[0]]
        else:
            for j in range(t.ints[NGOAL]):
                g = t.goal_list[j]
                if t.cost[g] < t.reals[BEST_COST]:
                    t.ints[BEST] = g
                    t.reals[BEST_COST] = t.cost[g]
                    if t.reals[BEST_COST] < p[COST_TOL]:
                        break
    if t.ints[NGOAL] == 0 and d_goal < t.reals[APPROX_DIST]:
        t.ints[APPROX] = v
        t.reals[APPROX_DIST] = d_goal
    return SATISFIED if t.ints[BEST] >= 0 and t.reals[BEST_COST] < p[COST_TOL] else DONE


@kjit
def run_chunk(t, p, obs, bounds, goals, table, iterations):
    """Up to ``iterations`` RRT* iterations; ``(outcome, done)``: ``DONE`` (all ran),
    ``SATISFIED`` or ``WAIT`` (the last one waits for FCL: the poses in ``table.pending``; it
    changed nothing in the tree and will run again from the same state). The iteration is
    written out here, not called: a call taking the tree counts references of its every
    array."""
    for done in range(iterations):
        rng, goal_pos = t.rng[0], t.ints[GOALPOS]
        if t.ints[RETRY] == 0:
            table.n[0] = 0
        table.n[1] = 0
        t.ints[ITER] += 1
        _sample(t.sample, t.rng, t.ints, p, bounds, goals)
        q = t.sample
        # the nearest vertex into near's scratch (free until near fills it): no allocation
        nearest_k(t.grid, t.cell_head, t.cell_next, t.poses, q, p[RADIUS], 1, t.nbh, t.nbh_d,
                  t.cand, t.cand_lb, t.ints[SOLVES:SOLVES + 1])
        nv, d = t.nbh[0], t.nbh_d[0]
        steered = d > p[RANGE]
        if steered:
            x, y, h = curve_pose_kernel(t.poses[nv, 0], t.poses[nv, 1], t.poses[nv, 2], q[0],
                                        q[1], q[2], p[RADIUS], p[RANGE])
            t.new[0], t.new[1], t.new[2] = x, y, h
        else:
            t.new[0], t.new[1], t.new[2] = q[0], q[1], q[2]
        t.ints[CHECKS] += 1
        ok = word_check(obs, t.poses[nv], t.new, p[RADIUS], p[STEP], table,
                        t.ints[POSES:POSES + 1], t.work, SOLVE, True)  # from a vertex
        parent, k, new_cost, inc, g0, gl = -1, 0, 0.0, 0.0, 0, 0
        if ok == VALID:
            if steered:  # the length of the steered motion, needed only when it is valid
                d = distance_one(t.poses[nv, 0], t.poses[nv, 1], t.poses[nv, 2], t.new[0],
                                 t.new[1], t.new[2], p[RADIUS], True)
            card = t.ints[N] + 1.0
            r = min(p[RANGE], p[R_RRT] * (math.log(card) / card) ** p[INV_DIM])
            k = near(t.grid, t.cell_head, t.cell_next, t.poses, t.new, p[RADIUS], r, t.nbh,
                     t.nbh_d, t.ints[SOLVES:SOLVES + 1])
            price_neighbours(t.poses, t.new, t.nbh, t.nbh_d, k, t.nbh_in, t.nbh_out,
                             t.nbh_g0, t.nbh_gl, p[RADIUS], p[REVERSE], p[CUSP], p[BACKWARDS])
            parent, new_cost, inc, g0, gl = _choose_parent(t, p, obs, table, k, nv, d)
            if parent != -2 and not _check_rewires(t, p, obs, table, k, parent, new_cost, gl):
                parent = -2
        if ok == PENDING or parent == -2:
            t.rng[0], t.ints[GOALPOS] = rng, goal_pos
            t.ints[ITER] -= 1
            t.ints[RETRY] = 1
            return WAIT, done
        t.ints[RETRY] = 0
        if ok == VALID and _commit(t, p, goals, k, parent, new_cost, inc, g0,
                                   gl) == SATISFIED:
            return SATISFIED, done + 1
    return DONE, iterations
