"""``ReedsSheppMotionValidator``: checks the Reeds-Shepp curve between two states.

The curve is the one the state space uses (the cached solved path), sampled so that no two
checked poses are more than ``max_gap`` metres apart along the path, and the poses are checked in
one batch by ``poses_valid`` (an ``(N, 3) -> (N,) bool`` function, e.g. the FCL world's).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .compat import ob
from .state_space import GeometricReedsSheppStateSpace


class ReedsSheppMotionValidator(ob.MotionValidator):
    """Motion validator on the exact Reeds-Shepp curve.

    ``max_gap``: the largest arc length (metres) between two checked footprints; with a vehicle
    rectangle of half-diagonal ``h`` and turning radius ``r``, a point of the body moves at most
    ``max_gap * (1 + h / r)`` between checks, so choose ``max_gap`` for the clearance you need.
    """

    def __init__(self, si, space: GeometricReedsSheppStateSpace,
                 poses_valid: Callable[[np.ndarray], np.ndarray], max_gap: float):
        super().__init__(si)
        if not (math.isfinite(max_gap) and max_gap > 0.0):
            raise ValueError(f"max_gap must be finite and positive, got {max_gap!r}")
        self._si = si
        self._space = space
        self._poses_valid = poses_valid
        self.max_gap = float(max_gap)
        self.motions_checked = 0
        self.poses_checked = 0

    def first_invalid(self, s1, s2) -> tuple[int, np.ndarray, float]:
        """Index of the first invalid sample (-1 if none), the samples, and the path length."""
        path = self._space.path(s1, s2)
        poses = path.sample(self.max_gap)
        ok = np.asarray(self._poses_valid(poses), dtype=bool)
        self.motions_checked += 1
        self.poses_checked += len(poses)
        bad = np.flatnonzero(~ok)
        return (int(bad[0]) if bad.size else -1), poses, path.length

    def checkMotion(self, s1, s2, last_valid=None) -> bool:  # noqa: N802 - OMPL's name
        index, poses, length = self.first_invalid(s1, s2)
        if index < 0:
            return True
        if last_valid is not None:
            k = max(index - 1, 0)
            fraction = k / max(len(poses) - 1, 1)
            state = last_valid[0] if isinstance(last_valid, tuple) else last_valid.first
            if state is not None:
                x, y, yaw = poses[k]
                state.setX(float(x))
                state.setY(float(y))
                state.setYaw(float(yaw) - (2.0 * math.pi if yaw >= math.pi else 0.0))
            if hasattr(last_valid, "second"):
                last_valid.second = fraction
        return False
