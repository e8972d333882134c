"""``GeometricReedsSheppStateSpace``: OMPL's SE(2) space with our metric and our curves.

OMPL's planners, ``PathSimplifier`` and ``PathGeometric.interpolate`` call ``distance`` and
``interpolate`` of the space; here both come from :func:`rs_ompl.shortest_path`. The solved path
of the most recent pairs is cached, so distance, interpolation and motion checking of the same
pair solve it once (OMPL's own ``ReedsSheppStateSpace`` solves it 2-3 times per checked motion);
``distance`` calls the compiled kernel directly, which costs less than a cache lookup.
"""

from __future__ import annotations

import math
from collections import OrderedDict

from ..rs.geometric import distance_one as _distance_kernel
from ..rs.path import Path
from ..rs.solver import shortest_path
from ..rs.validate import as_radius
from .compat import ob


class GeometricReedsSheppStateSpace(ob.SE2StateSpace):
    """SE(2) with the exact Reeds-Shepp metric of the switching-vector solver.

    ``turning_radius`` in metres; ``cache_size`` solved paths are kept (least recently used
    first out).
    """

    def __init__(self, turning_radius: float = 1.0, cache_size: int = 4096):
        super().__init__()
        self.turning_radius = as_radius(turning_radius)
        self._cache: OrderedDict = OrderedDict()
        self._cache_size = int(cache_size)
        self.distance_calls = 0
        self.interpolate_calls = 0
        self.solves = 0

    @staticmethod
    def pose(state) -> tuple[float, float, float]:
        """``(x, y, yaw)`` of an SE(2) state."""
        return (state.getX(), state.getY(), state.getYaw())

    def path(self, s1, s2) -> Path:
        """The (cached) shortest path between two states."""
        key = (s1.getX(), s1.getY(), s1.getYaw(), s2.getX(), s2.getY(), s2.getYaw())
        hit = self._cache.get(key)
        if hit is not None:
            self._cache.move_to_end(key)
            return hit
        self.solves += 1
        path = shortest_path(key[:3], key[3:], self.turning_radius)
        self._cache[key] = path
        if len(self._cache) > self._cache_size:
            self._cache.popitem(last=False)
        return path

    def distance(self, s1, s2) -> float:
        # The compiled kernel is cheaper than a cache lookup, so distances are not cached; OMPL
        # states always hold finite numbers, so the kernel is called without re-validation.
        self.distance_calls += 1
        return _distance_kernel(s1.getX(), s1.getY(), s1.getYaw(), s2.getX(), s2.getY(),
                                s2.getYaw(), self.turning_radius)

    def interpolate(self, s1, s2, t, state) -> None:
        self.interpolate_calls += 1
        if t >= 1.0:
            x, y, yaw = s2.getX(), s2.getY(), s2.getYaw()
        elif t <= 0.0:
            x, y, yaw = s1.getX(), s1.getY(), s1.getYaw()
        else:
            path = self.path(s1, s2)
            x, y, yaw = path.pose_at(t * path.length)
            if yaw >= math.pi:  # OMPL's SO(2) range is [-pi, pi), ours (-pi, pi]
                yaw -= 2.0 * math.pi
        state.setX(x)
        state.setY(y)
        state.setYaw(yaw)
