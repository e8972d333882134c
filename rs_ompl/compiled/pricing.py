"""What the compiled RRT*'s edges and vertices cost under a weighted cost (``forward +
reverse x backward + cusp x gear changes``, metres; see :mod:`rs_ompl.compiled.kernel`).

An edge is the shortest word between its ends, priced as the car drives it; a tree grown from
the goal drives each edge child -> parent (the time reversal: forward and backward swap). A
gear change *at* a vertex (the curve into it ends in one gear, the curve out of it starts in
the other) costs the cusp weight too: each vertex keeps the gears of the first and last pieces
of its curve from the parent (``gear_first``, ``gear_last``), and a rewiring that changes the
gear a vertex is reached in must lower its cost by at least the cusp weight, so that no cost
in the tree rises.
"""

from __future__ import annotations

import math

from ..rs.word_summary import shortest_split
from .jitkey import kjit


@kjit
def edge_costs(a, b, d, radius, reverse, cusp, backwards):
    """``(cost a -> b, cost b -> a, first gear, last gear)`` of the tree edges between poses
    ``a`` and ``b`` at distance ``d`` (metres), and the gears of the first and last pieces of
    the curve a -> b: costs ``d`` and no gears for the path length (``reverse`` 1, ``cusp``
    0); else the shortest word a -> b priced as it is driven (``backwards`` nonzero: a tree
    grown from the goal)."""
    if reverse == 1.0 and cusp == 0.0:
        return d, d, 0, 0
    forward, backward, cusps, g0, gl = shortest_split(a[0], a[1], a[2], b[0], b[1], b[2],
                                                      radius)
    ahead = forward + reverse * backward + cusp * cusps
    behind = backward + reverse * forward + cusp * cusps
    if backwards != 0.0:
        return behind, ahead, g0, gl
    return ahead, behind, g0, gl


@kjit
def junction(cusp, last, first):
    """``cusp`` when a vertex reached by a curve ending in gear ``last`` leaves by one starting
    in gear ``first`` (a gear change at the vertex), else 0. The rule is the same for a tree
    grown from the goal: driving both curves reversed flips both gears."""
    return cusp if last != 0 and first != 0 and last != first else 0.0


@kjit
def price_neighbours(poses, new, nbh, nbh_d, k, nbh_in, nbh_out, nbh_g0, nbh_gl, radius,
                     reverse, cusp, backwards):
    """``nbh_in`` / ``nbh_out`` (of a tree's arrays of those names: the arrays, not the tree,
    whose every array a call would count references of): the edge costs between each of the
    ``k`` neighbours ``nbh`` (at distances ``nbh_d``) and the new vertex ``new``, with the
    gears of the curve neighbour -> new (``nbh_g0``, ``nbh_gl``)."""
    for i in range(k):
        nbh_in[i], nbh_out[i], nbh_g0[i], nbh_gl[i] = edge_costs(
            poses[nbh[i]], new, nbh_d[i], radius, reverse, cusp, backwards)


@kjit
def rewired_cost(t, i, v, new_cost, cusp):
    """The cost of neighbour ``i`` through the new vertex ``v`` (cost ``new_cost``), or
    ``inf`` when that would not lower it, or when it changes the gear the neighbour is reached
    in and lowers its cost by less than ``cusp`` (its children's gear changes could then cost
    more: costs in the tree must only fall)."""
    u = t.nbh[i]
    through = new_cost + junction(cusp, t.gear_last[v], -t.nbh_gl[i]) + t.nbh_out[i]
    if not through < t.cost[u]:
        return math.inf
    if -t.nbh_g0[i] != t.gear_last[u] and t.child[u] >= 0 and through + cusp > t.cost[u]:
        return math.inf
    return through
