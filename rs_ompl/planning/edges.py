"""The gear-aware optimizer's edges (:mod:`rs_ompl.planning.optimize`): the weighted steering
curves that join its nodes, and the collision checks that decide which are free."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..rs.cost import Cost
from ..rs.path import Path
from ..rs.sampling import weighted_samples_kernel
from ..rs.solver import shortest_path
from ..rs.word_summary import weighted_summaries


@dataclass(frozen=True)
class Steering:
    """The curves the optimizer joins nodes with: the weighted steering function for turning
    radius ``radius`` and ``cost``, from a start reached in a given gear (+1, -1)."""

    radius: float
    cost: Cost

    def batch(self, starts: np.ndarray, goals: np.ndarray, start_gear: int):
        """``(cost, first_gear, last_gear)`` arrays of the curves of row pairs."""
        return weighted_summaries(starts, goals, self.radius, self.cost.reverse,
                                  self.cost.cusp, start_gear)

    def path(self, a, b, start_gear: int) -> Path:
        return shortest_path(tuple(map(float, a)), tuple(map(float, b)), self.radius,
                             cost=self.cost, start_gear=start_gear)

    def samples(self, a, b, start_gear: int, step: float) -> np.ndarray:
        """``path(a, b, start_gear).sample(step)``, row for row, in one compiled call."""
        return weighted_samples_kernel(*map(float, a), *map(float, b), self.radius,
                                       self.cost.reverse, self.cost.cusp, start_gear, step)


@dataclass(frozen=True)
class SampledCheck:
    """A curve is free when ``any_invalid`` finds no invalid pose among its samples every
    ``step`` metres (e.g. a padded :meth:`rs_ompl.world.World.any_invalid`; the compiled
    :class:`rs_ompl.compiled.curve_check.CurveCheck` answers the same, faster)."""

    any_invalid: Callable[[np.ndarray], bool]
    step: float

    def free(self, steering: Steering, a, b, start_gear: int) -> bool:
        """Whether ``steering.path(a, b, start_gear)`` is free, without building the path."""
        return not self.any_invalid(steering.samples(a, b, start_gear, self.step))


@dataclass(frozen=True)
class EdgeCheck:
    """Collision check of a curve: free when any check of ``checks`` (objects with
    ``free(steering, a, b, start_gear)``, each conservative for the true footprint: e.g. the
    planner's and the tight-end stage's finer one) finds it free."""

    checks: tuple

    def free_curve(self, steering: Steering, a, b, start_gear: int) -> bool:
        """Whether ``steering.path(a, b, start_gear)`` is free, without building the path."""
        return any(c.free(steering, a, b, start_gear) for c in self.checks)
