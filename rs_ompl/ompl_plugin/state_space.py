"""``GeometricReedsSheppStateSpace``: OMPL's SE(2) space with our metric and our curves.

OMPL's planners, ``PathSimplifier`` and ``PathGeometric.interpolate`` call ``distance`` and
``interpolate`` of the space; here both come from :func:`rs_ompl.shortest_path`. The solved path
of the most recent pairs is cached, so distance, interpolation and motion checking of the same
pair solve it once (OMPL's own ``ReedsSheppStateSpace`` solves it 2-3 times per checked motion);
``distance`` calls the compiled kernel directly, which costs less than a cache lookup.
"""

from __future__ import annotations

import math
import sys
import threading
from collections import OrderedDict

from ..rs.geometric import distance_one as _distance_kernel
from ..rs.path import Path
from ..rs.solver import shortest_path
from ..rs.validate import as_radius
from .compat import ob, to_ompl_yaw


class GeometricReedsSheppStateSpace(ob.SE2StateSpace):
    """SE(2) with the exact Reeds-Shepp metric of the switching-vector solver.

    ``turning_radius`` in metres; ``cache_size`` solved paths are kept (least recently used
    first out).
    """

    def __init__(self, turning_radius: float = 1.0, cache_size: int = 4096):
        super().__init__()
        self.turning_radius = as_radius(turning_radius)
        self._cache: OrderedDict = OrderedDict()
        self._lock = threading.Lock()
        self._cache_size = int(cache_size)
        self.distance_calls = 0
        self.interpolate_calls = 0
        self.solves = 0

    def getMaximumExtent(self) -> float:  # noqa: N802 - OMPL's name
        """An upper bound of the distance between two states in the bounds (metres).

        OMPL's SE(2) extent (the bounds' diagonal and pi) can be shorter than a Reeds-Shepp
        path; the path R S R between any two poses is at most ``D + 2 r`` straight and two arcs
        under a full turn each, so ``D + (2 + 4 pi) r`` bounds the optimum (D: the diagonal).
        """
        b = self.getBounds()
        diagonal = math.hypot(b.high[0] - b.low[0], b.high[1] - b.low[1])
        return diagonal + (2.0 + 4.0 * math.pi) * self.turning_radius

    def sanityChecks(self) -> None:  # noqa: N802 - OMPL's name
        """OMPL's checks of the space, all of them, interpolation included.

        The tolerance is not float epsilon: the exact Reeds-Shepp distance grows like the
        square root of a sideways offset, so two states that agree to rounding (1e-16 of the
        bounds) are ~1e-7 apart. ``20 sqrt(eps * extent * r)`` covers that and nothing more
        (OMPL's own ReedsSheppStateSpace skips the interpolation checks and uses 0.1).
        """
        eps = sys.float_info.epsilon
        tol = 20.0 * math.sqrt(eps * max(1.0, self.getMaximumExtent()) * self.turning_radius)
        # Boost.Python routes the C++ call back to this override while it exists on the class,
        # so it is taken off for the duration of the call (a diagnostic, not thread-safe).
        cls = GeometricReedsSheppStateSpace
        override = cls.__dict__["sanityChecks"]
        del cls.sanityChecks
        try:
            ob.SE2StateSpace.sanityChecks(self, eps, tol, 0xFFFFFFFF)
        finally:
            cls.sanityChecks = override

    @staticmethod
    def pose(state) -> tuple[float, float, float]:
        """``(x, y, yaw)`` of an SE(2) state."""
        return (state.getX(), state.getY(), state.getYaw())

    def path(self, s1, s2) -> Path:
        """The (cached) shortest path between two states."""
        key = (s1.getX(), s1.getY(), s1.getYaw(), s2.getX(), s2.getY(), s2.getYaw())
        with self._lock:  # planners may call from several threads
            hit = self._cache.get(key)
            if hit is not None:
                self._cache.move_to_end(key)
                return hit
        self.solves += 1
        path = shortest_path(key[:3], key[3:], self.turning_radius)
        self._remember(key, path)
        return path

    def _remember(self, key: tuple, path: Path) -> None:
        with self._lock:
            self._cache[key] = path
            if len(self._cache) > self._cache_size:
                self._cache.popitem(last=False)

    def distance(self, s1, s2) -> float:
        # The compiled kernel is cheaper than a cache lookup, so distances are not cached; OMPL
        # states always hold finite numbers, so the kernel is called without re-validation.
        self.distance_calls += 1
        return _distance_kernel(s1.getX(), s1.getY(), s1.getYaw(), s2.getX(), s2.getY(),
                                s2.getYaw(), self.turning_radius, True)

    def interpolate(self, s1, s2, t, state) -> None:
        self.interpolate_calls += 1
        if t >= 1.0:
            x, y, yaw = s2.getX(), s2.getY(), s2.getYaw()
        elif t <= 0.0:
            x, y, yaw = s1.getX(), s1.getY(), s1.getYaw()
        else:
            path = self.path(s1, s2)
            x, y, yaw = path.pose_at(t * path.length)
            yaw = to_ompl_yaw(yaw)  # OMPL's SO(2) range is [-pi, pi), ours (-pi, pi]
            # Remember the rest of this curve from the new state: where words tie, a later
            # interpolation from it towards s2 continues along the same curve (OMPL's path
            # subdivision and sanityChecks rely on that) rather than another word as short.
            self._remember((x, y, yaw, s2.getX(), s2.getY(), s2.getYaw()),
                           path.rest(t * path.length))
        state.setX(x)
        state.setY(y)
        state.setYaw(yaw)
