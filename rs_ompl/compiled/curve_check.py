"""Compiled collision checks of the weighted steering's curves (the gear-aware optimizer's
edges, :mod:`rs_ompl.planning.optimize`).

The curve of :func:`rs_ompl.rs.weighted.weighted_solve` is tested pose by pose with the
three-way footprint test of :mod:`rs_ompl.compiled.footprint`, coarse to fine, stopping at the
first invalid pose; the poses that test leaves open go to FCL (:meth:`World.collides`). The
poses tested are the rows of ``shortest_path(a, b, r, cost=..., start_gear=...).sample(step)``
(:func:`rs_ompl.rs.sampling.weighted_samples_kernel`), so the answer is the world's
``any_invalid`` on those samples, without building them or calling Python per pose.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

import numpy as np

from ..rs.weighted import weighted_solve
from ..world.collision import World
from .footprint import (
    INVALID,
    PENDING,
    VALID,
    FclTable,
    Obstacles,
    Workspace,
    answer_pending,
    fcl_table,
    obstacles,
    row_check,
    word_check,
    workspace,
)
from .jitkey import kjit

_TABLES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def world_obstacles(world: World) -> Obstacles:
    """The compiled tables of ``world`` (:func:`rs_ompl.compiled.footprint.obstacles`), built
    once per world and kept while it lives (their voxels fill as poses are tested)."""
    if world not in _TABLES:
        _TABLES[world] = obstacles(*world.prefilter_arrays)
    return _TABLES[world]


@kjit
def weighted_curve_check(obs, a, b, radius, reverse, cusp, start_gear, step, table, counter,
                         work):
    """``VALID``, ``INVALID`` or ``PENDING`` (see :func:`rs_ompl.compiled.footprint.
    motion_check`) for the least-cost curve from ``a`` to ``b`` (metres, radians) under
    forward + ``reverse`` x backward + ``cusp`` x gear changes after arriving at ``a`` in
    ``start_gear`` (+1, -1, 0), sampled every ``step`` metres or less."""
    c, count, steers, gears, lengths = weighted_solve(a[0], a[1], a[2], b[0], b[1], b[2],
                                                      radius, reverse, cusp, start_gear, True)
    if not c == c:  # NaN: outside the solver's domain, no curve to drive
        return INVALID
    for k in range(5):
        work.steer[k], work.gear[k], work.seg[k] = steers[k], gears[k], lengths[k]
    return word_check(obs, a, b, radius, step, table, counter, work, count)


@dataclass(eq=False)
class CurveCheck:
    """Whether weighted curves are free in ``world`` (a padded :class:`World`), sampled every
    ``step`` metres: :meth:`free`. ``poses`` counts the poses tested, ``fcl_calls`` FCL's."""

    world: World
    step: float
    obstacles: Obstacles = field(init=False)
    table: FclTable = field(init=False)
    work: Workspace = field(init=False)
    counter: np.ndarray = field(init=False)
    fcl_calls: int = 0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.step) and self.step > 0.0):
            raise ValueError(f"step must be finite and positive, got {self.step!r}")
        self.obstacles = world_obstacles(self.world)
        self.table, self.work = fcl_table(), workspace()
        self.counter = np.zeros(1, np.int64)

    @property
    def poses(self) -> int:
        return int(self.counter[0])

    def free(self, steering, a, b, start_gear: int) -> bool:
        """Whether ``steering.path(a, b, start_gear)`` (``steering``: a radius and a cost, see
        :class:`rs_ompl.planning.optimize.Steering`) has no invalid sample."""
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        cost = steering.cost
        self.table.n[:] = 0  # FCL's answers are kept for one curve
        while True:
            ok = weighted_curve_check(self.obstacles, a, b, float(steering.radius),
                                      float(cost.reverse), float(cost.cusp), int(start_gear),
                                      float(self.step), self.table, self.counter, self.work)
            if ok != PENDING:
                return ok == VALID
            self.table, calls = answer_pending(self.table, self.world.collides)
            self.fcl_calls += calls


@kjit
def first_invalid_row(obs, poses, start, table):
    """The first row of ``poses`` ``(N, 3)`` from ``start`` on that is invalid (its index),
    -1 when none is, or ``-2 - k`` when row ``k`` waits for FCL (in ``table.pending``), every
    row before it valid."""
    for k in range(start, poses.shape[0]):
        answer = row_check(obs, poses[k, 0], poses[k, 1], poses[k, 2], table)
        if answer == INVALID:
            return k
        if answer == PENDING:
            return -2 - k
    return -1


@dataclass(eq=False)
class PoseCheck:
    """The answers of ``world``'s :meth:`~rs_ompl.world.World.first_invalid` and
    :meth:`~rs_ompl.world.World.any_invalid` on rows of poses, by the compiled three-way
    footprint test, FCL only for the poses it leaves open (the tight-end stage's checks: in a
    slot every pose is near an obstacle, where the world's pre-filter clears none)."""

    world: World
    obstacles: Obstacles = field(init=False)
    table: FclTable = field(init=False)
    fcl_calls: int = 0

    def __post_init__(self) -> None:
        self.obstacles = world_obstacles(self.world)
        self.table = fcl_table()

    def first_invalid(self, poses: np.ndarray) -> int:
        """Index of the first invalid row of ``poses`` ``(N, 3)``, -1 when all are valid."""
        poses = np.ascontiguousarray(poses, dtype=float).reshape(-1, 3)
        self.table.n[:] = 0  # FCL's answers are kept for one row set
        start = 0
        while True:
            k = first_invalid_row(self.obstacles, poses, start, self.table)
            if k >= -1:
                return k
            start = -2 - k
            self.table, calls = answer_pending(self.table, self.world.collides)
            self.fcl_calls += calls

    def any_invalid(self, poses: np.ndarray) -> bool:
        return self.first_invalid(poses) >= 0


__all__ = ["INVALID", "VALID", "CurveCheck", "PoseCheck", "first_invalid_row",
           "weighted_curve_check", "world_obstacles"]
