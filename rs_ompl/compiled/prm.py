"""The compiled PRM* roadmap growth, OMPL's ``PRM::growRoadmap`` and ``PRM::addMilestone``
(ompl 1.7.0, ``PRMstar``: ``starStrategy_ = true``) with the path-length or a weighted objective.

One iteration: draw uniform poses in the bounds until one is valid (at most :data:`MAX_DRAWS`,
as OMPL's ``UniformValidStateSampler``), then add it as a milestone: its ``k = ceil(k_PRM
log(n))`` nearest vertices (``n``: vertices counting the new one, OMPL's ``KStarStrategy``;
``k_PRM = e + e / d``), each motion neighbour -> milestone checked, every valid one an
undirected edge weighted by its Reeds-Shepp length and, in each direction, by what driving it
costs (the shortest word priced by the weighted cost, as OMPL's PRM* weighs an edge by its
objective's ``motionCost``; the length itself for the path-length objective); the connected
components are kept in a union-find. Every check an iteration needs runs before the roadmap
changes, so an iteration can stop for FCL's answer (``WAIT``) and run again from the same
random state.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..rs.angles import wrap_angle
from .footprint import PENDING, VALID, Workspace, motion_check, row_check, workspace
from .index import insert, lists_of, nearest_k, next_uniform
from .jitkey import kjit
from .kernel import DONE, WAIT
from .pricing import edge_costs

# ints: vertices, edges, iterations, motion checks, poses tested, exact distance solves,
# retrying (an iteration waits for FCL), uniform draws, connection attempts (neighbours of
# the milestones added; checks count the retries of an iteration too)
N, E, ITER, CHECKS, POSES, SOLVES, RETRY, DRAWS, ATTEMPTS = range(9)
# params: turning radius, path step, k_PRM (OMPL's kPRMConstant_), the cost's reverse and cusp
# weights, and 1.0 when the car drives the roadmap's paths from the goal milestones to the
# starts (the planner's start is the scene's goal: see rs_ompl.compiled.pricing)
RADIUS, STEP, K_PRM, REVERSE, CUSP, BACKWARDS = range(6)
# Draws per iteration before it gives up (OMPL's magic::MAX_VALID_SAMPLE_ATTEMPTS).
MAX_DRAWS = 100


class Roadmap(NamedTuple):
    """The roadmap in arrays of ``capacity`` vertex rows and ``2 * edges`` half-edges (see
    :func:`new_roadmap`); half-edge ``h`` belongs to edge ``h >> 1``."""

    poses: np.ndarray  # (cap, 3)
    comp: np.ndarray  # union-find parent (the root: the lowest index of the component)
    is_goal: np.ndarray  # (cap,) bool: a goal milestone
    adj_head: np.ndarray  # first half-edge leaving the vertex, -1 if none
    half_to: np.ndarray  # (2 ecap,) the vertex a half-edge reaches
    half_next: np.ndarray  # next half-edge leaving the same vertex
    weight: np.ndarray  # (ecap,) Reeds-Shepp length of the edge (metres)
    half_cost: np.ndarray  # (2 ecap,) the cost of a path crossing the edge by the half-edge
    cell_next: np.ndarray  # the grid's lists (see index.py)
    cell_head: np.ndarray
    grid: np.ndarray
    ints: np.ndarray
    rng: np.ndarray  # uint64[1]
    # scratch of one iteration
    nbh: np.ndarray
    nbh_d: np.ndarray
    valid: np.ndarray  # bool: the motion neighbour -> new is valid
    cand: np.ndarray  # the neighbour query's candidate heap
    cand_lb: np.ndarray
    new: np.ndarray  # (3,)
    work: Workspace


_KEPT = ("cell_head", "grid", "ints", "rng", "new", "work")
_EDGE_ROWS = ("half_to", "half_next", "half_cost", "weight")


def new_roadmap(capacity: int, edges: int, grid: np.ndarray, seed: int) -> Roadmap:
    """An empty roadmap with room for ``capacity`` vertices and ``edges`` edges on ``grid``
    (see :func:`rs_ompl.compiled.index.grid_of`); ``seed``: the generator's state."""

    def links(size):
        return np.full(size, -1, np.int64)

    return Roadmap(poses=np.zeros((capacity, 3)), comp=links(capacity),
                   is_goal=np.zeros(capacity, np.bool_), adj_head=links(capacity),
                   half_to=links(2 * edges), half_next=links(2 * edges),
                   weight=np.zeros(edges), half_cost=np.zeros(2 * edges),
                   cell_next=links(capacity),
                   cell_head=np.full(lists_of(grid), -1, np.int64), grid=grid.copy(),
                   ints=np.zeros(9, np.int64), rng=np.array([seed % 2**64], dtype=np.uint64),
                   nbh=np.zeros(capacity, np.int64), nbh_d=np.zeros(capacity),
                   valid=np.zeros(capacity, np.bool_), cand=np.zeros(capacity, np.int64),
                   cand_lb=np.zeros(capacity), new=np.zeros(3), work=workspace())


def grown(g: Roadmap, capacity: int, edges: int) -> Roadmap:
    """The roadmap with room for ``capacity`` vertices and ``edges`` edges (rows copied)."""
    fields = {}
    for name, value in g._asdict().items():
        if name in _KEPT:
            fields[name] = value
            continue
        rows = (2 * edges if name != "weight" else edges) if name in _EDGE_ROWS else capacity
        rows = max(rows, value.shape[0])
        bigger = np.full((rows, *value.shape[1:]), 0 if value.dtype != np.int64 else -1,
                         dtype=value.dtype)
        bigger[:value.shape[0]] = value
        fields[name] = bigger
    return Roadmap(**fields)


@kjit
def neighbours_for(k_prm, n):
    """OMPL's ``KStarStrategy``: ``ceil(k_PRM log(n))`` neighbours for the ``n``-th vertex
    (``n``: the vertices counting it)."""
    return int(math.ceil(k_prm * math.log(n))) if n > 1 else 0


@kjit
def find(comp, v):
    """The component of vertex ``v`` (its root; path halving)."""
    while comp[v] != v:
        comp[v] = comp[comp[v]]
        v = comp[v]
    return v


@kjit
def _add_edge(g, p, a, b, w):
    """Edge ``a - b`` of length ``w``: half-edge ``2 e`` crosses it ``a -> b``, ``2 e + 1``
    ``b -> a``, each priced as the car drives it (:func:`rs_ompl.compiled.pricing.edge_costs`)."""
    e = g.ints[E]
    g.weight[e] = w
    g.half_cost[2 * e], g.half_cost[2 * e + 1], _, _ = edge_costs(
        g.poses[a], g.poses[b], w, p[RADIUS], p[REVERSE], p[CUSP], p[BACKWARDS])
    for h, frm, to in ((2 * e, a, b), (2 * e + 1, b, a)):
        g.half_to[h] = to
        g.half_next[h] = g.adj_head[frm]
        g.adj_head[frm] = h
    g.ints[E] = e + 1
    ra, rb = find(g.comp, a), find(g.comp, b)
    g.comp[max(ra, rb)] = min(ra, rb)


@kjit
def connect(g, p, obs, table, x, y, yaw):
    """Add the milestone ``(x, y, yaw)`` with its edges to its ``k`` nearest vertices:
    ``DONE``, or ``WAIT`` (FCL must answer ``table.pending``; nothing changed)."""
    n = g.ints[N]
    new = g.new
    new[0], new[1], new[2] = x, y, wrap_angle(yaw)
    k = min(neighbours_for(p[K_PRM], n + 1), n)
    m = nearest_k(g.grid, g.cell_head, g.cell_next, g.poses, new, p[RADIUS], k, g.nbh,
                  g.nbh_d, g.cand, g.cand_lb, g.ints[SOLVES:SOLVES + 1])
    for i in range(m):
        g.ints[CHECKS] += 1
        ok = motion_check(obs, g.poses[g.nbh[i]], new, p[RADIUS], p[STEP], table,
                          g.ints[POSES:POSES + 1], g.work)
        if ok == PENDING:
            return WAIT
        g.valid[i] = ok == VALID
    g.poses[n, 0], g.poses[n, 1], g.poses[n, 2] = new[0], new[1], new[2]
    g.comp[n] = n
    g.adj_head[n] = -1
    insert(g.grid, g.cell_head, g.cell_next, g.poses, n)
    g.ints[N] = n + 1
    g.ints[ATTEMPTS] += m
    for i in range(m):
        if g.valid[i]:
            _add_edge(g, p, g.nbh[i], n, g.nbh_d[i])
    return DONE


@kjit
def iterate(g, p, obs, bounds, table):
    """One growth iteration (see the module docstring): ``DONE`` or ``WAIT``."""
    for _ in range(MAX_DRAWS):
        g.ints[DRAWS] += 1
        x = bounds[0] + (bounds[1] - bounds[0]) * next_uniform(g.rng)
        y = bounds[2] + (bounds[3] - bounds[2]) * next_uniform(g.rng)
        yaw = wrap_angle(-math.pi + 2.0 * math.pi * next_uniform(g.rng))
        ok = row_check(obs, x, y, yaw, table)
        if ok == PENDING:
            return WAIT
        if ok == VALID:
            return connect(g, p, obs, table, x, y, yaw)
    return DONE


@kjit
def run_chunk(g, p, obs, bounds, table, iterations):
    """Up to ``iterations`` iterations; ``(outcome, done)``: ``DONE`` (all ran) or ``WAIT``
    (the last one waits for FCL and will run again from the same random state)."""
    for done in range(iterations):
        rng, draws = g.rng[0], g.ints[DRAWS]
        if g.ints[RETRY] == 0:
            table.n[0] = 0
        table.n[1] = 0
        g.ints[ITER] += 1
        if iterate(g, p, obs, bounds, table) == WAIT:
            g.rng[0], g.ints[DRAWS] = rng, draws
            g.ints[ITER] -= 1
            g.ints[RETRY] = 1
            return WAIT, done
        g.ints[RETRY] = 0
    return DONE, iterations
