"""Sampled shortest curves in one compiled call: solve, build the word, sample.

:func:`curve_samples` gives exactly the rows of ``shortest_path(start, goal, r).sample(step)``
(the same kernel, the same word table, the same sampler :func:`rs_ompl.rs.path.sample_segments`)
without building Python ``Segment`` and ``Path`` objects: a motion check of the planner costs
one call here instead of a solve, a path object and a sampling pass.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .angles import wrap_angle
from .geometric import solve
from .jit import KERNEL_SOURCES
from .path import advance_jit, sample_segments
from .validate import as_pose, as_radius, check_reach
from .weighted import weighted_solve
from .words import COUNT as _COUNT
from .words import GEAR as _GEAR
from .words import INDEX as _INDEX
from .words import STEER as _STEER


def _build_curve_word(sources: int):
    """The compiled word of the shortest path; ``sources``
    (:data:`rs_ompl.rs.jit.KERNEL_SOURCES`) is part of its cache key, because it takes in the
    kernel of another file."""

    @njit(cache=True)
    def curve_word(x0, y0, t0, x1, y1, t1, radius, steer, gear, length):
        """The segments of ``shortest_path(start, goal, radius)`` written to ``steer`` (+1 L,
        0 S, -1 R), ``gear`` and ``length`` (metres; arrays of 5 or more); their count, 0
        outside the domain."""
        k, code, _, l0, l1, l2, l3, l4, _, _, flip = solve(x0, y0, t0, x1, y1, t1, radius,
                                                           True)
        if k == 0 or sources < 0:  # (sources is never negative)
            return 0
        f = 1 if flip else 0
        lengths = (l0, l1, l2, l3, l4)
        count = _COUNT[k, code, f]
        for i in range(count):
            steer[i] = _STEER[k, code, f, i]
            gear[i] = _GEAR[k, code, f, i]
            length[i] = lengths[_INDEX[k, code, f, i]] * radius
        return count

    return curve_word


curve_word = _build_curve_word(KERNEL_SOURCES)


def _build_curve_samples(sources: int):
    """The compiled sampler, keyed like :func:`_build_curve_word`."""

    @njit(cache=True)
    def curve_samples_kernel(x0, y0, t0, x1, y1, t1, radius, step):
        """The samples of the shortest path, or a ``(0, 3)`` array outside the domain."""
        steer = np.empty(5, np.int64)
        gear = np.empty(5, np.int64)
        seg = np.empty(5)
        count = curve_word(x0, y0, t0, x1, y1, t1, radius, steer, gear, seg)
        if count == 0 or sources < 0:  # (sources is never negative)
            return np.empty((0, 3))
        return sample_segments(x0, y0, wrap_angle(t0), steer, gear, seg, count, radius, step,
                               x1, y1, wrap_angle(t1))

    return curve_samples_kernel


curve_samples_kernel = _build_curve_samples(KERNEL_SOURCES)
"""Compiled ``(x0, y0, yaw0, x1, y1, yaw1, radius, step) -> (N, 3)`` rows of
:func:`curve_samples` (callable from compiled code), a ``(0, 3)`` array outside the domain."""


def _build_curve_pose(sources: int):
    """The compiled :meth:`rs_ompl.rs.path.Path.pose_at` of the shortest path (keyed like
    :func:`_build_curve_word`)."""

    @njit(cache=True)
    def curve_pose_kernel(x0, y0, t0, x1, y1, t1, radius, s):
        """``shortest_path(start, goal, radius).pose_at(s)``: the pose ``s`` metres along the
        shortest path (the goal itself at or past its end, the start at or before 0; yaw in
        ``(-pi, pi]``), integrated in closed form from the knots as :class:`Path` does; NaNs
        outside the domain."""
        steer = np.empty(5, np.int64)
        gear = np.empty(5, np.int64)
        seg = np.empty(5)
        count = curve_word(x0, y0, t0, x1, y1, t1, radius, steer, gear, seg)
        if count == 0 or sources < 0:  # (sources is never negative)
            return math.nan, math.nan, math.nan
        total = 0.0
        for i in range(count):  # (Path.length is their math.fsum: at most an ulp apart)
            total += seg[i]
        if s >= total:
            return x1, y1, wrap_angle(t1)
        x, y, h = x0, y0, wrap_angle(t0)
        if s <= 0.0:
            return x, y, h
        for i in range(count):
            if s <= seg[i]:
                px, py, ph = advance_jit(x, y, h, steer[i], gear[i], s, radius)
                return px, py, wrap_angle(ph)
            s -= seg[i]
            x, y, h = advance_jit(x, y, h, steer[i], gear[i], seg[i], radius)
        return x1, y1, wrap_angle(t1)

    return curve_pose_kernel


curve_pose_kernel = _build_curve_pose(KERNEL_SOURCES)


def _build_weighted_samples(sources: int):
    """The compiled sampler of the weighted steering function's curve, keyed like
    :func:`_build_curve_word`."""

    @njit(cache=True)
    def weighted_samples_kernel(x0, y0, t0, x1, y1, t1, radius, reverse, cusp, start_gear,
                                step):
        """The samples of the least-cost path (:func:`rs_ompl.rs.weighted.weighted_solve`),
        or a ``(0, 3)`` array outside the domain."""
        c, count, steers, gears, lengths = weighted_solve(x0, y0, t0, x1, y1, t1, radius,
                                                          reverse, cusp, start_gear, True)
        if not c == c or sources < 0:  # NaN outside the domain (sources is never negative)
            return np.empty((0, 3))
        steer = np.empty(5, np.int64)
        gear = np.empty(5, np.int64)
        seg = np.empty(5)
        for k in range(5):
            steer[k], gear[k], seg[k] = steers[k], gears[k], lengths[k]
        return sample_segments(x0, y0, wrap_angle(t0), steer, gear, seg, count, radius, step,
                               x1, y1, wrap_angle(t1))

    return weighted_samples_kernel


weighted_samples_kernel = _build_weighted_samples(KERNEL_SOURCES)
"""Compiled ``(x0, y0, yaw0, x1, y1, yaw1, radius, reverse, cusp, start_gear, step) -> (N, 3)``:
``shortest_path(..., cost=Cost(reverse, cusp), start_gear=...).sample(step)`` row for row."""


def curve_samples(start, goal, turning_radius: float, step: float) -> np.ndarray:
    """``shortest_path(start, goal, turning_radius).sample(step)``, row for row, in one
    compiled call (``(N, 3)``, metres and radians)."""
    step = float(step)
    if not (math.isfinite(step) and step > 0.0):
        raise ValueError(f"step must be finite and positive, got {step!r}")
    a = as_pose(start, "start")
    b = as_pose(goal, "goal")
    r = as_radius(turning_radius)
    check_reach(a, b, r)
    return curve_samples_kernel(*a, *b, r, step)


def curve_samples_unchecked(pair: tuple, turning_radius: float, step: float) -> np.ndarray:
    """:func:`curve_samples` of ``pair = (x0, y0, yaw0, x1, y1, yaw1)`` (floats) for callers
    whose poses and step are valid by construction (a planner's states); any refusal of the
    kernel is explained by :func:`curve_samples`."""
    out = curve_samples_kernel(*pair, turning_radius, step)
    if len(out) == 0:
        return curve_samples(pair[:3], pair[3:], turning_radius, step)
    return out
