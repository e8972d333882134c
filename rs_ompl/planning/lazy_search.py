"""The optimizer's search: A* over (node, arrival gear) states of dense edge tables, checking
an edge for collisions only when the state it leads to is about to be settled.

A state is settled when it leaves the heap with its cheapest edge from a settled state known
free. If that edge has not been checked, the search stops and asks for it (``CHECK``); the
caller checks it, writes the verdict into the tables (the cost ``inf`` or a stand-in's cost),
marks it checked, and resumes: the state takes its cheapest settled parent again and goes back
on the heap. This is Cohen, Phillips and Likhachev's lazy weighted A* (2014) with weight 1: the
edges checked are those into settled states, and one search per round finds the cheapest chain
whose edges are all free, where re-searching after every colliding edge (LazySP) spent most
of the optimizer's time on searches (docs/reports/2026-12-17-parking-grade-10s.md).

Tables (see :class:`rs_ompl.planning.optimize.EdgeGraph`): ``cost[g, i, j]`` the cost of edge
i -> j after arriving at i in gear index g (inf: no edge), ``last[g, i, j]`` the gear index it
arrives at j in (-1: the gear stays), ``checked[g, i, j]`` whether its cost is final,
``h[i, g]`` a consistent lower bound of the cost from node i, arrived at in gear index g, to
the target.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..compiled.heap import heap_pop, heap_push
from ..compiled.jitkey import kjit

DONE, CHECK, NONE = 0, 1, 2


@dataclass
class SearchState:
    """The arrays of one resumable search over ``n`` nodes: ``dist`` and ``done`` per state
    ``(node, gear)``, ``prev[node, gear] = (node, gear)`` of the parent (-1 at the source,
    -2 unreached), the heap (``keys``, ``vals`` = 2 node + gear, size ``ints[0]``) and the
    state waiting for a check (``ints[1]``, -1 for none)."""

    dist: np.ndarray
    done: np.ndarray
    prev: np.ndarray
    keys: np.ndarray
    vals: np.ndarray
    ints: np.ndarray

    @classmethod
    def start(cls, n: int, source: int, h: np.ndarray) -> SearchState:
        """A search from ``source`` (reached in no gear) with heuristic ``h`` ``(N, 2)``."""
        cap = 4 * n * n + 4  # pushes: at most one per relaxation and per resumed state
        s = cls(np.full((n, 2), np.inf), np.zeros((n, 2), np.bool_),
                np.full((n, 2, 2), -2, np.int64), np.empty(cap), np.empty(cap, np.int64),
                np.array([0, -1], np.int64))
        for g in range(2):
            s.dist[source, g] = 0.0
            s.prev[source, g] = -1
            s.ints[0] = heap_push(s.keys, s.vals, s.ints[0], h[source, g], 2 * source + g)
        return s


@kjit
def _reparent(cost, last, dist, done, prev, i, g):
    """The cheapest settled parent of state ``(i, g)`` by the current tables (ties: the lower
    node, then gear); its cost is written to ``dist`` (inf when there is none)."""
    best, bp, bg = math.inf, -2, -2
    for p in range(cost.shape[1]):
        for pg in range(2):
            c = cost[pg, p, i]
            if not done[p, pg] or c == math.inf:
                continue
            tg = last[pg, p, i]
            if (tg if tg >= 0 else pg) == g and dist[p, pg] + c < best:
                best, bp, bg = dist[p, pg] + c, p, pg
    dist[i, g] = best
    prev[i, g, 0], prev[i, g, 1] = bp, bg


@kjit
def _relax(cost, last, h, dist, done, prev, keys, vals, n, i, g):
    """Relax every edge out of the settled state ``(i, g)``; the heap's new size."""
    base = dist[i, g]
    for j in range(cost.shape[1]):
        c = cost[g, i, j]
        if c == math.inf:
            continue
        tg = last[g, i, j]
        if tg < 0:
            tg = g
        if not done[j, tg] and base + c < dist[j, tg]:
            dist[j, tg] = base + c
            prev[j, tg, 0], prev[j, tg, 1] = i, g
            n = heap_push(keys, vals, n, base + c + h[j, tg], 2 * j + tg)
    return n


@kjit
def search(cost, last, checked, h, target, dist, done, prev, keys, vals, ints):
    """Run (or resume) the search: ``(DONE, target gear)`` when the target is settled (its
    chain in ``prev``), ``(CHECK, state)`` when the edge into ``state = 2 node + gear`` from
    its parent must be checked first, ``(NONE, -1)`` when the target is unreachable."""
    n = ints[0]
    if ints[1] >= 0:  # the checked edge's verdict is in the tables: the state tries again
        i, g = ints[1] // 2, ints[1] % 2
        ints[1] = -1
        _reparent(cost, last, dist, done, prev, i, g)
        if dist[i, g] < math.inf:
            n = heap_push(keys, vals, n, dist[i, g] + h[i, g], 2 * i + g)
    while n > 0:
        key, state, n = heap_pop(keys, vals, n)
        i, g = state // 2, state % 2
        if done[i, g] or key != dist[i, g] + h[i, g]:
            continue  # settled already, or stale (a check can raise a state's cost)
        p, pg = prev[i, g, 0], prev[i, g, 1]
        if p >= 0 and not checked[pg, p, i]:
            ints[0], ints[1] = n, state
            return CHECK, state
        done[i, g] = True
        if i == target:
            ints[0] = n
            return DONE, g
        n = _relax(cost, last, h, dist, done, prev, keys, vals, n, i, g)
    ints[0] = n
    return NONE, -1


def gear_heuristic(h) -> np.ndarray:
    """A heuristic as the ``(N, 2)`` array the search reads: a per-node ``(N,)`` one holds for
    both arrival gears."""
    h = np.asarray(h, dtype=float)
    return np.repeat(h[:, None], 2, axis=1) if h.ndim == 1 else np.ascontiguousarray(h)


def chain_of(prev: np.ndarray, source: int, target: int, g: int) -> list[tuple[int, int]]:
    """The chain ``[(node, gear index), ...]`` from ``source`` to the settled ``(target, g)``;
    the source's entry carries the gear index its first edge was priced for."""
    node, chain = target, [(target, g)]
    while node != source:
        node, g = int(prev[node, g, 0]), int(prev[node, g, 1])
        chain.append((node, g))
    return chain[::-1]


def cheapest_chain(cost: np.ndarray, last: np.ndarray, source: int, target: int,
                   heuristic: np.ndarray | None = None):
    """The cheapest chain from ``source`` (reached in no gear: either first gear is free) to
    ``target`` on dense tables, every edge taken as free: ``([(node, arrival gear index),
    ...], cost)``, the source's entry with the gear index its edge was priced for; ``([],
    inf)`` when unreachable. ``heuristic``: a consistent lower bound of the cost from each
    node (``(N,)``) or each node and arrival gear index (``(N, 2)``) to ``target`` (A*;
    default none, Dijkstra)."""
    n = cost.shape[1]
    h = np.zeros((n, 2)) if heuristic is None else gear_heuristic(heuristic)
    s = SearchState.start(n, source, h)
    status, g = search(cost, last, np.ones(cost.shape, np.bool_), h, target, s.dist, s.done,
                       s.prev, s.keys, s.vals, s.ints)
    if status != DONE:
        return [], math.inf
    return chain_of(s.prev, source, target, g), float(s.dist[target, g])
