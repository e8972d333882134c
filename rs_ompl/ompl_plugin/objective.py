"""``WeightedLengthObjective``: OMPL's path-length objective paying what an edge drives.

``motionCost(s1, s2)`` is the weighted cost of the edge (forward metres + ``reverse`` x
backward metres + ``cusp`` x gear changes inside the edge), given by ``edge_cost(s1, s2)``:
with our space, the cost of the weighted word the space interpolates and the motion check
checks (the edge that is checked is the edge that is paid for); with OMPL's space, the cost
of its shortest word (the pattern OMPL's users are given: the penalty in the objective only).
The heuristics OMPL's planners use to prune and to sample (``motionCostHeuristic``,
``costToGo``) stay the path length of :class:`ob.PathLengthOptimizationObjective`, a lower
bound of the weighted cost for ``reverse >= 1`` and ``cusp >= 0``. A gear change *between*
two edges (at a tree vertex) is not an additive edge cost and is not paid here: the
optimizer after planning (:mod:`rs_ompl.planning.optimize`) pays it.
"""

from __future__ import annotations

from collections.abc import Callable

from .compat import ob


class WeightedLengthObjective(ob.PathLengthOptimizationObjective):
    """Path length with weighted edges; ``edge_cost(s1, s2) -> float`` (metres).

    ``shortest_word``: ``(cost, backwards)`` when ``edge_cost`` is the shortest word's cost
    under that :class:`rs_ompl.Cost`, driven ``s2 -> s1`` when ``backwards`` (a tree grown
    from the goal); compiled planners price their edges with it (``None``: another edge
    cost, which they refuse).
    """

    def __init__(self, si, edge_cost: Callable[[object, object], float],
                 shortest_word: tuple | None = None):
        super().__init__(si)
        self._edge_cost = edge_cost
        self.shortest_word = shortest_word
        self.motion_costs = 0

    def motionCost(self, s1, s2):  # noqa: N802 - OMPL's name
        self.motion_costs += 1
        return ob.Cost(self._edge_cost(s1, s2))
