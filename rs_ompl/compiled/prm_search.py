"""The shortest path over the compiled roadmap (:mod:`rs_ompl.compiled.prm`): A* from every
start milestone at once to the nearest goal milestone, OMPL's ``PRM::constructSolution``
(``boost::astar_search`` with ``costHeuristic``) over all start-goal pairs in one search.

Each half-edge costs what driving it costs (``Roadmap.half_cost``: its length, or its shortest
word priced by the weighted cost). The heuristic is the Reeds-Shepp distance to the nearest
goal state, admissible and consistent for both (the metric's triangle inequality; a weighted
cost is at least the length for ``reverse >= 1`` and ``cusp >= 0``), so the first goal
milestone closed is reached by a cheapest path (up to rounding of ~1e-15 relative). When no
goal milestone is reachable the search closes every vertex reachable from the starts and
reports the one nearest to a goal state (OMPL's ``constructApproximateSolution``).
"""

from __future__ import annotations

import math

import numpy as np

from ..rs.geometric import distance_one
from .heap import heap_pop, heap_push
from .jitkey import kjit
from .prm import SOLVES, N


@kjit
def _to_goal(g, goals, v, radius):
    best = math.inf
    for j in range(goals.shape[0]):
        best = min(best, distance_one(g.poses[v, 0], g.poses[v, 1], g.poses[v, 2], goals[j, 0],
                                      goals[j, 1], goals[j, 2], radius, True))
    g.ints[SOLVES] += goals.shape[0]
    return best


@kjit
def shortest(g, sources, goals, radius, dist, prev, h, closed, heap_k, heap_v):
    """A* over roadmap ``g`` from the vertices ``sources`` to the first goal milestone
    (``g.is_goal``), heuristic: the distance to the nearest of the poses ``goals (G, 3)``.
    Scratch of the roadmap's size: ``dist`` (cost to come, metres of the cost), ``prev`` (-1 at a
    source), ``h``, ``closed``; ``heap_k``, ``heap_v``: room for ``2 E + len(sources)``.
    ``(goal, nearest)``: the goal milestone reached (-1: none) and, when none is, the
    reachable vertex nearest to a goal state (a source when none is nearer)."""
    n = g.ints[N]
    for v in range(n):
        dist[v], prev[v], closed[v] = math.inf, -1, False
    m = 0
    for s in sources:
        if dist[s] > 0.0:
            dist[s] = 0.0
            h[s] = _to_goal(g, goals, s, radius)
            m = heap_push(heap_k, heap_v, m, h[s], s)
    nearest_v, nearest_h = -1, math.inf
    while m > 0:
        _, u, m = heap_pop(heap_k, heap_v, m)
        if closed[u]:
            continue
        closed[u] = True
        if g.is_goal[u]:
            return u, nearest_v
        if h[u] < nearest_h:
            nearest_v, nearest_h = u, h[u]
        e = g.adj_head[u]
        while e >= 0:
            v = g.half_to[e]
            c = dist[u] + g.half_cost[e]
            if not closed[v] and c < dist[v]:
                if dist[v] == math.inf:
                    h[v] = _to_goal(g, goals, v, radius)
                dist[v], prev[v] = c, u
                m = heap_push(heap_k, heap_v, m, c + h[v], v)
            e = g.half_next[e]
    return -1, nearest_v


def search_scratch(vertices: int, edges: int, sources: int) -> tuple[np.ndarray, ...]:
    """Scratch arrays for :func:`shortest` on a roadmap of ``vertices`` and ``edges`` searched
    from ``sources`` starts: ``(dist, prev, h, closed, heap_k, heap_v)``."""
    heap = 2 * edges + sources + 1
    return (np.empty(vertices), np.empty(vertices, np.int64), np.empty(vertices),
            np.empty(vertices, np.bool_), np.empty(heap), np.empty(heap, np.int64))
